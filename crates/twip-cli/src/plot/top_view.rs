//! The top view of a spatial run: the world plane seen from above at one scale on both axes (X to
//! the right, Y up, metres), the path's reference dashed, the axle midpoint's track solid, the
//! robot drawn at regular times (axle, wheels and a heading arrow; light, the last one dark), the
//! start marked, and the first wheel lift marked with a red cross and its time.
//!
//! The same drawing, one frame at a time (the track so far and the robot now), is the top panel of
//! a spatial run's animation ([`Panel`]). Everything comes from the recorded columns
//! ([`twip_sim::spatial::SPATIAL_COLUMNS`], [`twip_sim::spatial::PATH_COLUMNS`]) and the summary.

use super::draw::{self, Areas, DResult, GRID, GUIDE, LEGEND_SIZE, PALETTE, font, line, nice_step};
use super::legend::{Entry, Key, Swatch};
use super::turning::{LIFT, PSI, X, X_REF, Y, Y_REF, has_path, is_spatial, lift_label};
use super::{Figure, Kind, Meta, stack};
use anyhow::Result;
use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use twip_sim::kinds::display_number;
use twip_sim::spatial::WheelLift;
use twip_sim::trajectory::Trajectory;

mod panel;
pub use panel::{Panel, Track};

/// Figure width \[px\].
const WIDTH: u32 = 1000;
/// Left margin outside the label area \[px\].
const LEFT: u32 = 12;
/// Left label area (tick labels and the axis label) \[px\].
const Y_AREA: u32 = 80;
/// Right margin \[px\].
const RIGHT: u32 = 36;
/// Bottom label area (tick labels and the axis label) \[px\].
const X_AREA: u32 = 58;
/// Smallest and largest height of the plotting area \[px\] (its width is fixed).
const PLOT_H: (u32, u32) = (420, 880);
/// Smallest half axle drawn \[px\]: a smaller robot is drawn larger than scale, and says so.
pub(super) const MIN_HALF_AXLE: f64 = 8.0;
/// Poses drawn over a run, about.
const POSES: f64 = 12.0;
/// The robot's ink (axle and wheels).
pub(super) const INK: RGBColor = RGBColor(60, 60, 60);
/// The robot at earlier times.
const PAST: RGBColor = RGBColor(165, 165, 165);
/// The start marker.
pub(super) const START: RGBColor = PALETTE[2];

/// The robot's pose at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Time \[s\].
    pub t: f64,
    /// Axle midpoint `X` \[m\].
    pub x: f64,
    /// Axle midpoint `Y` \[m\].
    pub y: f64,
    /// Heading ψ, counter-clockwise from `X` \[rad\].
    pub psi: f64,
}

/// A prepared top view.
#[derive(Clone, Debug)]
pub(super) struct TopView {
    title: String,
    subtitle: String,
    /// The axle midpoint's track, split where a value is not finite.
    actual: Vec<Vec<(f64, f64)>>,
    /// The path's reference points, if the run follows a path.
    reference: Vec<Vec<(f64, f64)>>,
    poses: Vec<Pose>,
    start: Option<(f64, f64)>,
    /// Where the first wheel lifts, and the words for it.
    lift: Option<((f64, f64), String)>,
    /// Half the drawn axle in metres (to scale, enlarged, or a fixed share of the plot).
    half_axle: f64,
    bounds: [f64; 4],
    plot: (u32, u32),
    margin: f64,
    key: Key,
}

/// `[x0, x1]` and `[y0, y1]` covering `bounds = [xmin, xmax, ymin, ymax]` on a plotting area
/// `px = (width, height)` pixels with at least `margin` pixels to spare on every side, at one
/// scale on both axes; and that scale \[px per unit\]. The data are centred; the axis with room
/// to spare gets the extra range. Empty or flat bounds get a span of 1 around their centre.
#[must_use]
pub fn equal_ranges(bounds: [f64; 4], px: (f64, f64), margin: f64) -> ((f64, f64), (f64, f64), f64) {
    let [x0, x1, y0, y1] = bounds;
    let ok = [x0, x1, y0, y1].iter().all(|v| v.is_finite()) && x1 >= x0 && y1 >= y0;
    let (cx, cy, sx, sy) =
        if ok { ((x0 + x1) / 2.0, (y0 + y1) / 2.0, x1 - x0, y1 - y0) } else { (0.0, 0.0, 0.0, 0.0) };
    let big = sx.max(sy);
    let floor = if big > 1e-9 { 1e-3 * big } else { 1.0 };
    let (sx, sy) = (sx.max(floor), sy.max(floor));
    let (w, h) = ((px.0 - 2.0 * margin).max(1.0), (px.1 - 2.0 * margin).max(1.0));
    let scale = (w / sx).min(h / sy);
    let (hx, hy) = (px.0 / scale / 2.0, px.1 / scale / 2.0);
    ((cx - hx, cx + hx), (cy - hy, cy + hy), scale)
}

