//! The figures, animation and stored scenario of one run directory (used by `simulate` and the
//! default run): what to write, with which titles. The drawing itself is in `crate::plot`.

use crate::output::write_atomic;
use crate::plot::{self, Meta, robot};
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use twip_core::fuzzy::{Defuzzifier, Mamdani};
use twip_sim::spatial::{PATH_COLUMNS, SPATIAL_COLUMNS, WheelLift};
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
/// `internals.{png,svg}` into `dir`; for a spatial run (its trajectory has the columns of
/// [`twip_sim::spatial::SPATIAL_COLUMNS`]) also `top_view.{png,svg}` and `turning.{png,svg}`.
/// Returns the files written.
pub fn write_figures(dir: &Path, sc: &Scenario, run: &Run) -> Result<Vec<PathBuf>> {
    let Some(tr) = &run.trajectory else { return Ok(Vec::new()) };
    let meta = meta(sc, run);
    let mut out = Vec::new();
    out.extend(plot::response(tr, &meta)?.save_pair(dir, "response").context("the response figure")?);
    if let Some(fig) = plot::internals(tr, &meta)? {
        out.extend(fig.save_pair(dir, "internals").context("the internals figure")?);
    }
    let lift = run.summary.turning.as_ref().and_then(|s| s.wheel_lift.as_ref());
    if let Some(fig) = plot::top_view(tr, &meta, track_width(sc), lift)? {
        out.extend(fig.save_pair(dir, "top_view").context("the top view")?);
    }
    if let Some(fig) = plot::turning(tr, &meta, lift)? {
        out.extend(fig.save_pair(dir, "turning").context("the turning figure")?);
    }
    Ok(out)
}

/// The spatial robot's track width \[m\] (`None` for a planar scenario).
#[must_use]
pub fn track_width(sc: &Scenario) -> Option<f64> {
    sc.spatial.as_ref().map(|s| s.params.track_width)
}

/// The top panel of a spatial run's animation (`None` for a planar run).
#[must_use]
pub fn top_track(
    columns: impl Fn(&str) -> Option<Vec<f64>>,
    track_width: Option<f64>,
    lift: Option<WheelLift>,
) -> Option<plot::Track> {
    let [x, y, psi, ..] = SPATIAL_COLUMNS;
    let path = match (columns(PATH_COLUMNS[0]), columns(PATH_COLUMNS[1])) {
        (Some(a), Some(b)) => Some((a, b)),
        _ => None,
    };
    Some(plot::Track { x: columns(x)?, y: columns(y)?, psi: columns(psi)?, path, track_width, lift })
}

/// The frame size of an animation: the side view alone, or with a square top view beside it.
#[must_use]
pub fn animation_size(spatial: bool) -> (u32, u32) {
    if spatial { (1120, 450) } else { (800, 450) }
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
    let lift = run.summary.turning.and_then(|s| s.wheel_lift);
    a.top = top_track(|c| tr.column(c), track_width(sc), lift);
    a.size = animation_size(a.top.is_some());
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

#[cfg(test)]
mod tests {
    use super::*;
    use twip_sim::spatial::{TurningSummary, WheelLift};

    /// A fresh empty folder for one test.
    fn folder(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("twip-figures-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn names(files: &[PathBuf]) -> Vec<String> {
        files.iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect()
    }

    #[test]
    fn a_planar_run_gets_no_top_view_or_turning_figure() {
        let sc = Scenario::from_toml_str("[simulation]\nduration = 0.2\n", "test", &[]).unwrap();
        let run = twip_sim::run_scenario(&sc, true).unwrap();
        let dir = folder("planar");
        let files = names(&write_figures(&dir, &sc, &run).unwrap());
        assert_eq!(files, ["response.png", "response.svg", "internals.png", "internals.svg"]);
        let a = animation(&sc, &run).unwrap();
        assert!(a.top.is_none() && a.size == (800, 450));
        assert_eq!(track_width(&sc), None);
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_spatial_run_gets_its_top_view_turning_figure_and_report_table() {
        // A shipped spatial scenario, shortened: its figures from the simulation itself.
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/turn-90.toml");
        let sc = Scenario::from_file(&path, &["simulation.duration=3".into()]).unwrap();
        let mut run = twip_sim::run_scenario(&sc, true).unwrap();
        assert_eq!(track_width(&sc), Some(0.16));
        assert!(run.summary.turning.is_some());
        let dir = folder("turn");
        let files = names(&write_figures(&dir, &sc, &run).unwrap());
        assert!(files.contains(&"top_view.svg".to_string()) && files.contains(&"turning.png".to_string()));
        let svg = std::fs::read_to_string(dir.join("top_view.svg")).unwrap();
        assert!(svg.contains("track width 0.16 m"), "drawn with the scenario's track width");
        std::fs::remove_dir_all(&dir).ok();
        // The same scenario's files for a synthetic lap round a circular path, a wheel lifting.
        run.trajectory = Some(crate::plot::tests::spatial::circle(0.02));
        run.summary.turning = Some(TurningSummary {
            min_normal_force: -0.8,
            wheel_lift: Some(WheelLift { t: 2.5, wheel: "left" }),
            max_abs_psi_dot: 0.785,
            final_psi: 6.0,
            rms_cross_track: Some(0.0141),
            max_abs_cross_track: Some(0.02),
            rms_heading_error: Some(0.007),
        });
        let dir = folder("spatial");
        let files = names(&write_figures(&dir, &sc, &run).unwrap());
        assert_eq!(
            files,
            [
                "response.png",
                "response.svg",
                "internals.png",
                "internals.svg",
                "top_view.png",
                "top_view.svg",
                "turning.png",
                "turning.svg"
            ]
        );
        let svg = std::fs::read_to_string(dir.join("top_view.svg")).unwrap();
        assert!(svg.contains("left wheel lifts at t = 2.5 s"));
        let a = animation(&sc, &run).unwrap();
        let top = a.top.as_ref().unwrap();
        assert_eq!((top.track_width, top.lift.map(|l| l.t)), (Some(0.16), Some(2.5)));
        assert!(top.path.is_some() && a.size == (1120, 450));
        // The report: the turning table after the metrics, the figures in order.
        std::fs::write(dir.join("summary.json"), serde_json::to_string(&run.summary).unwrap()).unwrap();
        let html = super::super::report::render(&dir, &dir.join("report.html")).unwrap();
        assert!(html.contains("<section id=\"turning\"><h2>Turning</h2>"), "turning section");
        assert!(html.contains(">left wheel at t = 2.5 s<") && html.contains(">RMS cross-track error<"));
        assert!(!html.contains("<code>turning."), "no turning key in the metrics table");
        let at = |f: &str| html.find(&format!("alt=\"{f}\"")).unwrap_or_else(|| panic!("{f} not shown"));
        assert!(at("response.png") < at("internals.png"));
        assert!(at("internals.png") < at("top_view.png") && at("top_view.png") < at("turning.png"));
        std::fs::remove_dir_all(&dir).ok();
    }
}
