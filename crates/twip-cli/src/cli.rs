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
#[command(name = "twip", version, about, long_about, propagate_version = true, after_help = AFTER_HELP)]
pub struct Cli {
    /// What to do (default: run the built-in paper scenario).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// Shown after `twip --help` and `twip -h`.
const AFTER_HELP: &str = "\
EXAMPLES (from the repository root, where scenarios/ is):
  twip                                    the paper's Fig. 4 run into out/fig4: results, figures,
                                          animation and report.html
  twip simulate scenarios/fig4.toml --out out/heavy --set plant.body_mass=0.78
  twip compare scenarios/compare-rest.toml --controllers all --out out/compare-rest
  twip sweep scenarios/study-montecarlo-paper.toml --runs 1000 --seed 1 \\
      --vary 'plant.body_mass=pct(30)' --out out/mc
  twip roa scenarios/study-roa.toml --theta0 -0.8:0.8:33 --theta-dot0 -4:4:33 --out out/roa
  twip lqr --q 10,10,1,0.1 --r 10
  twip excite scenarios/excite-paper.toml --out out/excite
                                          an identification experiment: scenario, log, excitation table
  twip identify out/excite/log.csv --wheel-radius 0.03 --out out/identified
                                          pi, friction, delay and tilt bias from that log
  twip simulate scenarios/fig4.toml --set-from out/identified/belief.toml
                                          the paper's task on the identified belief
  printf '0.25,0\\n0.75,0.3\\n' | twip fuzzy eval
  twip fuzzy surface --plot out/surface.png
  twip controllers pid                    a controller kind's keys and their defaults
  twip help SUBCOMMAND                    a subcommand's options, with examples

GETTING TWIP: `cargo install --path crates/twip-cli` puts `twip` in ~/.cargo/bin (on PATH after a
rustup install); without installing, `cargo run --release -- ARGS` runs it from the checkout.

OUTPUT FOLDERS (--out): created if missing; a folder that holds an earlier twip run is replaced
file by file (its stale figures, animation and report go too); a folder with other files is refused
unless --force. Every run's files appear together when it is done: a failed or interrupted
(Ctrl-C) run leaves nothing behind.";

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
    /// Monte Carlo sweep: N runs of a scenario with the `--vary` keys drawn at random.
    ///
    /// Example: twip sweep scenarios/study-montecarlo-paper.toml --runs 1000 --seed 1
    /// --vary plant.body_mass=pct(30) --out out/mc
    #[command(after_long_help = crate::commands::sweep::AFTER_HELP)]
    Sweep(crate::commands::sweep::SweepArgs),
    /// Join the shard directories of one sweep into one runs.csv and summary.json.
    ///
    /// Example: twip merge shards/0 shards/1 shards/2 --out out/mc
    #[command(after_long_help = crate::commands::merge::AFTER_HELP)]
    Merge(crate::commands::merge::MergeArgs),
    /// Region of attraction: which initial tilts and tilt rates each controller recovers from.
    ///
    /// Example: twip roa scenarios/study-roa.toml --theta0=-0.8:0.8:33 --theta-dot0=-4:4:33 --out out/roa
    #[command(after_long_help = crate::commands::roa::AFTER_HELP)]
    Roa(crate::commands::roa::RoaArgs),
    /// Animate a run directory's trajectory.csv: the robot from the side, as a GIF.
    ///
    /// Example: twip animate out/fig4 --out robot.gif --speed 2
    Animate(AnimateArgs),
    /// Run one scenario with every controller (or a list): per-controller results, a comparison
    /// table (Markdown on stdout, comparison.csv/.json) and an overlay figure.
    ///
    /// Example: twip compare scenarios/compare-rest.toml --controllers all --out out/compare-rest
    #[command(after_long_help = crate::commands::compare::AFTER_HELP)]
    Compare(crate::commands::compare::CompareArgs),
    /// The controller kinds a scenario may name, or one kind's keys with their defaults.
    ///
    /// Example: twip controllers pid
    #[command(after_long_help = crate::commands::controllers::AFTER_HELP)]
    Controllers(crate::commands::controllers::ControllersArgs),
    /// Identify the robot from an experiment log: pi with 95 % intervals, friction, delay, tilt
    /// bias, fit quality; identified.json, identified.toml and figures.
    ///
    /// Example: twip identify out/excite/log.csv --wheel-radius 0.03 --out out/identified
    #[command(after_long_help = crate::commands::identify::AFTER_HELP)]
    Identify(crate::commands::identify::IdentifyArgs),
    /// LQR design on the controller's belief: prints K, P, the closed-loop eigenvalues.
    ///
    /// Example: twip lqr --q 10,10,1,0.1 --r 10 --json
    #[command(after_long_help = crate::commands::lqr::AFTER_HELP)]
    Lqr(crate::commands::lqr::LqrArgs),
    /// The identification experiment to run on the robot: an LQR on the rough guess, a PRBS,
    /// multisine and position moves sized so the tilt stays within a bound, rehearsed in
    /// simulation; writes the scenario, the log, and the excitation table for the firmware.
    ///
    /// Example: twip excite scenarios/excite-paper.toml --out out/excite --tilt-bound 0.1
    #[command(after_long_help = crate::commands::excite::AFTER_HELP)]
    Excite(crate::commands::excite::ExciteArgs),
    /// One self-contained HTML page for a run, comparison or sweep directory.
    ///
    /// Example: twip report out/fig4 (writes out/fig4/report.html)
    Report(ReportArgs),
}

