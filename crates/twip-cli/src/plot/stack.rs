//! Stacked time-series panels on a shared time axis: the response, internals and overlay figures.

use super::draw::{self, Areas, DResult, Dash, GRID, GUIDE, PALETTE, font, line};
use super::{Figure, Kind, Meta, signals};
use anyhow::{Result, bail};
use plotters::coord::Shift;
use plotters::prelude::*;
use twip_sim::kinds::display_number;
use twip_sim::spatial::{PATH_COLUMNS, SPATIAL_COLUMNS};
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
    dash: Dash,
    /// `false`: the axis range ignores it, and it is cut to the range with its exits marked.
    fits: bool,
    /// Where it leaves the axes (for series that do not fit).
    exits: Vec<draw::Exit>,
    /// Mark the end of the series with a cross (a run that fell ends there).
    end_mark: bool,
}

#[derive(Clone, Debug)]
pub(super) struct Panel {
    ylabel: String,
    series: Vec<Series>,
    range: (f64, f64),
    /// The legend and the notes, drawn above the plotting area (off the data).
    key: draw::Key,
}

#[derive(Clone, Debug)]
pub(super) struct Stack {
    title: String,
    subtitle: String,
    xlabel: String,
    t: (f64, f64),
    panels: Vec<Panel>,
    /// Time intervals shaded in every panel (a spatial run's wheel lifting).
    spans: Vec<(f64, f64)>,
    /// Instants marked by a vertical line in every panel (the first wheel lift).
    marks: Vec<f64>,
}

/// The shading and line of [`Stack::spans`] and [`Stack::marks`] (a wheel lifting).
const MARK: RGBColor = super::turning::LIFT;

/// Pixel width of a panel's plotting area (for decimation).
fn plot_width() -> usize {
    (WIDTH - LEFT - Y_AREA - RIGHT) as usize
}

impl Panel {
    /// The height of the panel's band of the figure \[px\] (the last panel's tick labels aside).
    fn height(&self) -> u32 {
        PANEL_H + 14 + X_AREA + self.key_height()
    }

    /// The height of the key band above the plotting area (0 without a key).
    fn key_height(&self) -> u32 {
        let h = self.key.height(plot_width() as u32);
        if h == 0 { 0 } else { h + 4 }
    }
}

/// One panel being assembled: its series, caption and notes.
pub(super) struct PanelBuilder {
    ylabel: String,
    /// What the panel shows, in words (the key's caption).
    pub(super) caption: Option<String>,
    series: Vec<Series>,
    t: (f64, f64),
    /// Lines of text under the legend.
    pub(super) notes: Vec<String>,
}

impl PanelBuilder {
    /// An empty panel with this axis label over the time range `t`.
    pub(super) fn new(ylabel: impl Into<String>, t: (f64, f64)) -> Self {
        Self { ylabel: ylabel.into(), caption: None, series: Vec::new(), t, notes: Vec::new() }
    }

    /// Adds the series `(t, y)` (a legend entry when `label` is given).
    pub(super) fn add(
        &mut self,
        label: Option<&str>,
        t: &[f64],
        y: &[f64],
        color: RGBColor,
        width: u32,
        dash: Dash,
    ) {
        self.series.push(Series {
            label: label.map(str::to_string),
            segments: draw::decimate(t, y, self.t.0, self.t.1, plot_width()),
            color,
            width,
            dash,
            fits: true,
            exits: Vec::new(),
            end_mark: false,
        });
    }

    /// A horizontal line at `y` across the panel, with a legend entry.
    pub(super) fn hline(&mut self, label: &str, y: f64, color: RGBColor, dash: Dash) {
        self.hline_width(label, y, color, 1, dash);
    }

    /// [`Self::hline`] `width` pixels wide.
    pub(super) fn hline_width(&mut self, label: &str, y: f64, color: RGBColor, width: u32, dash: Dash) {
        if y.is_finite() {
            self.add(Some(label), &[self.t.0, self.t.1], &[y, y], color, width, dash);
        }
    }

    /// The finite values of the series that set the range (of all when none does).
    fn values(&self, only_fitting: bool) -> Vec<f64> {
        let any_fits = self.series.iter().any(|s| s.fits);
        self.series
            .iter()
            .filter(|s| !only_fitting || s.fits || !any_fits)
            .flat_map(|s| s.segments.iter().flatten().map(|p| p.1))
            .collect()
    }