/// The finite `(a, b)` points of two columns, split where either is not finite.
pub(super) fn segments(a: &[f64], b: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    for (&a, &b) in a.iter().zip(b) {
        if a.is_finite() && b.is_finite() {
            cur.push((a, b));
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// `[xmin, xmax, ymin, ymax]` of the points (infinite when there are none).
pub(super) fn extent<'a>(points: impl IntoIterator<Item = &'a (f64, f64)>) -> [f64; 4] {
    points.into_iter().fold([f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY], |b, p| {
        [b[0].min(p.0), b[1].max(p.0), b[2].min(p.1), b[3].max(p.1)]
    })
}

/// Draws the robot seen from above at pixel `c`: the axle across the heading (`half` pixels each
/// side) and a wheel at each end along the heading in `ink`, and an arrow along the heading ψ.
pub(super) fn glyph<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: (f64, f64),
    psi: f64,
    half: f64,
    ink: RGBColor,
    arrow: RGBColor,
) -> DResult<DB> {
    // Pixel rows grow downwards: the heading is (cos ψ, −sin ψ), the left side (−sin ψ, −cos ψ).
    let (s, k) = psi.sin_cos();
    let p = |a: f64, b: f64| ((c.0 + a * k - b * s).round() as i32, (c.1 - a * s - b * k).round() as i32);
    area.draw(&PathElement::new(vec![p(0.0, half), p(0.0, -half)], line(ink, 2)))?;
    let wheel = (0.45 * half).max(4.0);
    for side in [half, -half] {
        area.draw(&PathElement::new(vec![p(-wheel, side), p(wheel, side)], line(ink, 4)))?;
    }
    let len = 1.4 * half;
    let head = (0.5 * half).clamp(5.0, 10.0);
    area.draw(&PathElement::new(vec![p(0.0, 0.0), p(len - 0.5 * head, 0.0)], line(arrow, 2)))?;
    area.draw(&Polygon::new(
        vec![p(len, 0.0), p(len - head, 0.5 * head), p(len - head, -0.5 * head)],
        arrow.filled(),
    ))
}

/// Text for a length in metres at tick step `step`: as many decimals as the step needs.
pub(super) fn metres(v: f64, step: f64) -> String {
    let d = if step >= 1.0 { 0 } else { (-step.log10().floor()) as usize };
    let s = format!("{v:.d$}");
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') { "0".into() } else { s }
}

/// The robot's pose at `at`, interpolated (clamped to the run).
pub(super) fn pose_at(t: &[f64], x: &[f64], y: &[f64], psi: &[f64], at: f64) -> Pose {
    let i = |v: &[f64]| super::robot::interp(t, v, at);
    Pose { t: at, x: i(x), y: i(y), psi: i(psi) }
}

/// The top view of a spatial run (`None` for a planar one). `track_width` \[m\] draws the robot
/// to scale (larger when it would be smaller than a few pixels, and the key says how much);
/// without it the robot is drawn at a fixed share of the plot. `lift` (the summary's) marks where
/// the first wheel lifts. The title is the run's; "top view" leads the subtitle.
pub fn top_view(
    tr: &Trajectory,
    meta: &Meta,
    track_width: Option<f64>,
    lift: Option<&WheelLift>,
) -> Result<Option<Figure>> {
    if !is_spatial(tr) {
        return Ok(None);
    }
    let t = stack::col(tr, "t")?;
    stack::time_range(&t)?;
    let (x, y, psi) = (stack::col(tr, X)?, stack::col(tr, Y)?, stack::col(tr, PSI)?);
    let actual = segments(&x, &y);
    let reference =
        if has_path(tr) { segments(&stack::col(tr, X_REF)?, &stack::col(tr, Y_REF)?) } else { Vec::new() };
    let d = track_width.filter(|d| d.is_finite() && *d > 0.0);
    let mut bounds = extent(actual.iter().chain(&reference).flatten());
    if let Some(d) = d {
        // Room for the robot drawn to scale at the edges.
        bounds = [bounds[0] - 0.75 * d, bounds[1] + 0.75 * d, bounds[2] - 0.75 * d, bounds[3] + 0.75 * d];
    }
    let plot_w = WIDTH - LEFT - Y_AREA - RIGHT;
    let (sx, sy) = (bounds[1] - bounds[0], bounds[3] - bounds[2]);
    let ratio = if sx > 0.0 && sy.is_finite() { sy / sx } else { 1.0 };
    let plot_h = ((f64::from(plot_w) * ratio).round() as u32).clamp(PLOT_H.0, PLOT_H.1);
    let plot = (plot_w, plot_h);
    // The robot's size: to scale if it shows, else enlarged to MIN_HALF_AXLE; without a track
    // width, a fixed share of the plot.
    let fixed = 0.02 * f64::from(plot_w.min(plot_h));
    let margin = 1.5 * fixed.max(MIN_HALF_AXLE) + 8.0;
    let (_, _, scale) = equal_ranges(bounds, (f64::from(plot_w), f64::from(plot_h)), margin);
    let (half_axle, caption) = match d {
        Some(d) if 0.5 * d * scale >= MIN_HALF_AXLE => {
            (0.5 * d, format!("robot to scale (track width {} m); arrow: heading", display_number(d)))
        }
        Some(d) => {
            let zoom = MIN_HALF_AXLE / (0.5 * d * scale);
            (
                MIN_HALF_AXLE / scale,
                format!(
                    "robot drawn {zoom:.1}× larger than scale (track width {} m); arrow: heading",
                    display_number(d)
                ),
            )
        }
        None => (fixed / scale, "robot not to scale (the track width is not known); arrow: heading".into()),
    };
    let (t0, t1) = (t[0], t[t.len() - 1]);
    let every = nice_step((t1 - t0).max(1e-9), POSES);
    let mut poses = Vec::new();
    let mut k = 0.0;
    while t0 + k * every <= t1 + 1e-9 * every {
        poses.push(pose_at(&t, &x, &y, &psi, t0 + k * every));
        k += 1.0;
    }
    let start = actual.first().and_then(|s| s.first()).copied();
    let lift = lift.map(|l| {
        let p = pose_at(&t, &x, &y, &psi, l.t);
        ((p.x, p.y), lift_label(l))
    });
    let mut entries = Vec::new();
    if !reference.is_empty() {
        entries.push(Entry {
            label: "path (reference)".into(),
            color: GUIDE,
            swatch: Swatch::Dashed,
            width: 2,
        });
    }
    entries.push(Entry { label: "axle midpoint".into(), color: PALETTE[0], swatch: Swatch::Line, width: 2 });
    entries.push(Entry {
        label: format!("robot every {} s", display_number(every)),
        color: PAST,
        swatch: Swatch::Line,
        width: 4,
    });
    entries.push(Entry { label: "robot at the end".into(), color: INK, swatch: Swatch::Line, width: 4 });
    entries.push(Entry { label: "start".into(), color: START, swatch: Swatch::Line, width: 3 });
    let finite: Vec<f64> = psi.iter().copied().filter(|v| v.is_finite()).collect();
    let deg = |v: f64| display_number((10.0 * v.to_degrees()).round() / 10.0);
    let notes = match (finite.first(), finite.last()) {
        (Some(&a), Some(&b)) => vec![format!(
            "heading ψ {}° at the start, {}° at the end; earlier robots left out where they would overlap",
            deg(a),
            deg(b)
        )],
        _ => Vec::new(),
    };
    let key = Key { caption: Some(caption), entries, notes };
    let subtitle = if meta.subtitle.is_empty() {
        "top view".to_string()
    } else {
        format!("top view · {}", meta.subtitle)
    };
    let header = draw::header_height(WIDTH, &meta.title, &subtitle);
    let key_h = key_height(&key, plot_w);
    let height = header + 14 + key_h + plot_h + X_AREA + 12;
    let view = TopView {
        title: meta.title.clone(),
        subtitle,
        actual,
        reference,
        poses,
        start,
        lift,
        half_axle,
        bounds,
        plot,
        margin,
        key,
    };
    Ok(Some(Figure { width: WIDTH, height, kind: Kind::TopView(Box::new(view)) }))
}

/// A linear axis with the tick positions given (the top view's two axes share one step).
struct Axis {
    inner: RangedCoordf64,
    keys: Vec<f64>,
}

impl Axis {
    fn new(lo: f64, hi: f64, keys: Vec<f64>) -> Self {
        Self { inner: (lo..hi).into(), keys }
    }
}

impl Ranged for Axis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        // Grid lines at the ticks only (no light lines).
        if hint.weight().allow_light_points() { Vec::new() } else { self.keys.clone() }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

fn key_height(key: &Key, width: u32) -> u32 {
    let h = key.height(width);
    if h == 0 { 0 } else { h + 4 }
}

impl TopView {
    pub(super) fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DResult<DB, Areas> {
        let head = draw::header(root, &self.title, &self.subtitle)?;
        let (_, body) = root.split_vertically(head);
        let key_h = key_height(&self.key, self.plot.0);
        let mut builder = ChartBuilder::on(&body);
        builder
            .margin_top(14 + key_h)
            .margin_bottom(12)
            .margin_left(LEFT)
            .margin_right(RIGHT)
            .x_label_area_size(X_AREA)
            .y_label_area_size(Y_AREA);
        // The plotting area's pixels first, then ranges with one scale on both axes.
        let (pw, ph) = {
            let probe = builder.build_cartesian_2d(0.0..1.0, 0.0..1.0)?;
            let (xr, yr) = probe.plotting_area().get_pixel_range();
            (f64::from(xr.end - xr.start), f64::from(yr.end - yr.start))
        };
        let ((x0, x1), (y0, y1), scale) = equal_ranges(self.bounds, (pw, ph), self.margin);
        let step = nice_step(x1 - x0, (pw / 100.0).max(2.0));
        let keys = |lo: f64, hi: f64| -> Vec<f64> {
            let (a, b) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
            (a..=b).map(|k| k as f64 * step).collect()
        };
        let mut chart =
            builder.build_cartesian_2d(Axis::new(x0, x1, keys(x0, x1)), Axis::new(y0, y1, keys(y0, y1)))?;
        let fmt = |v: &f64| metres(*v, step);
        chart
            .configure_mesh()
            .max_light_lines(0)
            .bold_line_style(line(GRID, 1))
            .axis_style(line(BLACK, 1))
            .set_all_tick_mark_size(5)
            .label_style(font(draw::TICK_SIZE))
            .axis_desc_style(font(draw::LABEL_SIZE))
            .x_desc("X [m]")
            .y_desc("Y [m]")
            .x_label_formatter(&fmt)
            .y_label_formatter(&fmt)
            .draw()?;
        for seg in &self.reference {
            let pts = draw::simplify(seg, scale, scale, 0.25);
            chart.draw_series(DashedLineSeries::new(pts, 10, 6, line(GUIDE, 2)))?;
        }
        let px = |p: (f64, f64)| {
            let c = chart.backend_coord(&p);
            (f64::from(c.0), f64::from(c.1))
        };
        // The robot every so often, light, but not where it would overlap the one drawn before or
        // the last, which is drawn dark; the track over them.
        let half = self.half_axle * scale;
        let centres: Vec<(f64, f64)> = self.poses.iter().map(|p| px((p.x, p.y))).collect();
        let apart = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).hypot(a.1 - b.1) >= 1.2 * half;
        if let Some((&last, rest)) = centres.split_last() {
            let mut before: Option<(f64, f64)> = None;
            for (p, &c) in self.poses.iter().zip(rest) {
                if before.is_none_or(|b| apart(b, c)) && apart(c, last) {
                    glyph(root, c, p.psi, half, PAST, PAST)?;
                    before = Some(c);
                }
            }
            if let Some(p) = self.poses.last() {
                glyph(root, last, p.psi, half, INK, INK)?;
            }
        }
        for seg in &self.actual {
            let pts = draw::simplify(seg, scale, scale, 0.25);
            chart.draw_series(LineSeries::new(pts, line(PALETTE[0], 2)))?;
        }
        if let Some(s) = self.start {
            let c = chart.backend_coord(&s);
            root.draw(&Circle::new(c, 7, line(START, 3)))?;
        }
        let r = draw::frame(root, &chart)?;
        if let Some((at, label)) = &self.lift {
            let c = chart.backend_coord(at);
            root.draw(&(EmptyElement::at(c) + Cross::new((0, 0), 8, line(LIFT, 3))))?;
            // Above the cross, on the side with room, inside the frame, on a white ground.
            let w = super::text::width(LEGEND_SIZE as f64, label).ceil() as i32;
            let x = if c.0 + 10 + w <= r[2] - 6 { c.0 + 10 } else { (c.0 - 10 - w).max(r[0] + 6) };
            let y = (c.1 - 20).clamp(r[1] + 14, r[3] - 14);
            let half = LEGEND_SIZE as i32 / 2 + 3;
            root.draw(&Rectangle::new([(x - 4, y - half), (x + w + 4, y + half)], WHITE.mix(0.85).filled()))?;
            root.draw(&Text::new(
                label.clone(),
                (x, y),
                font(LEGEND_SIZE).color(&LIFT).pos(Pos::new(HPos::Left, VPos::Center)),
            ))?;
        }
        let mut areas = Areas::plots(vec![r]);
        areas.keys.push(self.key.draw(root, (r[0], r[2]), r[1] - key_h as i32 - 2)?);
        Ok(areas)
    }
}
