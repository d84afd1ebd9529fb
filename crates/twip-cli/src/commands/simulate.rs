//! `twip simulate` and the default run.

use super::{figures, load, print_summary, run_checked, write_run};
use crate::cli::SimulateArgs;
use anyhow::{Context, Result};
use std::path::PathBuf;
use twip_sim::Scenario;

/// `twip` with no arguments: the built-in paper scenario into `out/fig4`.
pub fn default_run() -> Result<()> {
    let sc = Scenario::default_with(&[])?;
    let run = run_checked(&sc)?;
    let dir = PathBuf::from("out/fig4");
    write_run(&dir, &sc, &run)?;
    figures::write_scenario(&dir, &sc)?;
    let plots = figures::write_figures(&dir, &sc, &run)?;
    let gif = figures::write_animation(&dir, &sc, &run)?;
    let report = super::report::write(&dir, &dir.join("report.html"))?;
    print_summary(&dir, &run);
    figures::print_outputs(&plots, gif.as_deref(), Some(&report));
    Ok(())
}

/// `twip simulate`.
pub fn run(a: SimulateArgs) -> Result<()> {
    let sc = load(Some(&a.scenario), &a.scenario_args.set)?;
    let run = run_checked(&sc)?;
    let dir = a.out.unwrap_or_else(|| {
        let stem = a.scenario.file_stem().and_then(|s| s.to_str()).unwrap_or("run");
        PathBuf::from("out").join(stem)
    });
    write_run(&dir, &sc, &run).context("writing the results")?;
    figures::write_scenario(&dir, &sc).context("writing the results")?;
    let plots = if a.no_plots { Vec::new() } else { figures::write_figures(&dir, &sc, &run)? };
    print_summary(&dir, &run);
    figures::print_outputs(&plots, None, None);
    Ok(())
}
