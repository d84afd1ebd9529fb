//! The turning studies of issue 14, item 5 (`docs/ROBUSTNESS.md`, "Turning"): the paper's robot
//! with the spatial model (`[plant] model = "spatial"`), its planar controller on the sum of the
//! wheel torques and a heading law on their difference.
//!
//! ```text
//! cargo run --release -p twip-sim --example turning_study -- <STUDY> [--threads N] [--out DIR]
//!     [--runs N] [--seed S] [--ramp SECONDS]
//! ```
//!
//! `STUDY` is one of
//!
//! - `roa`: the region of attraction in (θ0, θ̇0) while the robot spins. For each yaw rate
//!   ω ∈ {0, 1, 2, 4} rad/s, `scenarios/study-roa.toml` (the paper's robot and its default
//!   cascade believing the paper's robot, holding x = 0, 5 s, RK4 at 1 ms) with
//!   `plant.model = "spatial"`, `initial.psi_dot = ω` and `[heading] kind = "spin", rate = ω,
//!   start = 0, ramp = 1e-6` (`--ramp`): the robot spins at ω from t = 0 and the reference does
//!   from the first sample after it; the heading law is the default, `adaptive_robust`. (The spin
//!   reference starts at rate 0: a longer ramp is a rate error under a robot spinning at ω, and a
//!   short one asks for `ψ̈_ref` up to 1.875 ω / ramp. With 0.01 s, 750 rad/s² at ω = 4, the
//!   adaptive-robust law, whose sampled switching term needs `|Y| < 9.5 rad/s²`
//!   (`twip_core::control::heading::robust`), chatters for those 10 ms with ±14 N·m and normal
//!   forces of ±700 N, which the study would measure instead of the spin.) A 25 × 17 grid
//!   θ0 ∈ [−1.2, 1.2] rad × θ̇0 ∈ [−4, 4] rad/s. A cell is **inside** when the run does not fall
//!   and ends with |θ| < 0.05 rad (its last sample); the column "held" is `twip roa`'s stricter
//!   "recovered" (|θ| < 0.05 rad at every sample of the last second, `study::roa`), so that each
//!   row can be checked against `twip roa` on the same grid and overrides. Cells where a wheel
//!   would lift (a negative normal force: the model, which keeps both wheels on the ground, is
//!   then no longer valid) are counted, and those where it does at t = 0 (the initial state).
//! - `circle_speed`: the largest speed at which each closed-loop controller kind
//!   ([`closed_loop_kinds`], each with its defaults and the file's belief: `--set
//!   controller.kind=K`, which keeps the file's `[controller.heading]`, the `adaptive_robust` law
//!   with its defaults) follows a circle of radius 1 m with the paper's robot.
//!   `max_lateral_accel = 100` and `max_yaw_rate = 100` so that the path's `speed` is what is
//!   tested. The follower accelerates and brakes at `max_accel` (0.5 m/s², its default) along the
//!   path, so one turn at speed v needs `1 + v²/(a·2πR)` turns (run-up and braking included):
//!   with a single turn the speed profile would cap the peak at `sqrt(a·2πR)` = 1.77 m/s. The
//!   run lasts the speed profile's time plus 5 s. A run **follows** when it does not fall,
//!   travels at least the path's length less 0.1 m (it goes all the way round; running past the
//!   end is not held against it: the follower's reference chases a robot that overshoots the
//!   end, see `docs/ROBUSTNESS.md`) and its cross-track error stays below 0.1 m. Bisection over
//!   the speeds 0.1, 0.15, ..., 5 m/s for the largest that follows, and again for the largest
//!   that follows with both wheels on the ground; a scan every 0.25 m/s checks that both are
//!   monotonic (the table says where they are not). A kind that does not follow at 0.1 m/s is
//!   reported with its reason and not bisected.
//! - `figure_eight`: `scenarios/turn-figure-eight.toml` (1 m lobes, 0.5 m/s, 30 s) with ±30 %
//!   parameter errors, for each heading law (`pd`, `lqr`, `adaptive_robust`). Set `belief`: the
//!   true robot is the paper's, the controllers' belief (`controller.nominal.*`, all ten of the
//!   spatial model's parameters) is drawn uniformly within ±30 % of it, independently per key.
//!   Set `plant`: the belief is the paper's robot (`controller.nominal.from = "paper"`), the true
//!   robot's ten parameters (`plant.*`) are drawn. Run `i` draws from stream `i` of ChaCha8
//!   seeded with `--seed` (1), in the order of [`PARAM_KEYS`], exactly as `twip sweep --vary
//!   KEY=pct(30)` draws, and the three heading laws see the same draws. `--runs` (200) per set
//!   and law. The issue's criterion: RMS cross-track < 0.02 m and max |θ| < 0.2 rad (and no
//!   fall); wheel lifts are counted too.
//! - `all`: the three in turn.
//!
//! Each study prints a table (Markdown) and its wall time, and writes CSV files below `--out`
//! (default `out/turning-study`): `roa/roa.csv` and `roa/roa_summary.csv`;
//! `circle_speed/circle_speed.csv` (every run), `circle_speed/circle_speed_summary.csv` and the
//! base scenario `circle_speed/circle.toml` (a single run: `twip simulate DIR/circle.toml --set
//! controller.kind=K --set path.speed=V --set path.turns=T --set simulation.duration=D`, with T
//! and D from `circle_speed.csv`); `figure_eight/figure_eight.csv` (every run with its drawn
//! values) and `figure_eight/figure_eight_summary.csv`. The results depend only on the arguments,
//! not on `--threads` (default 2).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;
use twip_core::spatial::{SPATIAL_PARAM_NAMES, SpatialParams};
use twip_sim::scenario::{Edit, closed_loop_kinds};
use twip_sim::study::{Axis, exact, percentile};
use twip_sim::{Scenario, run_scenario};

