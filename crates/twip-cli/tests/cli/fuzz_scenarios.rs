//! Property test: generated scenarios (NaN, ±inf, huge, zero and negative numbers, wrong types,
//! unknown keys, truncated files) thrown at the built binary. Every case must end in a finished
//! run (exit 0, finite outputs) or an exit-2 error with a message and no output files: never a
//! panic (exit 101), a hang, or a NaN in an output file.

use crate::common::*;
use proptest::prelude::*;

const KEYS: &[(&str, &str)] = &[
    ("plant", "wheel_mass"),
    ("plant", "wheel_inertia"),
    ("plant", "body_mass"),
    ("plant", "body_inertia"),
    ("plant", "com_distance"),
    ("plant", "wheel_radius"),
    ("plant", "gravity"),
    ("plant", "actuation"),
    ("initial", "x"),
    ("initial", "theta"),
    ("initial", "x_dot"),
    ("initial", "theta_dot"),
    ("simulation", "duration"),
    ("simulation", "dt"),
    ("simulation", "control_period"),
    ("simulation", "integrator"),
    ("simulation", "fall_angle"),
    ("reference", "kind"),
    ("reference", "target"),
    ("reference", "duration"),
    ("controller", "kind"),
    ("controller", "torque"),
    ("controller", "lambda"),
    ("controller", "kp"),
    ("controller", "q"),
    ("controller", "theta_max"),
    ("friction", "wheel_viscous"),
    ("sensors", "delay"),
    ("actuator", "torque_limit"),
    ("plant", "no_such_key"),
    ("nowhere", "thing"),
];

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("-0.5".to_string()),
        Just("1e308".to_string()),
        Just("1e-300".to_string()),
        Just("true".to_string()),
        Just("\"rk4\"".to_string()),
        Just("\"dopri5\"".to_string()),
        Just("\"open_loop\"".to_string()),
        Just("\"fully_actuated\"".to_string()),
        Just("\"lqr\"".to_string()),
        Just("\"pid\"".to_string()),
        Just("\"takagi_sugeno\"".to_string()),
        Just("\"robust\"".to_string()),
        Just("[1, 2]".to_string()),
        Just("{ kind = \"sine\", amplitude = 1e300, omega = 5 }".to_string()),
        Just("{ kind = \"constant\", value = 0.2 }".to_string()),
        (0.001f64..2.0).prop_map(|v| format!("{v}")),
        (0.001f64..2.0).prop_map(|v| format!("{v}")),
        (-3.0f64..3.0).prop_map(|v| format!("{v}")),
    ]
}

fn scenario() -> impl Strategy<Value = String> {
    (prop::collection::vec((0..KEYS.len(), value()), 0..8), prop::option::of(0.0f64..1.0)).prop_map(
        |(entries, cut)| {
            let mut sections: Vec<(&str, Vec<String>)> = Vec::new();
            for (k, v) in entries {
                let (sec, key) = KEYS[k];
                match sections.iter_mut().find(|(s, _)| *s == sec) {
                    Some((_, lines)) => lines.push(format!("{key} = {v}")),
                    None => sections.push((sec, vec![format!("{key} = {v}")])),
                }
            }
            let mut text = String::from("[simulation]\nduration = 0.3\n");
            for (sec, lines) in sections {
                // Later tables with the same name as an earlier one are a TOML error: also worth throwing.
                text.push_str(&format!("[{sec}]\n{}\n", lines.join("\n")));
            }
            if let Some(c) = cut {
                let n = (text.len() as f64 * c) as usize;
                text.truncate(n);
            }
            text
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]
    #[test]
    fn generated_scenarios_end_in_a_run_or_exit_2(text in scenario()) {
        let dir = scratch("fuzz");
        std::fs::write(dir.join("s.toml"), &text).unwrap();
        let o = twip(&dir, &["simulate", "s.toml", "--out", "res"]);
        let code = o.status.code();
        prop_assert!(code == Some(0) || code == Some(2), "exit {:?} for\n{}\n{}", code, text, stderr(&o));
        if code == Some(0) {
            let csv = std::fs::read_to_string(dir.join("res/trajectory.csv")).unwrap();
            prop_assert!(!csv.contains("NaN") && !csv.contains("inf"), "non-finite CSV for\n{}", text);
            // serde_json writes a non-finite number as null: only the optional times may be null.
            let summary: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(dir.join("res/summary.json")).unwrap()).unwrap();
            for (k, v) in summary.as_object().unwrap() {
                let optional = ["fall_time", "settling_time", "time_to_upright"].contains(&k.as_str());
                prop_assert!(!v.is_null() || optional, "summary.{} is null for\n{}", k, text);
            }
        } else {
            prop_assert!(stderr(&o).starts_with("error: "), "no message: {}", stderr(&o));
            prop_assert!(!dir.join("res").exists(), "output left behind for\n{text}");
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}