    /// The finished panel: its range, simplified series and key.
    pub(super) fn build(mut self) -> Panel {
        let range = draw::padded_range(&self.values(true));
        let sx = plot_width() as f64 / (self.t.1 - self.t.0).max(1e-300);
        let sy = PANEL_H as f64 / (range.1 - range.0).max(1e-300);
        for s in &mut self.series {
            if !s.fits {
                let mut parts = Vec::new();
                for seg in &s.segments {
                    let (p, e) = draw::clip_y(seg, range.0, range.1);
                    parts.extend(p);
                    s.exits.extend(e);
                }
                s.segments = parts;
            }
            for seg in &mut s.segments {
                *seg = draw::simplify(seg, sx, sy, 0.25);
            }
        }
        let entries = self
            .series
            .iter()
            .filter_map(|s| {
                let label = s.label.clone()?;
                Some(draw::Entry { label, color: s.color, swatch: s.dash.swatch(), width: s.width })
            })
            .collect();
        let key = draw::Key { caption: self.caption, entries, notes: self.notes };
        Panel { range, ylabel: self.ylabel, series: self.series, key }
    }
}

/// The time axis of a run: its first and last sample (one second when they coincide).
pub(super) fn time_range(t: &[f64]) -> Result<(f64, f64)> {
    let (t0, t1) = match (t.first(), t.last()) {
        (Some(&a), Some(&b)) if a.is_finite() && b.is_finite() => (a, b),
        _ => bail!("the trajectory has no rows to plot"),
    };
    Ok(if t1 > t0 { (t0, t1) } else { (t0, t0 + 1.0) })
}

/// The named column, or an error naming it.
pub(super) fn col(tr: &Trajectory, name: &str) -> Result<Vec<f64>> {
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
    marked(meta, t, panels, Vec::new(), Vec::new())
}

/// A stacked figure whose panels all shade the time intervals `spans` and mark the instants
/// `marks` with a vertical line.
pub(super) fn marked(
    meta: &Meta,
    t: (f64, f64),
    panels: Vec<Panel>,
    spans: Vec<(f64, f64)>,
    marks: Vec<f64>,
) -> Figure {
    let header = draw::header_height(WIDTH, &meta.title, &meta.subtitle);
    let height = header + panels.iter().map(Panel::height).sum::<u32>() + (X_AREA_LAST - X_AREA) + 12;
    Figure {
        width: WIDTH,
        height,
        kind: Kind::Stack(Stack {
            title: meta.title.clone(),
            subtitle: meta.subtitle.clone(),
            xlabel: "time t [s]".into(),
            t,
            panels,
            spans,
            marks,
        }),
    }
}

/// The paper's figure layout for one run: θ (with θ_ref), θ − θ_ref, x (with x_ref and the
/// target), ẋ and τ over time. An open-loop run ([`Meta::open_loop`]) follows no reference: its x
/// panel has neither x_ref nor a target.
pub fn response(tr: &Trajectory, meta: &Meta) -> Result<Figure> {
    let t = col(tr, "t")?;
    let tr_ = time_range(&t)?;
    let (x, theta, x_dot, tau) = (col(tr, "x")?, col(tr, "theta")?, col(tr, "x_dot")?, col(tr, "tau")?);
    let theta_ref = tr.column("theta_ref");
    let x_ref = tr.column("x_ref").filter(|_| !meta.open_loop);
    let [c0, c1, ..] = PALETTE;

    let mut p = PanelBuilder::new("θ [rad]", tr_);
    let several = nonzero(&theta_ref);
    p.add(several.then_some("θ"), &t, &theta, c0, 2, Dash::Solid);
    if several {
        p.add(Some("θ_ref"), &t, theta_ref.as_deref().unwrap_or_default(), c1, 2, Dash::Dashed);
    }
    let mut panels = vec![p.build()];

    let mut p = PanelBuilder::new("θ − θ_ref [rad]", tr_);
    let err = match &theta_ref {
        Some(r) => difference(&theta, r),
        None => theta.clone(),
    };
    p.add(None, &t, &err, c0, 2, Dash::Solid);
    panels.push(p.build());

    let mut p = PanelBuilder::new("x [m]", tr_);
    let guides = x_ref.is_some() || (meta.target.is_some() && !meta.open_loop);
    p.add(guides.then_some("x"), &t, &x, c0, 2, Dash::Solid);
    if let Some(r) = &x_ref {
        p.add(Some("x_ref"), &t, r, c1, 2, Dash::Dashed);
    }
    if let Some(target) = meta.target.filter(|_| !meta.open_loop) {
        p.hline(&format!("target {}", short(target)), target, GUIDE, Dash::Dashed);
    }
    panels.push(p.build());

    let mut p = PanelBuilder::new("dx/dt [m/s]", tr_);
    p.add(None, &t, &x_dot, c0, 2, Dash::Solid);
    panels.push(p.build());

    let mut p = PanelBuilder::new("τ [N·m]", tr_);
    p.add(None, &t, &tau, c0, 2, Dash::Solid);
    panels.push(p.build());

    Ok(figure(meta, tr_, panels))
}

