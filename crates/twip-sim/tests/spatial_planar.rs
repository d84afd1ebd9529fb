//! The spatial plant reduces to the planar one: every shipped scenario that runs the real
//! (underactuated) robot, run again with `[plant] model = "spatial"` (equal wheel torques, no
//! heading command, so no yaw), reproduces the planar run's trajectory to 1e-9 (issue 14).
//!
//! Expected values: the planar loop's own results (`twip_sim::simulate`, verified against the
//! paper and independent integrations elsewhere); the spatial loop shares no code path with it
//! beyond the planar kernel the spatial model calls.

use std::path::PathBuf;
use twip_sim::{Scenario, run_scenario};

fn scenarios() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn every_planar_scenario_is_reproduced_by_the_spatial_plant() {
    let mut compared = 0;
    for path in scenarios() {
        let planar = Scenario::from_file(&path, &[]).unwrap();
        if planar.actuation != twip_sim::plant::Actuation::Underactuated {
            continue; // the fully actuated twin has no spatial counterpart
        }
        if planar.spatial.is_some() {
            continue; // a spatial scenario already (turn-*.toml): there is no planar run to reproduce
        }
        if planar.excitation.is_some() {
            continue; // an identification experiment (excite-*.toml): `[excitation]` is planar only
        }
        let spatial = match Scenario::from_file(&path, &["plant.model=\"spatial\"".to_string()]) {
            Ok(s) => s,
            Err(e) => panic!("{}: {e}", path.display()),
        };
        assert!(spatial.spatial.is_some());
        let a = run_scenario(&planar, true).unwrap();
        let b = run_scenario(&spatial, true).unwrap();
        let (ta, tb) = (a.trajectory.unwrap(), b.trajectory.unwrap());
        assert_eq!(ta.len(), tb.len(), "{}: row counts", path.display());
        let mut worst = 0.0f64;
        for col in ["t", "x", "theta", "x_dot", "theta_dot", "tau", "x_ref"] {
            let (ca, cb) = (ta.column(col).unwrap(), tb.column(col).unwrap());
            for (va, vb) in ca.iter().zip(&cb) {
                worst = worst.max((va - vb).abs());
            }
        }
        for col in ["psi", "psi_dot", "Y"] {
            assert!(tb.column(col).unwrap().iter().all(|v| *v == 0.0), "{}: {col} moved", path.display());
        }
        eprintln!("{}: max |planar - spatial| = {worst:.2e}", path.file_name().unwrap().to_string_lossy());
        assert!(worst <= 1e-9, "{}: {worst:e}", path.display());
        assert_eq!(a.summary.fell, b.summary.fell, "{}", path.display());
        compared += 1;
    }
    assert!(compared >= 15, "only {compared} scenarios compared");
}
