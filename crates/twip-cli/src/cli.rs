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
    /// The Table 1 fuzzy system in normalized units: evaluate it or tabulate its surface.
    #[command(subcommand)]
    Fuzzy(FuzzyCommand),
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

/// `twip fuzzy ...`.
#[derive(Debug, Subcommand)]
pub enum FuzzyCommand {
    /// Read CSV `e_n,de_n` (file or standard input; a header line is optional), write CSV
    /// `e_n,de_n,u_n` to standard output. Inputs are clamped to [-1, 1].
    ///
    /// Example: printf '0.25,0\n0.75,0.3\n' | twip fuzzy eval
    Eval(FuzzyEvalArgs),
    /// Tabulate the control surface on an N x N grid over [-1, 1]^2 as CSV `e_n,de_n,u_n`.
    ///
    /// Example: twip fuzzy surface --grid 41 --out surface.csv
    Surface(FuzzySurfaceArgs),
}

/// Defuzzification method.
#[derive(Debug, Clone, Copy, clap::ValueEnum, Default)]
pub enum Defuzz {
    /// Exact centroid of the aggregate (the paper's choice).
    #[default]
    Centroid,
    /// Exact bisector of area.
    Bisector,
    /// Mean of maximum.
    Mom,
}

/// `twip fuzzy eval`.
#[derive(Debug, Args)]
pub struct FuzzyEvalArgs {
    /// Input CSV file (default: standard input).
    #[arg(long)]
    pub input: Option<PathBuf>,
    /// Defuzzification method.
    #[arg(long, value_enum, default_value_t)]
    pub defuzz: Defuzz,
}

/// `twip fuzzy surface`.
#[derive(Debug, Args)]
pub struct FuzzySurfaceArgs {
    /// Grid points per axis (2..=2001).
    #[arg(long, default_value_t = 41)]
    pub grid: usize,
    /// Output CSV file (default: standard output).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Defuzzification method.
    #[arg(long, value_enum, default_value_t)]
    pub defuzz: Defuzz,
}

/// Parses the process arguments (exits with code 2 and a usage message on bad flags).
pub fn parse() -> Cli {
    Cli::parse()
}
