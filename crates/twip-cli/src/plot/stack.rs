//! Stacked time-series panels on a shared time axis: the response, internals and overlay figures.

use super::draw::{self, Areas, DResult, GRID, GUIDE, PALETTE, font, line};
use super::{Figure, Kind, Meta};
use anyhow::{Result, bail};
use plotters::coord::Shift;
use plotters::prelude::*;
use twip_sim::trajectory::Trajectory;

/// Figure width \[px\].
const WIDTH: u32 = 1200;
/// Left label area (tick labels and the rotated axis label) \[px\].
const Y_AREA: u32 = 105;
/// Right margin \[px\].
const RIGHT: u32 = 36;
/// Left margin outside the label area \[px\].
const LEFT: u32 = 12;
/// Bottom label area of the last panel (tick labels and the time label) \[px\].
const X_AREA_LAST: u32 = 58;
/// Bottom label area of the other panels (tick marks only) \[px\].
const X_AREA: u32 = 10;
/// Height of one panel's plotting area, roughly \[px\].
const PANEL_H: u32 = 232;

/// The columns every trajectory has; the rest are controller internals.
pub const BASE_COLUMNS: [&str; 8] = ["t", "x", "theta", "x_dot", "theta_dot", "tau", "x_ref", "theta_ref"];

#[derive(Clone, Debug)]
pub(super) struct Series {
    label: Option<String>,
    segments: Vec<Vec<(f64, f64)>>,
    color: RGBColor,
    width: u32,
    dashed: bool,
}

#[derive(Clone, Debug)]
pub(super) struct Panel {
    ylabel: String,
    series: Vec<Series>,
    range: (f64, f64),
    /// The legend and where it goes (off the curves).
    legend: Option<(draw::Corner, Vec<draw::Entry>)>,
}

#[derive(Clone, Debug)]
pub(super) struct Stack {
    title: String,
    subtitle: String,
    xlabel: String,
    t: (f64, f64),
    panels: Vec<Panel>,
}

/// Pixel width of a panel's plotting area (for decimation).
fn plot_width() -> usize {
    (WIDTH - LEFT - Y_AREA - RIGHT) as usize
}

struct PanelBuilder {
    ylabel: String,
    series: Vec<Series>,
    values: Vec<f64>,
    t: (f64, f64),
}

impl PanelBuilder {
    fn new(ylabel: impl Into<String>, t: (f64, f64)) -> Self {
        Self { ylabel: ylabel.into(), series: Vec::new(), values: Vec::new(), t }
    }

    fn add(&mut self, label: Option<&str>, t: &[f64], y: &[f64], color: RGBColor, width: u32, dashed: bool) {
        self.values.extend(y.iter().copied().filter(|v| v.is_finite()));
        self.series.push(Series {
            label: label.map(str::to_string),
            segments: draw::decimate(t, y, self.t.0, self.t.1, plot_width()),
            color,
            width,
            dashed,
        });
    }

    fn hline(&mut self, label: &str, y: f64, color: RGBColor) {
        if y.is_finite() {
            self.add(Some(label), &[self.t.0, self.t.1], &[y, y], color, 1, true);
        }
    }

    fn build(mut self) -> Panel {
        let mut range = draw::padded_range(&self.values);
        let sx = plot_width() as f64 / (self.t.1 - self.t.0).max(1e-300);
        let sy = PANEL_H as f64 / (range.1 - range.0).max(1e-300);
        let mut occupied = Vec::new();
        for s in &mut self.series {
            for seg in &s.segments {
                occupied.extend(seg.iter().step_by(3).copied());
            }
        }
        for s in &mut self.series {
            for seg in &mut s.segments {
                *seg = draw::simplify(seg, sx, sy, 0.25);
            }
        }
        let entries: Vec<draw::Entry> = self
            .series
            .iter()
            .filter_map(|s| {
                let swatch = if s.dashed { draw::Swatch::Dashed } else { draw::Swatch::Line };
                s.label.as_ref().map(|l| draw::Entry { label: l.clone(), color: s.color, swatch })
            })
            .collect();
        let legend = (!entries.is_empty()).then(|| {
            let (lw, lh) = draw::legend_size(&entries);
            let fw = f64::from(lw + 14) / plot_width() as f64;
            let fh = (f64::from(lh + 14) / f64::from(PANEL_H)).min(0.6);
            let (corner, covered) = draw::legend_corner(&occupied, self.t, range, fw, fh);
            if covered == 0 {
                return (corner, entries);
            }
            // Every corner would hide data: make room above the curves, as printed figures do.
            range.1 += (range.1 - range.0) * fh / (1.0 - fh);
            (draw::Corner::UpperRight, entries)
        });
        Panel { range, ylabel: self.ylabel, series: self.series, legend }
    }
}

