//! `twip fuzzy eval` and `twip fuzzy surface`.

use crate::common::*;
use std::io::Write;
use std::process::{Command, Stdio};

#[test]
fn eval_reads_stdin_and_clamps() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_twip"))
        .args(["fuzzy", "eval"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(b"e_n,de_n\n0.75,0.3\n-0.6,0.2\n5,5\n").unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<Vec<f64>> =
        text.lines().skip(1).map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    // Exact values of the issue: F(0.75, 0.3) = 0.5595, F(-0.6, 0.2) = -0.2903 (4 d.p.), F(1, 1) = 5/6.
    assert!((rows[0][2] - 0.5595).abs() < 5e-5);
    assert!((rows[1][2] + 0.2903).abs() < 5e-5);
    assert_eq!(&rows[2][..2], &[1.0, 1.0]);
    assert!((rows[2][2] - 5.0 / 6.0).abs() < 1e-12);
}

#[test]
fn eval_bad_row_is_exit_2_with_line() {
    let dir = scratch("fz");
    std::fs::write(dir.join("in.csv"), "e_n,de_n\n0.1,0.2\n0.1,zz\n").unwrap();
    let o = twip(&dir, &["fuzzy", "eval", "--input", "in.csv"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("in.csv:3"), "{}", stderr(&o));
}

#[test]
fn surface_grid_is_odd_symmetric() {
    let dir = scratch("surf");
    let o = twip(&dir, &["fuzzy", "surface", "--grid", "21", "--out", "s.csv"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.join("s.csv")).unwrap();
    let v: Vec<f64> = text.lines().skip(1).map(|l| l.rsplit(',').next().unwrap().parse().unwrap()).collect();
    assert_eq!(v.len(), 441);
    // Row-major over (e_n, de_n): the point (-a, -b) is the mirror index.
    for (i, u) in v.iter().enumerate() {
        assert!((u + v[440 - i]).abs() < 1e-12);
    }
    let o = twip(&dir, &["fuzzy", "surface", "--grid", "1"]);
    assert_eq!(o.status.code(), Some(2));
}