/// The repository's `scenarios/` directory.
fn scenarios_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

/// Command-line settings.
struct Args {
    study: String,
    threads: usize,
    out: PathBuf,
    runs: u64,
    seed: u64,
    ramp: f64,
}

const USAGE: &str = "usage: turning_study <roa|circle_speed|figure_eight|all> [--threads N] [--out DIR] [--runs N] [--seed S] [--ramp SECONDS]";

fn parse_args() -> Result<Args, String> {
    let mut it = std::env::args().skip(1);
    let mut args = Args {
        study: String::new(),
        threads: 2,
        out: PathBuf::from("out/turning-study"),
        runs: 200,
        seed: 1,
        ramp: 1e-6,
    };
    while let Some(a) = it.next() {
        let mut value = |name: &str| it.next().ok_or_else(|| format!("{name} needs a value"));
        match a.as_str() {
            "--threads" => {
                args.threads = value("--threads")?.parse().map_err(|e| format!("--threads: {e}"))?
            }
            "--out" => args.out = PathBuf::from(value("--out")?),
            "--runs" => args.runs = value("--runs")?.parse().map_err(|e| format!("--runs: {e}"))?,
            "--ramp" => args.ramp = value("--ramp")?.parse().map_err(|e| format!("--ramp: {e}"))?,
            "--seed" => args.seed = value("--seed")?.parse().map_err(|e| format!("--seed: {e}"))?,
            "-h" | "--help" => return Err(USAGE.into()),
            s if s.starts_with('-') => return Err(format!("unknown option `{s}`\n{USAGE}")),
            s if args.study.is_empty() => args.study = s.to_string(),
            s => return Err(format!("unexpected argument `{s}`\n{USAGE}")),
        }
    }
    if !["roa", "circle_speed", "figure_eight", "all"].contains(&args.study.as_str()) {
        return Err(USAGE.into());
    }
    Ok(args)
}

fn main() {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let pool = rayon::ThreadPoolBuilder::new().num_threads(args.threads).build().expect("thread pool");
    let studies: Vec<&str> = match args.study.as_str() {
        "all" => vec!["roa", "circle_speed", "figure_eight"],
        s => vec![s],
    };
    for study in studies {
        let dir = args.out.join(study);
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
        let t0 = Instant::now();
        pool.install(|| match study {
            "roa" => roa(&dir, args.ramp),
            "circle_speed" => circle_speed(&dir),
            _ => figure_eight(&dir, args.runs, args.seed),
        });
        println!(
            "\n{study}: {:.1} s wall time on {} thread(s); CSV in {}\n",
            t0.elapsed().as_secs_f64(),
            args.threads,
            dir.display()
        );
    }
}

fn write(dir: &Path, name: &str, text: &str) {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
}

/// A scenario from `path` with `--set` overrides (panics with the error: the study's own inputs).
fn load(path: &Path, overrides: &[String]) -> Scenario {
    Scenario::from_file(path, overrides).unwrap_or_else(|e| panic!("{e}"))
}

fn number(key: &str, v: f64) -> Edit {
    Edit::number(key, v).unwrap_or_else(|e| panic!("{key}: {e}"))
}

fn pct(sorted: &[f64], q: f64) -> f64 {
    percentile(sorted, q).unwrap_or(f64::NAN)
}

