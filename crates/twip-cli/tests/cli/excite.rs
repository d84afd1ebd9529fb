//! `twip excite`: the experiment's files, the tilt bound kept, the firmware's log and table, and
//! bad input refused with exit code 2.

use crate::common::*;

/// The CSV at `path`: its header and its rows of numbers.
fn csv(path: &std::path::Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines.next().unwrap_or("").to_string();
    let rows = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    (header, rows)
}

#[test]
fn excite_writes_the_experiment_within_the_bound() {
    let dir = scratch("excite");
    let fig4 = root().join("scenarios/fig4.toml");
    let o = twip(&dir, &["excite", fig4.to_str().unwrap(), "--out", "tmp", "--duration", "10"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.join("tmp");
    for f in
        ["scenario.toml", "trajectory.csv", "summary.json", "log.csv", "excitation.csv", "excitation.txt"]
    {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let (header, log) = csv(&out.join("log.csv"));
    assert_eq!(header, "t,x,theta,theta_dot,tau");
    assert_eq!(log.len(), 2001, "10 s at 200 Hz and the initial sample");
    let max_theta = log.iter().map(|r| r[2].abs()).fold(0.0, f64::max);
    assert!(max_theta <= 0.1 && max_theta > 0.03, "max |theta| {max_theta}");
    let (header, table) = csv(&out.join("excitation.csv"));
    assert_eq!(header, "k,t,tau_excitation,x_ref");
    assert_eq!(table.len(), 2001);
    // The table is what the run applied: log.csv's tau minus the controller's share is not
    // knowable here, but trajectory.csv's tau_excitation and x_ref are the table's.
    let text = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let cols: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let (j_exc, j_ref) = (
        cols.iter().position(|c| *c == "tau_excitation").unwrap(),
        cols.iter().position(|c| *c == "x_ref").unwrap(),
    );
    for (row, t) in text.lines().skip(1).zip(&table) {
        let v: Vec<f64> = row.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!((v[j_exc], v[j_ref]), (t[2], t[3]), "k = {}", t[0]);
    }
    let summary = std::fs::read_to_string(out.join("excitation.txt")).unwrap();
    for w in ["prbs:", "multisine:", "moves:", "predicted", "simulated", "200 Hz"] {
        assert!(summary.contains(w), "excitation.txt lacks {w:?}: {summary}");
    }
    assert!(stdout(&o).contains("predicted"), "the summary is printed");
    assert!(stderr(&o).contains("rehearsal 1"), "progress on standard error: {}", stderr(&o));
    // The scenario it wrote runs again with `twip simulate`, to the same trajectory.
    let o = twip(&dir, &["simulate", "tmp/scenario.toml", "--out", "again", "--no-plots"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read(dir.join("again/trajectory.csv")).unwrap(), text.as_bytes());
    // A second run replaces the first one's files without --force.
    let o = twip(
        &dir,
        &["excite", fig4.to_str().unwrap(), "--out", "tmp", "--duration", "5", "--signals", "prbs"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(csv(&out.join("log.csv")).1.len(), 1001);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_measured_values_are_logged_and_a_tight_bound_scales_the_amplitudes_down() {
    let dir = scratch("excite-paper");
    let sc = root().join("scenarios/excite-paper.toml");
    let o = twip(
        &dir,
        &["excite", sc.to_str().unwrap(), "--out", "res", "--duration", "12", "--tilt-bound", "0.02"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let summary: serde_json::Value = read_json(&dir.join("res/summary.json"));
    assert!(summary["max_abs_theta"].as_f64().unwrap() <= 0.02, "{summary}");
    // The log is the measured one (the tilt sensor's bias of 0.003 rad shows at rest).
    let text = std::fs::read_to_string(dir.join("res/log.csv")).unwrap();
    let first: Vec<f64> = text.lines().nth(1).unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    assert!(first[2] != 0.0 && first[3] != 0.0, "theta and theta_dot measured: {first:?}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_is_exit_2_and_writes_nothing() {
    let dir = scratch("excite-bad");
    std::fs::write(dir.join("spatial.toml"), "[plant]\nmodel = \"spatial\"\n").unwrap();
    let fig4 = root().join("scenarios/fig4.toml");
    let fig4 = fig4.to_str().unwrap();
    for (args, words) in [
        (
            vec!["excite", "spatial.toml", "--out", "res"],
            vec!["spatial.toml:2", "plant.model", "planar model only"],
        ),
        (vec!["excite", fig4, "--out", "res", "--tilt-bound", "-1"], vec!["--tilt-bound", "positive"]),
        (
            vec!["excite", fig4, "--out", "res", "--signals", "chirp"],
            vec!["--signals", "chirp", "prbs, multisine, moves"],
        ),
        (
            vec!["excite", fig4, "--out", "res", "--rate", "10"],
            vec!["excitation.multisine.f_max", "Nyquist", "--rate 10"],
        ),
        (
            vec!["excite", fig4, "--out", "res", "--set", "excitation.prbs.amplitude=-1"],
            vec!["excitation.prbs.amplitude"],
        ),
    ] {
        let o = twip(&dir, &args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        for w in words {
            assert!(stderr(&o).contains(w), "{args:?}: the error lacks {w:?}: {}", stderr(&o));
        }
        assert!(!dir.join("res").exists(), "{args:?}: output left behind");
    }
    // A bound the sensors' bias alone passes: the tilt does not fall with the amplitudes.
    let paper = root().join("scenarios/excite-paper.toml");
    let args =
        ["excite", paper.to_str().unwrap(), "--out", "res", "--duration", "12", "--tilt-bound", "0.004"];
    let o = twip(&dir, &args);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("does not fall with the amplitudes"), "{}", stderr(&o));
    assert!(stderr(&o).contains("scaled by"), "the scale-down is said: {}", stderr(&o));
    assert!(!dir.join("res").exists(), "output left behind");
    let o = twip(&dir, &["excite", "--help"]);
    assert!(stdout(&o).contains("twip excite scenarios/excite-paper.toml"), "an example in --help");
    std::fs::remove_dir_all(&dir).ok();
}
