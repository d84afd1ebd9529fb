//! `twip compare`: one scenario, every controller, one table.

use super::{figures, write_run};
use crate::BadInput;
use crate::output::{OutDir, write_atomic};
use crate::plot::{self, Meta};
use anyhow::{Context, Result};
use clap::Args;
use serde_json::{Value, json};

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use twip_sim::metrics::Summary;
use twip_sim::scenario::closed_loop_kinds;
use twip_sim::study::ranking;
use twip_sim::{Run, Scenario, run_scenario};

/// `twip compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// The scenario file (TOML): plant, start, reference, effects; its `[controller]` table is
    /// replaced for each run by `{ kind = ... }` plus its `[controller.nominal]`.
    pub scenario: PathBuf,
    /// `all` (every closed-loop kind) or a comma-separated list of kinds.
    #[arg(long, default_value = "all", value_name = "all|KIND,KIND,...")]
    pub controllers: String,
    /// Output directory (created if missing; default `out/compare-<scenario file stem>`).
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Do not draw the per-controller figures and the overlay.
    #[arg(long)]
    pub no_plots: bool,
    /// Scenario overrides, applied to every run after the controller table is replaced.
    #[command(flatten)]
    pub scenario_args: crate::cli::ScenarioArgs,
    /// Output folder policy.
    #[command(flatten)]
    pub force: crate::cli::ForceArgs,
}

/// Help text after the options.
pub const AFTER_HELP: &str = "\
Every controller runs on the same plant, initial state, reference, disturbances and seed, and with
the same belief of the plant ([controller.nominal], which defaults to [plant]). The file's own kind
runs with the file's [controller] settings; every other kind with its own defaults (its table is
replaced by { kind = K } and the belief). --set controller.<key> applies to the listed kinds that
have that key (`twip controllers KIND` lists them) and is refused when none has it; other --set
keys apply to every run.

Writes DIR/<kind>/ (trajectory.csv, summary.json, scenario.toml, figures) for every kind,
DIR/comparison.csv and DIR/comparison.json (one row per kind, summary.json's metric names) and
DIR/comparison.png/.svg (every run overlaid), and prints a Markdown table.

Rank: runs that did not fall first; among them those that settled (last entry into |x - target|
< 1 cm) before those that did not; then by settling time, then by control energy (integral of
tau^2 dt); runs that did not settle by final position error; fallen runs last, the longest
survivor first. Every kind listed appears, fallen or not.

Examples:
  twip compare scenarios/compare-rest.toml --controllers all --out out/compare-rest
  twip compare scenarios/fig4.toml --controllers lqr,pid,takagi_sugeno --set initial.theta=0.5";

/// The metrics of a row, in table order: (summary.json key, column header).
const COLUMNS: [(&str, &str); 10] = [
    ("settling_time", "settling [s]"),
    ("overshoot", "overshoot [m]"),
    ("final_position_error", "final error [m]"),
    ("max_abs_theta", "max abs(θ) [rad]"),
    ("peak_abs_tau", "peak abs(τ) [N·m]"),
    ("rms_tau", "RMS τ [N·m]"),
    ("control_energy", "∫τ² dt [N²·m²·s]"),
    ("time_to_upright", "upright [s]"),
    ("fell", "fell"),
    ("fall_time", "fall time [s]"),
];

/// The kinds named by `--controllers`.
fn kinds(spec: &str) -> Result<Vec<&'static str>, BadInput> {
    let all = closed_loop_kinds();
    if spec.trim() == "all" {
        return Ok(all);
    }
    let mut out: Vec<&'static str> = Vec::new();
    for name in spec.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let Some(k) = all.iter().copied().find(|k| *k == name) else {
            return Err(BadInput(format!(
                "--controllers: unknown or open-loop kind `{name}`; allowed: all, {}",
                all.join(", ")
            )));
        };
        if out.contains(&k) {
            return Err(BadInput(format!("--controllers: `{name}` is listed twice")));
        }
        out.push(k);
    }
    if out.is_empty() {
        return Err(BadInput("--controllers: name at least one controller kind (or `all`)".into()));
    }
    Ok(out)
}

