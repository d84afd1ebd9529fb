//! A newcomer's first hour (issue 13): help that teaches, input that is never silently dropped,
//! counts that are bounded with a message instead of a panic or an abort, output folders checked
//! before the work and replaced whole, messages in the words of the input.

use crate::common::*;
use proptest::prelude::*;
use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// `twip fuzzy eval` with `input` on standard input.
fn fuzzy_eval(input: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_twip"))
        .args(["fuzzy", "eval"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    child.wait_with_output().unwrap()
}

/// Runs `twip args` in `cwd`, killing it (and failing) after `limit`.
fn twip_within(cwd: &Path, args: &[&str], limit: Duration) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_twip"))
        .current_dir(cwd)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed() > limit {
            child.kill().ok();
            panic!("twip {args:?} still running after {limit:?}: the check should come before the work");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

fn fig4() -> String {
    root().join("scenarios/fig4.toml").to_string_lossy().into_owned()
}

/// Asserts exit 2 and that standard error names every one of `words`; returns standard error.
fn exit_2(o: &Output, words: &[&str]) -> String {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for w in words {
        assert!(err.contains(w), "the message lacks {w:?}: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn help_has_examples_and_says_how_to_get_twip() {
    let dir = scratch("help");
    for flag in ["--help", "-h"] {
        let o = twip(&dir, &[flag]);
        assert!(o.status.success());
        let text = stdout(&o);
        for w in [
            "EXAMPLES",
            "twip simulate scenarios/fig4.toml",
            "cargo install --path crates/twip-cli",
            "cargo run --release --",
        ] {
            assert!(text.contains(w), "twip {flag} lacks {w:?}:\n{text}");
        }
    }
}

#[test]
fn fuzzy_eval_takes_a_header_only_when_it_is_names_and_drops_nothing() {
    // One line of numbers is a row, not a header.
    let o = fuzzy_eval("0.25,0\n");
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o), "e_n,de_n,u_n\n0.25,0.0,0.25\n");
    // A header of two names is skipped; comments and blank lines too.
    let o = fuzzy_eval("# inputs\ne_n, de_n\n\n0.25,0\n");
    assert_eq!(stdout(&o), "e_n,de_n,u_n\n0.25,0.0,0.25\n");
    // A first line that is neither is an error with its line, and so is a bad later line.
    exit_2(&fuzzy_eval("0.1,zz\n0.25,0\n"), &["<stdin>:1", "0.1,zz"]);
    exit_2(&fuzzy_eval("e_n,de_n\n0.25,0\n0.1\n"), &["<stdin>:3", "`0.1`"]);
    exit_2(&fuzzy_eval("inf,0\n"), &["<stdin>:1", "finite"]);
    // No rows at all is not a silent success.
    exit_2(&fuzzy_eval(""), &["no input rows"]);
    exit_2(&fuzzy_eval("e_n,de_n\n"), &["no input rows"]);
}

#[test]
fn fuzzy_surface_plot_writes_the_figure_only_and_makes_its_folder() {
    let dir = scratch("surfplot");
    let o = twip(&dir, &["fuzzy", "surface", "--grid", "5", "--plot", "out/surface.png"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o), "figure:       out/surface.png\n");
    assert!(dir.join("out/surface.png").is_file());
    assert_eq!(files_below(&dir).len(), 1, "{:?}", files_below(&dir));
    // `--out -` asks for the table on standard output as well.
    let o = twip(&dir, &["fuzzy", "surface", "--grid", "5", "--plot", "out/surface.svg", "--out", "-"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o).lines().count(), 26);
}

#[test]
fn huge_counts_are_exit_2_before_anything_is_written() {
    let dir = scratch("counts");
    let sc = fig4();
    let roa = root().join("scenarios/study-roa.toml").to_string_lossy().into_owned();
    let cases: [(&[&str], &[&str]); 6] = [
        (
            &["sweep", &sc, "--runs", "18446744073709551615", "--out", "o"],
            &["--runs 18446744073709551615", "at most 10000000"],
        ),
        (&["sweep", &sc, "--runs", "1e12", "--out", "o"], &["--runs 1000000000000", "at most"]),
        (&["sweep", &sc, "--runs", "1e30", "--out", "o"], &["--runs", "too large"]),
        (
            &["sweep", &sc, "--runs", "10", "--threads", "100000", "--out", "o"],
            &["--threads 100000", "at most 1024"],
        ),
        (
            &["roa", &roa, "--theta0", "-0.5:0.5:100000", "--theta-dot0", "-1:1:100000", "--out", "o"],
            &["100000 × --theta-dot0 100000", "4000000 cells"],
        ),
        (&["fuzzy", "surface", "--grid", "100000", "--out", "o/s.csv"], &["--grid", "2001"]),
    ];
    for (args, words) in cases {
        exit_2(&twip_within(&dir, args, Duration::from_secs(30)), words);
        assert!(files_below(&dir).is_empty() && !dir.join("o").exists(), "{args:?} wrote something");
    }
}

#[test]
fn out_is_checked_before_the_runs() {
    let dir = scratch("outfirst");
    std::fs::write(dir.join("a-file"), "").unwrap();
    std::fs::create_dir_all(dir.join("taken/summary.json")).unwrap();
    std::fs::create_dir_all(dir.join("foreign")).unwrap();
    std::fs::write(dir.join("foreign/notes.txt"), "mine").unwrap();
    let sc = fig4();
    let roa = root().join("scenarios/study-roa.toml").to_string_lossy().into_owned();
    // A million runs would take hours: the answer must come at once.
    for (out, words) in [
        ("a-file", &["a-file", "is a file"][..]),
        ("taken", &["taken/summary.json", "is a folder where twip writes a file"][..]),
        ("foreign", &["foreign", "`notes.txt`", "--force"][..]),
    ] {
        let sweep = ["sweep", &sc, "--runs", "1e6", "--out", out];
        exit_2(&twip_within(&dir, &sweep, Duration::from_secs(30)), words);
        let grid = ["roa", &roa, "--theta0", "-0.5:0.5:1000", "--theta-dot0", "-1:1:1000", "--out", out];
        exit_2(&twip_within(&dir, &grid, Duration::from_secs(30)), words);
    }
    assert_eq!(std::fs::read_to_string(dir.join("foreign/notes.txt")).unwrap(), "mine");
    assert_eq!(files_below(&dir).len(), 2, "{:?}", files_below(&dir));
}

/// The file names directly in `dir`, sorted (hidden ones too).
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_new_run_replaces_an_earlier_runs_files_and_leaves_foreign_ones_alone() {
    let dir = scratch("replace");
    let sc = fig4();
    let short = ["--set", "simulation.duration=0.5"];
    let run = |extra: &[&str]| {
        let mut args = vec!["simulate", sc.as_str(), "--out", "res"];
        args.extend_from_slice(&short);
        args.extend_from_slice(extra);
        twip(&dir, &args)
    };
    let o = run(&[]);
    assert!(o.status.success(), "{}", stderr(&o));
    // What an earlier default run, `twip animate` and `twip report` leave in a run folder.
    for f in ["robot.gif", "report.html"] {
        std::fs::write(dir.join("res").join(f), "stale").unwrap();
    }
    let o = run(&["--no-plots"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(names(&dir.join("res")), ["scenario.toml", "summary.json", "trajectory.csv"]);

    // A folder with a file twip did not write is refused (and left as it was) without --force.
    std::fs::write(dir.join("res/notes.txt"), "mine").unwrap();
    let before = std::fs::read(dir.join("res/summary.json")).unwrap();
    exit_2(&run(&["--no-plots", "--set", "initial.theta=0.1"]), &["res", "`notes.txt`", "--force"]);
    assert_eq!(std::fs::read(dir.join("res/summary.json")).unwrap(), before);
    let o = run(&["--no-plots", "--set", "initial.theta=0.1", "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(names(&dir.join("res")), ["notes.txt", "scenario.toml", "summary.json", "trajectory.csv"]);
    assert_ne!(std::fs::read(dir.join("res/summary.json")).unwrap(), before);
}

#[test]
fn a_folder_where_a_result_goes_leaves_no_partial_set() {
    let dir = scratch("partial");
    std::fs::create_dir_all(dir.join("res/summary.json")).unwrap();
    let o = twip(&dir, &["simulate", &fig4(), "--out", "res", "--set", "simulation.duration=0.5"]);
    exit_2(&o, &["res/summary.json", "is a folder"]);
    assert_eq!(names(&dir.join("res")), ["summary.json"]);
    assert!(files_below(&dir).is_empty());
}

#[test]
fn messages_say_number_not_rust_types_and_say_each_thing_once() {
    let dir = scratch("words");
    std::fs::write(dir.join("bad.toml"), "[simulation]\nduration = \"long\"\n").unwrap();
    let err = exit_2(
        &twip(&dir, &["simulate", "bad.toml"]),
        &["bad.toml:2", "simulation.duration", "expected a number"],
    );
    assert!(!err.contains("f64"), "{err}");
    let err = exit_2(
        &twip(&dir, &["simulate", &fig4(), "--set", "plant.body_mass=[1]"]),
        &["--set plant.body_mass=[1]", "an array, expected a number"],
    );
    assert!(!err.contains("f64") && !err.contains("sequence"), "{err}");
    let err = exit_2(
        &twip(&dir, &["simulate", &fig4(), "--set", "controller.k=abc"]),
        &["a number or an array of two numbers"],
    );
    assert!(!err.contains("GainSpec") && !err.contains("untagged"), "{err}");
    // A missing file: the OS error once.
    let err = exit_2(&twip(&dir, &["simulate", "nope.toml"]), &["nope.toml"]);
    assert_eq!(err.matches("No such file or directory").count(), 1, "{err}");
    // dt above control_period: which is larger.
    exit_2(
        &twip(
            &dir,
            &["simulate", &fig4(), "--set", "simulation.dt=0.01", "--set", "simulation.control_period=0.001"],
        ),
        &["simulation.control_period", "is smaller than simulation.dt", "0.001 s < dt = 0.01 s"],
    );
    assert!(files_below(&dir).iter().all(|p| p.ends_with("bad.toml")));
}

#[test]
fn animate_writes_gifs_under_gif_names_only() {
    let dir = scratch("gifname");
    let o =
        twip(&dir, &["simulate", &fig4(), "--out", "res", "--no-plots", "--set", "simulation.duration=0.5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    exit_2(&twip(&dir, &["animate", "res", "--out", "a.png"]), &["--out a.png", ".gif"]);
    assert!(!dir.join("a.png").exists());
    let o = twip(&dir, &["animate", "res", "--out", "anim/a.GIF"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read(dir.join("anim/a.GIF")).unwrap().starts_with(b"GIF89a"));
}

#[test]
fn negative_numbers_are_taken_after_a_flag() {
    let dir = scratch("negative");
    // The program's own message, not the parser's "unexpected argument '-1'".
    exit_2(&twip(&dir, &["lqr", "--q", "-1,10,1,0.1"]), &["positive semidefinite"]);
    exit_2(&twip(&dir, &["lqr", "--r", "-1"]), &["`r` must be greater than 0"]);
    let o =
        twip(&dir, &["simulate", &fig4(), "--out", "res", "--no-plots", "--set", "simulation.duration=0.5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    exit_2(&twip(&dir, &["animate", "res", "--speed", "-2"]), &["--speed must be positive"]);
    exit_2(&twip(&dir, &["animate", "res", "--wheel-radius", "-0.1"]), &["--wheel-radius"]);
    let roa = root().join("scenarios/study-roa.toml").to_string_lossy().into_owned();
    exit_2(
        &twip(
            &dir,
            &["roa", &roa, "--theta0", "-0.1:0.1:2", "--theta-dot0", "-1:1:2", "--hold", "-1", "--out", "o"],
        ),
        &["hold"],
    );
    exit_2(&twip(&dir, &["sweep", &fig4(), "--runs", "4", "--shard", "-1/4", "--out", "o"]), &["-1/4"]);
}

#[test]
fn record_every_keeps_every_nth_sample_and_the_last() {
    let dir = scratch("every");
    let sc = fig4();
    let o = twip(&dir, &["simulate", &sc, "--out", "all", "--no-plots", "--set", "simulation.duration=1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = twip(
        &dir,
        &[
            "simulate",
            &sc,
            "--out",
            "few",
            "--no-plots",
            "--set",
            "simulation.duration=1",
            "--record-every",
            "300",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let all: Vec<String> =
        std::fs::read_to_string(dir.join("all/trajectory.csv")).unwrap().lines().map(String::from).collect();
    let few: Vec<String> =
        std::fs::read_to_string(dir.join("few/trajectory.csv")).unwrap().lines().map(String::from).collect();
    // Header, samples 0, 300, 600, 900 and the last one (1000).
    assert_eq!(all.len(), 1002);
    assert_eq!(few, [0, 1, 301, 601, 901, 1001].map(|i| all[i].clone()));
    // The summary is the same: it is computed from every sample.
    let summary = |d: &str| {
        let mut v = read_json(&dir.join(d).join("summary.json"));
        v.as_object_mut().unwrap().remove("command");
        v
    };
    assert_eq!(summary("all"), summary("few"));
    exit_2(&twip(&dir, &["simulate", &sc, "--out", "none", "--record-every", "0"]), &["--record-every"]);
}

/// A count as a user might type it: small, any `u64`, powers of ten past `u64`, malformed.
fn count() -> impl Strategy<Value = String> {
    prop_oneof![
        (0u64..=6).prop_map(|n| n.to_string()),
        any::<u64>().prop_map(|n| n.to_string()),
        (0u32..=40).prop_map(|k| format!("1e{k}")),
        "[0-9]{19,40}",
        prop::sample::select(vec!["-1", "1.5", "", "1e-3", "0x10", "nan", "1_000", "+3"])
            .prop_map(String::from),
    ]
}

/// A count that is either small or far above every bound (so a valid one runs fast).
fn small_or_huge() -> impl Strategy<Value = String> {
    prop_oneof![
        (0u64..=3).prop_map(|n| n.to_string()),
        (10_000_000u64..=u64::MAX).prop_map(|n| n.to_string()),
        "[0-9]{20,30}",
    ]
}

/// Exit 0 or 2, never a panic (101) or an abort (134); a message with exit 2.
fn no_panic(o: &Output, args: &[String]) -> Result<(), TestCaseError> {
    let err = stderr(o);
    prop_assert!(matches!(o.status.code(), Some(0 | 2)), "{args:?}: {:?}\n{err}", o.status);
    prop_assert!(!err.contains("panicked"), "{args:?}: {err}");
    if o.status.code() == Some(2) {
        prop_assert!(err.contains("error"), "{args:?}: {err}");
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn no_count_or_grid_size_panics(
        runs in count(),
        threads in prop::sample::select(vec!["0", "1", "3", "1024", "1025", "18446744073709551615", "99999999999999999999"]),
        shards in prop::sample::select(vec!["1", "1000000000000000", "18446744073709551615"]),
        every in count(),
        fps in count(),
        speed in prop::sample::select(vec!["1", "1e-300", "1e300", "0", "-1", "nan", "inf"]),
        (theta0, theta_dot0) in (small_or_huge(), small_or_huge()),
        grid in prop_oneof![(0usize..=6).prop_map(|n| n.to_string()), "[0-9]{4,30}"],
    ) {
        let dir = scratch("counts-prop");
        let sc = fig4();
        let short = ["--set", "simulation.duration=0.05", "--no-plots"];
        let run = |args: Vec<&str>| -> Result<(), TestCaseError> {
            let o = twip(&dir, &args);
            no_panic(&o, &args.iter().map(|s| (*s).to_string()).collect::<Vec<_>>())
        };
        // A small whole sweep runs; a large --runs is only valid with a shard count that makes
        // this shard small.
        let small = runs.parse::<u64>().is_ok_and(|n| n <= 6);
        let shard = if small { "0/1".to_string() } else { format!("0/{shards}") };
        let mut sweep = vec!["sweep", &sc, "--runs", &runs, "--shard", &shard, "--threads", threads, "--out", "sweep"];
        sweep.extend_from_slice(&short);
        run(sweep)?;
        let roa = root().join("scenarios/study-roa.toml").to_string_lossy().into_owned();
        let (t, d) = (format!("-0.1:0.1:{theta0}"), format!("-1:1:{theta_dot0}"));
        let mut grid_run = vec!["roa", &roa, "--theta0", &t, "--theta-dot0", &d, "--hold", "0.05", "--out", "roa"];
        grid_run.extend_from_slice(&short);
        run(grid_run)?;
        run(vec!["fuzzy", "surface", "--grid", &grid, "--out", "surface.csv"])?;
        let mut sim = vec!["simulate", &sc, "--record-every", &every, "--out", "sim"];
        sim.extend_from_slice(&short);
        run(sim)?;
        if dir.join("sim/trajectory.csv").exists() {
            run(vec!["animate", "sim", "--fps", &fps, "--speed", speed, "--out", "sim/a.gif"])?;
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}