// ---------------------------------------------------------------------------------------------
// Region of attraction while spinning

/// The yaw rates of the region-of-attraction study [rad/s].
pub const ROA_YAW_RATES: [f64; 4] = [0.0, 1.0, 2.0, 4.0];

/// The `--set` overrides that make `scenarios/study-roa.toml` spin at `omega` from t = 0.
fn roa_overrides(omega: f64, ramp: f64) -> Vec<String> {
    vec![
        "plant.model=\"spatial\"".into(),
        format!("initial.psi_dot={}", exact(omega)),
        "heading.kind=\"spin\"".into(),
        format!("heading.rate={}", exact(omega)),
        "heading.start=0.0".into(),
        format!("heading.ramp={}", exact(ramp)),
    ]
}

/// One cell of the grid.
struct RoaCell {
    omega: f64,
    theta0: f64,
    theta_dot0: f64,
    fell: bool,
    /// `|θ| < 0.05` at the last sample (and not fallen).
    inside: bool,
    /// `|θ| < 0.05` over the last second (`twip roa`'s "recovered").
    held: bool,
    lift: Option<f64>,
    min_normal_force: f64,
    error: Option<String>,
}

impl RoaCell {
    /// Inside, and both wheels on the ground throughout.
    fn inside_grounded(&self) -> bool {
        self.inside && self.lift.is_none()
    }
}

fn roa_cell(base: &Scenario, omega: f64, theta0: f64, theta_dot0: f64) -> RoaCell {
    let mut cell = RoaCell {
        omega,
        theta0,
        theta_dot0,
        fell: false,
        inside: false,
        held: false,
        lift: None,
        min_normal_force: f64::NAN,
        error: None,
    };
    let sc = match base.edited(&[number("initial.theta", theta0), number("initial.theta_dot", theta_dot0)]) {
        Ok(sc) => sc,
        Err(e) => {
            cell.error = Some(e.to_string());
            return cell;
        }
    };
    let run = match run_scenario(&sc, true) {
        Ok(r) => r,
        Err(e) => {
            cell.error = Some(e.to_string());
            return cell;
        }
    };
    let turning = run.summary.turning.expect("a spatial run");
    cell.lift = turning.wheel_lift.map(|l| l.t);
    cell.min_normal_force = turning.min_normal_force;
    cell.fell = run.summary.fell;
    if cell.fell {
        return cell;
    }
    let tr = run.trajectory.expect("recorded");
    let (t, theta) = (tr.column("t").expect("t"), tr.column("theta").expect("theta"));
    let upright = twip_sim::metrics::UPRIGHT_ANGLE;
    cell.inside = theta.last().is_some_and(|th| th.abs() < upright);
    // As `study::roa` classifies with hold = 1 s: the final upright stretch starts by end - 1 s.
    let entry = theta.iter().rposition(|th| !(th.abs() < upright)).map_or(0, |j| j + 1);
    cell.held = t.get(entry).is_some_and(|&te| te <= run.summary.duration - 1.0 + 1e-9);
    cell
}

