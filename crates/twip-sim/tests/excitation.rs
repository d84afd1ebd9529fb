//! `[excitation]` in the sampled-data loop: its validation errors name the file, line and key;
//! a run is deterministic from its seed; the torque enters before the delay and the limits and is
//! logged; the moves reach the controller's setpoint; scenarios without it are unchanged; the
//! lock step gives what the lone run gives.

use std::path::Path;
use twip_sim::simulate::run_scenario_pair;
use twip_sim::trajectory::Trajectory;
use twip_sim::{Scenario, run_scenario};

fn shipped(file: &str, overrides: &[&str]) -> Scenario {
    let path = format!("{}/../../scenarios/{file}", env!("CARGO_MANIFEST_DIR"));
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Scenario::from_file(Path::new(&path), &overrides).unwrap_or_else(|e| panic!("{file}: {e}"))
}

fn inline(text: &str, overrides: &[&str]) -> Result<Scenario, String> {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Scenario::from_toml_str(text, "exp.toml", &overrides).map_err(|e| e.to_string())
}

fn trajectory(sc: &Scenario) -> Trajectory {
    run_scenario(sc, true).unwrap().trajectory.unwrap()
}

/// An LQR holding its position, with `excitation` appended.
fn lqr_with(excitation: &str) -> String {
    format!(
        "[simulation]\nduration = 4.0\ncontrol_period = 0.005\n[reference]\nkind = \"hold\"\n[controller]\nkind = \"lqr\"\n{excitation}"
    )
}

#[test]
fn bad_values_name_the_file_line_and_key_and_what_is_allowed() {
    let cases: [(&str, &[&str]); 10] = [
        (
            "[excitation.prbs]\namplitude = -0.1\n",
            &["exp.toml:9", "excitation.prbs.amplitude", "0 or greater"],
        ),
        ("[excitation.prbs]\nhold = 0.01\n", &["exp.toml:8", "excitation.prbs.amplitude", "is required"]),
        (
            "[excitation.prbs]\namplitude = 0.01\nhold = 0.007\n",
            &["exp.toml:10", "excitation.prbs.hold", "whole number of control periods"],
        ),
        (
            "[excitation.prbs]\namplitude = 0.01\norder = 40\n",
            &["exp.toml:10", "excitation.prbs.order", "2..=20"],
        ),
        (
            "[excitation.multisine]\namplitude = 0.01\nf_max = 150\n",
            &["exp.toml:10", "excitation.multisine.f_max", "Nyquist", "100"],
        ),
        (
            "[excitation.multisine]\namplitude = 0.01\nf_min = 1\nf_max = 5\ncount = 8\n",
            &["exp.toml:12", "excitation.multisine.count", "at most 5"],
        ),
        (
            "[excitation.moves]\namplitude = 0.1\nperiod = 2\ntransition = 1.5\n",
            &["exp.toml:11", "excitation.moves.transition", "(0, 1]", "half the period"],
        ),
        (
            "[excitation]\nstart = 5.0\n[excitation.prbs]\namplitude = 0.01\n",
            &["exp.toml:9", "excitation.start", "before it ends"],
        ),
        ("[excitation]\nstart = 1.0\n", &["exp.toml:8", "`excitation`", "has no signal"]),
        (
            "[excitation.prbs]\namplitude = 0.01\nampl = 0.02\n",
            &["exp.toml:10", "excitation.prbs.ampl", "amplitude", "hold", "order"],
        ),
    ];
    for (excitation, words) in cases {
        let e = inline(&lqr_with(excitation), &[]).unwrap_err();
        for w in words {
            assert!(e.contains(w), "{excitation:?}: the error lacks {w:?}: {e}");
        }
    }
}

#[test]
fn the_spatial_model_the_twin_and_open_loop_take_no_excitation() {
    let e = inline("[plant]\nmodel = \"spatial\"\n[excitation.prbs]\namplitude = 0.01\n", &[]).unwrap_err();
    assert!(e.contains("exp.toml:3") && e.contains("`excitation`") && e.contains("planar model only"), "{e}");
    let e = inline(
        "[plant]\nactuation = \"fully_actuated\"\n[controller]\nkind = \"robust\"\n[excitation.prbs]\namplitude = 0.01\n",
        &[],
    )
    .unwrap_err();
    assert!(e.contains("`excitation`") && e.contains("fully actuated"), "{e}");
    let e =
        inline("[controller]\nkind = \"open_loop\"\n[excitation.prbs]\namplitude = 0.01\n", &[]).unwrap_err();
    assert!(e.contains("`excitation`") && e.contains("closed-loop"), "{e}");
}

#[test]
fn set_reaches_the_excitation_and_its_errors_name_the_argument() {
    let sc = shipped("fig4.toml", &["excitation.prbs.amplitude=0.05"]);
    let p = sc.excitation.unwrap().prbs.unwrap();
    assert_eq!((p.amplitude, p.hold, p.order), (0.05, 0.002, 10), "hold: two control periods of 1 ms");
    let e = inline("", &["excitation.prbs.amplitude=-1"]).unwrap_err();
    assert!(e.contains("--set excitation.prbs.amplitude=-1") && e.contains("0 or greater"), "{e}");
    let e = inline("", &["excitation.prbs.amplitud=1"]).unwrap_err();
    assert!(e.contains("amplitud") && e.contains("amplitude"), "{e}");
}

