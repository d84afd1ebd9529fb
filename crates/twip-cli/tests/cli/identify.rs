//! `twip identify`: a log in, identified.json/.toml, belief.toml and figures out; bad logs exit 2
//! and write nothing. Accuracy is `twip-ident`'s tests; here the command's contract.

use super::common::{read_json, root, scratch, stderr, stdout, twip};

fn write_log(dir: &std::path::Path, name: &str, rows: impl Fn(usize, f64) -> String) -> String {
    let mut s = String::from("t,x,theta,tau\n");
    for k in 0..2000 {
        let t = k as f64 * 0.005;
        s += &rows(k, t);
    }
    let p = dir.join(name);
    std::fs::write(&p, s).unwrap();
    p.to_string_lossy().into_owned()
}

fn refused(args: &[&str], words: &[&str]) {
    let dir = scratch("identify-bad");
    let out = dir.join("out");
    let mut all: Vec<&str> = vec!["identify"];
    all.extend(args);
    let out_s = out.to_string_lossy().into_owned();
    all.extend(["--out", &out_s]);
    let o = twip(&dir, &all);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for w in words {
        assert!(err.contains(w), "{w:?} not in: {err}");
    }
    assert!(!out.exists(), "nothing may be written for a refused log");
}

#[test]
fn an_independent_log_gives_every_file_and_the_truth() {
    let dir = scratch("identify");
    let log = root().join("tools/identify/logs/hobby_noisy.csv");
    let o = twip(
        &dir,
        &[
            "identify",
            log.to_str().unwrap(),
            "--wheel-radius",
            "0.0325",
            "--total-mass",
            "1.22",
            "--wheel-mass",
            "0.12",
            "--out",
            "id",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "identified.json",
        "identified.toml",
        "belief.toml",
        "fit.png",
        "fit.svg",
        "residuals.png",
        "residuals.svg",
    ] {
        assert!(dir.join("id").join(f).is_file(), "{f}");
    }
    let j = read_json(&dir.join("id/identified.json"));
    for key in ["pi", "pi_ci95", "params", "friction", "delay_samples", "theta_bias", "fit", "method", "log"]
    {
        assert!(j.get(key).is_some(), "identified.json lacks `{key}`");
    }
    // The hobby robot's truth (tools/identify/logs/truth.json): l = 0.07 m, Jp = 4e-3 kg m².
    let l = j["params"]["com_distance"].as_f64().unwrap();
    assert!((l / 0.07 - 1.0).abs() < 0.03, "com_distance {l}");
    assert_eq!(j["delay_samples"], 2);
    assert!(stdout(&o).contains("pi4/pi2"));
    // The identified robot loads as a scenario and balances.
    let sim = twip(
        &dir,
        &[
            "simulate",
            root().join("scenarios/fig4.toml").to_str().unwrap(),
            "--set-from",
            "id/identified.toml",
            "--out",
            "sim",
            "--no-plots",
        ],
    );
    assert!(sim.status.success(), "{}", stderr(&sim));
    assert!(stdout(&sim).contains("balanced"), "{}", stdout(&sim));
}

#[test]
fn bad_logs_are_exit_2_naming_what_is_wrong() {
    let dir = scratch("identify-logs");
    let no_tau = dir.join("no_tau.csv");
    std::fs::write(&no_tau, "t,x,theta\n0,0,0\n").unwrap();
    refused(&[no_tau.to_str().unwrap(), "--wheel-radius", "0.03"], &["no_tau.csv", "no column `tau`"]);
    let fell = write_log(&dir, "fell.csv", |k, t| format!("{t},0,{},{}\n", 0.001 * k as f64, 0.01 * t.sin()));
    refused(&[&fell, "--wheel-radius", "0.03"], &["fell.csv", "line", "the robot fell"]);
    let still = write_log(&dir, "still.csv", |_, t| format!("{t},0,0.01,0.002\n"));
    refused(&[&still, "--wheel-radius", "0.03"], &["still.csv", "too little excitation", "tau is constant"]);
    let quiet = write_log(&dir, "quiet.csv", |k, t| {
        format!("{t},{},{},{}\n", 1e-4 * t, 1e-7 * (k % 2) as f64, 0.01 * (3.0 * t).sin())
    });
    refused(&[&quiet, "--wheel-radius", "0.03"], &["quiet.csv", "too little excitation", "tilt"]);
    refused(
        &[root().join("tools/identify/logs/paper_noisy.csv").to_str().unwrap(), "--wheel-radius=-1"],
        &["wheel_radius"],
    );
    refused(&["missing.csv", "--wheel-radius", "0.03"], &["missing.csv"]);
}