fn roa(dir: &Path, ramp: f64) {
    let path = scenarios_dir().join("study-roa.toml");
    let theta0 = Axis { start: -1.2, end: 1.2, points: 25 }.values();
    let theta_dot0 = Axis { start: -4.0, end: 4.0, points: 17 }.values();
    let per = theta0.len() * theta_dot0.len();
    let bases: Vec<Scenario> = ROA_YAW_RATES.iter().map(|&w| load(&path, &roa_overrides(w, ramp))).collect();
    let cells: Vec<RoaCell> = (0..ROA_YAW_RATES.len() * per)
        .into_par_iter()
        .map(|n| {
            let (w, rest) = (n / per, n % per);
            let (i, j) = (rest / theta_dot0.len(), rest % theta_dot0.len());
            roa_cell(&bases[w], ROA_YAW_RATES[w], theta0[i], theta_dot0[j])
        })
        .collect();
    let mut csv = String::from(
        "psi_dot0,theta0,theta_dot0,outcome,inside,held_last_1s,wheel_lift_t,min_normal_force,error\n",
    );
    for c in &cells {
        let outcome = if c.error.is_some() {
            "error"
        } else if c.fell {
            "fell"
        } else if c.inside {
            "inside"
        } else {
            "not_upright"
        };
        let _ = writeln!(
            csv,
            "{},{},{},{outcome},{},{},{},{},{}",
            exact(c.omega),
            exact(c.theta0),
            exact(c.theta_dot0),
            c.inside,
            c.held,
            c.lift.map(exact).unwrap_or_default(),
            exact(c.min_normal_force),
            c.error.as_deref().unwrap_or("").replace([',', '\n'], ";"),
        );
    }
    write(dir, "roa.csv", &csv);
    println!(
        "## Region of attraction while spinning ({} × {} grid, 5 s runs)\n",
        theta0.len(),
        theta_dot0.len()
    );
    println!(
        "| ψ̇0 = ψ̇_ref [rad/s] | inside (ends \\|θ\\| < 0.05) | held over the last 1 s (`twip roa`) | fell | not upright | inside, both wheels down throughout | a wheel lifts (at t = 0) | errors |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    let mut summary = String::from(
        "psi_dot0,cells,inside,fraction_inside,held_last_1s,fraction_held,fell,not_upright,inside_grounded,fraction_inside_grounded,wheel_lift,wheel_lift_at_t0,errors\n",
    );
    for &w in &ROA_YAW_RATES {
        let mine: Vec<&RoaCell> = cells.iter().filter(|c| c.omega == w).collect();
        let n = mine.len();
        let count = |f: &dyn Fn(&RoaCell) -> bool| mine.iter().filter(|c| f(c)).count();
        let inside = count(&|c| c.inside);
        let held = count(&|c| c.held);
        let fell = count(&|c| c.fell);
        let errors = count(&|c| c.error.is_some());
        let not_upright = n - inside - fell - errors;
        let grounded = count(&|c| c.inside_grounded());
        let lift = count(&|c| c.lift.is_some());
        let lift0 = count(&|c| c.lift == Some(0.0));
        let f = |k: usize| 100.0 * k as f64 / n as f64;
        println!(
            "| {w} | {inside}/{n} ({:.1} %) | {held} ({:.1} %) | {fell} | {not_upright} | {grounded} ({:.1} %) | {lift} ({lift0}) | {errors} |",
            f(inside),
            f(held),
            f(grounded)
        );
        let _ = writeln!(
            summary,
            "{},{n},{inside},{},{held},{},{fell},{not_upright},{grounded},{},{lift},{lift0},{errors}",
            exact(w),
            exact(inside as f64 / n as f64),
            exact(held as f64 / n as f64),
            exact(grounded as f64 / n as f64)
        );
    }
    write(dir, "roa_summary.csv", &summary);
}

// ---------------------------------------------------------------------------------------------
// The largest speed on a 1 m circle

/// The circle study's base scenario (written to `circle.toml` in the output directory).
pub const CIRCLE_TOML: &str = r#"# The circle-speed study of crates/twip-sim/examples/turning_study.rs: the paper's robot on a circle
# of radius 1 m. `speed`, `turns` and the duration are set per run (`--set`); the lateral
# acceleration and yaw-rate limits are high so that the speed profile is capped by `speed` only.
name = "Circle of radius 1 m, turning study"

[plant]
model = "spatial"

[simulation]
duration = 20.0

[controller]
kind = "adaptive_robust_fuzzy"

[controller.heading]
kind = "adaptive_robust"

[path]
kind = "circle"
radius = 1.0
turns = 1.0
speed = 0.5
max_lateral_accel = 100.0
max_yaw_rate = 100.0
"#;

const CIRCLE_RADIUS: f64 = 1.0;
/// The follower's default `max_accel` [m/s²] (`FollowerConfig::paper`).
const CIRCLE_ACCEL: f64 = 0.5;
/// The speed grid: 0.1 + 0.05 k m/s, k = 0..=98.
const SPEED_STEPS: usize = 98;

fn grid_speed(k: usize) -> f64 {
    // Rounded to the 0.01 m/s grid so that speeds print and read back as written.
    ((10.0 + 5.0 * k as f64).round()) / 100.0
}

/// Turns and duration for one full turn at speed `v` after the run-up and before the braking.
fn circle_plan(v: f64) -> (f64, f64) {
    let lap = 2.0 * std::f64::consts::PI * CIRCLE_RADIUS;
    let turns = 1.0 + v * v / (CIRCLE_ACCEL * lap);
    let duration = 2.0 * v / CIRCLE_ACCEL + lap / v + 5.0;
    (turns, (duration * 10.0).ceil() / 10.0)
}

/// One run of the circle study.
#[derive(Clone)]
struct CircleRun {
    kind: String,
    speed: f64,
    turns: f64,
    duration: f64,
    fell: bool,
    /// The path's length less the arc length travelled at the end [m] (negative: past the end).
    short: f64,
    max_cross_track: f64,
    rms_cross_track: f64,
    max_theta: f64,
    lift: Option<f64>,
    min_normal_force: f64,
    error: Option<String>,
}

