//! The baselines of the paper's related work (docs/CONTROLLERS.md): each balances the paper's
//! robot on the Fig. 4 task and reaches 10 m ± 1 cm with its defaults; the LQR gain against the
//! prototype's; the scenario keys and their errors.

use std::path::PathBuf;
use twip_sim::kinds::ControllerConfig;
use twip_sim::metrics::Summary;
use twip_sim::{Scenario, run_scenario};

fn scenario(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenarios/{name}.toml"))
}

/// `scenarios/fig4.toml` with `controller.kind` set to `kind`: the file's cascade keys are dropped
/// and only `[controller.nominal]` kept (`Scenario::from_file_for_kind`, what `twip compare` runs),
/// then `set` applies.
fn fig4(kind: &str, set: &[&str]) -> Scenario {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    Scenario::from_file_for_kind(&scenario("fig4"), &set, kind).unwrap()
}

fn reaches_the_target(kind: &str) -> Summary {
    let sc = fig4(kind, &[]);
    assert_eq!(sc.controller.kind(), kind);
    let s = run_scenario(&sc, false).unwrap().summary;
    eprintln!(
        "{kind}: settling {:?} s, overshoot {:.4} m, final error {:.2e} m, max|theta| {:.4} rad, peak|tau| {:.4} N m, energy {:.4e}",
        s.settling_time,
        s.overshoot,
        s.final_position_error,
        s.max_abs_theta,
        s.peak_abs_tau,
        s.control_energy
    );
    assert!(!s.fell, "{kind} fell at {:?}", s.fall_time);
    assert!(s.final_position_error < 0.01, "{kind}: final error {} m", s.final_position_error);
    assert!(s.settling_time.is_some(), "{kind} did not settle in the 1 cm band");
    assert!(s.max_abs_theta < 0.2, "{kind}: max |theta| {}", s.max_abs_theta);
    s
}

#[test]
fn lqr_reaches_10_m() {
    let s = reaches_the_target("lqr");
    // The prototype: settled (1 cm) in 9.1 s with 0.19 m overshoot.
    assert!((s.settling_time.unwrap() - 9.1).abs() < 0.05 && (s.overshoot - 0.19).abs() < 0.01, "{s:?}");
}

#[test]
fn dlqr_reaches_10_m() {
    reaches_the_target("dlqr");
}

#[test]
fn pole_placement_reaches_10_m() {
    reaches_the_target("pole_placement");
}

#[test]
fn pid_reaches_10_m() {
    reaches_the_target("pid");
}

#[test]
fn pd_fuzzy_reaches_10_m() {
    reaches_the_target("pd_fuzzy");
}

#[test]
fn feedback_linearization_reaches_10_m() {
    reaches_the_target("feedback_linearization");
}

#[test]
fn takagi_sugeno_reaches_10_m() {
    reaches_the_target("takagi_sugeno");
}

#[test]
fn slotine_li_reaches_10_m() {
    reaches_the_target("slotine_li");
}

/// `x` rounded to `n` significant digits.
fn significant(x: f64, n: i32) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    let scale = 10f64.powi(n - 1 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}

#[test]
fn lqr_gain_matches_the_prototype_to_4_significant_digits() {
    let sc = fig4("lqr", &["controller.q=[10, 10, 1, 0.1]", "controller.r=10"]);
    let ControllerConfig::StateFeedback(twip_sim::kinds::StateFeedbackSettings { config, .. }) =
        &sc.controller
    else {
        panic!("{:?}", sc.controller)
    };
    let want = [-1.0, -2.351, -0.8066, -0.3861];
    for (k, w) in config.k.iter().zip(want) {
        assert_eq!(significant(*k, 4), w, "K = {:?}", config.k);
    }
    // The defaults are these weights.
    let ControllerConfig::StateFeedback(twip_sim::kinds::StateFeedbackSettings { config: d, .. }) =
        fig4("lqr", &[]).controller
    else {
        unreachable!()
    };
    assert_eq!(d.k, config.k);
}

