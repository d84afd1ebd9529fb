//! `twip merge`: joins the shard directories of one sweep.

use super::sweep::{print_summary, write_summary};
use crate::BadInput;
use crate::output::{OutDir, command_line, write_atomic};
use anyhow::{Context, Result};
use clap::Args;
use std::path::PathBuf;
use twip_sim::study::{ShardData, merge_shards};

/// Shown after `twip merge --help`.
pub const AFTER_HELP: &str = "\
Each DIR is the --out of one `twip sweep --shard k/n`. The shards must all be of one sweep (same
scenario text, --vary, --set, --runs, --seed and twip version) and every k in 0..n must be given
exactly once; otherwise nothing is written and the error names the missing or repeated shard or the
setting that differs. The merged runs.csv is byte-identical to the one an unsharded sweep writes;
summary.json is recomputed from the merged rows.

EXAMPLES:
  twip merge shards/0 shards/1 shards/2 --out out/mc
  twip merge shards/* --out out/mc";

/// `twip merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shard directories (each with runs.csv and summary.json).
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Output directory (created if missing).
    #[arg(long, short, value_name = "DIR")]
    pub out: PathBuf,
    /// Output folder policy.
    #[command(flatten)]
    pub force: crate::cli::ForceArgs,
}

/// `twip merge`.
pub fn run(a: MergeArgs) -> Result<()> {
    let mut shards = Vec::with_capacity(a.dirs.len());
    for dir in &a.dirs {
        let read = |name: &str| {
            let p = dir.join(name);
            std::fs::read_to_string(&p).map_err(|e| {
                BadInput(format!("{}: cannot read it ({e}); is this a sweep shard directory?", p.display()))
            })
        };
        shards.push(ShardData {
            dir: dir.display().to_string(),
            summary_json: read("summary.json")?,
            runs_csv: read("runs.csv")?,
        });
    }
    let merged = merge_shards(&shards, &command_line()).map_err(|e| BadInput(e.to_string()))?;
    let out = OutDir::prepare(&a.out, a.force.force)?;
    let stage = out.path();
    write_atomic(&stage.join("runs.csv"), merged.runs_csv.as_bytes()).context("writing runs.csv")?;
    write_summary(stage, &merged.summary)?;
    super::study_plots::sweep_figures(stage, &merged.rows, "merged sweep")?;
    out.commit()?;
    print_summary(&a.out, &merged.summary);
    Ok(())
}
