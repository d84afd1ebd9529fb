//! Command-line arguments (clap derive).

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// twip: balance and position control of two-wheeled self-balancing (Segway) robots.
///
/// With no subcommand, runs the built-in paper scenario and writes its results into `out/`.
///
/// Scenarios are TOML files (see `scenarios/`); every key is optional and defaults to the paper's
/// robot and task. Exit codes: 0 success, 2 bad input (the message names the file, line and key),
/// 1 anything else.
#[derive(Debug, Parser)]
#[command(name = "twip", version, about, long_about, propagate_version = true)]
pub struct Cli {
    /// What to do (default: run the built-in paper scenario).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run one scenario: writes trajectory.csv (one row per control period) and summary.json.
    ///
    /// Example: twip simulate scenarios/fig4.toml --out out/fig4 --set plant.body_mass=0.78
    Simulate(SimulateArgs),
    /// Linearize the plant at the upright: prints A, B and the eigenvalues.
    ///
    /// Example: twip linearize scenarios/fig4.toml --json
    Linearize(LinearizeArgs),
}

/// Options shared by every command that reads a scenario.
#[derive(Debug, Args, Clone, Default)]
pub struct ScenarioArgs {
    /// Override a scenario value, e.g. `--set plant.body_mass=0.78` or
    /// `--set controller.kind=fuzzy`; repeatable. The value is TOML (a bare word is a string).
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
}

/// `twip simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    /// Output directory (created if missing; default `out/<scenario file stem>`).
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Scenario overrides.
    #[command(flatten)]
    pub scenario_args: ScenarioArgs,
}

/// `twip linearize`.
#[derive(Debug, Args)]
pub struct LinearizeArgs {
    /// The scenario whose `[plant]` to linearize (default: the paper's robot).
    pub scenario: Option<PathBuf>,
    /// Print JSON `{"A": [[..]], "B": [..], "eigenvalues": [[re, im], ..]}` instead of text.
    #[arg(long)]
    pub json: bool,
    /// Scenario overrides.
    #[command(flatten)]
    pub scenario_args: ScenarioArgs,
}

/// Parses the process arguments (exits with code 2 and a usage message on bad flags).
pub fn parse() -> Cli {
    Cli::parse()
}
