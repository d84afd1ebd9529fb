//! The whole simulator on the independent reference: each open-loop case of
//! `tools/turning/reference.json` (sympy derivation, scipy DOP853 at 1e-12; see
//! `crates/twip-core/tests/spatial_reference.rs` for the model alone) run as a scenario — `[plant]
//! model = "spatial"`, the case's parameters and initial state, `open_loop` with constant
//! `torque_left`/`torque_right`, RK4 at 0.1 ms — and its `trajectory.csv` columns compared with the
//! reference's states and normal forces every 0.05 s. Issue 14 asks for 1e-6 over 1.5 s.

use twip_sim::{Scenario, run_scenario};

const REFERENCE: &str = include_str!("../../../tools/turning/reference.json");
const COLUMNS: [&str; 8] = ["X", "Y", "psi", "x", "theta", "x_dot", "theta_dot", "psi_dot"];

#[test]
fn open_loop_runs_match_the_independent_reference() {
    let doc: serde_json::Value = serde_json::from_str(REFERENCE).unwrap();
    let cases = doc["cases"].as_array().unwrap();
    let mut compared = 0;
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let max_tilt = case["states"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r[4].as_f64().unwrap().abs())
            .fold(0.0, f64::max);
        if max_tilt >= std::f64::consts::PI {
            // The body swings through the ground (the energy case of the model test): a simulation
            // stops at its fall angle, at most pi.
            eprintln!("{name}: skipped, |theta| reaches {max_tilt:.2} rad");
            continue;
        }
        compared += 1;
        let mut text = String::from("[plant]\nmodel = \"spatial\"\n");
        for (k, v) in case["params"].as_object().unwrap() {
            text += &format!("{k} = {}\n", v.as_f64().unwrap());
        }
        let s0: Vec<f64> =
            case["initial_state"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        text += "[initial]\n";
        for (k, v) in COLUMNS.iter().zip(&s0) {
            text += &format!("{k} = {v:?}\n");
        }
        text += "[simulation]\nduration = 1.5\ndt = 1e-4\ncontrol_period = 1e-4\nfall_angle = 3.141592653589793\n";
        text += &format!(
            "[controller]\nkind = \"open_loop\"\ntorque_left = {{ kind = \"constant\", value = {:?} }}\ntorque_right = {{ kind = \"constant\", value = {:?} }}\n",
            case["tau_left"].as_f64().unwrap(),
            case["tau_right"].as_f64().unwrap()
        );
        let sc = Scenario::from_toml_str(&text, name, &[]).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
        let tr = run_scenario(&sc, true).unwrap().trajectory.unwrap();
        let cols: Vec<Vec<f64>> = COLUMNS.iter().map(|c| tr.column(c).unwrap()).collect();
        let normal = [tr.column("N_left").unwrap(), tr.column("N_right").unwrap()];
        let weight =
            sc.spatial.as_ref().unwrap().params.planar.gravity * (sc.params.body_mass + sc.params.wheel_mass);
        let (mut worst, mut worst_n) = (0.0f64, 0.0f64);
        for (i, (t, row)) in
            case["t"].as_array().unwrap().iter().zip(case["states"].as_array().unwrap()).enumerate()
        {
            let t = t.as_f64().unwrap();
            let k = (t / 1e-4).round() as usize;
            assert!((tr.row(k)[0] - t).abs() < 1e-9, "{name}: sample {k} is at t = {}", tr.row(k)[0]);
            for (j, v) in row.as_array().unwrap().iter().enumerate() {
                worst = worst.max((cols[j][k] - v.as_f64().unwrap()).abs());
            }
            let n_ref = case["normal_forces"][i].as_array().unwrap();
            for w in 0..2 {
                worst_n = worst_n.max((normal[w][k] - n_ref[w].as_f64().unwrap()).abs() / weight);
            }
        }
        eprintln!("{name}: max |state - reference| {worst:.2e}, max |N - reference| / weight {worst_n:.2e}");
        assert!(worst <= 1e-6, "{name}: {worst:e}");
        assert!(worst_n <= 1e-6, "{name}: {worst_n:e}");
    }
    assert!(compared >= 4, "only {compared} cases compared");
}
