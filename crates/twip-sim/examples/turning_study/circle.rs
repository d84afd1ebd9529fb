//! The largest speed on a 1 m circle.

use super::write;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;
use twip_sim::scenario::closed_loop_kinds;
use twip_sim::study::exact;
use twip_sim::{Scenario, run_scenario};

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

pub(super) fn circle_speed(dir: &Path) {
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
