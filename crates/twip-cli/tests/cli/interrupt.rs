//! Ctrl-C on a real `twip` process: SIGINT (as a terminal sends it) while it simulates, while it
//! writes, and during a sweep into a folder that holds an earlier run. It must say
//! "interrupted", exit 130, and leave no temporary file, no empty folder and no partial set.

use crate::common::*;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn spawn(cwd: &Path, args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_twip"))
        .current_dir(cwd)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run twip")
}

fn signal(child: &Child, name: &str) {
    let ok = Command::new("kill").args([&format!("-{name}"), &child.id().to_string()]).status().unwrap();
    assert!(ok.success(), "kill -{name} failed");
}

/// Waits (up to a minute) until `ready` holds, failing if the process ends first.
fn wait_for(child: &mut Child, what: &str, ready: impl Fn() -> bool) {
    let t0 = Instant::now();
    while !ready() {
        if let Some(status) = child.try_wait().unwrap() {
            panic!("twip ended ({status}) before {what}");
        }
        assert!(t0.elapsed() < Duration::from_secs(60), "no {what} after a minute");
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// The staging folder of a run writing into `out`, if there is one.
fn staging(out: &Path) -> Option<PathBuf> {
    std::fs::read_dir(out)
        .ok()?
        .flatten()
        .map(|e| e.path())
        .find(|p| p.file_name().is_some_and(|n| n.to_string_lossy().starts_with(".twip-staging-")))
}

/// A temporary file with data in it below `out`.
fn writing(out: &Path) -> bool {
    files_below(out)
        .iter()
        .any(|p| p.to_string_lossy().ends_with(".tmp") && std::fs::metadata(p).is_ok_and(|m| m.len() > 0))
}

/// Sends `sig`, waits, and checks the exit code and the message.
fn interrupt(mut child: Child, sig: &str, code: i32) -> String {
    signal(&child, sig);
    let t0 = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed() > Duration::from_secs(30) {
            child.kill().ok();
            panic!("twip did not stop within 30 s of SIG{sig}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "{err}");
    assert!(err.contains("interrupted"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// A long run: 2000 s of Fig. 4 (two million control samples, a CSV of hundreds of MB).
fn long_run(dir: &Path) -> Child {
    let sc = root().join("scenarios/fig4.toml");
    spawn(
        dir,
        &[
            "simulate",
            sc.to_str().unwrap(),
            "--out",
            "res",
            "--no-plots",
            "--set",
            "simulation.duration=2000",
        ],
    )
}

#[test]
fn ctrl_c_while_simulating_leaves_no_folder() {
    let dir = scratch("sigint-sim");
    let mut child = long_run(&dir);
    let res = dir.join("res");
    wait_for(&mut child, "the staging folder", || staging(&res).is_some());
    std::thread::sleep(Duration::from_millis(200));
    let err = interrupt(child, "INT", 130);
    assert!(err.contains("the unfinished output was removed"), "{err}");
    assert!(!res.exists(), "the output folder it created is left: {:?}", files_below(&dir));
    assert!(files_below(&dir).is_empty());
}

#[test]
fn ctrl_c_while_writing_leaves_no_temporary_file() {
    let dir = scratch("sigint-write");
    let mut child = long_run(&dir);
    let res = dir.join("res");
    wait_for(&mut child, "a temporary file being written", || writing(&res));
    let _ = interrupt(child, "INT", 130);
    assert!(!res.exists(), "left behind: {:?}", files_below(&dir));
}

#[test]
fn ctrl_c_or_sigterm_during_a_sweep_keeps_the_earlier_results_whole() {
    let dir = scratch("sigint-sweep");
    let sc = root().join("scenarios/fig4.toml");
    let sc = sc.to_str().unwrap();
    let sweep = |runs: &str| {
        spawn(
            &dir,
            &[
                "sweep",
                sc,
                "--runs",
                runs,
                "--vary",
                "plant.body_mass=pct(10)",
                "--no-plots",
                "--set",
                "simulation.duration=2",
                "--out",
                "mc",
            ],
        )
    };
    let first = sweep("4").wait_with_output().unwrap();
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    let before: Vec<(PathBuf, Vec<u8>)> =
        files_below(&dir.join("mc")).into_iter().map(|p| (p.clone(), std::fs::read(&p).unwrap())).collect();
    assert_eq!(before.len(), 2);
    for (sig, code) in [("INT", 130), ("TERM", 143)] {
        let mut child = sweep("100000");
        wait_for(&mut child, "the staging folder", || staging(&dir.join("mc")).is_some());
        std::thread::sleep(Duration::from_millis(300));
        let _ = interrupt(child, sig, code);
        let after: Vec<(PathBuf, Vec<u8>)> = files_below(&dir.join("mc"))
            .into_iter()
            .map(|p| (p.clone(), std::fs::read(&p).unwrap()))
            .collect();
        assert_eq!(after, before, "SIG{sig} changed the earlier results");
    }
}