#[test]
fn dlqr_is_designed_for_the_sample_period() {
    // The per-sample cost with the same Q, r tends to the continuous design as the period
    // shrinks (within 3 % at 1 kHz: the fast pole at -44 rad/s is 4 % of the sample rate); at
    // 100 Hz it is 22 % softer on the tilt.
    let gain = |kind: &str, cp: &str| match fig4(kind, &[cp]).controller {
        ControllerConfig::StateFeedback(twip_sim::kinds::StateFeedbackSettings { config, .. }) => config.k,
        other => panic!("{other:?}"),
    };
    let (c, d1, d100) = (
        gain("lqr", "simulation.control_period=0.001"),
        gain("dlqr", "simulation.control_period=0.001"),
        gain("dlqr", "simulation.control_period=0.01"),
    );
    assert!((c[1] - d1[1]).abs() < 0.03 * c[1].abs(), "{c:?} {d1:?}");
    assert!((c[1] - d100[1]).abs() > 0.2 * c[1].abs(), "{c:?} {d100:?}");
    // And the 100 Hz discrete design still balances and reaches the target.
    let s = run_scenario(&fig4("dlqr", &["simulation.control_period=0.01"]), false).unwrap().summary;
    assert!(!s.fell && s.final_position_error < 0.01, "{s:?}");
}

#[test]
fn the_belief_not_the_plant_is_designed_on() {
    let k = |set: &[&str]| match fig4("lqr", set).controller {
        ControllerConfig::StateFeedback(twip_sim::kinds::StateFeedbackSettings { config, .. }) => config.k,
        other => panic!("{other:?}"),
    };
    assert_eq!(k(&["plant.body_mass=0.78"]), k(&[]));
    assert_ne!(k(&["controller.nominal.body_mass=0.78"]), k(&[]));
}

#[test]
fn compare_rest_with_set_kind_is_fig4_with_that_kind() {
    // `--set controller.kind=...` on compare-rest.toml (whose [controller] has only `kind`) runs
    // exactly what the tests above run on fig4.toml.
    for kind in ["lqr", "pid"] {
        let sc =
            Scenario::from_file(&scenario("compare-rest"), &[format!("controller.kind={kind}")]).unwrap();
        let a = run_scenario(&sc, false).unwrap().summary;
        let b = run_scenario(&fig4(kind, &[]), false).unwrap().summary;
        assert_eq!(a.settling_time, b.settling_time);
        assert_eq!(a.control_energy, b.control_energy);
    }
}

fn error(kind: &str, set: &[&str]) -> String {
    let mut v: Vec<String> = vec![format!("controller.kind={kind}")];
    v.extend(set.iter().map(|s| s.to_string()));
    Scenario::from_file(&scenario("compare-rest"), &v).unwrap_err().to_string()
}

#[test]
fn bad_keys_name_the_key_and_what_is_allowed() {
    let cases: &[(&str, &[&str], &[&str])] = &[
        ("lqr", &["controller.r=-1"], &["controller.r", "greater than 0"]),
        ("lqr", &["controller.q=[1, 2, 3]"], &["controller.q", "4 numbers"]),
        ("dlqr", &["controller.q=[1, -2, 3, 4]"], &["controller.q", "0 or greater"]),
        ("lqr", &["controller.q=[0, 0, 0, 0]"], &["controller.q", "not detectable"]),
        ("lqr", &["controller.lambda=20"], &["controller.lambda", "unknown field", "lqr"]),
        ("pole_placement", &["controller.poles=[-1, -2, -3]"], &["controller.poles", "4 poles"]),
        (
            "pole_placement",
            &["controller.poles=[[-1, 1], [-1, 2], -3, -4]"],
            &["controller.poles", "conjugate"],
        ),
        (
            "feedback_linearization",
            &["controller.poles=[-1, -2, -3, \"x\"]"],
            &["controller.poles", "[re, im]"],
        ),
        ("pid", &["controller.kp=0"], &["controller.kp", "greater than 0"]),
        ("pid", &["controller.tracking_time=0.1"], &["controller.tracking_time", "back_calculation"]),
        ("pid", &["controller.anti_windup=\"none\""], &["controller.anti_windup", "clamping"]),
        ("pid", &["controller.theta_max=2"], &["controller.theta_max", "pi/2"]),
        ("pd_fuzzy", &["controller.fuzzy.u_scale=0"], &["controller.fuzzy.u_scale"]),
        ("takagi_sugeno", &["controller.theta_m=1.6"], &["controller.theta_m", "pi/2"]),
        ("takagi_sugeno", &["controller.membership=\"square\""], &["controller.membership", "gaussian"]),
    ];
    for (kind, set, words) in cases {
        let e = error(kind, set);
        for w in *words {
            assert!(e.contains(w), "{kind} {set:?}: {e:?} lacks {w:?}");
        }
    }
}

