//! The subcommands: each reads its input, calls `twip-sim`, and writes its outputs.
//! One file per subcommand; shared helpers live here.

mod animate;
pub mod compare;
pub mod controllers;
mod figures;
mod fuzzy;
mod linearize;
pub mod lqr;
pub mod merge;
mod outcome;
mod report;
pub mod roa;
mod simulate;
mod study_plots;
pub mod sweep;

use crate::BadInput;
use crate::cli::{Cli, Command};
use crate::output::{command_line, ensure_dir, write_atomic};
use anyhow::Result;
use serde_json::json;
use std::path::Path;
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
    }
}

pub fn load(path: Option<&Path>, set: &[String]) -> Result<Scenario> {
    Ok(match path {
        Some(p) => Scenario::from_file(p, set)?,
        None => Scenario::default_with(set)?,
    })
}

pub fn run_checked(sc: &Scenario) -> Result<Run> {
    run_scenario(sc, true).map_err(|e| {
        anyhow::Error::new(BadInput(format!("{}: the simulation could not be completed: {e}", sc.origin)))
    })
}

/// Writes `trajectory.csv` and `summary.json` of a run into `dir`.
pub fn write_run(dir: &Path, sc: &Scenario, run: &Run) -> Result<()> {
    ensure_dir(dir)?;
    if let Some(tr) = &run.trajectory {
        let mut buf = Vec::with_capacity(tr.len() * 96);
        tr.write_csv(&mut buf)?;
        write_atomic(&dir.join("trajectory.csv"), &buf)?;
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
