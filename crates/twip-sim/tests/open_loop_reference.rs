//! Open-loop runs of the shipped scenarios against an independent integration.
//!
//! Expected values: `tests/data/<scenario>.csv`, made by `tools/reference/open_loop_scipy.py`
//! (scipy DOP853, rtol = atol = 1e-13, the equations re-derived from docs/CONVENTIONS.md in numpy, no
//! twip code). twip's RK4 at 1 ms must agree to 1e-6 in every state.

use std::path::PathBuf;
use twip_sim::{Scenario, run_scenario};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn check(name: &str) {
    check_with(name, &[], 1e-6);
}

fn check_with(name: &str, set: &[&str], tol: f64) -> f64 {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let sc = Scenario::from_file(&root().join(format!("scenarios/{name}.toml")), &set).unwrap();
    assert_eq!(sc.sim.control_period, 1e-3);
    let run = run_scenario(&sc, true).unwrap();
    assert!(!run.summary.fell, "{name} fell");
    let tr = run.trajectory.unwrap();
    let reference =
        std::fs::read_to_string(root().join(format!("crates/twip-sim/tests/data/{name}.csv"))).unwrap();
    let mut worst = 0.0f64;
    let mut n = 0;
    for line in reference.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|s| s.parse().unwrap()).collect();
        let k = (v[0] / sc.sim.control_period).round() as usize;
        let row = tr.row(k);
        assert!((row[0] - v[0]).abs() < 1e-12, "time mismatch");
        for j in 1..5 {
            worst = worst.max((row[j] - v[j]).abs());
        }
        n += 1;
    }
    assert!(n >= 41, "{name}: only {n} reference rows");
    assert!(worst < tol, "{name} {set:?}: worst state error {worst:e} >= {tol:e}");
    eprintln!("{name} {set:?}: worst state error against scipy DOP853: {worst:.3e}");
    worst
}

#[test]
fn sine_torque_matches_scipy() {
    check("open-loop-sine");
}

#[test]
fn constant_torque_matches_scipy() {
    check("open-loop-constant");
}

#[test]
fn file_torque_matches_scipy() {
    check("open-loop-file");
}

#[test]
fn adaptive_dopri5_matches_scipy() {
    // Dormand-Prince 5(4) at rtol 1e-9 covering each 1 ms control period adaptively.
    check_with("open-loop-sine", &["simulation.integrator=dopri5"], 1e-7);
    check_with("open-loop-constant", &["simulation.integrator=dopri5"], 1e-7);
}

#[test]
fn semi_implicit_euler_converges_at_first_order() {
    // Against the same reference, halving the step must halve the error (order 1).
    let e1 = check_with("open-loop-sine", &["simulation.integrator=euler", "simulation.dt=0.0002"], 1.0);
    let e2 = check_with("open-loop-sine", &["simulation.integrator=euler", "simulation.dt=0.0001"], 1.0);
    let order = (e1 / e2).log2();
    assert!((order - 1.0).abs() < 0.15, "observed order {order}");
}
