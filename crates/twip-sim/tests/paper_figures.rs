//! The paper's Figs 4–7 as shipped scenarios, and the acceptance numbers of the paper's-controllers
//! issue: settling (1 cm band), tilt, torque, time to upright; and the ±30 % unknown-parameter corners.
//!
//! The bounds are the acceptance criteria (measured first on a prototype of the reference
//! design, then by twip itself: see docs/PAPER.md for twip's own numbers).

use std::path::PathBuf;
use twip_sim::metrics::Summary;
use twip_sim::{Scenario, run_scenario};

fn scenario(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenarios/{name}.toml"))
}

fn run(name: &str, set: &[String]) -> Summary {
    let sc = Scenario::from_file(&scenario(name), set).unwrap();
    run_scenario(&sc, false).unwrap().summary
}

fn check_figure(name: &str, settle_by: f64, max_theta: Option<f64>, peak_tau: f64, upright_by: Option<f64>) {
    let s = run(name, &[]);
    assert!(!s.fell, "{name} fell at {:?}", s.fall_time);
    let ts = s.settling_time.unwrap_or(f64::INFINITY);
    assert!(ts <= settle_by, "{name}: settled at {ts} s, bound {settle_by} s");
    assert!(s.final_position_error < 0.01, "{name}: final error {}", s.final_position_error);
    if let Some(m) = max_theta {
        assert!(s.max_abs_theta <= m, "{name}: max |theta| {} > {m}", s.max_abs_theta);
    }
    assert!(s.peak_abs_tau <= peak_tau, "{name}: peak |tau| {} > {peak_tau}", s.peak_abs_tau);
    if let Some(u) = upright_by {
        let t = s.time_to_upright.unwrap_or(f64::INFINITY);
        assert!(t <= u, "{name}: upright at {t} s, bound {u} s");
    }
    eprintln!(
        "{name}: settling {ts:.3} s, overshoot {:.4} m, max|theta| {:.4} rad, peak|tau| {:.4} N m, upright {:?}",
        s.overshoot, s.max_abs_theta, s.peak_abs_tau, s.time_to_upright
    );
}

#[test]
fn fig4_rest_lambda_20() {
    check_figure("fig4", 12.5, Some(0.13), 0.05, None);
}

#[test]
fn fig5_rest_lambda_50() {
    check_figure("fig5", 9.0, None, 0.05, None);
}

#[test]
fn fig6_one_radian_lambda_20() {
    check_figure("fig6", 12.5, None, 0.55, Some(0.5));
}

#[test]
fn fig7_one_radian_lambda_50() {
    check_figure("fig7", 9.0, None, 0.55, Some(0.5));
}

const UNCERTAIN: [&str; 5] = ["wheel_mass", "wheel_inertia", "body_mass", "body_inertia", "com_distance"];

/// All 2^5 corners of ±30 % on the five uncertain parameters, as `--set` overrides of `section`.
fn corners(section: &str) -> Vec<Vec<String>> {
    let nominal = twip_core::Params::<f64>::paper().to_array();
    (0..32u32)
        .map(|mask| {
            UNCERTAIN
                .iter()
                .enumerate()
                .map(|(i, key)| {
                    let f = if mask & (1 << i) != 0 { 1.3 } else { 0.7 };
                    format!("{section}.{key}={}", nominal[i] * f)
                })
                .collect()
        })
        .collect()
}

fn unknown_parameters(fig: &str, settle_by: f64) {
    let mut worst: f64 = 0.0;
    for section in ["plant", "controller.nominal"] {
        for set in corners(section) {
            let s = run(fig, &set);
            let ts = s.settling_time.unwrap_or(f64::INFINITY);
            assert!(!s.fell && ts <= settle_by, "{fig} with {set:?}: fell {} settled {ts}", s.fell);
            worst = worst.max(ts);
        }
    }
    eprintln!("{fig}: worst settling time over 64 corners: {worst:.3} s (bound {settle_by} s)");
}

#[test]
fn unknown_parameters_fig4() {
    unknown_parameters("fig4", 15.5);
}

#[test]
fn unknown_parameters_fig5() {
    unknown_parameters("fig5", 9.8);
}

#[test]
fn unknown_parameters_fig6() {
    unknown_parameters("fig6", 15.5);
}

#[test]
fn unknown_parameters_fig7() {
    unknown_parameters("fig7", 9.8);
}
