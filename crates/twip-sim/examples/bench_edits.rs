//! What a sweep pays per run to build the run's scenario, side by side in one process:
//!
//! - **text**: the way sweeps worked before typed edits: the scenario file's text parsed again
//!   with the run's values as `--set` strings (`Scenario::from_toml_str(text, origin, overrides)`);
//! - **typed**: the way they work now: the validated base scenario with the run's values as typed
//!   edits (`Scenario::edited`), the file parsed once.
//!
//! Both build the same scenarios (checked). Rounds alternate A/B; medians are printed as JSON.
//!
//! ```text
//! cargo run --release -p twip-sim --example bench_edits -- [ROUNDS] [RUNS_PER_ROUND]
//! ```

use std::time::Instant;
use twip_sim::Scenario;
use twip_sim::scenario::{DEFAULT_SCENARIO, Edit};

const KEYS: [&str; 5] = [
    "plant.wheel_mass",
    "plant.wheel_inertia",
    "plant.body_mass",
    "plant.body_inertia",
    "plant.com_distance",
];

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Run `i`'s five values: the paper's within ±30 % (deterministic, no RNG needed here).
fn values(i: usize, base: &Scenario) -> [f64; 5] {
    let p = base.params;
    let own = [p.wheel_mass, p.wheel_inertia, p.body_mass, p.body_inertia, p.com_distance];
    let mut out = [0.0; 5];
    for (j, v) in own.iter().enumerate() {
        let u = ((i * 7 + j * 13) % 101) as f64 / 100.0;
        out[j] = v * (0.7 + 0.6 * u);
    }
    out
}

fn main() {
    let args: Vec<usize> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let rounds = args.first().copied().unwrap_or(15);
    let per = args.get(1).copied().unwrap_or(2000);
    let origin = "fig4.toml";
    let base = Scenario::from_toml_str(DEFAULT_SCENARIO, origin, &[]).expect("fig4 validates");
    let text_way = |i: usize| {
        let o: Vec<String> = KEYS
            .iter()
            .zip(values(i, &base))
            .map(|(k, v)| format!("{k}={}", twip_sim::study::exact(v)))
            .collect();
        Scenario::from_toml_str(DEFAULT_SCENARIO, origin, &o).expect("valid")
    };
    let typed_way = |i: usize| {
        let e: Vec<Edit> =
            KEYS.iter().zip(values(i, &base)).map(|(k, v)| Edit::number(k, v).expect("key")).collect();
        base.edited(&e).expect("valid")
    };
    for i in 0..50 {
        let (a, b) = (text_way(i), typed_way(i));
        assert_eq!(
            (a.params, &a.controller, &a.overrides),
            (b.params, &b.controller, &b.overrides),
            "run {i}"
        );
    }
    let (mut text, mut typed) = (Vec::new(), Vec::new());
    for _ in 0..rounds {
        let t0 = Instant::now();
        for i in 0..per {
            std::hint::black_box(text_way(i));
        }
        text.push(t0.elapsed().as_secs_f64() / per as f64);
        let t0 = Instant::now();
        for i in 0..per {
            std::hint::black_box(typed_way(i));
        }
        typed.push(t0.elapsed().as_secs_f64() / per as f64);
    }
    let (a, b) = (median(text), median(typed));
    println!(
        "{{\"rounds\": {rounds}, \"runs_per_round\": {per}, \"text_us_per_run\": {:.2}, \"typed_us_per_run\": {:.2}, \"speedup\": {:.2}}}",
        a * 1e6,
        b * 1e6,
        a / b
    );
}
