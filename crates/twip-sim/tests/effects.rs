//! The real-world effects: each does what it says (acceptance criteria of the studies issue).

use std::path::PathBuf;
use twip_sim::{Scenario, run_scenario};

fn scenario(name: &str, set: &[&str]) -> Scenario {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenarios/{name}.toml"));
    Scenario::from_file(&p, &set.iter().map(|s| s.to_string()).collect::<Vec<_>>()).unwrap()
}

fn inline(text: &str) -> Scenario {
    Scenario::from_toml_str(text, "inline.toml", &[]).unwrap()
}

#[test]
fn every_effect_scenario_balances() {
    for e in ["friction", "push", "wind", "torque", "slope", "actuator", "sensors", "payload"] {
        let s = run_scenario(&scenario(&format!("effect-{e}"), &[]), false).unwrap().summary;
        assert!(!s.fell, "effect-{e} fell at {:?}", s.fall_time);
        assert!(s.final_position_error < 0.2, "effect-{e}: final error {}", s.final_position_error);
        eprintln!(
            "effect-{e}: settling {:?}, final error {:.4} m, max|theta| {:.3}",
            s.settling_time, s.final_position_error, s.max_abs_theta
        );
    }
}

#[test]
fn a_small_push_is_survived_and_a_large_one_is_a_fall_with_its_time() {
    let small = run_scenario(&scenario("effect-push", &[]), false).unwrap().summary;
    assert!(!small.fell);
    // `--set` reaches into a list of tables with an index.
    let big = run_scenario(
        &scenario("effect-push", &["disturbance[0].force=80", "disturbance[0].duration=0.1"]),
        false,
    )
    .unwrap()
    .summary;
    let t = big.fall_time.expect("the large push must knock the robot over");
    assert!((12.0..12.5).contains(&t), "fell at {t} s; the push starts at 12 s");
}

#[test]
fn wind_with_a_seed_reproduces_exactly_and_another_seed_differs() {
    let a = run_scenario(&scenario("effect-wind", &[]), true).unwrap().trajectory.unwrap();
    let b = run_scenario(&scenario("effect-wind", &[]), true).unwrap().trajectory.unwrap();
    assert_eq!(a, b, "same seed, same output bit for bit");
    let c = run_scenario(&scenario("effect-wind", &["seed=8"]), true).unwrap().trajectory.unwrap();
    assert_ne!(a, c);
    let mut sc = scenario("effect-wind", &[]);
    sc.noise_stream = 3;
    let d = run_scenario(&sc, true).unwrap().trajectory.unwrap();
    assert_ne!(a, d, "another stream of the same seed differs");
}

#[test]
fn friction_dissipates_energy_monotonically() {
    // Unforced plant (open loop, zero torque), rolling and swinging below the horizontal, with friction.
    let sc = inline(
        "[initial]\ntheta = 2.5\ntheta_dot = 1.0\nx_dot = 0.5\n[simulation]\nduration = 3.0\nfall_angle = 3.14159\n\
         [controller]\nkind = \"open_loop\"\n\
         [friction]\nwheel_viscous = 0.05\nwheel_coulomb = 0.02\nbearing_viscous = 1e-4\nbearing_coulomb = 0.002\nsmoothing = 0.01\n",
    );
    let model = sc.plant().model;
    let tr = run_scenario(&sc, true).unwrap().trajectory.unwrap();
    let energies: Vec<f64> =
        tr.rows().map(|r| model.energy(&twip_core::State::new(r[1], r[2], r[3], r[4]))).collect();
    for w in energies.windows(2) {
        assert!(w[1] <= w[0] + 1e-12, "energy rose from {} to {}", w[0], w[1]);
    }
    let lost = energies[0] - energies[energies.len() - 1];
    assert!(lost > 1e-3, "friction removed only {lost} J");
}

#[test]
fn torque_saturation_is_never_exceeded_in_the_trajectory() {
    let sc = scenario("effect-actuator", &["actuator.torque_limit=0.02"]);
    let tr = run_scenario(&sc, true).unwrap().trajectory.unwrap();
    let tau = tr.column("tau").unwrap();
    let cmd = tr.column("tau_cmd").unwrap();
    assert!(tau.iter().all(|t| t.abs() <= 0.02), "tau exceeded the limit");
    assert!(cmd.iter().any(|t| t.abs() > 0.02), "the limit never bit: the test would prove nothing");
    // Rate limit: 20 N m/s at 1 ms is 0.02 N m per sample.
    assert!(tau.windows(2).all(|w| (w[1] - w[0]).abs() <= 0.02 + 1e-12));
}

#[test]
fn the_payload_event_changes_the_plant_at_the_stated_time() {
    let with = run_scenario(&scenario("effect-payload", &[]), true).unwrap().trajectory.unwrap();
    let text = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/effect-payload.toml"),
    )
    .unwrap();
    let cut = text.find("[[event]]").unwrap();
    let without = run_scenario(&inline(&text[..cut]), true).unwrap().trajectory.unwrap();
    // Identical up to and including t = 5 s (the event acts on steps starting at 5 s), different after.
    let k5 = 5000;
    assert_eq!(with.row(k5)[0], 5.0);
    for k in 0..=k5 {
        assert_eq!(with.row(k), without.row(k), "differs before the event at row {k}");
    }
    assert_ne!(with.row(k5 + 1), without.row(k5 + 1), "the event had no effect right after 5 s");
}

#[test]
fn the_slope_pulls_the_robot_downhill_when_unforced() {
    let flat = inline("[controller]\nkind = \"open_loop\"\n[simulation]\nduration = 0.2\n");
    let hill = inline(
        "[controller]\nkind = \"open_loop\"\n[simulation]\nduration = 0.2\n[[disturbance]]\nkind = \"slope\"\nangle = 0.1\n",
    );
    let xf = run_scenario(&flat, false).unwrap().summary.final_state.x;
    let xh = run_scenario(&hill, false).unwrap().summary.final_state.x;
    assert_eq!(xf, 0.0);
    assert!(xh < 0.0, "uphill toward +x: gravity must roll it back (x = {xh})");
}

#[test]
fn sensor_noise_reproduces_from_its_seed() {
    let a = run_scenario(&scenario("effect-sensors", &[]), true).unwrap().trajectory.unwrap();
    let b = run_scenario(&scenario("effect-sensors", &[]), true).unwrap().trajectory.unwrap();
    assert_eq!(a, b);
    let theta = a.column("theta").unwrap();
    let meas = a.column("theta_meas").unwrap();
    assert!(theta.iter().zip(&meas).any(|(t, m)| (t - m).abs() > 1e-4), "the IMU estimate equals the truth");
}