impl CircleRun {
    fn follows(&self) -> bool {
        self.error.is_none() && !self.fell && self.short < 0.1 && self.max_cross_track < 0.1
    }

    fn follows_grounded(&self) -> bool {
        self.follows() && self.lift.is_none()
    }

    fn why_not(&self) -> String {
        if let Some(e) = &self.error {
            return format!("error: {e}");
        }
        let mut v = Vec::new();
        if self.fell {
            v.push("fell".to_string());
        }
        if self.short >= 0.1 {
            v.push(format!("{:.2} m short of the end", self.short));
        }
        if self.max_cross_track >= 0.1 {
            v.push(format!("max cross-track {:.2} m", self.max_cross_track));
        }
        if v.is_empty() { "follows".into() } else { v.join(", ") }
    }
}

fn circle_run(kind: &str, speed: f64) -> CircleRun {
    let (turns, duration) = circle_plan(speed);
    let overrides = vec![
        format!("controller.kind={kind}"),
        format!("path.speed={}", exact(speed)),
        format!("path.turns={}", exact(turns)),
        format!("simulation.duration={}", exact(duration)),
    ];
    let mut out = CircleRun {
        kind: kind.to_string(),
        speed,
        turns,
        duration,
        fell: false,
        short: f64::NAN,
        max_cross_track: f64::NAN,
        rms_cross_track: f64::NAN,
        max_theta: f64::NAN,
        lift: None,
        min_normal_force: f64::NAN,
        error: None,
    };
    let run = Scenario::from_toml_str(CIRCLE_TOML, "circle.toml", &overrides)
        .map_err(|e| e.to_string())
        .and_then(|sc| run_scenario(&sc, false).map_err(|e| e.to_string()));
    match run {
        Err(e) => out.error = Some(e),
        Ok(run) => {
            let s = run.summary;
            let t = s.turning.expect("a spatial run");
            out.fell = s.fell;
            out.short = CIRCLE_RADIUS * 2.0 * std::f64::consts::PI * turns - s.final_state.x;
            out.max_cross_track = t.max_abs_cross_track.unwrap_or(f64::NAN);
            out.rms_cross_track = t.rms_cross_track.unwrap_or(f64::NAN);
            out.max_theta = s.max_abs_theta;
            out.lift = t.wheel_lift.map(|l| l.t);
            out.min_normal_force = t.min_normal_force;
        }
    }
    out
}

