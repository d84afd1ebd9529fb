//! `twip compare` and `twip lqr` on the built binary.

use crate::common::*;

/// Every closed-loop kind (`twip compare --controllers all`).
const ALL: [&str; 11] = [
    "adaptive_robust_fuzzy",
    "slotine_li",
    "robust",
    "fuzzy",
    "lqr",
    "dlqr",
    "pole_placement",
    "pid",
    "pd_fuzzy",
    "feedback_linearization",
    "takagi_sugeno",
];

#[test]
fn compare_all_on_fig4_writes_a_row_per_controller() {
    let dir = scratch("compare");
    let sc = root().join("scenarios/fig4.toml");
    // Figures are drawn by `figures_of_a_comparison` (drawing 11 runs in a debug build is slow).
    let o =
        twip(&dir, &["compare", sc.to_str().unwrap(), "--controllers", "all", "--out", "res", "--no-plots"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let res = dir.join("res");
    for f in ["comparison.csv", "comparison.json"] {
        assert!(res.join(f).is_file(), "missing {f}");
    }
    for kind in ALL {
        for f in ["trajectory.csv", "summary.json", "scenario.toml"] {
            assert!(res.join(kind).join(f).is_file(), "missing {kind}/{f}");
        }
        let s = read_json(&res.join(kind).join("summary.json"));
        assert_eq!(s["controller"], kind);
    }
    let rows = read_json(&res.join("comparison.json"));
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), ALL.len());
    let kinds: Vec<&str> = rows.iter().map(|r| r["controller"].as_str().unwrap()).collect();
    for kind in ALL {
        assert!(kinds.contains(&kind), "{kind} missing from {kinds:?}");
    }
    for key in [
        "rank",
        "settling_time",
        "overshoot",
        "final_position_error",
        "max_abs_theta",
        "peak_abs_tau",
        "rms_tau",
        "control_energy",
        "time_to_upright",
        "fell",
    ] {
        assert!(rows.iter().all(|r| r.get(key).is_some()), "a row lacks {key}");
    }
    // The literal law falls, is listed, and ranks last; every baseline reaches the target.
    let robust = rows.iter().find(|r| r["controller"] == "robust").unwrap();
    assert_eq!(robust["fell"], true);
    assert_eq!(rows.last().unwrap()["controller"], "robust");
    for r in rows.iter().filter(|r| !["robust", "fuzzy"].contains(&r["controller"].as_str().unwrap())) {
        assert_eq!(r["fell"], false, "{r}");
        assert!(r["final_position_error"].as_f64().unwrap() < 0.01, "{r}");
    }
    // Ranks are 1..=n in order, settled runs before unsettled ones.
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r["rank"].as_u64(), Some(i as u64 + 1));
    }
    let settled: Vec<bool> = rows.iter().map(|r| !r["settling_time"].is_null()).collect();
    assert!(settled.windows(2).all(|w| w[0] || !w[1]), "{settled:?}");
    // The CSV has the same rows; the Markdown table names every controller and the fall.
    let csv = std::fs::read_to_string(res.join("comparison.csv")).unwrap();
    assert!(csv.starts_with("rank,controller,settling_time,"));
    assert_eq!(csv.lines().count(), ALL.len() + 1);
    let out = stdout(&o);
    for kind in ALL {
        assert!(out.contains(&format!("| {kind} |")), "table lacks {kind}:\n{out}");
    }
    assert!(out.contains("yes, at 0.93"), "{out}");
    // Each run directory reproduces its run: its scenario.toml names only its own kind.
    let toml = std::fs::read_to_string(res.join("lqr/scenario.toml")).unwrap();
    assert!(toml.contains("kind = \"lqr\"") && !toml.contains("lambda"), "{toml}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn figures_of_a_comparison() {
    let dir = scratch("compare-fig");
    let sc = root().join("scenarios/fig4.toml");
    let o = twip(&dir, &["compare", sc.to_str().unwrap(), "--controllers", "pid,robust", "--out", "res"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let res = dir.join("res");
    for f in ["comparison.png", "comparison.svg", "pid/response.png", "robust/response.svg"] {
        assert!(res.join(f).is_file(), "missing {f}");
    }
    let rows = read_json(&res.join("comparison.json"));
    assert_eq!(rows[0]["controller"], "pid");
    assert_eq!(rows[1]["controller"], "robust");
    assert!(files_below(&dir).iter().all(|p| !p.to_string_lossy().ends_with(".tmp")));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn compare_rejects_unknown_controllers() {
    let dir = scratch("compare-bad");
    let sc = root().join("scenarios/fig4.toml");
    for list in ["lqr,magic", "open_loop", "lqr,lqr"] {
        let o = twip(&dir, &["compare", sc.to_str().unwrap(), "--controllers", list, "--out", "res"]);
        assert_eq!(o.status.code(), Some(2), "{list}: {}", stderr(&o));
        assert!(stderr(&o).contains("--controllers"), "{}", stderr(&o));
    }
    // A controller --set applies to the listed kinds that have the key (q: lqr, not pid) ...
    let o = twip(
        &dir,
        &[
            "compare",
            sc.to_str().unwrap(),
            "--controllers",
            "lqr,pid",
            "--set",
            "controller.q=[1,1,1,1]",
            "--out",
            "ok",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let lqr = std::fs::read_to_string(dir.join("ok/lqr/scenario.toml")).unwrap();
    let pid = std::fs::read_to_string(dir.join("ok/pid/scenario.toml")).unwrap();
    assert!(lqr.contains("controller.q=[1,1,1,1]") && !pid.contains("controller.q"), "{lqr}\n{pid}");
    // ... and one no listed kind has is bad input naming the key and the kinds that have it.
    let o = twip(
        &dir,
        &[
            "compare",
            sc.to_str().unwrap(),
            "--controllers",
            "lqr,pid",
            "--set",
            "controller.scaling=auto",
            "--out",
            "res",
        ],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("controller.scaling") && stderr(&o).contains("adaptive_robust_fuzzy"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.join("res").exists());
}

#[test]
fn lqr_json_has_the_prototype_gain() {
    let dir = scratch("lqr");
    let o = twip(&dir, &["lqr", "--q", "10,10,1,0.1", "--r", "10", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let k: Vec<f64> = v["K"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert_eq!(k.len(), 4);
    for (got, want) in k.iter().zip([-1.0, -2.351, -0.8066, -0.3861]) {
        assert!((got - want).abs() < 5e-5 * want.abs().max(1.0), "K = {k:?}");
    }
    let p = v["P"].as_array().unwrap();
    assert_eq!(p.len(), 4);
    assert!(p.iter().all(|row| row.as_array().unwrap().len() == 4));
    let eig = v["closed_loop_eigenvalues"].as_array().unwrap();
    assert_eq!(eig.len(), 4);
    assert!(eig.iter().all(|e| e.as_array().unwrap().len() == 2 && e[0].as_f64().unwrap() < 0.0));
    assert!(v["residual"].as_f64().unwrap() < 1e-9);
    // Discrete: multipliers inside the unit circle.
    let o = twip(&dir, &["lqr", "--q", "10,10,1,0.1", "--r", "10", "--dt", "0.01", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for e in v["closed_loop_eigenvalues"].as_array().unwrap() {
        assert!(e[0].as_f64().unwrap().hypot(e[1].as_f64().unwrap()) < 1.0);
    }
}

#[test]
fn lqr_bad_input_is_exit_2() {
    let dir = scratch("lqr-bad");
    for (args, word) in [
        (&["lqr", "--r", "-1"][..], "`r` must be greater than 0"),
        (&["lqr", "--r=-1", "--json"][..], "`r` must be greater than 0"),
        (&["lqr", "--q", "1,2,3"][..], "4 numbers"),
        (&["lqr", "--q", "0,0,0,0"][..], "not detectable"),
        (&["lqr", "--dt", "0"][..], "--dt"),
        (&["lqr", "--set", "controller.nominal.body_mass=-1"][..], "controller.nominal.body_mass"),
    ] {
        let o = twip(&dir, args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(word), "{args:?}: {}", stderr(&o));
        assert!(o.stdout.is_empty());
    }
}
