//! How the cost of simulation grows: with the simulated duration, the number of Monte Carlo runs
//! and the number of threads. The numbers of `docs/PERFORMANCE.md`.
//!
//! ```text
//! cargo run --release --example bench_scaling -p twip-sim -- duration        # fig4 for 1, 10, 100 s
//! cargo run --release --example bench_scaling -p twip-sim -- runs 10000      # 1, 10, ..., 10^4 runs, 1 and 2 threads
//! cargo run --release --example bench_scaling -p twip-sim -- sweep 100000 2  # one sweep: 10^5 runs on 2 threads
//! cargo run --release --example bench_scaling -p twip-sim -- fig4 200        # fig4 (20 s) 200 times (for profilers)
//! cargo run --release --example bench_scaling -p twip-sim -- pair 200        # two fig4 runs: one after the other vs in lock step
//! ```
//!
//! Monte Carlo runs are the library's sweep runner (`twip_sim::study::run_sweep`, recording off)
//! on `scenarios/fig4.toml` with `simulation.duration` set (10 s unless `--duration`) and the five
//! uncertain plant parameters of `scenarios/study-montecarlo-paper.toml` drawn within ±30 %
//! (`pct(30)`). Each line is printed as JSON.

use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;
use twip_sim::simulate::run_scenario_pair;
use twip_sim::study::{Shard, SweepSpec, run_sweep};
use twip_sim::{Scenario, run_scenario};

const FIG4: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/fig4.toml");
const VARIED: [&str; 5] = ["wheel_mass", "wheel_inertia", "body_mass", "body_inertia", "com_distance"];

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) }
}

/// Median wall time [s] of `repeats` calls of `f`, after one warm-up call.
fn time<R>(repeats: usize, mut f: impl FnMut() -> R) -> f64 {
    std::hint::black_box(f());
    median(
        (0..repeats)
            .map(|_| {
                let t0 = Instant::now();
                std::hint::black_box(f());
                t0.elapsed().as_secs_f64()
            })
            .collect(),
    )
}

fn fig4(overrides: &[String]) -> Scenario {
    Scenario::from_file(Path::new(FIG4), overrides).expect("fig4.toml validates")
}

/// Wall time [s] of one sweep and how many of its runs stayed upright (did not fall; with 10 s
/// runs none has settled yet, since Fig. 4's move settles at about 12 s).
fn sweep(text: &str, runs: u64, duration: f64, threads: usize) -> (f64, usize) {
    let spec = SweepSpec {
        text: text.to_string(),
        origin: "scenarios/fig4.toml".into(),
        overrides: vec![format!("simulation.duration={duration:?}")],
        vary: VARIED.iter().map(|k| format!("plant.{k}=pct(30)").parse().expect("valid --vary")).collect(),
        runs,
        seed: 1,
        shard: Shard::WHOLE,
    };
    let t0 = Instant::now();
    let rows = run_sweep(spec, threads).expect("the sweep is valid");
    let secs = t0.elapsed().as_secs_f64();
    (secs, rows.iter().filter(|r| r.result.as_ref().is_ok_and(|m| !m.fell)).count())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize| args.get(i).map(String::as_str);
    let num = |i: usize, default: f64| arg(i).and_then(|s| s.parse::<f64>().ok()).unwrap_or(default);
    let duration = args
        .iter()
        .position(|a| a == "--duration")
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse::<f64>().ok())
        .unwrap_or(10.0);
    let text = std::fs::read_to_string(FIG4).expect("fig4.toml is readable");
    match arg(0) {
        Some("duration") => {
            for d in [1.0, 10.0, 100.0] {
                let sc = fig4(&[format!("simulation.duration={d:?}")]);
                let repeats = if d > 50.0 { 11 } else { 51 };
                let no_rec = time(repeats, || run_scenario(&sc, false));
                let rec = time(repeats, || run_scenario(&sc, true));
                println!(
                    "{{\"what\":\"fig4\",\"duration_s\":{d},\"median_s_no_recording\":{no_rec:.6e},\"median_s_recording\":{rec:.6e},\"ns_per_sample\":{:.1}}}",
                    no_rec / (d * 1000.0) * 1e9
                );
            }
        }
        Some("runs") => {
            let max = num(1, 10_000.0) as u64;
            let mut runs = 1;
            while runs <= max {
                for threads in [1, 2] {
                    let repeats = if runs <= 100 { 5 } else { 1 };
                    let mut best = Vec::new();
                    let mut ok = 0;
                    for _ in 0..repeats {
                        let (s, k) = sweep(&text, runs, duration, threads);
                        best.push(s);
                        ok = k;
                    }
                    let s = median(best);
                    println!(
                        "{{\"what\":\"sweep\",\"runs\":{runs},\"threads\":{threads},\"duration_s\":{duration},\"median_wall_s\":{s:.6e},\"runs_per_s\":{:.1},\"upright\":{ok},\"repeats\":{repeats}}}",
                        runs as f64 / s
                    );
                }
                runs *= 10;
            }
        }
        Some("sweep") => {
            let runs = num(1, 100_000.0) as u64;
            let threads = num(2, 2.0) as usize;
            let (s, ok) = sweep(&text, runs, duration, threads);
            println!(
                "{{\"what\":\"sweep\",\"runs\":{runs},\"threads\":{threads},\"duration_s\":{duration},\"wall_s\":{s:.6e},\"runs_per_s\":{:.1},\"upright\":{ok}}}",
                runs as f64 / s
            );
        }
        Some("pair") => {
            // Two different robots (the second 20 % heavier) on fig4's task, `--duration` long.
            let n = num(1, 200.0) as usize;
            let d = format!("simulation.duration={duration:?}");
            let a = fig4(std::slice::from_ref(&d));
            let b = fig4(&[d, "plant.body_mass=0.72".into()]);
            let (pa, pb) = run_scenario_pair(&a, &b);
            assert_eq!(pa.unwrap().summary, run_scenario(&a, false).unwrap().summary);
            assert_eq!(pb.unwrap().summary, run_scenario(&b, false).unwrap().summary);
            let mut one_after_other = Vec::new();
            let mut lock_step = Vec::new();
            for _ in 0..n {
                one_after_other.push(time(1, || (run_scenario(&a, false), run_scenario(&b, false))));
                lock_step.push(time(1, || run_scenario_pair(&a, &b)));
            }
            let (s, p) = (median(one_after_other), median(lock_step));
            println!(
                "{{\"what\":\"pair\",\"duration_s\":{duration},\"repeats\":{n},\"median_s_one_after_other\":{s:.6e},\"median_s_lock_step\":{p:.6e},\"speedup\":{:.3}}}",
                s / p
            );
        }
        Some("fig4") => {
            let n = num(1, 200.0) as usize;
            let sc = fig4(&[]);
            let m = time(n, || run_scenario(&sc, false));
            println!("{{\"what\":\"fig4\",\"repeats\":{n},\"median_s_no_recording\":{m:.6e}}}");
        }
        _ => {
            eprintln!(
                "usage: bench_scaling duration | runs [MAX] | sweep [RUNS] [THREADS] | fig4 [N] | pair [N]  [--duration S]"
            );
            return ExitCode::from(2);
        }
    }
    ExitCode::SUCCESS
}