/// One row of comparison.json: `rank`, `controller`, then the metrics under summary.json's names.
fn row_json(rank: usize, s: &Summary) -> Value {
    let full = serde_json::to_value(s).unwrap_or(Value::Null);
    let mut row = serde_json::Map::new();
    row.insert("rank".into(), json!(rank));
    row.insert("controller".into(), json!(s.controller));
    for (k, _) in COLUMNS {
        row.insert(k.into(), full.get(k).cloned().unwrap_or(Value::Null));
    }
    row.insert("final_state".into(), full.get("final_state").cloned().unwrap_or(Value::Null));
    Value::Object(row)
}

fn csv_cell(v: &Value) -> String {
    match v {
        Value::Null => String::new(),
        Value::Number(n) => n.to_string(),
        Value::Bool(b) => b.to_string(),
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// comparison.csv: `rank,controller,<metrics>`; empty cells for "none" (not settled, no fall).
fn csv(rows: &[Value]) -> String {
    let mut out = String::from("rank,controller");
    for (k, _) in COLUMNS {
        out.push(',');
        out.push_str(k);
    }
    out.push('\n');
    for r in rows {
        let mut cells = vec![csv_cell(&r["rank"]), csv_cell(&r["controller"])];
        cells.extend(COLUMNS.iter().map(|(k, _)| csv_cell(&r[*k])));
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

fn num(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "—".to_string(), |x| format!("{x:.digits$}"))
}

/// The Markdown table printed on standard output.
#[must_use]
pub fn markdown(ranked: &[&Summary]) -> String {
    let mut out = String::from("| rank | controller |");
    for (_, h) in COLUMNS.iter().take(8) {
        let _ = write!(out, " {h} |");
    }
    out.push_str(" fell |\n| ---: | --- |");
    out.push_str(&" ---: |".repeat(8));
    out.push_str(" --- |\n");
    for (i, s) in ranked.iter().enumerate() {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {:.3e} | {} | {} |",
            i + 1,
            s.controller,
            num(s.settling_time, 3),
            num(Some(s.overshoot), 3),
            num(Some(s.final_position_error), 4),
            num(Some(s.max_abs_theta), 3),
            num(Some(s.peak_abs_tau), 3),
            num(Some(s.rms_tau), 4),
            s.control_energy,
            num(s.time_to_upright, 3),
            s.fall_time.map_or_else(|| "no".to_string(), |t| format!("**yes, at {t:.3} s**")),
        );
    }
    out
}

/// `twip compare`.
pub fn run(a: CompareArgs) -> Result<()> {
    let set = &a.scenario_args.overrides()?;
    // The file as written must be a valid scenario (errors carry its own lines and keys); the
    // overrides are for the compared kinds, so they are checked per kind below.
    let own_kind = Scenario::from_file(&a.scenario, &[])?.controller.kind();
    let kinds = kinds(&a.controllers)?;
    let sets = twip_sim::scenario::overrides_for_kinds(&kinds, set).map_err(BadInput)?;
    let scenarios = kinds
        .iter()
        .zip(&sets)
        .map(|(k, set)| Scenario::from_file_for_kind(&a.scenario, set, k))
        .collect::<Result<Vec<_>, _>>()?;
    for sc in &scenarios {
        super::print_notes(&sc.notes);
    }
    let dest = a.out.clone().unwrap_or_else(|| {
        let stem = a.scenario.file_stem().and_then(|s| s.to_str()).unwrap_or("run");
        PathBuf::from("out").join(format!("compare-{stem}"))
    });
    let out = OutDir::prepare(&dest, a.force.force)?;
    // One thread per controller; results in the order of `kinds`.
    let runs: Vec<Run> = std::thread::scope(|scope| {
        let handles: Vec<_> =
            scenarios.iter().map(|sc| scope.spawn(move || run_scenario(sc, true))).collect();
        handles
            .into_iter()
            .zip(&scenarios)
            .map(|(h, sc)| {
                let res =
                    h.join().map_err(|_| anyhow::anyhow!("the {} run panicked", sc.controller.kind()))?;
                res.map_err(|e| {
                    anyhow::Error::new(BadInput(format!(
                        "{}: controller {}: the simulation could not be completed: {e}",
                        sc.origin,
                        sc.controller.kind()
                    )))
                })
            })
            .collect::<Result<Vec<_>>>()
    })?;

    let dir = out.path();
    // Per-controller directories in parallel too (drawing the figures dominates).
    std::thread::scope(|scope| {
        let handles: Vec<_> = scenarios
            .iter()
            .zip(&runs)
            .map(|(sc, run)| {
                let sub = dir.join(sc.controller.kind());
                scope.spawn(move || -> Result<()> {
                    write_run(&sub, sc, run, 1).with_context(|| format!("writing {}", sub.display()))?;
                    figures::write_scenario(&sub, sc)?;
                    if !a.no_plots {
                        figures::write_figures(&sub, sc, run)?;
                    }
                    Ok(())
                })
            })
            .collect();
        handles
            .into_iter()
            .try_for_each(|h| h.join().map_err(|_| anyhow::anyhow!("writing a run directory panicked"))?)
    })?;

    let order = ranking(runs.iter().map(|r| &r.summary));
    let ranked: Vec<&Summary> = order.iter().map(|&i| &runs[i].summary).collect();
    let rows: Vec<Value> = ranked.iter().enumerate().map(|(i, s)| row_json(i + 1, s)).collect();
    let mut text = serde_json::to_string_pretty(&rows)?;
    text.push('\n');
    write_atomic(&dir.join("comparison.json"), text.as_bytes())?;
    write_atomic(&dir.join("comparison.csv"), csv(&rows).as_bytes())?;
    if !a.no_plots {
        write_overlay(dir, &scenarios, &runs, &order, own_kind)?;
    }
    out.commit()?;

    let name = scenarios.first().map_or_else(String::new, |s| s.name.clone());
    println!("## {name}\n");
    print!("{}", markdown(&ranked));
    println!("\nresults in: {}", dest.display());
    Ok(())
}

/// `comparison.png/.svg`: every run in the response layout, in rank order (each kind in its own
/// fixed style; runs that fell are cut to the axes of the others).
fn write_overlay(
    dir: &Path,
    scenarios: &[Scenario],
    runs: &[Run],
    order: &[usize],
    own_kind: &str,
) -> Result<()> {
    let labels: Vec<String> = order
        .iter()
        .enumerate()
        .map(|(rank, &i)| format!("{}. {}", rank + 1, scenarios.get(i).map_or("", |s| s.controller.kind())))
        .collect();
    let series: Vec<plot::OverlayRun<'_>> = order
        .iter()
        .zip(&labels)
        .filter_map(|(&i, label)| {
            let (kind, run) = (scenarios.get(i)?.controller.kind(), runs.get(i)?);
            Some(plot::OverlayRun {
                label,
                kind,
                trajectory: run.trajectory.as_ref()?,
                fell_at: run.summary.fall_time,
            })
        })
        .collect();
    let (Some(first), Some(run)) = (order.first().and_then(|&i| scenarios.get(i)), runs.first()) else {
        return Ok(());
    };
    let fell: Vec<&str> = order
        .iter()
        .filter_map(|&i| runs.get(i).filter(|r| r.summary.fell).and(scenarios.get(i)))
        .map(|s| s.controller.kind())
        .collect();
    let mut subtitle = format!(
        "{} controllers: {own_kind} with the file's settings, the others with their own defaults",
        series.len()
    );
    if !fell.is_empty() {
        subtitle.push_str(&format!(" · fell: {}", fell.join(", ")));
    }
    let meta =
        Meta { title: first.name.clone(), subtitle, target: Some(run.summary.target), ..Meta::default() };
    plot::overlay(&series, &meta)?.save_pair(dir, "comparison").context("the comparison figure")?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_are_checked() {
        assert!(kinds("all").unwrap().contains(&"robust"));
        assert!(!kinds("all").unwrap().contains(&"open_loop"));
        assert_eq!(kinds(" lqr , pid ").unwrap(), vec!["lqr", "pid"]);
        assert!(kinds("open_loop").unwrap_err().0.contains("allowed"));
        assert!(kinds("lqr,lqr").unwrap_err().0.contains("twice"));
        assert!(kinds(",").is_err());
    }
}
