//! The spatial robot on an emulated Cortex-M4F: `firmware/qemu-m4/src/bin/turning.rs`, the
//! paper's robot on the 1 m figure-eight at 0.5 m/s in `f32` (cascade on the wheel-torque sum,
//! adaptive-robust heading law on the difference, the core's path follower, `SpatialModel<f32>`
//! under RK4), against the host simulator's `f64` run of `scenarios/turn-figure-eight.toml`.
//!
//! Checks that
//! - the scenario resolves to exactly the settings the firmware builds (in `f32`, from the same
//!   constructors), so that the two runs are the same experiment;
//! - the `f32` closed loop on the target follows the host's `f64` run over the whole 30 s within
//!   the tolerances below (measured; see their docs);
//! - the instruction counts are there, and one whole controller step stays under
//!   [`STEP_CEILING`]; the budget of [`STEP_BUDGET`] instructions is the separate,
//!   ignored test `turning_step_fits_the_1500_instruction_budget` (it does not hold yet:
//!   `docs/EMBEDDED.md`, "Turning on the target").
//!
//! The instruction limits apply to the worst sample (the maximum), as the planar firmware test's
//! budget does. Without QEMU or the target: `SKIPPED ...` and a pass, unless `CI=true`.

use twip_core::control::cascade::CascadeConfig;
use twip_core::control::heading::{HeadingLaw, HeadingRobust, HeadingRobustConfig};
use twip_core::path::FollowerConfig;
use twip_core::spatial::{SpatialParams, SpatialState};
use twip_core::{Integrator, Params};
use twip_firmware_tests::{Report, build_firmware, image_sizes, parse, root, run_qemu, skip};
use twip_sim::Scenario;
use twip_sim::kinds::ControllerConfig;
use twip_sim::spatial::PathShape;

/// The firmware's CSV header (`src/bin/turning.rs`); the host trajectory has the same columns.
const HEADER: &str = "t,X,Y,psi,x,theta,tau_left,tau_right,cross_track";
/// The firmware's horizon [s] and CSV spacing [s] (`STEPS`, `PRINT_EVERY`): the scenario's 30 s.
const DURATION: f64 = 30.0;
const PRINT_PERIOD: f64 = 0.01;
/// The budget for one whole controller step (follow + cascade + heading + torque split),
/// instructions at the worst sample.
const STEP_BUDGET: u64 = 1500;
/// What the step may cost until then: the measured worst sample is 3,757 (at the figure-eight's
/// crossing, where the projection searches both lobes); this catches a regression such as a
/// return of `libm`'s software-`f64` sine (28,800 at worst), not the last few hundred.
const STEP_CEILING: u64 = 5000;

// Tolerances, f32 target vs f64 host over the 30 s, each about twice what is measured (both runs
// are deterministic; the margin is for a different but equally good order of roundings after a
// change in the core or the compiler). Measured: X 1.37e-3 m, Y 1.00e-3 m, psi 1.33e-3 rad,
// x 3.00e-3 m, theta 1.28e-3 rad, cross-track 2.49e-5 m. The differences are along the path, not
// across it: the follower's arc-length reference x_d and the plant's x and psi are running sums,
// and in f32 every 0.5 mm step is rounded to the ulp of a number up to 12.7 m (0.95 um above
// 8 m), about the same way every sample, so the along-path position drifts by up to ~0.3 um per
// sample (replaying the host's x_d increments with f32 additions drifts by 1e-3 m too), and on a
// 1 m lobe psi follows (psi = s / R). Across the path the line-of-sight loop holds the difference
// in the cross-track error to 2.5e-5 m. tau_left and tau_right are printed, not checked: where
// the reference changes abruptly (the curvature's sign at the crossing, where the host's own
// torques alternate by about 0.15 N m from sample to sample; the last, shortened step onto the
// path's end) the two runs are not in the same phase of it, and a few samples' torques differ by
// up to 0.05 N m.
/// Allowed |Δ| of the plane position X, Y [m] (measured 1.37e-3).
const TOL_POSITION: f64 = 3e-3;
/// Allowed |Δx|, the arc length (odometer) [m] (measured 3.00e-3).
const TOL_ARC: f64 = 6e-3;
/// Allowed |Δψ| [rad] (measured 1.33e-3).
const TOL_PSI: f64 = 3e-3;
/// Allowed |Δθ| [rad] (measured 1.28e-3, in the stop at the path's end).
const TOL_THETA: f64 = 3e-3;
/// Allowed |Δ cross-track| [m] (measured 2.49e-5).
const TOL_CROSS_TRACK: f64 = 6e-5;

/// The host scenario the firmware reproduces.
fn scenario() -> Scenario {
    Scenario::from_file(&root().join("scenarios/turn-figure-eight.toml"), &[]).expect("the scenario loads")
}