fn time_range(t: &[f64]) -> Result<(f64, f64)> {
    let (t0, t1) = match (t.first(), t.last()) {
        (Some(&a), Some(&b)) if a.is_finite() && b.is_finite() => (a, b),
        _ => bail!("the trajectory has no rows to plot"),
    };
    Ok(if t1 > t0 { (t0, t1) } else { (t0, t0 + 1.0) })
}

fn col(tr: &Trajectory, name: &str) -> Result<Vec<f64>> {
    tr.column(name).ok_or_else(|| anyhow::anyhow!("the trajectory has no column `{name}`"))
}

/// True when the column is present and not identically zero.
fn nonzero(v: &Option<Vec<f64>>) -> bool {
    v.as_ref().is_some_and(|v| v.iter().any(|&y| y != 0.0))
}

fn difference(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(a, b)| a - b).collect()
}

fn figure(meta: &Meta, t: (f64, f64), panels: Vec<Panel>) -> Figure {
    let n = panels.len() as u32;
    let header = draw::header_height(WIDTH, &meta.title, &meta.subtitle);
    let height = header + n * (PANEL_H + 14 + X_AREA) + (X_AREA_LAST - X_AREA) + 12;
    Figure {
        width: WIDTH,
        height,
        kind: Kind::Stack(Stack {
            title: meta.title.clone(),
            subtitle: meta.subtitle.clone(),
            xlabel: "time t [s]".into(),
            t,
            panels,
        }),
    }
}

/// The paper's figure layout for one run: θ (with θ_ref), θ − θ_ref, x (with x_ref and the
/// target), ẋ and τ over time.
pub fn response(tr: &Trajectory, meta: &Meta) -> Result<Figure> {
    let t = col(tr, "t")?;
    let tr_ = time_range(&t)?;
    let (x, theta, x_dot, tau) = (col(tr, "x")?, col(tr, "theta")?, col(tr, "x_dot")?, col(tr, "tau")?);
    let theta_ref = tr.column("theta_ref");
    let x_ref = tr.column("x_ref");
    let [c0, c1, ..] = PALETTE;

    let mut p = PanelBuilder::new("θ [rad]", tr_);
    p.add(Some("θ"), &t, &theta, c0, 2, false);
    if nonzero(&theta_ref) {
        p.add(Some("θ_ref"), &t, theta_ref.as_deref().unwrap_or_default(), c1, 2, true);
    }
    let mut panels = vec![p.build()];

    let mut p = PanelBuilder::new("θ − θ_ref [rad]", tr_);
    let err = match &theta_ref {
        Some(r) => difference(&theta, r),
        None => theta.clone(),
    };
    p.add(None, &t, &err, c0, 2, false);
    panels.push(p.build());

    let mut p = PanelBuilder::new("x [m]", tr_);
    p.add(Some("x"), &t, &x, c0, 2, false);
    if let Some(r) = &x_ref {
        p.add(Some("x_ref"), &t, r, c1, 2, true);
    }
    if let Some(target) = meta.target {
        p.hline(&format!("target {}", short(target)), target, GUIDE);
    }
    panels.push(p.build());

    let mut p = PanelBuilder::new("dx/dt [m/s]", tr_);
    p.add(None, &t, &x_dot, c0, 2, false);
    panels.push(p.build());

    let mut p = PanelBuilder::new("τ [N·m]", tr_);
    p.add(None, &t, &tau, c0, 2, false);
    panels.push(p.build());

    Ok(figure(meta, tr_, panels))
}