/// Options shared by every command that reads a scenario.
#[derive(Debug, Args, Clone, Default)]
pub struct ScenarioArgs {
    /// Override a scenario value, e.g. `--set plant.body_mass=0.78` or
    /// `--set controller.kind=fuzzy`; repeatable. The value is TOML (a bare word is a string).
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    /// Apply every key of a TOML file as an override before the `--set`s, e.g. the
    /// `identified.toml` of `twip identify`; repeatable.
    #[arg(long = "set-from", value_name = "FILE.toml")]
    pub set_from: Vec<PathBuf>,
}

impl ScenarioArgs {
    /// The overrides in the order they apply: each `--set-from` file's keys, then the `--set`s.
    pub fn overrides(&self) -> anyhow::Result<Vec<String>> {
        let mut out = Vec::new();
        for f in &self.set_from {
            out.extend(crate::commands::set_from::overrides(f)?);
        }
        out.extend(self.set.iter().cloned());
        Ok(out)
    }
}

/// `--force`: for every command that writes an output folder.
#[derive(Debug, Args, Clone, Copy, Default)]
pub struct ForceArgs {
    /// Write into an output folder that holds files twip did not write: they are left alone, and
    /// only twip's own files there are replaced.
    #[arg(long)]
    pub force: bool,
}

/// [`count`] as a `usize`.
pub fn count_usize(s: &str) -> Result<usize, String> {
    let n = count(s)?;
    usize::try_from(n).map_err(|_| format!("`{s}` is too large (at most {})", usize::MAX))
}

/// [`count`] as a `u32`.
pub fn count_u32(s: &str) -> Result<u32, String> {
    let n = count(s)?;
    u32::try_from(n).map_err(|_| format!("`{s}` is too large (at most {})", u32::MAX))
}