/// One run of an [`overlay`].
#[derive(Clone, Copy, Debug)]
pub struct OverlayRun<'a> {
    /// The legend label.
    pub label: &'a str,
    /// The controller kind: chooses the line's colour and dash ([`draw::kind_style`]), the same
    /// in every comparison whatever the order of the runs.
    pub kind: &'a str,
    /// The run.
    pub trajectory: &'a Trajectory,
    /// When it fell \[s\], if it did: it is then cut to the axes the other runs set, its exits
    /// marked with triangles and its end with a cross, and its legend entry says so.
    pub fell_at: Option<f64>,
}

/// A panel's extent counts a non-fallen run as a runaway when leaving that run out shrinks the
/// span by more than this factor: it is then cut to the others' axes too, and a note says how far
/// it went.
const RUNAWAY: f64 = 3.0;

/// Several runs in the response layout, with a legend above the data; the reference and the
/// target are those of the first run. The axes are set by the runs that did not fall (and did not
/// run away, [`RUNAWAY`]): the others are cut to them, with their exits marked, so one controller
/// that fell cannot squeeze the rest into a corner.
pub fn overlay(runs: &[OverlayRun<'_>], meta: &Meta) -> Result<Figure> {
    if runs.is_empty() {
        bail!("no runs to overlay");
    }
    let mut t_all = (f64::INFINITY, f64::NEG_INFINITY);
    let mut cols = Vec::new();
    for r in runs {
        let tr = r.trajectory;
        let t = col(tr, "t")?;
        let (a, b) = time_range(&t)?;
        t_all = (t_all.0.min(a), t_all.1.max(b));
        let theta = col(tr, "theta")?;
        let err = match tr.column("theta_ref") {
            Some(r) => difference(&theta, &r),
            None => theta.clone(),
        };
        cols.push((t, [theta, err, col(tr, "x")?, col(tr, "x_dot")?, col(tr, "tau")?]));
    }
    let names = [
        ("θ [rad]", "rad"),
        ("θ − θ_ref [rad]", "rad"),
        ("x [m]", "m"),
        ("dx/dt [m/s]", "m/s"),
        ("τ [N·m]", "N·m"),
    ];
    let mut builders: Vec<PanelBuilder> = names.iter().map(|(n, _)| PanelBuilder::new(*n, t_all)).collect();
    // Legend entries (first panel) in the order given; lines drawn in reverse, so the first run
    // (the best ranked, in a comparison) is on top.
    let mut first = Vec::new();
    for (r, (t, ys)) in runs.iter().zip(&cols).rev() {
        let (c, dash) = draw::kind_style(r.kind);
        for (b, y) in builders.iter_mut().zip(ys) {
            b.add(None, t, y, c, 2, dash);
            let s = b.series.last_mut().expect("just added");
            s.fits = r.fell_at.is_none();
            s.end_mark = r.fell_at.is_some();
        }
        let label = match r.fell_at {
            Some(tf) => format!("{}: fell at {} s", r.label, display_number(tf)),
            None => r.label.to_string(),
        };
        first.push(draw::Entry { label, color: c, swatch: dash.swatch(), width: 2 });
    }
    first.reverse();
    // Runaways: runs that did not fall but would stretch a panel's axis by more than RUNAWAY.
    for (b, (_, unit)) in builders.iter_mut().zip(names) {
        let n = b.series.len();
        let mut runaway = Vec::new();
        for i in 0..n {
            if !b.series[i].fits || b.series.iter().filter(|s| s.fits).count() < 2 {
                continue;
            }
            let span = |skip: Option<usize>| {
                let (lo, hi) = b
                    .series
                    .iter()
                    .enumerate()
                    .filter(|(k, s)| s.fits && Some(*k) != skip)
                    .flat_map(|(_, s)| s.segments.iter().flatten().map(|p| p.1))
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, c), y| (a.min(y), c.max(y)));
                (hi - lo, lo, hi)
            };
            let (all, _, _) = span(None);
            let (rest, lo, hi) = span(Some(i));
            if rest > 0.0 && all > RUNAWAY * rest {
                let ys = b.series[i].segments.iter().flatten().map(|p| p.1);
                let (mn, mx) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, c), y| (a.min(y), c.max(y)));
                let far = if mx - hi >= lo - mn { mx } else { mn };
                runaway.push((n - 1 - i, far));
            }
        }
        runaway.sort_by_key(|(k, _)| *k);
        for (k, far) in runaway {
            b.series[n - 1 - k].fits = false;
            b.notes.push(format!(
                "off the axis (cut, ▲▼ where it leaves): {} reaches {} {unit}",
                runs[k].label,
                display_number(far)
            ));
        }
    }
    if let Some(r) = runs[0].trajectory.column("x_ref").filter(|_| !meta.open_loop) {
        let t = col(runs[0].trajectory, "t")?;
        builders[2].add(Some("x_ref"), &t, &r, GUIDE, 1, Dash::Dashed);
    }
    if let Some(target) = meta.target.filter(|_| !meta.open_loop) {
        builders[2].hline(&format!("target {}", short(target)), target, GUIDE, Dash::Dotted);
    }
    let mut panels: Vec<Panel> = builders.into_iter().map(PanelBuilder::build).collect();
    panels[0].key.entries.splice(0..0, first);
    Ok(figure(meta, t_all, panels))
}