/// Several runs in the response layout, one colour per run, with a legend; the reference and the
/// target are those of the first run.
pub fn overlay(runs: &[(&str, &Trajectory)], meta: &Meta) -> Result<Figure> {
    if runs.is_empty() {
        bail!("no runs to overlay");
    }
    let mut t_all = (f64::INFINITY, f64::NEG_INFINITY);
    let mut cols = Vec::new();
    for (label, tr) in runs {
        let t = col(tr, "t")?;
        let (a, b) = time_range(&t)?;
        t_all = (t_all.0.min(a), t_all.1.max(b));
        let theta = col(tr, "theta")?;
        let err = match tr.column("theta_ref") {
            Some(r) => difference(&theta, &r),
            None => theta.clone(),
        };
        cols.push((*label, t, theta, err, col(tr, "x")?, col(tr, "x_dot")?, col(tr, "tau")?));
    }
    let color = |i: usize| PALETTE[i % PALETTE.len()];
    let names = ["θ [rad]", "θ − θ_ref [rad]", "x [m]", "dx/dt [m/s]", "τ [N·m]"];
    let mut builders: Vec<PanelBuilder> = names.iter().map(|n| PanelBuilder::new(*n, t_all)).collect();
    for (i, (label, t, theta, err, x, x_dot, tau)) in cols.iter().enumerate() {
        let c = color(i);
        builders[0].add(Some(label), t, theta, c, 2, false);
        builders[1].add(None, t, err, c, 2, false);
        builders[2].add(None, t, x, c, 2, false);
        builders[3].add(None, t, x_dot, c, 2, false);
        builders[4].add(None, t, tau, c, 2, false);
    }
    if let Some(r) = runs[0].1.column("x_ref") {
        let t = col(runs[0].1, "t")?;
        builders[2].add(Some("x_ref"), &t, &r, GUIDE, 1, true);
    }
    if let Some(target) = meta.target {
        builders[2].hline(&format!("target {}", short(target)), target, RGBColor(0, 0, 0));
    }
    Ok(figure(meta, t_all, builders.into_iter().map(PanelBuilder::build).collect()))
}

/// The groups of internal signals drawn in one panel each, with their axis labels.
const GROUPS: &[(&[&str], &str)] = &[
    (&["theta_ref"], "θ_ref [rad]"),
    (&["y_tilde"], "ỹ = x + h0 θ − x_ref [m]"),
    (&["sigma"], "σ [m/s]"),
    (&["sigma_x", "sigma_theta"], "σ [m/s, rad/s]"),
    (&["w"], "w [m²/s³]"),
    (&["w_norm"], "‖w‖"),
    (&["rho_hat", "u"], "ρ_hat, u [kg]"),
    (&["force"], "F [N]"),
    (&["f_x", "f_theta"], "generalized force [N, N·m]"),
    (&["pi1_hat"], "π1_hat [kg]"),
    (&["pi4_hat"], "π4_hat"),
    (&["e_n", "de_n", "u_n"], "normalized fuzzy I/O"),
    (&["w1", "w2", "w3", "w4"], "firing strengths"),
    (&["V"], "V [J]"),
    (&["V_dot", "V_dot_bound"], "dV/dt [W]"),
    (&["x_norm"], "‖x‖ of the error state"),
];

/// The controller's internal signals: every column beyond the fixed ones (and θ_ref), grouped
/// (`w1..w4` together, `e_n, de_n, u_n` together, `V_dot` with its bound, ...), one panel per
/// group in the order the columns appear. `None` when there is nothing beyond the fixed columns.
pub fn internals(tr: &Trajectory, meta: &Meta) -> Result<Option<Figure>> {
    let t = col(tr, "t")?;
    let tr_ = time_range(&t)?;
    let columns = tr.columns();
    let extra: Vec<&str> = columns.iter().map(String::as_str).filter(|c| !BASE_COLUMNS.contains(c)).collect();
    if extra.is_empty() {
        return Ok(None);
    }
    // theta_ref is a fixed column but an internal signal of cascades: show it when it is used.
    let mut wanted: Vec<&str> = Vec::new();
    if nonzero(&tr.column("theta_ref")) {
        wanted.push("theta_ref");
    }
    wanted.extend(extra);
    let mut done = vec![false; wanted.len()];
    let mut panels = Vec::new();
    for i in 0..wanted.len() {
        if done[i] {
            continue;
        }
        let name = wanted[i];
        let (members, ylabel): (Vec<&str>, String) = match GROUPS.iter().find(|(m, _)| m.contains(&name)) {
            Some((m, label)) => {
                (m.iter().copied().filter(|c| wanted.contains(c)).collect(), (*label).to_string())
            }
            None => (vec![name], name.to_string()),
        };
        let mut p = PanelBuilder::new(ylabel, tr_);
        let with_theta = name == "theta_ref";
        if with_theta {
            p.add(Some("θ"), &t, &col(tr, "theta")?, RGBColor(160, 160, 160), 1, false);
        }
        let several = members.len() > 1 || with_theta;
        for (k, m) in members.iter().enumerate() {
            let j = wanted.iter().position(|c| c == m).unwrap_or(i);
            done[j] = true;
            let y = col(tr, m)?;
            let dashed = *m == "V_dot_bound";
            p.add(several.then_some(display_name(m)), &t, &y, PALETTE[k % PALETTE.len()], 2, dashed);
        }
        panels.push(p.build());
    }
    let meta = Meta { title: format!("{}: controller internals", meta.title), ..meta.clone() };
    Ok(Some(figure(&meta, tr_, panels)))
}