/// The largest grid index for which `ok` holds, by bisection (`ok(0)` holds, `ok` assumed
/// monotonic); the runs made are appended to `log`.
fn bisect(kind: &str, ok: fn(&CircleRun) -> bool, log: &mut Vec<CircleRun>) -> usize {
    let run_at = |k: usize, log: &mut Vec<CircleRun>| -> bool {
        let r = match log.iter().find(|r| r.speed == grid_speed(k)) {
            Some(r) => r.clone(),
            None => {
                let r = circle_run(kind, grid_speed(k));
                log.push(r.clone());
                r
            }
        };
        ok(&r)
    };
    let (mut lo, mut hi) = (0, SPEED_STEPS);
    if run_at(hi, log) {
        return hi;
    }
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if run_at(mid, log) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// A kind's result.
struct CircleResult {
    kind: String,
    /// `None`: does not follow even at the lowest speed (the run says why).
    v_max: Option<f64>,
    v_grounded: Option<f64>,
    at_v_max: CircleRun,
    first_failure: Option<CircleRun>,
    /// Scan speeds at which the outcome contradicts the bisection (non-monotonic).
    scan_contradictions: Vec<String>,
    runs: Vec<CircleRun>,
}

fn circle_kind(kind: &str) -> CircleResult {
    let mut log = vec![circle_run(kind, grid_speed(0))];
    let slow = log[0].clone();
    if !slow.follows() {
        return CircleResult {
            kind: kind.into(),
            v_max: None,
            v_grounded: None,
            at_v_max: slow.clone(),
            first_failure: Some(slow),
            scan_contradictions: vec![],
            runs: log,
        };
    }
    let k_max = bisect(kind, CircleRun::follows, &mut log);
    let k_grounded = if slow.follows_grounded() {
        Some(bisect(kind, CircleRun::follows_grounded, &mut log))
    } else {
        None
    };
    let find = |log: &[CircleRun], k: usize| log.iter().find(|r| r.speed == grid_speed(k)).cloned();
    let at_v_max = find(&log, k_max).expect("ran");
    let first_failure = (k_max < SPEED_STEPS).then(|| find(&log, k_max + 1).expect("ran"));
    // The monotonicity check: every 0.25 m/s (grid index 3 + 5 j).
    let mut scan_contradictions = Vec::new();
    for k in (3..=SPEED_STEPS).step_by(5) {
        let r = match find(&log, k) {
            Some(r) => r,
            None => {
                let r = circle_run(kind, grid_speed(k));
                log.push(r.clone());
                r
            }
        };
        if r.follows() != (k <= k_max) {
            scan_contradictions.push(format!(
                "{} m/s {}",
                r.speed,
                if r.follows() { "follows" } else { "fails" }
            ));
        }
        if let Some(kg) = k_grounded
            && r.follows_grounded() != (k <= kg)
        {
            scan_contradictions.push(format!(
                "{} m/s {} grounded",
                r.speed,
                if r.follows_grounded() { "follows" } else { "not" }
            ));
        }
    }
    log.sort_by(|a, b| a.speed.total_cmp(&b.speed));
    CircleResult {
        kind: kind.into(),
        v_max: Some(grid_speed(k_max)),
        v_grounded: k_grounded.map(grid_speed),
        at_v_max,
        first_failure,
        scan_contradictions,
        runs: log,
    }
}

fn circle_speed(dir: &Path) {
    write(dir, "circle.toml", CIRCLE_TOML);
    let kinds = closed_loop_kinds();
    let results: Vec<CircleResult> = kinds.par_iter().map(|k| circle_kind(k)).collect();
    let mut csv = String::from(
        "controller,speed,turns,duration,follows,fell,short_of_end,max_cross_track,rms_cross_track,max_abs_theta,wheel_lift_t,min_normal_force,error\n",
    );
    for r in &results {
        for c in &r.runs {
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{},{},{},{},{},{},{}",
                c.kind,
                exact(c.speed),
                exact(c.turns),
                exact(c.duration),
                c.follows(),
                c.fell,
                exact(c.short),
                exact(c.max_cross_track),
                exact(c.rms_cross_track),
                exact(c.max_theta),
                c.lift.map(exact).unwrap_or_default(),
                exact(c.min_normal_force),
                c.error.as_deref().unwrap_or("").replace([',', '\n'], ";")
            );
        }
    }
    write(dir, "circle_speed.csv", &csv);
    println!("## The largest speed on a circle of radius 1 m (heading law adaptive_robust)\n");
    println!(
        "| controller | largest speed that follows [m/s] | a wheel lifts there? (min N [N]) | largest with both wheels down [m/s] | RMS / max cross-track there [mm] | max \\|θ\\| there [rad] | past the end there [m] | next speed up | runs |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    let mut summary = String::from(
        "controller,v_max,wheel_lift_at_v_max,min_normal_force_at_v_max,v_max_grounded,rms_cross_track_at_v_max,max_cross_track_at_v_max,max_abs_theta_at_v_max,next_speed_failure,scan_contradictions\n",
    );
    for r in &results {
        let a = &r.at_v_max;
        let next = r
            .first_failure
            .as_ref()
            .map_or("—".to_string(), |f| format!("{} m/s: {}", f.speed, f.why_not()));
        let scan = if r.scan_contradictions.is_empty() {
            String::new()
        } else {
            format!(" (not monotonic: {})", r.scan_contradictions.join("; "))
        };
        match r.v_max {
            None => println!(
                "| `{}` | does not follow at {} m/s: {} | | | | | | | {} |",
                r.kind,
                a.speed,
                a.why_not(),
                r.runs.len()
            ),
            Some(v) => println!(
                "| `{}` | {v:.2} | {} ({:.2}) | {} | {:.1} / {:.1} | {:.3} | {:.3} | {next}{scan} | {} |",
                r.kind,
                if a.lift.is_some() { "yes" } else { "no" },
                a.min_normal_force,
                r.v_grounded.map_or("—".to_string(), |g| format!("{g:.2}")),
                1e3 * a.rms_cross_track,
                1e3 * a.max_cross_track,
                a.max_theta,
                -a.short,
                r.runs.len()
            ),
        }
        let _ = writeln!(
            summary,
            "{},{},{},{},{},{},{},{},{},{}",
            r.kind,
            r.v_max.map(exact).unwrap_or_default(),
            a.lift.is_some(),
            exact(a.min_normal_force),
            r.v_grounded.map(exact).unwrap_or_default(),
            exact(a.rms_cross_track),
            exact(a.max_cross_track),
            exact(a.max_theta),
            next.replace(',', ";"),
            r.scan_contradictions.join("; ").replace(',', ";"),
        );
    }
    write(dir, "circle_speed_summary.csv", &summary);
}