#[test]
fn every_kind_accepts_the_belief() {
    for kind in twip_sim::scenario::closed_loop_kinds() {
        let sc = fig4(kind, &["controller.nominal.body_mass=0.7"]);
        assert_eq!(sc.controller.kind(), kind);
    }
    assert!(!twip_sim::scenario::closed_loop_kinds().contains(&"open_loop"));
}

/// The ±30 % corners of docs/PAPER.md for every closed-loop kind from `start` (the
/// robustness table of docs/CONTROLLERS.md): the nominal case, the 32 corners of (wheel_mass,
/// wheel_inertia, body_mass, body_inertia, com_distance) on the plant with the belief nominal,
/// and the same 32 on the belief with the plant nominal. Returns, per kind, how many of the 65
/// runs did not fall, how many reached 10 m ± 1 cm, and the worst settling time.
fn corners(start: &str) -> Vec<(&'static str, usize, usize, f64)> {
    const KEYS: [&str; 5] = ["wheel_mass", "wheel_inertia", "body_mass", "body_inertia", "com_distance"];
    let p = twip_core::Params::<f64>::paper();
    let nominal = [p.wheel_mass, p.wheel_inertia, p.body_mass, p.body_inertia, p.com_distance];
    let mut cases: Vec<Vec<String>> = vec![vec![]];
    for section in ["plant", "controller.nominal"] {
        for mask in 0..32u32 {
            cases.push(
                KEYS.iter()
                    .zip(nominal)
                    .enumerate()
                    .map(|(i, (k, v))| {
                        let f = if mask & (1 << i) != 0 { 1.3 } else { 0.7 };
                        format!("{section}.{k}={}", v * f)
                    })
                    .collect(),
            );
        }
    }
    twip_sim::scenario::closed_loop_kinds()
        .into_iter()
        .map(|kind| {
            let (mut alive, mut reached, mut worst) = (0, 0, 0.0f64);
            for case in &cases {
                let mut set = case.clone();
                set.push(format!("initial.theta={start}"));
                let sc = Scenario::from_file_for_kind(&scenario("fig4"), &set, kind).unwrap();
                let s = run_scenario(&sc, false).unwrap().summary;
                alive += usize::from(!s.fell);
                if let (false, Some(t)) = (s.fell, s.settling_time) {
                    reached += 1;
                    worst = worst.max(t);
                }
            }
            (kind, alive, reached, worst)
        })
        .collect()
}

#[test]
#[ignore = "715 runs of 20 s each: run with --release -- --ignored --nocapture"]
fn parameter_corners() {
    for start in ["0", "1"] {
        eprintln!("\nfrom theta0 = {start} rad: 65 cases (nominal, 32 plant corners, 32 belief corners)");
        eprintln!("| controller | did not fall | reached 10 m ± 1 cm | worst settling [s] |");
        eprintln!("| --- | ---: | ---: | ---: |");
        for (kind, alive, reached, worst) in corners(start) {
            eprintln!("| {kind} | {alive} | {reached} | {worst:.2} |");
        }
    }
}
