//! Whole runs: the paper's Fig. 4 scenario (20 s at 1 kHz, RK4, the adaptive-robust + fuzzy
//! cascade) with and without trajectory recording, loading a scenario (the per-run overhead of a
//! sweep), and Monte Carlo throughput with the library's sweep runner (`twip_sim::study`): 10 s
//! runs of Fig. 4 with the five uncertain plant parameters of
//! `scenarios/study-montecarlo-paper.toml` drawn within ±30 %, on 1 and 2 threads (reported as
//! runs per second).
//!
//! Run with `cargo bench -p twip-sim --bench simulate`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;
use twip_sim::Scenario;
use twip_sim::run_scenario;
use twip_sim::study::{Shard, SweepSpec, run_sweep};

/// The shipped Fig. 4 scenario.
const FIG4: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/fig4.toml");

/// The parameters a Monte Carlo sweep varies by ±30 % (those of `study-montecarlo-paper.toml`).
const VARIED: [&str; 5] = ["wheel_mass", "wheel_inertia", "body_mass", "body_inertia", "com_distance"];

/// Runs per Monte Carlo iteration.
const MC_RUNS: u64 = 40;

fn sweep_spec(text: &str, runs: u64, duration: f64) -> SweepSpec {
    SweepSpec {
        text: text.to_string(),
        origin: "scenarios/fig4.toml".into(),
        overrides: vec![format!("simulation.duration={duration:?}")],
        vary: VARIED.iter().map(|k| format!("plant.{k}=pct(30)").parse().expect("valid --vary")).collect(),
        runs,
        seed: 1,
        shard: Shard::WHOLE,
    }
}

fn runs(c: &mut Criterion) {
    let sc = Scenario::from_file(Path::new(FIG4), &[]).expect("fig4.toml validates");
    let text = std::fs::read_to_string(FIG4).expect("fig4.toml is readable");

    let mut g = c.benchmark_group("fig4");
    g.sample_size(30).measurement_time(Duration::from_secs(8));
    g.bench_function("run_20s_no_recording", |b| b.iter(|| run_scenario(black_box(&sc), false)));
    g.bench_function("run_20s_recording", |b| b.iter(|| run_scenario(black_box(&sc), true)));
    g.bench_function("load_scenario_from_toml_str", |b| {
        b.iter(|| Scenario::from_toml_str(black_box(&text), "fig4.toml", &[]))
    });
    // What a sweep's run pays before simulating: the base override and one per varied key
    // (values 10 % above the paper's).
    let paper = twip_core::Params::<f64>::paper();
    let values =
        [paper.wheel_mass, paper.wheel_inertia, paper.body_mass, paper.body_inertia, paper.com_distance];
    let overrides: Vec<String> = std::iter::once("simulation.duration=10.0".to_string())
        .chain(VARIED.iter().zip(values).map(|(k, v)| format!("plant.{k}={:?}", 1.1 * v)))
        .collect();
    assert!(Scenario::from_toml_str(&text, "fig4.toml", &overrides).is_ok(), "{overrides:?}");
    g.bench_function("load_scenario_with_6_overrides", |b| {
        b.iter(|| Scenario::from_toml_str(black_box(&text), "fig4.toml", black_box(&overrides)))
    });
    g.finish();

    let mut g = c.benchmark_group("monte_carlo");
    g.sample_size(10).measurement_time(Duration::from_secs(10)).throughput(Throughput::Elements(MC_RUNS));
    for threads in [1, 2] {
        g.bench_function(format!("fig4_10s_pct30_{MC_RUNS}_runs/{threads}_threads"), |b| {
            b.iter(|| run_sweep(sweep_spec(&text, MC_RUNS, 10.0), threads).expect("the sweep is valid"))
        });
    }
    g.finish();
}

criterion_group!(benches, runs);
criterion_main!(benches);