// ---------------------------------------------------------------------------------------------
// The figure-eight with ±30 % parameter errors

/// The ten parameters of the spatial model, in the order they are drawn.
pub const PARAM_KEYS: [&str; 10] = [
    "wheel_mass",
    "wheel_inertia",
    "body_mass",
    "body_inertia",
    "com_distance",
    "wheel_radius",
    "track_width",
    "body_roll_inertia",
    "body_yaw_inertia",
    "wheel_diametral_inertia",
];

/// The heading laws compared.
pub const HEADING_LAWS: [&str; 3] = ["pd", "lqr", "adaptive_robust"];

/// The value of parameter `name` in `p`.
fn param(p: &SpatialParams<f64>, name: &str) -> f64 {
    match SPATIAL_PARAM_NAMES.iter().position(|n| *n == name) {
        Some(j) => p.spatial_array()[j],
        None => p.planar.get(name).unwrap_or_else(|| panic!("no parameter {name}")),
    }
}

/// Run `i`'s draws: ChaCha8 seeded with `seed`, stream `i`, one 53-bit uniform per key, within
/// ±30 % of `own` (as `twip sweep --vary KEY=pct(30)` draws them).
fn draws(own: &[f64; 10], seed: u64, i: u64) -> [f64; 10] {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(i);
    let p = 30.0;
    own.map(|v| {
        let (a, b) = (v * (1.0 - p / 100.0), v * (1.0 + p / 100.0));
        let (low, high) = (a.min(b), a.max(b));
        let u = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        low + (high - low) * u
    })
}

/// One figure-eight run.
struct EightRun {
    set: &'static str,
    heading: &'static str,
    run: u64,
    values: [f64; 10],
    fell: bool,
    lift: Option<f64>,
    min_normal_force: f64,
    rms_cross_track: f64,
    max_cross_track: f64,
    max_theta: f64,
    error: Option<String>,
}

impl EightRun {
    fn meets(&self) -> bool {
        self.error.is_none() && !self.fell && self.rms_cross_track < 0.02 && self.max_theta < 0.2
    }
}

fn eight_run(
    base: &Scenario,
    set: &'static str,
    heading: &'static str,
    run: u64,
    values: [f64; 10],
) -> EightRun {
    let section = if set == "belief" { "controller.nominal" } else { "plant" };
    let edits: Vec<Edit> =
        PARAM_KEYS.iter().zip(values).map(|(k, v)| number(&format!("{section}.{k}"), v)).collect();
    let mut out = EightRun {
        set,
        heading,
        run,
        values,
        fell: false,
        lift: None,
        min_normal_force: f64::NAN,
        rms_cross_track: f64::NAN,
        max_cross_track: f64::NAN,
        max_theta: f64::NAN,
        error: None,
    };
    let r = base
        .edited(&edits)
        .map_err(|e| e.to_string())
        .and_then(|sc| run_scenario(&sc, false).map_err(|e| e.to_string()));
    match r {
        Err(e) => out.error = Some(e),
        Ok(r) => {
            let t = r.summary.turning.expect("a spatial run");
            out.fell = r.summary.fell;
            out.lift = t.wheel_lift.map(|l| l.t);
            out.min_normal_force = t.min_normal_force;
            out.rms_cross_track = t.rms_cross_track.unwrap_or(f64::NAN);
            out.max_cross_track = t.max_abs_cross_track.unwrap_or(f64::NAN);
            out.max_theta = r.summary.max_abs_theta;
        }
    }
    out
}

