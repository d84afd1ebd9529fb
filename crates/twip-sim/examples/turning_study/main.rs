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

mod circle;
mod eight;
mod roa;

use std::path::{Path, PathBuf};
use std::time::Instant;
use twip_sim::Scenario;
use twip_sim::scenario::Edit;
use twip_sim::study::percentile;

/// The repository's `scenarios/` directory.
pub(crate) fn scenarios_dir() -> PathBuf {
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
            "roa" => roa::roa(&dir, args.ramp),
            "circle_speed" => circle::circle_speed(&dir),
            _ => eight::figure_eight(&dir, args.runs, args.seed),
        });
        println!(
            "\n{study}: {:.1} s wall time on {} thread(s); CSV in {}\n",
            t0.elapsed().as_secs_f64(),
            args.threads,
            dir.display()
        );
    }
}

pub(crate) fn write(dir: &Path, name: &str, text: &str) {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
}

/// A scenario from `path` with `--set` overrides (panics with the error: the study's own inputs).
pub(crate) fn load(path: &Path, overrides: &[String]) -> Scenario {
    Scenario::from_file(path, overrides).unwrap_or_else(|e| panic!("{e}"))
}

pub(crate) fn number(key: &str, v: f64) -> Edit {
    Edit::number(key, v).unwrap_or_else(|e| panic!("{key}: {e}"))
}

pub(crate) fn pct(sorted: &[f64], q: f64) -> f64 {
    percentile(sorted, q).unwrap_or(f64::NAN)
}
