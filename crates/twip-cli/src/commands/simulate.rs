//! `twip simulate` and the default run.

use super::{figures, load, print_summary, run_checked, write_run};
use crate::BadInput;
use crate::cli::SimulateArgs;
use crate::output::OutDir;
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use twip_sim::Scenario;

/// `twip` with no arguments: the built-in paper scenario into `out/fig4`.
pub fn default_run() -> Result<()> {
    let sc = Scenario::default_with(&[])?;
    let dir = PathBuf::from("out/fig4");
    let out = OutDir::prepare(&dir, false)?;
    let run = run_checked(&sc)?;
    let stage = out.path();
    write_run(stage, &sc, &run, 1)?;
    figures::write_scenario(stage, &sc)?;
    let plots = figures::write_figures(stage, &sc, &run)?;
    let gif = figures::write_animation(stage, &sc, &run)?;
    super::report::write_staged(stage, &dir)?;
    let plots: Vec<PathBuf> = plots.iter().map(|p| out.shown(p)).collect();
    let gif = gif.map(|g| out.shown(&g));
    out.commit()?;
    print_summary(&dir, &run);
    figures::print_outputs(&plots, gif.as_deref(), Some(&dir.join("report.html")));
    Ok(())
}

/// `twip simulate`.
pub fn run(a: SimulateArgs) -> Result<()> {
    let sc = load(Some(&a.scenario), &a.scenario_args.overrides()?)?;
    if a.record_every == 0 {
        return Err(BadInput("--record-every must be 1 or more (1 keeps every control sample)".into()).into());
    }
    let dir = a.out.clone().unwrap_or_else(|| default_dir(&a.scenario));
    let out = OutDir::prepare(&dir, a.force.force)?;
    let run = run_checked(&sc)?;
    let stage = out.path();
    write_run(stage, &sc, &run, a.record_every).context("writing the results")?;
    figures::write_scenario(stage, &sc).context("writing the results")?;
    let plots = if a.no_plots { Vec::new() } else { figures::write_figures(stage, &sc, &run)? };
    let plots: Vec<PathBuf> = plots.iter().map(|p| out.shown(p)).collect();
    out.commit().context("writing the results")?;
    print_summary(&dir, &run);
    figures::print_outputs(&plots, None, None);
    Ok(())
}

/// `out/<scenario file stem>`.
fn default_dir(scenario: &Path) -> PathBuf {
    let stem = scenario.file_stem().and_then(|s| s.to_str()).unwrap_or("run");
    PathBuf::from("out").join(stem)
}