/// The controller's internal signals: every column beyond the fixed ones (and θ_ref; for a
/// spatial run also beyond its pose, wheel and path columns, which [`super::turning()`] shows),
/// grouped by [`signals::GROUPS`] into panels of one unit each (`w1..w4` together, `e_n, de_n,
/// u_n` together, `V_dot` with its bound, ...), in the order the columns appear. The title is the
/// run's; "controller internals" leads the subtitle. `None` when there is nothing beyond the
/// fixed columns.
pub fn internals(tr: &Trajectory, meta: &Meta) -> Result<Option<Figure>> {
    let t = col(tr, "t")?;
    let tr_ = time_range(&t)?;
    let columns = tr.columns();
    // A spatial run's pose, wheel and path columns are the top view's and the turning figure's.
    let spatial = super::turning::is_spatial(tr);
    let extra: Vec<&str> = columns
        .iter()
        .map(String::as_str)
        .filter(|c| !BASE_COLUMNS.contains(c))
        .filter(|c| !spatial || !(SPATIAL_COLUMNS.contains(c) || PATH_COLUMNS.contains(c)))
        .collect();
    if extra.is_empty() {
        return Ok(None);
    }
    // theta_ref is a fixed column but an internal signal of cascades: show it when it is used.
    let mut wanted: Vec<&str> = Vec::new();
    if nonzero(&tr.column("theta_ref")) {
        wanted.push("theta_ref");
    }
    wanted.extend(extra);
    let kind = meta.kind.as_deref();
    let mut done = vec![false; wanted.len()];
    let mut panels = Vec::new();
    for i in 0..wanted.len() {
        if done[i] {
            continue;
        }
        let name = wanted[i];
        let group = signals::group_of(kind, name);
        let (members, ylabel): (Vec<&str>, String) = match group {
            Some(g) => {
                let m = g.members.iter().map(|(c, _)| *c).filter(|c| wanted.contains(c)).collect();
                (m, g.axis_label())
            }
            None => (vec![name], name.to_string()),
        };
        let mut p = PanelBuilder::new(ylabel, tr_);
        p.caption = group.map(|g| g.what.to_string());
        let with_theta = name == "theta_ref";
        if with_theta {
            p.add(Some("θ"), &t, &col(tr, "theta")?, RGBColor(160, 160, 160), 1, Dash::Solid);
        }
        let several = members.len() > 1 || with_theta;
        for (k, m) in members.iter().enumerate() {
            let j = wanted.iter().position(|c| c == m).unwrap_or(i);
            done[j] = true;
            let y = col(tr, m)?;
            let dash = if *m == "V_dot_bound" { Dash::Dashed } else { Dash::Solid };
            let label = group.map_or(*m, |g| g.legend(m));
            p.add(several.then_some(label), &t, &y, PALETTE[k % PALETTE.len()], 2, dash);
        }
        panels.push(p.build());
    }
    let subtitle = if meta.subtitle.is_empty() {
        "controller internals".to_string()
    } else {
        format!("controller internals · {}", meta.subtitle)
    };
    let meta = Meta { subtitle, ..meta.clone() };
    Ok(Some(figure(&meta, tr_, panels)))
}

