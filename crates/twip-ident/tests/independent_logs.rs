//! Identification of logs made OUTSIDE twip: `tools/identify/make_logs.py` (numpy/scipy; its own
//! Lagrange derivation checked with sympy, DOP853 at 1e-10, its own LQR designed on a model
//! 20–25 % wrong, its own PRBS and setpoint steps, encoder quantization, tilt noise and bias,
//! gyro noise, delay). Truth in `tools/identify/logs/truth.json`. An error shared by twip's
//! simulator and its estimator cannot hide here.
//!
//! Tolerances are issue 15's "Done means": noisy logs — every pi within ±3 %, the viscous
//! friction terms within ±30 %, the delay exact; noise-free logs — pi within 1e-3 relative.

#![allow(clippy::needless_range_loop)] // parallel arrays: pi, its truth, its interval

use std::path::PathBuf;
use twip_ident::{ExperimentLog, Identified, Options, identify};

fn logs() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tools/identify/logs")
}

fn truth(robot: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(logs().join("truth.json")).unwrap();
    serde_json::from_str::<serde_json::Value>(&text).unwrap()[robot].clone()
}

fn run(robot: &str, kind: &str) -> (Identified, serde_json::Value) {
    let t = truth(robot);
    let log =
        ExperimentLog::parse(&std::fs::read_to_string(logs().join(format!("{robot}_{kind}.csv"))).unwrap())
            .unwrap();
    let r = t["physical"]["r"].as_f64().unwrap();
    let start = std::time::Instant::now();
    let id = identify(&log, &Options::new(r)).unwrap();
    let elapsed = start.elapsed().as_secs_f64();
    let pi_true: Vec<f64> = (1..=4).map(|i| t["pi"][format!("pi{i}")].as_f64().unwrap()).collect();
    let f = &t["friction"];
    let fr = &id.friction;
    println!(
        "{robot} {kind} ({elapsed:.2} s): delay {} (true {}), theta_bias {:.5} ± {:.5} (true {})",
        id.delay_samples,
        t["delay_samples"],
        id.theta_bias.value,
        id.theta_bias.ci95,
        if kind == "noisy" { t["theta_bias"].as_f64().unwrap() } else { 0.0 }
    );
    for i in 0..4 {
        println!(
            "  pi{}: {:.6e} ± {:.1e}  error {:+.2e}",
            i + 1,
            id.pi[i],
            id.pi_ci95[i],
            id.pi[i] / pi_true[i] - 1.0
        );
    }
    for (name, est, key) in [
        ("wheel_viscous", fr.wheel_viscous, "bw"),
        ("wheel_coulomb", fr.wheel_coulomb, "cw"),
        ("bearing_viscous", fr.bearing_viscous, "bb"),
        ("bearing_coulomb", fr.bearing_coulomb, "cb"),
    ] {
        let tv = f[key].as_f64().unwrap();
        println!(
            "  {name}: {:.4e} ± {:.1e} (true {tv:.3e}) error {:+.3}",
            est.value,
            est.ci95,
            est.value / tv - 1.0
        );
    }
    println!(
        "  fit: multi-step NRMSE x {:.2e} theta {:.2e}; one-step x {:.2e} theta {:.2e}",
        id.fit.estimation.multi_step.x,
        id.fit.estimation.multi_step.theta,
        id.fit.estimation.one_step.x,
        id.fit.estimation.one_step.theta
    );
    (id, t)
}

fn check(robot: &str, kind: &str) {
    let (id, t) = run(robot, kind);
    assert_eq!(id.delay_samples as u64, t["delay_samples"].as_u64().unwrap(), "{robot} {kind}: delay");
    let tol = if kind == "noisy" { 0.03 } else { 1e-3 };
    for i in 0..4 {
        let truth = t["pi"][format!("pi{}", i + 1)].as_f64().unwrap();
        let e = id.pi[i] / truth - 1.0;
        assert!(e.abs() < tol, "{robot} {kind}: pi{} error {e:+.3e} (bound {tol})", i + 1);
    }
    let f = &t["friction"];
    for (est, key) in [(id.friction.wheel_viscous, "bw"), (id.friction.bearing_viscous, "bb")] {
        let e = est.value / f[key].as_f64().unwrap() - 1.0;
        assert!(e.abs() < 0.3, "{robot} {kind}: {key} error {e:+.3}");
    }
    if kind == "noisy" {
        let b = t["theta_bias"].as_f64().unwrap();
        assert!((id.theta_bias.value - b).abs() < 3e-4, "{robot}: bias {}", id.theta_bias.value);
    }
}

#[test]
fn paper_noisy() {
    check("paper", "noisy");
}
#[test]
fn paper_clean() {
    check("paper", "clean");
}
#[test]
fn segway_noisy() {
    check("segway", "noisy");
}
#[test]
fn segway_clean() {
    check("segway", "clean");
}
#[test]
fn hobby_noisy() {
    check("hobby", "noisy");
}
#[test]
fn hobby_clean() {
    check("hobby", "clean");
}