/// The legend name of a column.
fn display_name(c: &str) -> &str {
    match c {
        "theta_ref" => "θ_ref",
        "rho_hat" => "ρ_hat",
        "sigma_x" => "σ_x",
        "sigma_theta" => "σ_θ",
        "f_x" => "F_x",
        "f_theta" => "F_θ",
        "V_dot" => "dV/dt",
        "V_dot_bound" => "bound (eq 2.15)",
        other => other,
    }
}

/// A number as short as it can be written (`10`, `0.5`, `1.25`).
fn short(v: f64) -> String {
    let s = format!("{v}");
    if s.len() > 8 { format!("{v:.4}") } else { s }.trim_end_matches('.').to_string() + " m"
}

impl Stack {
    pub(super) fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DResult<DB, Areas> {
        let head = draw::header(root, &self.title, &self.subtitle)?;
        let (_, body) = root.split_vertically(head);
        let (_, h) = body.dim_in_pixel();
        let n = self.panels.len() as u32;
        let extra = X_AREA_LAST - X_AREA;
        let each = (h.saturating_sub(extra + 12)) / n.max(1);
        let breaks: Vec<u32> = (1..n).map(|i| i * each).collect();
        let areas = body.split_by_breakpoints::<u32, u32, _, _>([], breaks);
        let (t0, t1) = self.t;
        let x_fmt = draw::tick_formatter(t0, t1, 11);
        let blank = |_: &f64| String::new();
        let mut drawn_areas = Areas::new();
        for (i, (panel, area)) in self.panels.iter().zip(&areas).enumerate() {
            let last = i + 1 == self.panels.len();
            let (y0, y1) = panel.range;
            let mut chart = ChartBuilder::on(area)
                .margin_top(14)
                .margin_bottom(if last { 12 } else { 0 })
                .margin_left(LEFT)
                .margin_right(RIGHT)
                .x_label_area_size(if last { X_AREA_LAST } else { X_AREA })
                .y_label_area_size(Y_AREA)
                .build_cartesian_2d(t0..t1, y0..y1)?;
            let y_fmt = draw::tick_formatter(y0, y1, 6);
            let mut mesh = chart.configure_mesh();
            mesh.x_labels(11)
                .y_labels(6)
                .max_light_lines(0)
                .bold_line_style(line(GRID, 1))
                .axis_style(line(BLACK, 1))
                .set_all_tick_mark_size(5)
                .label_style(font(draw::TICK_SIZE))
                .axis_desc_style(font(draw::LABEL_SIZE))
                .y_desc(panel.ylabel.as_str())
                .y_label_formatter(&y_fmt);
            if last {
                mesh.x_desc(self.xlabel.as_str()).x_label_formatter(&x_fmt);
            } else {
                mesh.x_label_formatter(&blank);
            }
            mesh.draw()?;
            for s in &panel.series {
                let style = line(s.color, s.width);
                for seg in &s.segments {
                    if s.dashed {
                        chart.draw_series(DashedLineSeries::new(seg.iter().copied(), 10, 6, style))?;
                    } else {
                        chart.draw_series(LineSeries::new(seg.iter().copied(), style))?;
                    }
                }
            }
            // The frame: a full box, as in print.
            let r = draw::frame(root, &chart)?;
            drawn_areas.push(r);
            if let Some((corner, entries)) = &panel.legend {
                draw::legend(root, r, *corner, entries)?;
            }
        }
        Ok(drawn_areas)
    }
}
