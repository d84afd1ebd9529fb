//! The CLI harness: the built binary on every shipped scenario and on bad input.

use crate::common::*;

#[test]
fn every_shipped_scenario_runs() {
    let scenarios: Vec<_> = std::fs::read_dir(root().join("scenarios"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    assert!(scenarios.len() >= 4);
    for sc in scenarios {
        let dir = scratch("shipped");
        // Plots are tested in the `plots` module; here every scenario runs without them (fast in debug).
        let o = twip(&dir, &["simulate", sc.to_str().unwrap(), "--out", "res", "--no-plots"]);
        assert!(o.status.success(), "{}: {}", sc.display(), stderr(&o));
        let csv = std::fs::read_to_string(dir.join("res/trajectory.csv")).unwrap();
        assert!(csv.starts_with("t,x,theta,x_dot,theta_dot,tau"), "{}", sc.display());
        assert!(!csv.contains("NaN") && !csv.contains("inf"), "{}", sc.display());
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("res/summary.json")).unwrap()).unwrap();
        for key in [
            "fell",
            "fall_time",
            "final_state",
            "max_abs_theta",
            "peak_abs_tau",
            "rms_tau",
            "duration",
            "steps",
        ] {
            assert!(summary.get(key).is_some(), "{}: summary lacks {key}", sc.display());
        }
        // One row per control period plus the initial state (or fewer, ending at a fall).
        let rows = csv.lines().count() - 1;
        let period = twip_sim::Scenario::from_file(&sc, &[]).unwrap().sim.control_period;
        let duration = summary["duration"].as_f64().unwrap();
        if !summary["fell"].as_bool().unwrap() {
            assert_eq!(rows, (duration / period).round() as usize + 1, "{}", sc.display());
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}

fn bad_scenario(text: &str, words: &[&str]) {
    let dir = scratch("bad");
    std::fs::write(dir.join("bad.toml"), text).unwrap();
    let o = twip(&dir, &["simulate", "bad.toml", "--out", "res"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    for w in words {
        assert!(err.contains(w), "error message lacks {w:?}: {err}");
    }
    assert!(files_below(&dir.join("res")).is_empty(), "output files left behind");
    assert!(!dir.join("res").exists(), "output directory created for a bad scenario");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn unknown_key_is_exit_2_naming_the_key_and_line() {
    bad_scenario("name = \"x\"\n[plant]\nbody_mas = 0.6\n", &["bad.toml:3", "plant.body_mas", "body_mass"]);
}

#[test]
fn wrong_type_is_exit_2() {
    bad_scenario("[simulation]\nduration = \"long\"\n", &["bad.toml:2", "simulation.duration"]);
}

#[test]
fn negative_mass_is_exit_2() {
    bad_scenario(
        "[plant]\nwheel_mass = 0.07\nbody_mass = -1\n",
        &["bad.toml:3", "plant.body_mass", "greater than 0"],
    );
}

#[test]
fn unknown_controller_kind_lists_the_allowed_ones() {
    bad_scenario("[controller]\nkind = \"magic\"\n", &["bad.toml:2", "controller.kind", "open_loop"]);
}

#[test]
fn bad_override_is_exit_2_naming_the_flag() {
    let dir = scratch("set");
    let sc = root().join("scenarios/open-loop-sine.toml");
    let o = twip(&dir, &["simulate", sc.to_str().unwrap(), "--set", "plant.gravity=-9.81", "--out", "res"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--set plant.gravity=-9.81"), "{}", stderr(&o));
    assert!(!dir.join("res").exists());
    let o = twip(&dir, &["simulate", sc.to_str().unwrap(), "--set", "plant.body_mass=0.7", "--out", "res"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn missing_file_is_exit_2() {
    let dir = scratch("missing");
    let o = twip(&dir, &["simulate", "nope.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("nope.toml"));
}

#[test]
fn bad_flag_is_exit_2() {
    let dir = scratch("flag");
    let o = twip(&dir, &["simulate", "--frobnicate"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn linearize_json_has_the_unstable_pole() {
    let dir = scratch("lin");
    let o = twip(&dir, &["linearize", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["A"].as_array().unwrap().len(), 4);
    assert_eq!(v["B"].as_array().unwrap().len(), 4);
    let max_re =
        v["eigenvalues"].as_array().unwrap().iter().map(|e| e[0].as_f64().unwrap()).fold(f64::MIN, f64::max);
    // docs/CONVENTIONS.md: the open-loop upright has an unstable pole near +7.5 rad/s.
    assert!((max_re - 7.53).abs() < 0.01, "{max_re}");
}

#[test]
fn no_arguments_runs_the_default_into_out() {
    let dir = scratch("default");
    let o = twip(&dir, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("out/fig4/summary.json").exists());
    assert!(dir.join("out/fig4/trajectory.csv").exists());
    // No temporary files are left next to the results.
    assert!(files_below(&dir).iter().all(|p| !p.to_string_lossy().ends_with(".tmp")));
}

/// The README's "Your own robot" section, run as written: its TOML saved as `my-robot.toml`, its
/// commands run in that directory. The paper's controller balances and drives that robot to the
/// target, and the comparison lists every closed-loop kind with the settings it ran with.
#[test]
fn the_readme_own_robot_section_runs_as_written() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let section = readme.split("## Your own robot").nth(1).expect("README has the section");
    let section = section.split("\n## ").next().unwrap();
    let block = |lang: &str| {
        let start = section.find(&format!("```{lang}\n")).unwrap_or_else(|| panic!("a ```{lang} block"));
        let rest = &section[start + lang.len() + 4..];
        rest[..rest.find("```").unwrap()].to_string()
    };
    let dir = scratch("own-robot");
    std::fs::write(dir.join("my-robot.toml"), block("toml")).unwrap();
    let commands: Vec<String> =
        block("sh").lines().filter(|l| !l.trim().is_empty()).map(String::from).collect();
    assert_eq!(commands.len(), 2, "{commands:?}");
    for c in &commands {
        let args: Vec<&str> = c.split_whitespace().collect();
        assert_eq!(args[0], "twip", "{c}");
        let out = twip(&dir, &args[1..]);
        assert!(out.status.success(), "{c}: {}", stderr(&out));
    }
    let run = read_json(&dir.join("out/my-robot/summary.json"));
    assert_eq!(run["fell"], false);
    let settled = run["settling_time"].as_f64().expect("settles");
    assert!(settled < 12.0, "settles at {settled} s");
    assert!((run["final_state"]["x"].as_f64().unwrap() - 2.0).abs() < 0.01);
    let rows = read_json(&dir.join("out/my-robot-compare/comparison.json"));
    let listed: Vec<&str> =
        rows.as_array().unwrap().iter().map(|r| r["controller"].as_str().unwrap()).collect();
    for kind in twip_sim::scenario::closed_loop_kinds() {
        assert!(listed.contains(&kind), "{kind} missing from the comparison: {listed:?}");
        // Each kind ran on the robot of [plant] as its belief.
        let sc =
            std::fs::read_to_string(dir.join(format!("out/my-robot-compare/{kind}/scenario.toml"))).unwrap();
        assert!(sc.contains("body_mass = 3.0"), "{kind}");
    }
}