#[test]
fn a_run_is_deterministic_from_the_seed() {
    let text = lqr_with("[excitation.prbs]\namplitude = 0.02\n[excitation.multisine]\namplitude = 0.01\n");
    let a = trajectory(&inline(&text, &[]).unwrap());
    assert_eq!(a, trajectory(&inline(&text, &[]).unwrap()));
    let other = trajectory(&inline(&text, &["seed=3"]).unwrap());
    assert_ne!(a.column("tau_excitation"), other.column("tau_excitation"));
    // `excitation.seed` wins over the scenario's seed.
    let pinned = |seed: &str| trajectory(&inline(&text, &[seed, "excitation.seed=5"]).unwrap());
    assert_eq!(pinned("seed=3"), pinned("seed=4"));
}

#[test]
fn the_torque_enters_before_the_delay_and_is_logged_with_the_command() {
    let text = lqr_with(
        "[sensors]\ndelay = 2\nnoise = { theta_dot = 0.02 }\n[excitation.prbs]\namplitude = 0.02\n[excitation.moves]\namplitude = 0.05\nperiod = 2.0\n",
    );
    let tr = trajectory(&inline(&text, &[]).unwrap());
    let col = |c: &str| tr.column(c).unwrap_or_else(|| panic!("no column {c}: {:?}", tr.columns()));
    let (tau, cmd, exc) = (col("tau"), col("tau_cmd"), col("tau_excitation"));
    let terms = ["tau_x", "tau_theta", "tau_x_dot", "tau_theta_dot"].map(col);
    for k in 0..tr.len() {
        let controller: f64 = terms.iter().map(|c| c[k]).sum();
        assert!(
            (cmd[k] - (controller + exc[k])).abs() < 1e-12,
            "row {k}: tau_cmd is the controller's plus the excitation"
        );
        if k >= 2 {
            assert_eq!(tau[k], cmd[k - 2], "row {k}: the held torque is the command of two samples before");
        }
    }
    // From 1 s to the end (4 s, not included).
    assert!(exc[..200].iter().all(|&e| e == 0.0) && exc[200..800].iter().all(|&e| e.abs() == 0.02));
    assert_eq!((tr.len(), exc[800]), (801, 0.0));
    // The moves are the setpoint the controller saw; the gyro is logged.
    let x_ref = col("x_ref");
    assert!(x_ref.contains(&0.05) && x_ref.contains(&-0.05));
    let (w, w_meas) = (col("theta_dot"), col("theta_dot_meas"));
    assert!(
        w.iter().zip(&w_meas).any(|(a, b)| (a - b).abs() > 1e-3),
        "the gyro's noise is in theta_dot_meas"
    );
}

#[test]
fn without_delay_or_limits_the_held_torque_is_the_command() {
    let text = lqr_with("[excitation.multisine]\namplitude = 0.01\n");
    let tr = trajectory(&inline(&text, &[]).unwrap());
    assert!(tr.column("tau_cmd").is_none(), "{:?}", tr.columns());
    let terms = ["tau_x", "tau_theta", "tau_x_dot", "tau_theta_dot"].map(|c| tr.column(c).unwrap());
    let (tau, exc) = (tr.column("tau").unwrap(), tr.column("tau_excitation").unwrap());
    let peak = exc.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    assert!(peak <= 0.01 && peak > 0.009, "{peak}");
    for k in 0..tr.len() {
        let controller: f64 = terms.iter().map(|c| c[k]).sum();
        assert!((tau[k] - controller - exc[k]).abs() < 1e-12, "row {k}");
    }
}

#[test]
fn scenarios_without_it_are_unchanged_and_a_zero_excitation_changes_nothing_else() {
    for file in ["fig4.toml", "effect-sensors.toml", "effect-actuator.toml", "segway-person.toml"] {
        let sc = shipped(file, &["simulation.duration=3.0"]);
        assert!(sc.excitation.is_none());
        let plain = trajectory(&sc);
        assert!(plain.column("tau_excitation").is_none(), "{file}");
        let zero = trajectory(&shipped(
            file,
            &["simulation.duration=3.0", "excitation.prbs.amplitude=0.0", "excitation.moves.amplitude=0.0"],
        ));
        for c in plain.columns() {
            assert_eq!(plain.column(c), zero.column(c), "{file}: column {c}");
        }
        assert!(zero.column("tau_excitation").unwrap().iter().all(|&e| e == 0.0));
    }
}

#[test]
fn the_lock_step_gives_what_the_lone_runs_give() {
    let a = shipped("excite-paper.toml", &["simulation.duration=3.0"]);
    let b = shipped("excite-paper.toml", &["simulation.duration=3.0", "seed=2", "plant.body_mass=0.7"]);
    let alone = (run_scenario(&a, false), run_scenario(&b, false));
    assert_eq!(run_scenario_pair(&a, &b), alone);
    let fig4 = shipped("fig4.toml", &["simulation.duration=3.0", "excitation.prbs.amplitude=0.01"]);
    let plain = shipped("fig4.toml", &["simulation.duration=3.0"]);
    assert_eq!(run_scenario_pair(&fig4, &plain), (run_scenario(&fig4, false), run_scenario(&plain, false)));
}
