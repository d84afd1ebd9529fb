//! The figures, animation and stored scenario of one run directory (used by `simulate` and the
//! default run): what to write, with which titles. The drawing itself is in `crate::plot`.

use crate::output::write_atomic;
use crate::plot::{self, Meta, robot};
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use twip_core::fuzzy::{Defuzzifier, Mamdani};
use twip_sim::{Run, Scenario};

/// One line of the controller's settings (from the kind's registry entry) and the plant's
/// parameters.
#[must_use]
pub fn subtitle(sc: &Scenario) -> String {
    let mut parts = vec![sc.controller.subtitle()];
    let (p, n) = (&sc.params, twip_sim::kinds::display_number);
    parts.push(format!(
        "plant Mp = {} kg, Jp = {} kg·m², Mw = {} kg, l = {} m, r = {} m",
        n(p.body_mass),
        n(p.body_inertia),
        n(p.wheel_mass),
        n(p.com_distance),
        n(p.wheel_radius)
    ));
    if !sc.overrides.is_empty() {
        parts.push(format!("--set {}", sc.overrides.join(" --set ")));
    }
    parts.join(" · ")
}

/// The figures' metadata for a run (an open-loop run has no position target to draw).
#[must_use]
pub fn meta(sc: &Scenario, run: &Run) -> Meta {
    let mut subtitle = subtitle(sc);
    if let Some(t) = run.summary.fall_time {
        subtitle.push_str(&format!(" · FELL at t = {t:.3} s"));
    }
    let kind = sc.controller.kind();
    let open_loop = !super::outcome::closes_loop(kind);
    Meta {
        title: sc.name.clone(),
        subtitle,
        target: (!open_loop).then_some(run.summary.target),
        kind: Some(kind.to_string()),
        open_loop,
    }
}

/// Writes `dir/scenario.toml`: the scenario file as read, with the `--set` overrides as comments.
pub fn write_scenario(dir: &Path, sc: &Scenario) -> Result<PathBuf> {
    let mut text = String::new();
    text.push_str(&format!("{}, from {}.\n", crate::output::SCENARIO_COPY, sc.origin));
    if !sc.overrides.is_empty() {
        text.push_str("# Applied on top with --set:\n");
        for o in &sc.overrides {
            text.push_str(&format!("#   {o}\n"));
        }
    }
    text.push_str(&sc.text);
    if !text.ends_with('\n') {
        text.push('\n');
    }
    let path = dir.join("scenario.toml");
    write_atomic(&path, text.as_bytes())?;
    Ok(path)
}

/// Writes `response.{png,svg}` and, when the controller reports internal signals,
/// `internals.{png,svg}` into `dir`; returns the files written.
pub fn write_figures(dir: &Path, sc: &Scenario, run: &Run) -> Result<Vec<PathBuf>> {
    let Some(tr) = &run.trajectory else { return Ok(Vec::new()) };
    let meta = meta(sc, run);
    let mut out = Vec::new();
    out.extend(plot::response(tr, &meta)?.save_pair(dir, "response").context("the response figure")?);
    if let Some(fig) = plot::internals(tr, &meta)? {
        out.extend(fig.save_pair(dir, "internals").context("the internals figure")?);
    }
    Ok(out)
}

/// The animation of a run with the scenario's geometry.
#[must_use]
pub fn animation(sc: &Scenario, run: &Run) -> Option<robot::Animation> {
    let tr = run.trajectory.as_ref()?;
    let mut a = robot::Animation::new(tr.column("t")?, tr.column("x")?, tr.column("theta")?);
    // An open-loop run follows no reference and has no target.
    let closed = super::outcome::closes_loop(sc.controller.kind());
    a.x_ref = tr.column("x_ref").filter(|_| closed);
    a.target = closed.then_some(run.summary.target);
    a.wheel_radius = sc.params.wheel_radius;
    a.com_distance = sc.params.com_distance;
    a.title = sc.name.clone();
    Some(a)
}

/// Writes `dir/robot.gif` (real time, 25 fps); returns its path (`None` without a trajectory).
pub fn write_animation(dir: &Path, sc: &Scenario, run: &Run) -> Result<Option<PathBuf>> {
    let Some(a) = animation(sc, run) else { return Ok(None) };
    let path = dir.join("robot.gif");
    write_atomic(&path, &robot::gif(&a)?).context("writing the animation")?;
    Ok(Some(path))
}

/// Prints where the figures, the animation and the report went.
pub fn print_outputs(plots: &[PathBuf], gif: Option<&Path>, report: Option<&Path>) {
    let pngs: Vec<String> = plots
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .map(|p| p.display().to_string())
        .collect();
    if !pngs.is_empty() {
        println!("figures:      {} (and .svg)", pngs.join(", "));
    }
    if let Some(g) = gif {
        println!("animation:    {}", g.display());
    }
    if let Some(r) = report {
        println!("report:       {} (self-contained; open it in a browser)", r.display());
    }
}

/// Grid points per axis the surface figure is evaluated on at least (about two pixels per point):
/// the figure shows the surface itself, however coarse the CSV's grid.
const SURFACE_PLOT_GRID: usize = 301;

/// The Table 1 control surface `u_n(e_n, de_n)` over `[-1, 1]²` as a heatmap with labelled
/// contours, the rule grid (the sets' peaks at 0, ±0.5, ±1) drawn as thin dashed lines. It is
/// evaluated on `max(n, 301)` points per axis (the CSV keeps its `n × n` grid) and shaded smoothly.
pub fn fuzzy_surface(n: usize, d: Defuzzifier, method: &str) -> Result<plot::Figure> {
    let n = n.max(SURFACE_PLOT_GRID);
    let engine = Mamdani::<f64, 5>::table1();
    let at = |i: usize| -1.0 + 2.0 * i as f64 / (n - 1) as f64;
    let xs: Vec<f64> = (0..n).map(at).collect();
    let values: Vec<f64> = xs
        .iter()
        .flat_map(|&de| xs.iter().map(move |&e| (e, de)))
        .map(|(e, de)| engine.evaluate(e, de, d))
        .collect();
    let rules = vec![-1.0, -0.5, 0.0, 0.5, 1.0];
    plot::heatmap(plot::Heatmap {
        title: "Table 1 fuzzy control surface".into(),
        subtitle: format!(
            "Mamdani, five sets per input, {method} defuzzification, evaluated on {n} × {n} points · dashed: the rule grid (set peaks) · contours every 0.2, labelled"
        ),
        x_label: "tilt error e_n (normalized)".into(),
        y_label: "tilt-rate error de_n (normalized)".into(),
        value_label: "output u_n (normalized)".into(),
        contours: contour_levels(&values),
        xs: xs.clone(),
        ys: xs,
        values,
        scale: plot::Scale::Continuous,
        guides_x: rules.clone(),
        guides_y: rules,
    })
}

/// Contours every 0.2 inside the surface's range.
fn contour_levels(values: &[f64]) -> Vec<f64> {
    let (lo, hi) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    (-9..=9)
        .map(|k| k as f64 * 0.2)
        .map(|v| if v.abs() < 1e-12 { 0.0 } else { v })
        .filter(|&v| v > lo && v < hi)
        .collect()
}
