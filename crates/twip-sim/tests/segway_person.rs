//! The person-sized Segway with `scaling = "auto"`: balances the Fig. 4 task, and so do the 32
//! corners of a ±30 % wrong belief (acceptance criteria of the paper's-controllers issue).

use std::path::PathBuf;
use twip_sim::{Scenario, run_scenario};

fn path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/segway-person.toml")
}

#[test]
fn person_sized_segway_reaches_the_target() {
    let s = run_scenario(&Scenario::from_file(&path(), &[]).unwrap(), false).unwrap().summary;
    assert!(!s.fell);
    assert!(s.settling_time.is_some() && s.final_position_error < 0.01, "{s:?}");
    eprintln!("segway-person: settling {:?} s, peak |tau| {:.2} N m", s.settling_time, s.peak_abs_tau);
}

#[test]
fn paper_constants_fail_on_the_person_sized_segway() {
    // The reason `scaling = "auto"` exists: with the paper's constants it falls (within 2 s).
    let sc = Scenario::from_file(&path(), &["controller.scaling=paper".into()]).unwrap();
    let s = run_scenario(&sc, false).unwrap().summary;
    assert!(s.fell && s.fall_time.unwrap() < 2.0, "{s:?}");
}

#[test]
fn person_sized_segway_with_a_wrong_belief() {
    let base = Scenario::from_file(&path(), &[]).unwrap().params.to_array();
    let keys = ["wheel_mass", "wheel_inertia", "body_mass", "body_inertia", "com_distance"];
    let mut worst: f64 = 0.0;
    for mask in 0..32u32 {
        let set: Vec<String> = keys
            .iter()
            .enumerate()
            .map(|(i, k)| {
                format!("controller.nominal.{k}={}", base[i] * if mask & (1 << i) != 0 { 1.3 } else { 0.7 })
            })
            .collect();
        let s = run_scenario(&Scenario::from_file(&path(), &set).unwrap(), false).unwrap().summary;
        assert!(!s.fell && s.settling_time.is_some(), "belief corner {mask:05b}: {s:?}");
        worst = worst.max(s.settling_time.unwrap());
    }
    eprintln!("segway-person: worst settling over 32 belief corners {worst:.3} s");
}