/// Parses a count: digits (`_` allowed between them) or an exact power-of-ten form such as
/// `1e6` or `2.5e3`.
pub fn count(s: &str) -> Result<u64, String> {
    let t: String = s.trim().chars().filter(|&c| c != '_').collect();
    let bad = || format!("`{s}` is not a whole number (write it like 1000 or 1e3)");
    let too_large = || format!("`{s}` is too large (at most {})", u64::MAX);
    if t.starts_with('-') {
        return Err(format!("`{s}` is negative: give a whole number, 0 or more"));
    }
    let (mantissa, exp) = match t.split_once(['e', 'E']) {
        Some((m, e)) => (m, e.strip_prefix('+').unwrap_or(e).parse::<i64>().map_err(|_| bad())?),
        None => (t.as_str(), 0),
    };
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    if (int.is_empty() && frac.is_empty()) || !int.chars().chain(frac.chars()).all(|c| c.is_ascii_digit()) {
        return Err(bad());
    }
    // The value is `digits` × 10^shift.
    let mut digits = format!("{int}{frac}").trim_start_matches('0').to_string();
    if digits.is_empty() {
        return Ok(0);
    }
    let mut shift = exp - frac.len() as i64;
    while shift < 0 && digits.ends_with('0') {
        digits.pop();
        shift += 1;
    }
    if shift < 0 {
        return Err(format!("`{s}` is not a whole number"));
    }
    let mut v: u64 = digits.parse().map_err(|_| too_large())?;
    for _ in 0..shift {
        v = v.checked_mul(10).ok_or_else(too_large)?;
    }
    Ok(v)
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
    /// Do not draw response.png/.svg and internals.png/.svg.
    #[arg(long)]
    pub no_plots: bool,
    /// Keep every N-th control sample in trajectory.csv (and the last one), for long runs whose
    /// full table would be large; the figures and summary.json still use every sample.
    #[arg(long, value_name = "N", default_value = "1", value_parser = count, allow_negative_numbers = true)]
    pub record_every: u64,
    /// Output folder policy.
    #[command(flatten)]
    pub force: ForceArgs,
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
    /// Read CSV `e_n,de_n` (file or standard input), write CSV `e_n,de_n,u_n` to standard
    /// output. Inputs are clamped to [-1, 1].
    ///
    /// Every line is two numbers `e_n,de_n`, except: the first line is a header when both its
    /// fields are names (start with a letter or `_`, like `e_n,de_n`); blank lines and lines
    /// starting with `#` are skipped. Any other line is an error naming its line number (exit 2),
    /// and so is an input without rows.
    ///
    /// Example: printf '0.25,0\n0.75,0.3\n' | twip fuzzy eval
    Eval(FuzzyEvalArgs),
    /// Tabulate the control surface on an N x N grid over [-1, 1]^2 as CSV `e_n,de_n,u_n`, or
    /// draw it.
    ///
    /// Examples: twip fuzzy surface --grid 41 --out out/surface.csv;
    /// twip fuzzy surface --plot out/surface.png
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
    #[arg(long, default_value_t = 41, value_parser = count_usize, allow_negative_numbers = true)]
    pub grid: usize,
    /// Output CSV file; `-` is standard output, the default without --plot (with --plot and no
    /// --out, only the figure is written).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Defuzzification method.
    #[arg(long, value_enum, default_value_t)]
    pub defuzz: Defuzz,
    /// Draw the surface as a heatmap with contours into FILE (.png or .svg; its folder is created
    /// if missing).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
}

/// `twip animate`.
#[derive(Debug, Args)]
pub struct AnimateArgs {
    /// A run directory (with trajectory.csv; summary.json and scenario.toml are used if present).
    pub dir: PathBuf,
    /// Output GIF, a `.gif` file (default DIR/robot.gif).
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Simulated seconds per second of animation (1 = real time; 0.001 to 1000).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub speed: f64,
    /// Frames per second (1..=50); runs longer than 600 frames are sampled more coarsely.
    #[arg(long, default_value_t = 25, value_parser = count_u32, allow_negative_numbers = true)]
    pub fps: u32,
    /// Wheel radius r in metres (default: from DIR/scenario.toml, else 0.03).
    #[arg(long, allow_negative_numbers = true)]
    pub wheel_radius: Option<f64>,
    /// Axle to body centre of mass l in metres; the body is drawn as a rod of length 2l
    /// (default: from DIR/scenario.toml, else 0.15).
    #[arg(long, allow_negative_numbers = true)]
    pub body_length: Option<f64>,
}

/// `twip report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// A run, comparison or sweep directory.
    pub dir: PathBuf,
    /// Output HTML file (default DIR/report.html).
    #[arg(long, short)]
    pub out: Option<PathBuf>,
}

/// Parses the process arguments (exits with code 2 and a usage message on bad flags).
pub fn parse() -> Cli {
    Cli::parse()
}

#[cfg(test)]
mod tests {
    use super::count;

    #[test]
    fn counts_are_whole_numbers_written_plainly_or_as_powers_of_ten() {
        for (text, n) in [
            ("0", 0),
            ("1000", 1000),
            ("1_000_000", 1_000_000),
            ("1e5", 100_000),
            ("2.5e3", 2500),
            ("2.50e1", 25),
            ("1E3", 1000),
            ("1e+2", 100),
            ("0e99", 0),
            ("18446744073709551615", u64::MAX),
        ] {
            assert_eq!(count(text), Ok(n), "{text}");
        }
        for (text, word) in [
            ("-1", "negative"),
            ("1.5", "not a whole number"),
            ("1e-3", "not a whole number"),
            ("", "not a whole number"),
            ("abc", "not a whole number"),
            ("0x10", "not a whole number"),
            ("18446744073709551616", "too large"),
            ("1e20", "too large"),
            ("1e999999999999", "too large"),
        ] {
            let e = count(text).unwrap_err();
            assert!(e.contains(word), "{text}: {e}");
        }
    }
}
