//! The issue-14 criterion at the corners of the ±30 % belief box (the fast part of the
//! figure-eight study, `examples/turning_study.rs`, `docs/ROBUSTNESS.md` "Turning"): the paper's
//! robot follows the 1 m-lobe figure-eight at 0.5 m/s (`scenarios/turn-figure-eight.toml`: the
//! paper's cascade on the sum channel, the adaptive-robust law on the yaw row) with RMS
//! cross-track < 2 cm and max |θ| < 0.2 rad, without falling and with both wheels on the ground,
//! when the controllers' belief of each of the spatial model's ten parameters is 30 % off.
//!
//! The true robot is the paper's; the belief `controller.nominal.<key>` is the paper's value
//! times 1.3 (`+`) or 0.7 (`-`). Sign patterns over the keys in the order of [`keys`]:
//!
//! | corner | pattern | what it is |
//! | --- | --- | --- |
//! | 0 | `++++++++++` | everything believed 30 % larger |
//! | 1 | `----------` | everything believed 30 % smaller |
//! | 2 | `--+++--++-` | a heavy, tall body on light, small wheels and a narrow track |
//! | 3 | `++---++--+` | the reverse: a light, low body on heavy, large wheels, a wide track |
//! | 4 | `+-+-+-+-+-` | alternating, from `+` |
//! | 5 | `-+-+-+-+-+` | alternating, from `-` |
//! | 6 | `++++++----` | the planar parameters larger, the four spatial ones smaller |
//! | 7 | `------++++` | the reverse |
//!
//! The eight 30 s runs share the rayon pool: 2–7 s in a debug build on the 2-core machine.

use rayon::prelude::*;
use std::path::PathBuf;
use twip_core::params::PARAM_NAMES;
use twip_core::spatial::{SPATIAL_PARAM_NAMES, SpatialParams};
use twip_sim::scenario::Edit;
use twip_sim::{Scenario, run_scenario};

/// The spatial model's ten parameters: the core's planar and spatial names without gravity
/// (wheel_mass, wheel_inertia, body_mass, body_inertia, com_distance, wheel_radius, track_width,
/// body_roll_inertia, body_yaw_inertia, wheel_diametral_inertia).
fn keys() -> Vec<&'static str> {
    PARAM_NAMES.iter().chain(&SPATIAL_PARAM_NAMES).copied().filter(|n| *n != "gravity").collect()
}

/// The corners of the table above.
const CORNERS: [&str; 8] = [
    "++++++++++",
    "----------",
    "--+++--++-",
    "++---++--+",
    "+-+-+-+-+-",
    "-+-+-+-+-+",
    "++++++----",
    "------++++",
];

fn paper_value(name: &str) -> f64 {
    SpatialParams::<f64>::paper().get(name).unwrap()
}

#[test]
fn the_figure_eight_meets_the_criterion_at_the_corners_of_the_belief_box() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/turn-figure-eight.toml");
    let base = Scenario::from_file(&path, &[]).unwrap();
    let spatial = base.spatial.as_ref().unwrap();
    assert_eq!(spatial.params, SpatialParams::paper(), "the true robot is the paper's");
    assert_eq!(spatial.heading.kind, "adaptive_robust");
    let results: Vec<(bool, String)> = CORNERS
        .par_iter()
        .map(|pattern| {
            let edits: Vec<Edit> = keys()
                .iter()
                .zip(pattern.chars())
                .map(|(k, sign)| {
                    let f = if sign == '+' { 1.3 } else { 0.7 };
                    Edit::number(&format!("controller.nominal.{k}"), f * paper_value(k)).unwrap()
                })
                .collect();
            let sc = base.edited(&edits).unwrap();
            let run = run_scenario(&sc, false).unwrap();
            let t = run.summary.turning.unwrap();
            let rms = t.rms_cross_track.unwrap();
            let theta = run.summary.max_abs_theta;
            let ok = !run.summary.fell && t.wheel_lift.is_none() && rms < 0.02 && theta < 0.2;
            let line = format!(
                "{pattern}: fell {}, wheel lift {:?}, min normal force {:.3} N, RMS cross-track {:.3} mm, \
                 max |theta| {theta:.4} rad",
                run.summary.fell,
                t.wheel_lift,
                t.min_normal_force,
                1e3 * rms
            );
            (ok, line)
        })
        .collect();
    // `cargo test --test turning_study -- --nocapture` shows each corner's numbers.
    for (_, line) in &results {
        eprintln!("{line}");
    }
    let failures: Vec<&String> = results.iter().filter(|(ok, _)| !ok).map(|(_, l)| l).collect();
    assert!(failures.is_empty(), "{failures:#?}");
}
