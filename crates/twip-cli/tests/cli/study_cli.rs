//! `twip sweep` and `twip roa` from the command line: determinism, bad arguments, outputs.

use crate::common::*;

fn mc() -> String {
    root().join("scenarios/study-montecarlo-paper.toml").to_str().unwrap().to_string()
}

#[test]
fn sweep_csv_is_bit_identical_for_one_and_two_threads() {
    let dir = scratch("threads");
    let sc = mc();
    for t in ["1", "2"] {
        let out = format!("t{t}");
        let o = twip(
            &dir,
            &[
                "sweep",
                &sc,
                "--runs",
                "6",
                "--seed",
                "3",
                "--vary",
                "plant.body_mass=pct(30)",
                "--vary",
                "plant.com_distance=uniform(0.1,0.2)",
                "--vary",
                "controller.fuzzy.defuzz=list(centroid,mom)",
                "--set",
                "simulation.duration=2",
                "--threads",
                t,
                "--out",
                &out,
            ],
        );
        assert!(o.status.success(), "{}", stderr(&o));
        // Not a terminal: no progress bar, nothing on standard error.
        assert!(o.stderr.is_empty(), "{}", stderr(&o));
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(text.contains("success:") && text.contains("Wilson"), "{text}");
    }
    let a = std::fs::read(dir.join("t1/runs.csv")).unwrap();
    assert_eq!(a, std::fs::read(dir.join("t2/runs.csv")).unwrap());
    let text = String::from_utf8(a).unwrap();
    let header = text.lines().next().unwrap();
    assert!(header.starts_with("run,plant.body_mass,plant.com_distance,controller.fuzzy.defuzz,fell,"));
    assert!(header.ends_with(",time_to_upright,duration,steps,success,error"));
    let defuzz: Vec<&str> = text.lines().skip(1).map(|l| l.split(',').nth(3).unwrap()).collect();
    assert_eq!(defuzz, ["centroid", "mom", "centroid", "mom", "centroid", "mom"]);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("t1/summary.json")).unwrap()).unwrap();
    for key in
        ["success_rate", "success_interval_95", "metrics", "scenario_hash", "twip_version", "vary", "seed"]
    {
        assert!(s.get(key).is_some(), "summary.json lacks {key}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

fn bad(args: &[&str], words: &[&str]) {
    let dir = scratch("study-bad");
    let o = twip(&dir, args);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    for w in words {
        assert!(stderr(&o).contains(w), "{args:?}: lacks {w:?}: {}", stderr(&o));
    }
    assert!(files_below(&dir).is_empty() && !dir.join("res").exists(), "{args:?} wrote output");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_sweep_arguments_are_exit_2_naming_the_argument() {
    let sc = mc();
    let s = |extra: &[&str], words: &[&str]| {
        let mut args = vec!["sweep", sc.as_str(), "--runs", "3", "--out", "res"];
        args.extend(extra);
        bad(&args, words);
    };
    s(&["--vary", "plant.body_mass=pct(x)"], &["--vary `plant.body_mass=pct(x)`", "uniform(a,b)"]);
    s(&["--vary", "plant.body_mass=gauss(0,1)"], &["unknown distribution `gauss`"]);
    s(
        &["--vary", "plant.body_mas=uniform(0.5,1)"],
        &["--vary `plant.body_mas=uniform(0.5,1)`", "unknown field"],
    );
    s(&["--vary", "plant.body_mas=pct(10)"], &["plant.body_mas", "spelled right"]);
    s(&["--shard", "3/3"], &["--shard `3/3`", "0 to 2", "0-based"]);
    s(&["--shard", "4/3"], &["--shard `4/3`"]);
    s(&["--shard", "0/0"], &["--shard `0/0`", "at least 1"]);
    s(&["--set", "plant.gravity=-1"], &["--set plant.gravity=-1", "greater than 0"]);
    bad(&["sweep", sc.as_str(), "--runs", "0", "--out", "res"], &["--runs"]);
    bad(&["sweep", "nope.toml", "--runs", "2", "--out", "res"], &["nope.toml"]);
}

#[test]
fn bad_roa_arguments_are_exit_2_naming_the_argument() {
    let sc = root().join("scenarios/study-roa.toml");
    let sc = sc.to_str().unwrap();
    let r = |theta0: &str, rate: &str, extra: &[&str], words: &[&str]| {
        let t = format!("--theta0={theta0}");
        let d = format!("--theta-dot0={rate}");
        let mut args = vec!["roa", sc, t.as_str(), d.as_str(), "--out", "res"];
        args.extend(extra);
        bad(&args, words);
    };
    r("0:1:0", "0:0:1", &[], &["--theta0 `0:1:0`", "n must be at least 1", "a:b:n"]);
    r("0:1:3", "0:1", &[], &["--theta-dot0 `0:1`", "a:b:n"]);
    r("-2:2:3", "0:0:1", &[], &["--theta0", "fall angle"]);
    r("0:0.5:2", "0:0:1", &["--controllers", "fuzzy,magic"], &["--controllers `magic`", "open_loop"]);
    r("0:0.5:2", "0:0:1", &["--set", "initial.thta=1"], &["initial.thta"]);
}

#[test]
fn roa_on_a_tiny_grid_recovers_upright_and_falls_near_the_fall_angle() {
    let dir = scratch("roa");
    let sc = root().join("scenarios/study-roa.toml");
    let o = twip(
        &dir,
        &[
            "roa",
            sc.to_str().unwrap(),
            "--theta0=0:1.5:3",
            "--theta-dot0=0:2:3",
            "--controllers",
            "adaptive_robust_fuzzy,fuzzy",
            "--set",
            "simulation.duration=2",
            "--out",
            "res",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(table.contains("adaptive_robust_fuzzy") && table.contains("recovered"), "{table}");
    let csv = std::fs::read_to_string(dir.join("res/roa.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("controller,theta0,theta_dot0,outcome,time_to_upright,error"));
    let cells: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(cells.len(), 18);
    for c in &cells {
        match c[1] {
            "0.0" => assert_eq!(c[3], "recovered", "{c:?}"),
            "1.5" => assert_eq!(c[3], "fell", "{c:?}"),
            _ => {}
        }
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("res/summary.json")).unwrap()).unwrap();
    let per = s["controllers"].as_array().unwrap();
    assert_eq!(per.len(), 2);
    for c in per {
        let f = c["fraction_recovered"].as_f64().unwrap();
        assert!((3.0 / 9.0..=6.0 / 9.0).contains(&f), "{c}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn study_help_has_examples() {
    let dir = scratch("help");
    for cmd in ["sweep", "merge", "roa"] {
        let o = twip(&dir, &[cmd, "--help"]);
        assert!(o.status.success());
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(text.contains("EXAMPLES:") && text.contains(&format!("twip {cmd} ")), "{cmd}: {text}");
    }
    let o = twip(&dir, &["sweep", "--help"]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("i mod len"));
    std::fs::remove_dir_all(&dir).ok();
}
