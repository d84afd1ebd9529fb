//! `twip roa`: regions of attraction over initial tilt × tilt rate, per controller.

use super::sweep::{finish_progress, progress_bar, read_scenario};
use crate::BadInput;
use crate::cli::ScenarioArgs;
use crate::output::{OutDir, command_line, write_atomic};
use anyhow::{Context, Result};
use clap::Args;
use std::path::PathBuf;
use twip_sim::study::roa::{RoaSpec, roa_csv};
use twip_sim::study::{ArgError, Axis, Outcome, Roa, RoaCell, RoaError};

/// Shown after `twip roa --help`.
pub const AFTER_HELP: &str = "\
Each grid cell is one run of the scenario with initial.theta and initial.theta_dot overridden (and
the controller, for each of --controllers, run as `twip compare` runs it: the file's own kind with
the file's settings, any other with its defaults and the file's belief; a --set controller.<key>
goes to the listed kinds that have the key). A cell is RECOVERED when the run did not fall and |theta| < 0.05 rad at every control
sample of its last --hold seconds; its time_to_upright is the first sample from which |theta| stays
below 0.05 rad to the end. Other outcomes: fell, not_upright (did not fall, not held upright at the
end), error (invalid scenario or failed simulation).

OUTPUT (in --out DIR):
  roa.csv        controller, theta0, theta_dot0, outcome, time_to_upright, error (one line per cell)
  summary.json   the fraction of the grid recovered per controller, and the settings

Every file is written when every cell is done, and they appear together: an interrupted study
(Ctrl-C) leaves none behind. --out is checked before the first cell; a folder of an earlier twip
run is replaced (a folder with other files needs --force). At most 4,000,000 cells
(controllers × theta0 points × theta_dot0 points).

EXAMPLES:
  twip roa scenarios/study-roa.toml --theta0=-0.8:0.8:33 --theta-dot0=-4:4:33 --out out/roa
  twip roa scenarios/study-roa.toml --theta0 0:0.6:7 --theta-dot0 0:0:1 \\
      --controllers adaptive_robust_fuzzy,fuzzy,slotine_li --out out/roa-line";

/// `twip roa`.
#[derive(Debug, Args)]
pub struct RoaArgs {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    /// Initial tilts a:b:n (rad): n >= 1 evenly spaced values from a to b.
    #[arg(long, value_name = "a:b:n", allow_hyphen_values = true)]
    pub theta0: String,
    /// Initial tilt rates a:b:n (rad/s).
    #[arg(long = "theta-dot0", value_name = "a:b:n", allow_hyphen_values = true)]
    pub theta_dot0: String,
    /// Controller kinds to compare, comma-separated (default: the scenario's own controller).
    #[arg(long, value_name = "KIND,KIND", value_delimiter = ',')]
    pub controllers: Vec<String>,
    /// Scenario overrides applied to every cell.
    #[command(flatten)]
    pub scenario_args: ScenarioArgs,
    /// Seconds the run must end upright for to count as recovered.
    #[arg(long, value_name = "SECONDS", default_value_t = 1.0, allow_negative_numbers = true)]
    pub hold: f64,
    /// Worker threads (0: one per core).
    #[arg(long, value_name = "T", default_value_t = 0, value_parser = crate::cli::count_usize, allow_negative_numbers = true)]
    pub threads: usize,
    /// Output directory (created if missing).
    #[arg(long, short, value_name = "DIR")]
    pub out: PathBuf,
    /// Skip the outcome maps.
    #[arg(long)]
    pub no_plots: bool,
    /// Output folder policy.
    #[command(flatten)]
    pub force: crate::cli::ForceArgs,
}

/// The most cells of one study (controllers × theta0 × theta_dot0): every cell is kept in
/// memory, and 2000 × 2000 cells take hours already.
pub const MAX_CELLS: u64 = 4_000_000;

fn axis(flag: &str, s: &str) -> Result<Axis> {
    s.parse().map_err(|e: ArgError| BadInput(format!("{flag} {e}")).into())
}

