//! Issue 14's done criteria for the turning robot, on the shipped scenarios:
//! - the paper's robot follows a 1 m figure-eight at 0.5 m/s with RMS cross-track < 2 cm and
//!   max |θ| < 0.2 rad under the paper's cascade plus the adaptive-robust heading law, also with a
//!   ±30 % error in the controller's belief;
//! - the person-sized Segway follows a 5 m circle at 3 m/s;
//! - a spin in place at 2 rad/s and a 90° turn on the spot keep balance.
//!
//! The thresholds are the issue's; the measured values are printed (`--nocapture`) and recorded
//! in docs/TURNING.md.

use std::path::PathBuf;
use twip_sim::{Scenario, run_scenario};

fn scenario(name: &str, overrides: &[&str]) -> Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(name);
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Scenario::from_file(&path, &o).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn figure_eight_with_the_papers_cascade_and_the_adaptive_robust_heading_law() {
    let run = run_scenario(&scenario("turn-figure-eight.toml", &[]), true).unwrap();
    let s = &run.summary;
    let t = s.turning.unwrap();
    eprintln!("figure-eight: {t:?}, max |theta| {}", s.max_abs_theta);
    assert!(!s.fell && t.wheel_lift.is_none());
    assert!(t.rms_cross_track.unwrap() < 0.02);
    assert!(s.max_abs_theta < 0.2);
    // The robot went round the whole figure: its path reference ends where it started, and so
    // does it.
    let tr = run.trajectory.unwrap();
    let (x, y) = (tr.column("X").unwrap(), tr.column("Y").unwrap());
    assert!(
        x.last().unwrap().abs() < 0.05 && y.last().unwrap().abs() < 0.05,
        "ends at ({}, {})",
        x.last().unwrap(),
        y.last().unwrap()
    );
    let reach = x.iter().zip(&y).map(|(a, b)| a.hypot(*b)).fold(0.0, f64::max);
    assert!(reach > 1.9, "the lobes are 2 m across: the robot reached {reach} m");
}

#[test]
fn figure_eight_with_thirty_percent_belief_errors() {
    // Every belief parameter 30 % high, then 30 % low: the two corners of the ±30 % box where
    // all errors push the same way (the mixed corners are in tests/turning_study.rs).
    // The ten parameters: the core's planar and spatial names without gravity.
    let keys: Vec<&str> = twip_core::params::PARAM_NAMES
        .iter()
        .chain(&twip_core::spatial::SPATIAL_PARAM_NAMES)
        .copied()
        .filter(|n| *n != "gravity")
        .collect();
    let paper = twip_core::spatial::SpatialParams::<f64>::paper();
    for factor in [1.3, 0.7] {
        let sets: Vec<String> = keys
            .iter()
            .map(|k| format!("controller.nominal.{k}={}", paper.get(k).unwrap() * factor))
            .collect();
        let refs: Vec<&str> = sets.iter().map(String::as_str).collect();
        let s = run_scenario(&scenario("turn-figure-eight.toml", &refs), false).unwrap().summary;
        let t = s.turning.unwrap();
        eprintln!("belief x{factor}: {t:?}, max |theta| {}", s.max_abs_theta);
        assert!(!s.fell && t.wheel_lift.is_none(), "x{factor}");
        assert!(t.rms_cross_track.unwrap() < 0.02, "x{factor}");
        assert!(s.max_abs_theta < 0.2, "x{factor}");
    }
}

#[test]
fn person_sized_segway_follows_a_five_metre_circle_at_three_metres_per_second() {
    let run = run_scenario(&scenario("turn-segway-circle.toml", &[]), true).unwrap();
    let s = &run.summary;
    let t = s.turning.unwrap();
    eprintln!("segway circle: {t:?}, max |theta| {}", s.max_abs_theta);
    assert!(!s.fell && t.wheel_lift.is_none());
    assert!(t.rms_cross_track.unwrap() < 0.05);
    // It reached the cruise speed (the cascade overshoots it a little while catching up).
    let v = run.trajectory.unwrap().column("x_dot").unwrap();
    assert!(v.iter().cloned().fold(0.0, f64::max) >= 3.0);
    // One whole turn.
    assert!((t.final_psi - std::f64::consts::TAU).abs() < 0.05, "final heading {}", t.final_psi);
}

#[test]
fn spin_in_place_at_two_radians_per_second_keeps_balance() {
    let run = run_scenario(&scenario("turn-spin.toml", &[]), true).unwrap();
    let s = &run.summary;
    let t = s.turning.unwrap();
    assert!(!s.fell && t.wheel_lift.is_none());
    let tr = run.trajectory.unwrap();
    let rate = tr.column("psi_dot").unwrap();
    assert!((rate.last().unwrap() - 2.0).abs() < 1e-3, "final rate {}", rate.last().unwrap());
    // On the spot: the axle midpoint stays within a centimetre of where it started.
    let (x, y) = (tr.column("X").unwrap(), tr.column("Y").unwrap());
    let drift = x.iter().zip(&y).map(|(a, b)| a.hypot(*b)).fold(0.0, f64::max);
    assert!(drift < 0.1, "drift {drift}");
    eprintln!("spin: drift {drift} m, {t:?}, max |theta| {}", s.max_abs_theta);
}

#[test]
fn a_ninety_degree_turn_on_the_spot_keeps_balance() {
    let s = run_scenario(&scenario("turn-90.toml", &[]), false).unwrap().summary;
    let t = s.turning.unwrap();
    assert!(!s.fell && t.wheel_lift.is_none());
    assert!((t.final_psi - std::f64::consts::FRAC_PI_2).abs() < 1e-3, "final heading {}", t.final_psi);
    assert!(s.final_position_error < 0.01);
}
