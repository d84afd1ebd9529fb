//! The subcommands: each reads its input, calls `twip-sim`, and writes its outputs.
//! One file per subcommand; shared helpers live here.

mod animate;
pub mod compare;
pub mod controllers;
pub mod excite;
mod figures;
mod fuzzy;
pub mod identify;
mod linearize;
pub mod lqr;
pub mod merge;
mod outcome;
mod report;
pub mod roa;
pub mod set_from;
mod simulate;
mod study_plots;
pub mod sweep;

use crate::BadInput;
use crate::cli::{Cli, Command};
use crate::output::{command_line, ensure_dir, write_atomic, write_atomic_with};
use anyhow::Result;
use serde_json::json;
use std::path::Path;
use twip_sim::trajectory::Trajectory;
use twip_sim::{Run, Scenario, run_scenario};

/// Dispatches a parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        None => simulate::default_run(),
        Some(Command::Simulate(a)) => simulate::run(a),
        Some(Command::Fuzzy(c)) => fuzzy::run(c),
        Some(Command::Linearize(a)) => linearize::run(a),
        Some(Command::Sweep(a)) => sweep::run(a),
        Some(Command::Merge(a)) => merge::run(a),
        Some(Command::Roa(a)) => roa::run(a),
        Some(Command::Animate(a)) => animate::run(a),
        Some(Command::Report(a)) => report::run(a),
        Some(Command::Compare(a)) => compare::run(a),
        Some(Command::Lqr(a)) => lqr::run(a),
        Some(Command::Controllers(a)) => controllers::run(a),
        Some(Command::Identify(a)) => identify::run(a),
        Some(Command::Excite(a)) => excite::run(a),
    }
}

pub fn load(path: Option<&Path>, set: &[String]) -> Result<Scenario> {
    let sc = match path {
        Some(p) => Scenario::from_file(p, set)?,
        None => Scenario::default_with(set)?,
    };
    print_notes(&sc.notes);
    Ok(sc)
}

/// Prints what validation noted about valid but questionable settings, on standard error.
pub fn print_notes(notes: &[String]) {
    for n in notes {
        eprintln!("note: {n}");
    }
}

pub fn run_checked(sc: &Scenario) -> Result<Run> {
    run_scenario(sc, true).map_err(|e| {
        anyhow::Error::new(BadInput(format!("{}: the simulation could not be completed: {e}", sc.origin)))
    })
}

/// Above this size (bytes) `trajectory.csv` comes with a warning and a `--record-every` hint.
pub const LARGE_CSV: u64 = 100_000_000;

/// Writes `trajectory.csv` (every `every`-th row and the last) and `summary.json` of a run into
/// `dir`; warns on standard error when the CSV is large.
pub fn write_run(dir: &Path, sc: &Scenario, run: &Run, every: u64) -> Result<()> {
    ensure_dir(dir)?;
    if let Some(tr) = &run.trajectory {
        let kept = decimated(tr, every);
        let tr = kept.as_ref().unwrap_or(tr);
        warn_if_large(tr, every);
        write_atomic_with(&dir.join("trajectory.csv"), |w| tr.write_csv(w))?;
    }
    let mut summary = serde_json::to_value(&run.summary)?;
    if let Some(obj) = summary.as_object_mut() {
        obj.insert("scenario".into(), json!(sc.origin));
        obj.insert("overrides".into(), json!(sc.overrides));
        obj.insert("twip_version".into(), json!(env!("CARGO_PKG_VERSION")));
        obj.insert("command".into(), json!(command_line()));
    }
    let mut text = serde_json::to_string_pretty(&summary)?;
    text.push('\n');
    write_atomic(&dir.join("summary.json"), text.as_bytes())
}

/// Rows `0, every, 2·every, ...` and the last row of `tr` (`None` for `every <= 1`: all of them).
fn decimated(tr: &Trajectory, every: u64) -> Option<Trajectory> {
    let every = usize::try_from(every).unwrap_or(usize::MAX);
    if every <= 1 {
        return None;
    }
    let mut out = Trajectory::new(tr.columns().to_vec());
    out.reserve_rows(tr.len() / every + 2);
    for (i, row) in tr.rows().enumerate() {
        if i % every == 0 || i + 1 == tr.len() {
            out.push(row);
        }
    }
    Some(out)
}