/// A length for a label, rounded for display (`10 m`, `0.5 m`, `1.571 m`).
fn short(v: f64) -> String {
    format!("{} m", display_number(v))
}

impl Stack {
    /// Each panel's axis range and key (for tests).
    #[cfg(test)]
    pub(super) fn panels(&self) -> Vec<((f64, f64), draw::Key)> {
        self.panels.iter().map(|p| (p.range, p.key.clone())).collect()
    }

    pub(super) fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DResult<DB, Areas> {
        let head = draw::header(root, &self.title, &self.subtitle)?;
        let (_, body) = root.split_vertically(head);
        let mut breaks = Vec::new();
        let mut y = 0;
        for p in &self.panels[..self.panels.len().saturating_sub(1)] {
            y += p.height();
            breaks.push(y);
        }
        let areas = body.split_by_breakpoints::<u32, u32, _, _>([], breaks);
        let (t0, t1) = self.t;
        let x_fmt = draw::tick_formatter(t0, t1, 11);
        let blank = |_: &f64| String::new();
        let mut drawn = Areas::default();
        for (i, (panel, area)) in self.panels.iter().zip(&areas).enumerate() {
            let last = i + 1 == self.panels.len();
            let (y0, y1) = panel.range;
            let mut chart = ChartBuilder::on(area)
                .margin_top(14 + panel.key_height())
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
            for &(a, b) in &self.spans {
                let (a, b) = (a.max(t0), b.min(t1));
                if b > a {
                    chart.draw_series(std::iter::once(Rectangle::new(
                        [(a, y0), (b, y1)],
                        MARK.mix(0.12).filled(),
                    )))?;
                }
            }
            for &m in self.marks.iter().filter(|m| (t0..=t1).contains(*m)) {
                let style = line(MARK, 1);
                chart.draw_series(DashedLineSeries::new([(m, y0), (m, y1)], 6, 4, style))?;
            }
            for s in &panel.series {
                let style = line(s.color, s.width);
                for seg in &s.segments {
                    let pts = seg.iter().copied();
                    match s.dash {
                        Dash::Solid => chart.draw_series(LineSeries::new(pts, style))?,
                        Dash::Dashed => chart.draw_series(DashedLineSeries::new(pts, 10, 6, style))?,
                        Dash::Dotted => chart.draw_series(DashedLineSeries::new(pts, 2, 5, style))?,
                    };
                }
                let fill = s.color.filled();
                // Half a triangle's width in time units: its base stays inside the frame.
                let half = 6.0 * (t1 - t0) / f64::from(chart.plotting_area().dim_in_pixel().0.max(1));
                for e in &s.exits {
                    // A triangle pointing off the axes, its tip on the frame.
                    let (at, tri) = match *e {
                        draw::Exit::Above(p) => (p, vec![(0, 0), (-5, 9), (5, 9)]),
                        draw::Exit::Below(p) => (p, vec![(0, 0), (-5, -9), (5, -9)]),
                    };
                    let at = (at.0.clamp(t0 + half, (t1 - half).max(t0 + half)), at.1);
                    chart.draw_series(std::iter::once(EmptyElement::at(at) + Polygon::new(tri, fill)))?;
                }
                let end = s.segments.last().and_then(|g| g.last()).filter(|_| s.end_mark);
                if let Some(&(t, y)) = end.filter(|p| p.1 > y0 && p.1 < y1) {
                    let half_y = 6.0 * (y1 - y0) / f64::from(chart.plotting_area().dim_in_pixel().1.max(1));
                    let at =
                        (t.clamp(t0 + half, (t1 - half).max(t0 + half)), y.max(y0 + half_y).min(y1 - half_y));
                    chart.draw_series(std::iter::once(
                        EmptyElement::at(at) + Cross::new((0, 0), 5, line(s.color, 2)),
                    ))?;
                }
            }
            // The frame: a full box, as in print.
            let r = draw::frame(root, &chart)?;
            drawn.plots.push(r);
            if !panel.key.is_empty() {
                let top = r[1] - panel.key_height() as i32 - 6;
                drawn.keys.push(panel.key.draw(root, (r[0], r[2]), top)?);
            }
        }
        Ok(drawn)
    }
}