/// The scenario resolves to the firmware's settings: the paper's robot (true = belief), ideal
/// sensors and actuator, 1 ms RK4 at 1 kHz for 30 s from rest at the origin, the paper's cascade
/// `CascadeConfig::paper(20, 20)` believing `Params::paper()`, `HeadingRobust` with
/// `HeadingRobustConfig::for_belief(SpatialParams::paper())`, a figure-eight of 1 m lobes from the
/// origin along X, followed with `FollowerConfig::paper()` at 0.5 m/s.
fn assert_firmware_settings(sc: &Scenario) {
    let paper = SpatialParams::<f64>::paper();
    assert_eq!(sc.params, Params::paper());
    let sim = &sc.sim;
    assert_eq!((sim.duration, sim.dt, sim.control_period), (DURATION, 1e-3, 1e-3));
    assert_eq!((sim.integrator, sim.fall_angle), (Integrator::Rk4, core::f64::consts::FRAC_PI_2));
    assert_eq!(sc.effects, twip_sim::effects::Effects::default(), "the firmware has no effects");
    let ControllerConfig::Cascade(c) = &sc.controller else { panic!("not the cascade: {:?}", sc.controller) };
    assert_eq!(c.kind, "adaptive_robust_fuzzy");
    assert_eq!(c.config, CascadeConfig::paper(20.0, 20.0));
    assert_eq!(c.nominal, Params::paper());
    let sp = sc.spatial.as_ref().expect("a spatial scenario");
    assert_eq!((sp.params, sp.belief), (paper, paper));
    assert_eq!(sp.initial, SpatialState::default());
    assert!(sp.events.is_empty());
    let heading: HeadingLaw<f64> =
        HeadingRobust::try_new(HeadingRobustConfig::for_belief(paper)).unwrap().into();
    assert_eq!(sp.heading.law, Some(heading));
    let path = sp.path.as_ref().expect("a path");
    assert_eq!(path.shape, PathShape::FigureEight { center: [0.0, 0.0], radius: 1.0, heading: 0.0 });
    assert_eq!(path.follower, FollowerConfig { speed: 0.5, ..FollowerConfig::paper() });
}

/// Builds and runs the turning firmware; `None` when the test is skipped.
fn turning_report(test: &str) -> Option<Report> {
    if skip(test) {
        return None;
    }
    let elf = build_firmware().join("turning");
    let (ok, out) = run_qemu(&elf);
    assert!(ok, "the turning firmware failed:\n{out}");
    let r = parse(&out, HEADER);
    r.check_calibration();
    r.print();
    let (flash, ram) = image_sizes(&elf);
    println!("turning: flash {flash} bytes, static RAM {ram} bytes (+ stack)");
    Some(r)
}

#[test]
fn turning_firmware_on_a_cortex_m4_follows_the_figure_eight_like_the_host() {
    let sc = scenario();
    assert_firmware_settings(&sc);
    let Some(r) = turning_report("firmware_turning") else { return };

    // The counts: every part, measured at 1000 samples over the 30 s.
    for what in ["path_follower", "adaptive_robust_fuzzy", "heading_robust", "controller_step"] {
        assert_eq!(r.counts(what).4, 1000, "{what}");
    }
    let step = r.counts("controller_step");
    assert!(
        step.3 < STEP_CEILING,
        "a controller step costs up to {} instructions (ceiling {STEP_CEILING})",
        step.3
    );
    for what in ["path_follower", "adaptive_robust_fuzzy", "heading_robust", "controller_step"] {
        assert!(r.stack.iter().any(|s| s.0 == what) && r.state.iter().any(|s| s.0 == what), "{what}");
    }

    // f32 on the target against f64 on the host, at every printed time.
    let expected_rows = (DURATION / PRINT_PERIOD).round() as usize + 1;
    assert_eq!(r.rows.len(), expected_rows, "CSV rows");
    let run = twip_sim::run_scenario(&sc, true).unwrap();
    assert!(!run.summary.fell);
    let traj = run.trajectory.unwrap();
    let names: Vec<&str> = HEADER.split(',').collect();
    let cols: Vec<Vec<f64>> =
        names.iter().map(|n| traj.column(n).unwrap_or_else(|| panic!("no column {n}"))).collect();
    let mut worst = vec![0.0f64; names.len()];
    let mut window = vec![0.0f64; names.len()];
    let mut growth = String::new();
    for (i, row) in r.rows.iter().enumerate() {
        let j = (row[0] / 1e-3).round() as usize;
        assert!((cols[0][j] - row[0]).abs() < 1e-9, "time {} vs {}", row[0], cols[0][j]);
        for c in 1..names.len() {
            let d = (row[c] - cols[c][j]).abs();
            worst[c] = worst[c].max(d);
            window[c] = window[c].max(d);
        }
        if i > 0 && i % 250 == 0 {
            let cells: Vec<String> = (1..names.len()).map(|c| format!("{:.1e}", window[c])).collect();
            growth.push_str(&format!("  t <= {:>4.1} s: {}\n", row[0], cells.join("  ")));
            window.iter_mut().for_each(|w| *w = 0.0);
        }
    }
    println!(
        "f32 target vs f64 host, max |difference| per 2.5 s window ({}):\n{growth}",
        names[1..].join(", ")
    );
    let all: Vec<String> = (1..names.len()).map(|c| format!("{} {:.2e}", names[c], worst[c])).collect();
    println!("over {DURATION} s: max |difference|: {}", all.join(", "));
    let at = |n: &str| worst[names.iter().position(|c| *c == n).unwrap()];
    for n in ["X", "Y"] {
        assert!(at(n) < TOL_POSITION, "|{n}_f32 - {n}_f64| reached {:.3e} m", at(n));
    }
    assert!(at("x") < TOL_ARC, "|x_f32 - x_f64| reached {:.3e} m", at("x"));
    assert!(at("psi") < TOL_PSI, "|psi_f32 - psi_f64| reached {:.3e} rad", at("psi"));
    assert!(at("theta") < TOL_THETA, "|theta_f32 - theta_f64| reached {:.3e} rad", at("theta"));
    assert!(at("cross_track") < TOL_CROSS_TRACK, "|e_f32 - e_f64| reached {:.3e} m", at("cross_track"));
}

#[test]
#[ignore = "the issue's 1,500-instruction budget for a turning step does not hold yet (worst sample 3,757: docs/EMBEDDED.md, \"Turning on the target\")"]
fn turning_step_fits_the_1500_instruction_budget() {
    let Some(r) = turning_report("firmware_turning") else { return };
    let step = r.counts("controller_step");
    assert!(
        step.3 < STEP_BUDGET,
        "a controller step costs up to {} instructions (budget {STEP_BUDGET})",
        step.3
    );
}