/// The size `tr.write_csv` will write, estimated from its first rows.
fn csv_size(tr: &Trajectory) -> u64 {
    let sample = tr.len().min(200);
    let mut head = Vec::new();
    let mut part = Trajectory::new(tr.columns().to_vec());
    for row in tr.rows().take(sample) {
        part.push(row);
    }
    let _ = part.write_csv(&mut head);
    let header = tr.columns().join(",").len() as u64 + 1;
    let per_row = (head.len() as u64).saturating_sub(header) as f64 / sample.max(1) as f64;
    header + (per_row * tr.len() as f64) as u64
}

fn warn_if_large(tr: &Trajectory, every: u64) {
    if let Some(w) = large_csv_warning(tr, every, LARGE_CSV) {
        eprintln!("{w}");
    }
}

/// The warning for a `trajectory.csv` (`tr`, already kept one row in `every`) above `limit` bytes,
/// with the `--record-every` that brings it to about 50 MB.
fn large_csv_warning(tr: &Trajectory, every: u64, limit: u64) -> Option<String> {
    let size = csv_size(tr);
    if size <= limit {
        return None;
    }
    // The smallest 1-2-5 step that brings it to about 50 MB.
    let need = size.div_ceil(50_000_000).saturating_mul(every.max(1));
    let step =
        (0..19).flat_map(|k| [1u64, 2, 5].map(|m| m * 10u64.pow(k))).find(|&n| n >= need).unwrap_or(need);
    let smaller = size as f64 * every.max(1) as f64 / step as f64;
    Some(format!(
        "warning: trajectory.csv will be about {} MB ({} rows of {} columns); --record-every {step} keeps one control sample in {step} (about {:.0} MB)",
        size / 1_000_000,
        tr.len(),
        tr.columns().len(),
        smaller / 1e6
    ))
}

pub fn print_summary(dir: &Path, run: &Run) {
    let s = &run.summary;
    println!("scenario:     {}", s.name);
    println!("controller:   {}", s.controller);
    println!("{}", outcome::outcome_line(s));
    let f = &s.final_state;
    println!(
        "final state:  x = {:.4} m, theta = {:.4} rad, x_dot = {:.4} m/s, theta_dot = {:.4} rad/s",
        f.x, f.theta, f.x_dot, f.theta_dot
    );
    println!(
        "max |theta|:  {:.4} rad   peak |tau|: {:.4} N·m   rms tau: {:.4} N·m",
        s.max_abs_theta, s.peak_abs_tau, s.rms_tau
    );
    println!("{}", outcome::position_line(s));
    println!("results in:   {}", dir.display());
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(rows: usize) -> Trajectory {
        let mut t = Trajectory::new(vec!["t".into(), "x".into()]);
        for i in 0..rows {
            t.push(&[i as f64, 0.123_456_789_012_345_67]);
        }
        t
    }

    #[test]
    fn a_large_table_warns_with_a_record_every_that_helps() {
        let t = table(1000);
        let size = csv_size(&t);
        let mut buf = Vec::new();
        t.write_csv(&mut buf).unwrap();
        assert!((size as f64 - buf.len() as f64).abs() < 0.05 * buf.len() as f64, "{size} vs {}", buf.len());
        assert!(large_csv_warning(&t, 1, size).is_none());
        // As if the limit were a thousandth of this table: about 50 MB per 1/1000 means a step of 1.
        let w = large_csv_warning(&t, 1, size / 1000).unwrap();
        assert!(w.contains("1000 rows of 2 columns") && w.contains("--record-every 1 "), "{w}");
    }

    #[test]
    fn decimation_keeps_every_nth_row_and_the_last() {
        let t = table(10);
        assert!(decimated(&t, 1).is_none());
        let d = decimated(&t, 4).unwrap();
        let times: Vec<f64> = d.rows().map(|r| r[0]).collect();
        assert_eq!(times, [0.0, 4.0, 8.0, 9.0]);
        assert_eq!(decimated(&t, u64::MAX).unwrap().len(), 2);
    }
}
