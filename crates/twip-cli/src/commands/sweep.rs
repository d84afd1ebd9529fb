//! `twip sweep`: a seeded Monte Carlo sweep (or one shard of it) into `runs.csv` and `summary.json`.

use crate::BadInput;
use crate::cli::ScenarioArgs;
use crate::output::{OutDir, command_line, write_atomic};
use anyhow::{Context, Result};
use clap::Args;
use indicatif::{ProgressBar, ProgressState, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use twip_sim::study::{Shard, Sweep, SweepError, SweepSpec, SweepSummary, VarySpec};

/// Shown after `twip sweep --help`.
pub const AFTER_HELP: &str = "\
DISTRIBUTIONS (--vary KEY=DIST, repeatable):
  uniform(a,b)      a + (b - a) u, u uniform in [0, 1)
  normal(mu,sigma)  a normal draw (not truncated: a draw that makes the scenario invalid is a failed run)
  pct(p)            uniform within +-p % of the scenario's own value of KEY (from the file, a --set,
                    or the default it validated to, e.g. the paper's parameters for plant.*)
  list(v1,v2,..)    run i takes element i mod len (no randomness); values are passed like --set values

Run i draws its values from stream i of the seed (ChaCha8), so results do not depend on --threads or
--shard; its scenario's noise (wind, sensors) uses the scenario's own `seed` key on stream i (vary
that with --set seed=K). A run succeeds when it did not fall and settled (settling_time present: it ended within 1 cm
of the target). A run whose scenario is invalid or whose simulation fails is a failure row with its
error; it does not stop the sweep.

OUTPUT (in --out DIR):
  runs.csv       run, each varied value, every metric (empty when absent), success, error;
                 ordered by run index, byte-identical for the same inputs whatever the threads/shards
  summary.json   success rate with a 95 % Wilson interval, percentiles of each metric over the
                 successful runs, and the settings (scenario hash, seed, runs, --vary, --set, version)

Every file is written when every run is done, and they appear together: an interrupted sweep
(Ctrl-C) leaves no runs.csv or summary.json behind, never a partial one. --out is checked before
the first run; a folder of an earlier twip run is replaced (a folder with other files needs
--force). --runs is at most 10^7 (all shards together): every row is kept in memory.

SHARDS: --shard k/n runs the k-th of n contiguous blocks of run indices; k is 0-based (0 <= k < n),
like Slurm array and Kubernetes Indexed Job indices. Join the shard directories with `twip merge`
(see docs/CLUSTER.md).

EXAMPLES:
  twip sweep scenarios/study-montecarlo-paper.toml --runs 1000 --seed 1 \\
      --vary plant.body_mass=pct(30) --vary plant.com_distance=pct(30) --out out/mc
  twip sweep scenarios/fig4.toml --runs 50 --vary initial.theta=normal(0,0.05) \\
      --set simulation.duration=10 --threads 2 --out out/theta
  twip sweep scenarios/fig4.toml --runs 1000 --seed 1 --vary plant.body_mass=pct(30) \\
      --shard 0/4 --out shards/0";

/// `twip sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    /// Number of runs in the whole sweep (all shards together), 1 to 10^7 (`1e5` may be written).
    #[arg(long, value_name = "N", value_parser = crate::cli::count, allow_negative_numbers = true)]
    pub runs: u64,
    /// Seed of the draws.
    #[arg(long, value_name = "S", default_value_t = 0, value_parser = crate::cli::count, allow_negative_numbers = true)]
    pub seed: u64,
    /// A key to vary and its distribution, e.g. `plant.body_mass=pct(30)`; repeatable.
    #[arg(long, value_name = "KEY=DIST")]
    pub vary: Vec<String>,
    /// Scenario overrides applied to every run (before the varied values).
    #[command(flatten)]
    pub scenario_args: ScenarioArgs,
    /// Worker threads (0: one per core; at most 1024).
    #[arg(long, value_name = "T", default_value_t = 0, value_parser = crate::cli::count_usize, allow_negative_numbers = true)]
    pub threads: usize,
    /// Run only shard k of n (k 0-based, 0 <= k < n).
    #[arg(long, value_name = "k/n", default_value = "0/1", allow_hyphen_values = true)]
    pub shard: String,
    /// Output directory (created if missing).
    #[arg(long, short, value_name = "DIR")]
    pub out: PathBuf,
    /// Skip the histograms and the settling-time ECDF.
    #[arg(long)]
    pub no_plots: bool,
    /// Output folder policy.
    #[command(flatten)]
    pub force: crate::cli::ForceArgs,
}

/// The most runs of one sweep: every run's row is kept in memory (about 0.5 kB each, and `twip
/// merge` holds the rows of all shards), and runs.csv is built whole.
pub const MAX_RUNS: u64 = 10_000_000;

/// The most worker threads.
pub const MAX_THREADS: usize = 1024;

/// Checks `--threads` (exit 2 above [`MAX_THREADS`]).
pub fn check_threads(threads: usize) -> Result<(), BadInput> {
    if threads > MAX_THREADS {
        return Err(BadInput(format!(
            "--threads {threads}: at most {MAX_THREADS} worker threads (0: one per core)"
        )));
    }
    Ok(())
}