fn figure_eight(dir: &Path, runs: u64, seed: u64) {
    let path = scenarios_dir().join("turn-figure-eight.toml");
    let sets: [(&'static str, &[&str]); 2] =
        [("belief", &[]), ("plant", &["controller.nominal.from=\"paper\""])];
    let mut jobs = Vec::new();
    for (set, extra) in sets {
        for heading in HEADING_LAWS {
            let mut o: Vec<String> = extra.iter().map(|s| (*s).to_string()).collect();
            o.push(format!("controller.heading.kind=\"{heading}\""));
            let base = load(&path, &o);
            let spatial = base.spatial.as_ref().expect("a spatial scenario");
            let of = if set == "belief" { spatial.belief } else { spatial.params };
            let own = PARAM_KEYS.map(|k| param(&of, k));
            assert!(of == SpatialParams::paper(), "{set}: the unperturbed robot is the paper's");
            for i in 0..runs {
                jobs.push((set, heading, base.clone(), i, draws(&own, seed, i)));
            }
        }
    }
    let results: Vec<EightRun> =
        jobs.par_iter().map(|(set, heading, base, i, v)| eight_run(base, set, heading, *i, *v)).collect();
    let mut csv = String::from("set,heading,run,");
    for k in PARAM_KEYS {
        let _ = write!(csv, "{k},");
    }
    csv.push_str(
        "meets,fell,wheel_lift_t,min_normal_force,rms_cross_track,max_abs_cross_track,max_abs_theta,error\n",
    );
    for r in &results {
        let _ = write!(csv, "{},{},{},", r.set, r.heading, r.run);
        for v in r.values {
            let _ = write!(csv, "{},", exact(v));
        }
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{}",
            r.meets(),
            r.fell,
            r.lift.map(exact).unwrap_or_default(),
            exact(r.min_normal_force),
            exact(r.rms_cross_track),
            exact(r.max_cross_track),
            exact(r.max_theta),
            r.error.as_deref().unwrap_or("").replace([',', '\n'], ";")
        );
    }
    write(dir, "figure_eight.csv", &csv);
    println!(
        "## Figure-eight (1 m lobes, 0.5 m/s) with ±30 % parameter errors ({runs} runs each, seed {seed})\n"
    );
    println!(
        "| ±30 % on | heading law | meets the criterion | fell | wheel lift | RMS cross-track [mm] p50 / p95 / max | max \\|θ\\| [rad] p50 / p95 / max | errors |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    let mut summary = String::from(
        "set,heading,runs,meets,fell,wheel_lift,errors,rms_cross_track_p50,rms_cross_track_p95,rms_cross_track_max,max_abs_theta_p50,max_abs_theta_p95,max_abs_theta_max\n",
    );
    let mut failures = Vec::new();
    for (set, _) in sets {
        for heading in HEADING_LAWS {
            let mine: Vec<&EightRun> =
                results.iter().filter(|r| r.set == set && r.heading == heading).collect();
            let n = mine.len();
            let meets = mine.iter().filter(|r| r.meets()).count();
            let fell = mine.iter().filter(|r| r.fell).count();
            let lift = mine.iter().filter(|r| r.lift.is_some()).count();
            let errors = mine.iter().filter(|r| r.error.is_some()).count();
            let sorted = |f: fn(&EightRun) -> f64| {
                let mut v: Vec<f64> = mine.iter().map(|r| f(r)).filter(|v| v.is_finite()).collect();
                v.sort_by(f64::total_cmp);
                v
            };
            let ct = sorted(|r| r.rms_cross_track);
            let th = sorted(|r| r.max_theta);
            let what =
                if set == "belief" { "belief (`controller.nominal.*`)" } else { "true robot (`plant.*`)" };
            println!(
                "| {what} | `{heading}` | {meets}/{n} | {fell} | {lift} | {:.2} / {:.2} / {:.2} | {:.4} / {:.4} / {:.4} | {errors} |",
                1e3 * pct(&ct, 0.5),
                1e3 * pct(&ct, 0.95),
                1e3 * pct(&ct, 1.0),
                pct(&th, 0.5),
                pct(&th, 0.95),
                pct(&th, 1.0),
            );
            let _ = writeln!(
                summary,
                "{set},{heading},{n},{meets},{fell},{lift},{errors},{},{},{},{},{},{}",
                exact(pct(&ct, 0.5)),
                exact(pct(&ct, 0.95)),
                exact(pct(&ct, 1.0)),
                exact(pct(&th, 0.5)),
                exact(pct(&th, 0.95)),
                exact(pct(&th, 1.0)),
            );
            failures.extend(mine.into_iter().filter(|r| !r.meets() || r.lift.is_some()));
        }
    }
    write(dir, "figure_eight_summary.csv", &summary);
    if failures.is_empty() {
        println!(
            "\nEvery run meets RMS cross-track < 0.02 m and max |θ| < 0.2 rad without a fall or a wheel lift."
        );
    } else {
        println!("\nRuns that miss the criterion (or lift a wheel):\n");
        for r in failures {
            println!(
                "- {} / {} run {}: fell {}, RMS cross-track {:.4} m, max |θ| {:.4} rad, wheel lift {:?}, error {:?}; values {:?}",
                r.set, r.heading, r.run, r.fell, r.rms_cross_track, r.max_theta, r.lift, r.error, r.values
            );
        }
    }
}