/// `twip roa`.
pub fn run(a: RoaArgs) -> Result<()> {
    let theta0 = axis("--theta0", &a.theta0)?;
    let theta_dot0 = axis("--theta-dot0", &a.theta_dot0)?;
    let controllers: Vec<String> =
        a.controllers.iter().map(|c| c.trim().to_string()).filter(|c| !c.is_empty()).collect();
    let cells = [theta0.points, theta_dot0.points, controllers.len().max(1)]
        .iter()
        .try_fold(1u64, |acc, &n| acc.checked_mul(n as u64))
        .filter(|&c| c <= MAX_CELLS);
    if cells.is_none() {
        return Err(BadInput(format!(
            "--theta0 {} × --theta-dot0 {} × {} controller(s) is more than {MAX_CELLS} cells (2000 × 2000); every cell is a run kept in memory: use fewer points",
            theta0.points,
            theta_dot0.points,
            controllers.len().max(1)
        ))
        .into());
    }
    super::sweep::check_threads(a.threads)?;
    let spec = RoaSpec {
        text: read_scenario(&a.scenario)?,
        origin: a.scenario.display().to_string(),
        overrides: a.scenario_args.overrides()?,
        controllers,
        theta0,
        theta_dot0,
        hold: a.hold,
    };
    let roa = Roa::new(spec).map_err(|e| match e {
        RoaError::Threads(_) => anyhow::Error::new(e),
        other => BadInput(other.to_string()).into(),
    })?;
    let out = OutDir::prepare(&a.out, a.force.force)?;
    let pb = progress_bar(roa.len() as u64, "cells");
    let cells = roa.run(a.threads, &|_, _| pb.inc(1))?;
    finish_progress(&pb);
    let summary = roa.summary(&command_line(), &cells);
    let stage = out.path();
    write_atomic(&stage.join("roa.csv"), roa_csv(&cells).as_bytes()).context("writing roa.csv")?;
    let mut text = serde_json::to_string_pretty(&summary)?;
    text.push('\n');
    write_atomic(&stage.join("summary.json"), text.as_bytes()).context("writing summary.json")?;
    if !a.no_plots {
        let title = a.scenario.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        super::study_plots::roa_figures(stage, &cells, &theta0.values(), &theta_dot0.values(), &title)?;
    }
    out.commit()?;

    println!(
        "{:<24} {:>6} {:>9} {:>9} {:>11} {:>6} {:>6}",
        "controller", "cells", "recovered", "fraction", "not upright", "fell", "errors"
    );
    for c in &summary.controllers {
        println!(
            "{:<24} {:>6} {:>9} {:>7.1} % {:>11} {:>6} {:>6}",
            c.controller,
            c.cells,
            c.recovered,
            100.0 * c.fraction_recovered,
            c.not_upright,
            c.fell,
            c.errors
        );
    }
    print_maps(&roa, &cells, theta0, theta_dot0);
    println!("results in:   {}", a.out.display());
    Ok(())
}

/// A character map per controller (rows: theta_dot0 from high to low; columns: theta0), if the
/// grid fits a terminal.
fn print_maps(roa: &Roa, cells: &[RoaCell], theta0: Axis, theta_dot0: Axis) {
    let (nt, nd) = (theta0.values().len(), theta_dot0.values().len());
    if !(2..=100).contains(&nt) || nd > 60 {
        return;
    }
    println!(
        "\nmaps: # recovered, o not upright, . fell, ! error; columns theta0 {theta0}, rows theta_dot0 {theta_dot0} (top = largest)"
    );
    for (c, kind) in roa.controllers().enumerate() {
        println!("{kind}:");
        let mine = &cells[c * nt * nd..(c + 1) * nt * nd];
        for j in (0..nd).rev() {
            let row: String = (0..nt)
                .map(|i| match mine[i * nd + j].outcome {
                    Outcome::Recovered => '#',
                    Outcome::NotUpright => 'o',
                    Outcome::Fell => '.',
                    Outcome::Error => '!',
                })
                .collect();
            println!("  {row}");
        }
    }
}