/// A progress bar on standard error with rate and ETA, hidden unless standard error is a terminal.
/// It is the line a signal ends ([`crate::interrupt`]) until `finish_progress`.
pub fn progress_bar(total: u64, unit: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(total);
    crate::interrupt::set_progress(Some((pb.clone(), unit.to_string())));
    let template = format!("{{elapsed_precise}} {{wide_bar}} {{pos}}/{{len}} {unit}  {{rate}}  ETA {{eta}}");
    if let Ok(style) = ProgressStyle::with_template(&template) {
        let rate = |s: &ProgressState, w: &mut dyn std::fmt::Write| {
            let _ = write!(w, "{:.0}/s", s.per_sec());
        };
        pb.set_style(style.with_key("rate", rate).progress_chars("=> "));
    }
    pb
}

/// Clears the progress line (the work is done).
pub fn finish_progress(pb: &ProgressBar) {
    crate::interrupt::set_progress(None);
    pb.finish_and_clear();
}

/// Reads a scenario file's text (exit 2 if it cannot be read).
pub fn read_scenario(path: &Path) -> Result<String> {
    std::fs::read_to_string(path)
        .map_err(|e| BadInput(format!("{}: cannot read the scenario file: {e}", path.display())).into())
}

fn bad(e: SweepError) -> anyhow::Error {
    match e {
        SweepError::Threads(_) => anyhow::Error::new(e),
        other => BadInput(other.to_string()).into(),
    }
}

/// `twip sweep`.
pub fn run(a: SweepArgs) -> Result<()> {
    let shard: Shard = a.shard.parse().map_err(|e: twip_sim::study::ArgError| BadInput(e.to_string()))?;
    let vary = a
        .vary
        .iter()
        .map(|v| v.parse::<VarySpec>())
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| BadInput(e.to_string()))?;
    if a.runs > MAX_RUNS {
        return Err(BadInput(format!(
            "--runs {}: at most {MAX_RUNS} runs (10^7) per sweep, all shards together: every run's row is kept in memory, here and in `twip merge`",
            a.runs
        ))
        .into());
    }
    check_threads(a.threads)?;
    let text = read_scenario(&a.scenario)?;
    let spec = SweepSpec {
        text,
        origin: a.scenario.display().to_string(),
        overrides: a.scenario_args.overrides()?,
        vary,
        runs: a.runs,
        seed: a.seed,
        shard,
    };
    let sweep = Sweep::new(spec).map_err(bad)?;
    super::print_notes(&sweep.notes());
    let out = OutDir::prepare(&a.out, a.force.force)?;
    let range = sweep.range();
    let pb = progress_bar(range.end - range.start, "runs");
    let rows = sweep.run(a.threads, &|_, _| pb.inc(1)).map_err(bad)?;
    finish_progress(&pb);
    let summary = sweep.summary(&command_line(), &rows);
    let stage = out.path();
    write_atomic(&stage.join("runs.csv"), sweep.runs_csv(&rows).as_bytes()).context("writing runs.csv")?;
    write_summary(stage, &summary)?;
    if !a.no_plots {
        let title = a.scenario.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        super::study_plots::sweep_figures(stage, &rows, &title)?;
    }
    out.commit()?;
    print_summary(&a.out, &summary);
    Ok(())
}

/// Writes `summary.json` (pretty, with a final newline) atomically.
pub fn write_summary(dir: &Path, summary: &SweepSummary) -> Result<()> {
    let mut text = serde_json::to_string_pretty(summary)?;
    text.push('\n');
    write_atomic(&dir.join("summary.json"), text.as_bytes()).context("writing summary.json")
}

/// Prints the short report of a sweep.
pub fn print_summary(dir: &Path, s: &SweepSummary) {
    let pct = |v: f64| format!("{:.1} %", 100.0 * v);
    match s.shard {
        Some(sh) if sh.count > 1 => println!(
            "sweep:        shard {sh}, runs {} to {} of {} (seed {})",
            s.run_range[0],
            s.run_range[1].saturating_sub(1),
            s.settings.runs,
            s.settings.seed
        ),
        _ => println!("sweep:        {} runs (seed {})", s.settings.runs, s.settings.seed),
    }
    match (s.success_rate, s.success_interval_95) {
        (Some(r), Some([lo, hi])) => println!(
            "success:      {} of {} = {} (95 % Wilson interval {} to {})",
            s.successes,
            s.rows,
            pct(r),
            pct(lo),
            pct(hi)
        ),
        _ => println!("success:      no runs"),
    }
    println!("failures:     {} fell, {} did not settle, {} errors", s.fell, s.not_settled, s.errors);
    match s.metrics.get("settling_time").and_then(Option::as_ref) {
        Some(t) => println!(
            "settling:     median {:.3} s (p5 {:.3} s, p95 {:.3} s) over the successful runs",
            t.p50, t.p5, t.p95
        ),
        None => println!("settling:     no successful run"),
    }
    println!("results in:   {}", dir.display());
}
