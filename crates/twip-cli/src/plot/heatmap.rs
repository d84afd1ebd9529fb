//! A value grid over two axes as coloured cells, with contour lines (marching squares) and guide
//! lines: the fuzzy control surface, region-of-attraction maps.

use super::draw::{self, Areas, DResult, GUIDE, font, line};
use super::{Figure, Kind};
use anyhow::{Result, bail};
use plotters::coord::Shift;
use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{BackendCoord, DrawingErrorKind};
use twip_sim::kinds::display_number;

/// How values map to colours.
#[derive(Clone, Debug, PartialEq)]
pub enum Scale {
    /// A colour ramp with a colour bar: diverging (blue–white–red, symmetric about 0) when the
    /// values have both signs, sequential (viridis) otherwise.
    Continuous,
    /// Values are category indices `0, 1, ..` (rounded) named and coloured by these; a legend
    /// instead of a colour bar. The colours carry the emphasis: the [`OUTCOME`] colours give
    /// the good outcome a calm colour and the worst a strong one.
    Categorical(Vec<(String, RGBColor)>),
}

/// Colours of outcomes by severity, for [`Scale::Categorical`]: the aim met (light green), fell
/// short but harmless (light amber), failed (strong red: the one to see first), no result (grey).
pub const OUTCOME: [RGBColor; 4] =
    [RGBColor(178, 223, 138), RGBColor(254, 224, 144), RGBColor(202, 0, 32), RGBColor(130, 130, 130)];

/// A grid of values to draw. `values[j * xs.len() + i]` is the value at `(xs[i], ys[j])`; NaN
/// means "no data" (drawn light grey).
#[derive(Clone, Debug, PartialEq)]
pub struct Heatmap {
    /// Title.
    pub title: String,
    /// Subtitle (may be empty).
    pub subtitle: String,
    /// Horizontal axis label, with unit.
    pub x_label: String,
    /// Vertical axis label, with unit.
    pub y_label: String,
    /// What the colour means, with unit.
    pub value_label: String,
    /// Grid coordinates along x, strictly increasing.
    pub xs: Vec<f64>,
    /// Grid coordinates along y, strictly increasing.
    pub ys: Vec<f64>,
    /// The values, row by row (`ys` outer, `xs` inner).
    pub values: Vec<f64>,
    /// Colour scale.
    pub scale: Scale,
    /// Contour levels drawn as thin black lines (continuous scale only).
    pub contours: Vec<f64>,
    /// Vertical guide lines at these x (e.g. the fuzzy sets' peaks).
    pub guides_x: Vec<f64>,
    /// Horizontal guide lines at these y.
    pub guides_y: Vec<f64>,
}

#[cfg(test)]
impl Heatmap {
    /// About `k` round contour levels strictly inside the range of the finite values.
    #[must_use]
    pub fn levels(values: &[f64], k: usize) -> Vec<f64> {
        let (lo, hi) = finite_range(values);
        if !(lo < hi) {
            return Vec::new();
        }
        let step = draw::nice_step(hi - lo, (k + 1) as f64);
        let first = (lo / step).floor() as i64 + 1;
        (first..)
            .map(|i| i as f64 * step)
            .take_while(|&v| v < hi)
            .filter(|&v| v > lo)
            .map(|v| if v.abs() < 1e-9 * step { 0.0 } else { v })
            .collect()
    }
}

/// Font size of the contour labels \[px\].
const CONTOUR_LABEL: u32 = 13;

/// A bitmap drawn at a pixel position (through the backend's `blit_bitmap`).
struct Raster {
    at: (i32, i32),
    size: (u32, u32),
    rgb: Vec<u8>,
}

impl<'a> PointCollection<'a, (i32, i32)> for &'a Raster {
    type Point = &'a (i32, i32);
    type IntoIter = std::iter::Once<&'a (i32, i32)>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<DB: DrawingBackend> Drawable<DB> for Raster {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut pos: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        match pos.next() {
            Some(p) => backend.blit_bitmap(p, self.size, &self.rgb),
            None => Ok(()),
        }
    }
}

const WIDTH: u32 = 1000;
const HEIGHT_BODY: u32 = 760;

/// Prepares a heatmap figure (checks the grid's shape).
pub fn heatmap(h: Heatmap) -> Result<Figure> {
    let (n, m) = (h.xs.len(), h.ys.len());
    if n < 2 || m < 2 {
        bail!("a heatmap needs at least 2 x 2 grid points (got {n} x {m})");
    }
    if h.values.len() != n * m {
        bail!("a {n} x {m} heatmap needs {} values (got {})", n * m, h.values.len());
    }
    let increasing = |v: &[f64]| v.windows(2).all(|w| w[0] < w[1]) && v.iter().all(|x| x.is_finite());
    if !increasing(&h.xs) || !increasing(&h.ys) {
        bail!("heatmap grid coordinates must be finite and strictly increasing");
    }
    let height = draw::header_height(WIDTH, &h.title, &h.subtitle) + HEIGHT_BODY;
    Ok(Figure { width: WIDTH, height, kind: Kind::Heatmap(Box::new(h)) })
}

fn finite_range(v: &[f64]) -> (f64, f64) {
    v.iter()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)))
}

const NO_DATA: RGBColor = RGBColor(225, 225, 225);

fn lerp(a: RGBColor, b: RGBColor, s: f64) -> RGBColor {
    let f = |x: u8, y: u8| (x as f64 + (y as f64 - x as f64) * s).round().clamp(0.0, 255.0) as u8;
    RGBColor(f(a.0, b.0), f(a.1, b.1), f(a.2, b.2))
}

fn ramp(stops: &[RGBColor], s: f64) -> RGBColor {
    let s = s.clamp(0.0, 1.0) * (stops.len() - 1) as f64;
    let i = (s.floor() as usize).min(stops.len() - 2);
    lerp(stops[i], stops[i + 1], s - i as f64)
}

const RDBU: [RGBColor; 7] = [
    RGBColor(33, 102, 172),
    RGBColor(103, 169, 207),
    RGBColor(209, 229, 240),
    RGBColor(247, 247, 247),
    RGBColor(253, 219, 199),
    RGBColor(239, 138, 98),
    RGBColor(178, 24, 43),
];
const VIRIDIS: [RGBColor; 9] = [
    RGBColor(68, 1, 84),
    RGBColor(71, 45, 123),
    RGBColor(59, 82, 139),
    RGBColor(44, 114, 142),
    RGBColor(33, 145, 140),
    RGBColor(40, 174, 128),
    RGBColor(94, 201, 98),
    RGBColor(173, 220, 48),
    RGBColor(253, 231, 37),
];

/// The continuous colour map of a value range: `(lo, hi, colour of value)`.
pub(super) fn color_map(values: &[f64]) -> (f64, f64, Box<dyn Fn(f64) -> RGBColor>) {
    let (lo, hi) = finite_range(values);
    if !(lo <= hi) {
        return (0.0, 1.0, Box::new(|_| NO_DATA));
    }
    if lo < 0.0 && hi > 0.0 {
        let a = lo.abs().max(hi.abs());
        (-a, a, Box::new(move |v| ramp(&RDBU, (v + a) / (2.0 * a))))
    } else {
        let (lo, hi) = if hi > lo { (lo, hi) } else { (lo - 0.5, hi + 0.5) };
        (lo, hi, Box::new(move |v| ramp(&VIRIDIS, (v - lo) / (hi - lo))))
    }
}

/// Cell edges around grid points: midpoints, half a spacing beyond the ends.
fn edges(c: &[f64]) -> Vec<f64> {
    let n = c.len();
    let mut e = Vec::with_capacity(n + 1);
    e.push(c[0] - 0.5 * (c[1] - c[0]));
    for w in c.windows(2) {
        e.push(0.5 * (w[0] + w[1]));
    }
    e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
    e
}

/// Contour segments of `level` through the grid (marching squares, saddles split by the centre).
#[must_use]
pub fn contour_segments(xs: &[f64], ys: &[f64], v: &[f64], level: f64) -> Vec<[(f64, f64); 2]> {
    let n = xs.len();
    let mut out = Vec::new();
    let at = |i: usize, j: usize| v[j * n + i];
    // Values within rounding of the level count as on it (above): a plateau at exactly the
    // level (a fully firing rule's constant output) then has its edge as the contour, instead of
    // a dotted trail of tiny loops around values 1e-16 either side.
    let (lo, hi) = finite_range(v);
    let tol = if lo < hi { 1e-9 * (hi - lo) } else { 0.0 };
    for j in 0..ys.len().saturating_sub(1) {
        for i in 0..n.saturating_sub(1) {
            // Corners counter-clockwise from bottom-left.
            let c = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
            if c.iter().any(|x| !x.is_finite()) {
                continue;
            }
            let p = [(xs[i], ys[j]), (xs[i + 1], ys[j]), (xs[i + 1], ys[j + 1]), (xs[i], ys[j + 1])];
            let above: [bool; 4] = c.map(|x| x >= level - tol);
            // Crossing points on edges k = (corner k, corner k+1), always interpolated from the
            // edge's lower-left end, so the two cells sharing an edge give the same point to the
            // bit (and contour_lines can join their segments).
            let cross = |k: usize| {
                let (a, b) = (k, (k + 1) % 4);
                let (a, b) = if p[a] <= p[b] { (a, b) } else { (b, a) };
                let s = ((level - c[a]) / (c[b] - c[a])).clamp(0.0, 1.0);
                (p[a].0 + s * (p[b].0 - p[a].0), p[a].1 + s * (p[b].1 - p[a].1))
            };
            let ed: Vec<usize> = (0..4).filter(|&k| above[k] != above[(k + 1) % 4]).collect();
            match ed.len() {
                2 => out.push([cross(ed[0]), cross(ed[1])]),
                4 => {
                    let centre_above = c.iter().sum::<f64>() / 4.0 >= level - tol;
                    // Join the crossings so that the centre's side stays connected.
                    if centre_above == above[0] {
                        out.push([cross(0), cross(1)]);
                        out.push([cross(2), cross(3)]);
                    } else {
                        out.push([cross(3), cross(0)]);
                        out.push([cross(1), cross(2)]);
                    }
                }
                _ => {}
            }
        }
    }
    out
}

/// A polyline in data coordinates.
pub type Polyline = Vec<(f64, f64)>;

/// The contour of `level` as polylines: [`contour_segments`] joined end to end (a closed contour
/// ends where it starts), so it draws as unbroken lines.
#[must_use]
pub fn contour_lines(xs: &[f64], ys: &[f64], v: &[f64], level: f64) -> Vec<Polyline> {
    use std::collections::BTreeMap;
    let segs: Vec<[(f64, f64); 2]> =
        contour_segments(xs, ys, v, level).into_iter().filter(|s| s[0] != s[1]).collect();
    let key = |p: (f64, f64)| (p.0.to_bits(), p.1.to_bits());
    let mut at: BTreeMap<(u64, u64), Vec<usize>> = BTreeMap::new();
    for (i, s) in segs.iter().enumerate() {
        for p in s {
            at.entry(key(*p)).or_default().push(i);
        }
    }
    let mut used = vec![false; segs.len()];
    // The unused segment at `p` other than `from`, and its far end.
    let next = |p: (f64, f64), used: &[bool]| -> Option<(usize, (f64, f64))> {
        let i = *at.get(&key(p))?.iter().find(|&&i| !used[i])?;
        Some((i, if key(segs[i][0]) == key(p) { segs[i][1] } else { segs[i][0] }))
    };
    let mut lines = Vec::new();
    // Open lines first (from an end that only one segment touches), then the closed ones.
    let starts: Vec<usize> = (0..segs.len())
        .filter(|&i| segs[i].iter().any(|p| at.get(&key(*p)).is_some_and(|v| v.len() == 1)))
        .chain(0..segs.len())
        .collect();
    for i in starts {
        if used[i] {
            continue;
        }
        let s = segs[i];
        let open_end = |p: (f64, f64)| at.get(&key(p)).is_some_and(|v| v.len() == 1);
        let (first, second) = if open_end(s[1]) && !open_end(s[0]) { (s[1], s[0]) } else { (s[0], s[1]) };
        used[i] = true;
        let mut line = vec![first, second];
        let mut end = second;
        while let Some((j, far)) = next(end, &used) {
            used[j] = true;
            line.push(far);
            end = far;
        }
        lines.push(line);
    }
    lines
}

/// Where to write the value of each contour level: on its longest lines (up to two per level,
/// each at least `min_len` pixels long; one label per 400 pixels of line, at most three), each
/// at the first of a few points near its share of the line whose label box (`size(level)`
/// pixels, centred there) stays inside `area` and clear of the boxes already placed. `px` maps
/// data to pixels. Returns `(level, pixel centre)`.
pub fn label_spots(
    lines: &[(f64, Vec<Polyline>)],
    px: impl Fn((f64, f64)) -> (i32, i32),
    size: impl Fn(f64) -> (i32, i32),
    area: [i32; 4],
    min_len: f64,
) -> Vec<(f64, (i32, i32))> {
    let mut placed: Vec<[i32; 4]> = Vec::new();
    let mut spots = Vec::new();
    for (level, chains) in lines {
        let (w, h) = size(*level);
        let mut by_len: Vec<(f64, &Polyline)> = chains
            .iter()
            .map(|c| {
                let len = c
                    .windows(2)
                    .map(|s| {
                        let (a, b) = (px(s[0]), px(s[1]));
                        f64::from(a.0 - b.0).hypot(f64::from(a.1 - b.1))
                    })
                    .sum();
                (len, c)
            })
            .filter(|(len, _)| *len >= min_len)
            .collect();
        by_len.sort_by(|a, b| b.0.total_cmp(&a.0));
        for (len, chain) in by_len.into_iter().take(2) {
            let count = (len / 400.0).round().clamp(1.0, 3.0) as usize;
            for k in 0..count {
                let share = 1.0 / count as f64;
                let mid = (k as f64 + 0.5) * share;
                for f in [0.0, -0.3, 0.3, -0.45, 0.45].map(|d| mid + d * share) {
                    let (cx, cy) = px(chain[((chain.len() - 1) as f64 * f).round() as usize]);
                    let b = [cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2];
                    let inside =
                        b[0] > area[0] + 4 && b[2] < area[2] - 4 && b[1] > area[1] + 4 && b[3] < area[3] - 4;
                    let clear =
                        placed.iter().all(|o| b[2] < o[0] || b[0] > o[2] || b[3] < o[1] || b[1] > o[3]);
                    if inside && clear {
                        placed.push(b);
                        spots.push((*level, (cx, cy)));
                        break;
                    }
                }
            }
        }
    }
    spots
}

/// `(i, s)` with `c[i] + s (c[i + 1] - c[i]) = x`, `s` in `[0, 1]` (clamped at the ends).
fn locate(c: &[f64], x: f64) -> (usize, f64) {
    let n = c.len();
    if !(x > c[0]) {
        return (0, 0.0);
    }
    if x >= c[n - 1] {
        return (n - 2, 1.0);
    }
    let i = c.partition_point(|&g| g <= x).saturating_sub(1).min(n - 2);
    (i, (x - c[i]) / (c[i + 1] - c[i]))
}

impl Heatmap {
    /// The value at `(x, y)`, interpolated bilinearly between the grid points (the nearest
    /// grid point's where a neighbour has no data).
    #[must_use]
    pub fn value_at(&self, x: f64, y: f64) -> f64 {
        let n = self.xs.len();
        let ((i, sx), (j, sy)) = (locate(&self.xs, x), locate(&self.ys, y));
        let v = |a: usize, b: usize| self.values[b * n + a];
        let c = [v(i, j), v(i + 1, j), v(i, j + 1), v(i + 1, j + 1)];
        if c.iter().all(|c| c.is_finite()) {
            (1.0 - sy) * ((1.0 - sx) * c[0] + sx * c[1]) + sy * ((1.0 - sx) * c[2] + sx * c[3])
        } else {
            c[usize::from(sx >= 0.5) + 2 * usize::from(sy >= 0.5)]
        }
    }

    /// The continuous scale's colours, one pixel each, for a plotting area of `w × h` pixels
    /// covering `[x0, x1] × [y0, y1]` (RGB rows, top first): smooth at any grid size.
    pub(super) fn raster(
        &self,
        (w, h): (u32, u32),
        (x0, x1): (f64, f64),
        (y0, y1): (f64, f64),
        cmap: &dyn Fn(f64) -> RGBColor,
    ) -> Vec<u8> {
        let mut rgb = Vec::with_capacity(w as usize * h as usize * 3);
        for py in 0..h {
            let y = y1 - (f64::from(py) + 0.5) / f64::from(h) * (y1 - y0);
            for px in 0..w {
                let x = x0 + (f64::from(px) + 0.5) / f64::from(w) * (x1 - x0);
                let v = self.value_at(x, y);
                let c = if v.is_finite() { cmap(v) } else { NO_DATA };
                rgb.extend([c.0, c.1, c.2]);
            }
        }
        rgb
    }

    pub(super) fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DResult<DB, Areas> {
        let head = draw::header(root, &self.title, &self.subtitle)?;
        let (_, body) = root.split_vertically(head);
        let (bw, _) = body.dim_in_pixel();
        let side = 190;
        let (main, bar) = body.split_horizontally(bw - side);
        let ex = edges(&self.xs);
        let ey = edges(&self.ys);
        let (x0, x1) = (ex[0], ex[ex.len() - 1]);
        let (y0, y1) = (ey[0], ey[ey.len() - 1]);
        let mut chart = ChartBuilder::on(&main)
            .margin_top(10)
            .margin_bottom(14)
            .margin_left(12)
            .margin_right(24)
            .x_label_area_size(62)
            .y_label_area_size(100)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        let (xf, yf) = (draw::tick_formatter(x0, x1, 9), draw::tick_formatter(y0, y1, 9));
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(9)
            .y_labels(9)
            .axis_style(line(BLACK, 1))
            .set_all_tick_mark_size(5)
            .label_style(font(draw::TICK_SIZE))
            .axis_desc_style(font(draw::LABEL_SIZE))
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .x_label_formatter(&xf)
            .y_label_formatter(&yf)
            .draw()?;
        let n = self.xs.len();
        let (lo, hi, cmap) = color_map(&self.values);
        let color = |v: f64| -> RGBColor {
            if !v.is_finite() {
                return NO_DATA;
            }
            match &self.scale {
                Scale::Continuous => cmap(v),
                Scale::Categorical(cats) => {
                    cats.get(v.round().max(0.0) as usize).map_or(NO_DATA, |(_, c)| *c)
                }
            }
        };
        match self.scale {
            // A continuous surface is drawn smooth: one colour per pixel, interpolated.
            Scale::Continuous => {
                let (xr, yr) = chart.plotting_area().get_pixel_range();
                let size = ((xr.end - xr.start).max(1) as u32, (yr.end - yr.start).max(1) as u32);
                let rgb = self.raster(size, (x0, x1), (y0, y1), &cmap);
                root.draw(&Raster { at: (xr.start, yr.start), size, rgb })?;
            }
            // Categories are cells: each is one run's outcome.
            Scale::Categorical(_) => {
                chart.draw_series(self.values.iter().enumerate().map(|(k, &v)| {
                    let (i, j) = (k % n, k / n);
                    Rectangle::new([(ex[i], ey[j]), (ex[i + 1], ey[j + 1])], color(v).filled())
                }))?;
            }
        }
        for &g in &self.guides_x {
            chart.draw_series(DashedLineSeries::new(
                [(g, y0), (g, y1)],
                6,
                5,
                line(RGBColor(60, 60, 60), 1),
            ))?;
        }
        for &g in &self.guides_y {
            chart.draw_series(DashedLineSeries::new(
                [(x0, g), (x1, g)],
                6,
                5,
                line(RGBColor(60, 60, 60), 1),
            ))?;
        }
        let mut labels = Vec::new();
        if matches!(self.scale, Scale::Continuous) {
            let lines: Vec<(f64, Vec<Polyline>)> = self
                .contours
                .iter()
                .map(|&l| (l, contour_lines(&self.xs, &self.ys, &self.values, l)))
                .collect();
            for (_, chains) in &lines {
                chart.draw_series(chains.iter().map(|c| PathElement::new(c.clone(), line(BLACK, 1))))?;
            }
            let (xr, yr) = chart.plotting_area().get_pixel_range();
            let size = |l: f64| {
                let w = super::text::width(f64::from(CONTOUR_LABEL), &display_number(l)).ceil() as i32;
                (w + 8, CONTOUR_LABEL as i32 + 4)
            };
            let px = |p: (f64, f64)| chart.backend_coord(&p);
            labels = label_spots(&lines, px, size, [xr.start, yr.start, xr.end, yr.end], 60.0)
                .into_iter()
                .map(|(l, at)| (l, at, size(l)))
                .collect();
        }
        let area = draw::frame(root, &chart)?;
        // Each contour's value on a white patch over its line (after the frame, inside it).
        let centre = Pos::new(HPos::Center, VPos::Center);
        for (level, (cx, cy), (w, h)) in labels {
            let (a, b) = ((cx - w / 2, cy - h / 2), (cx + w / 2, cy + h / 2));
            root.draw(&Rectangle::new([a, b], WHITE.mix(0.85).filled()))?;
            root.draw(&Text::new(display_number(level), (cx, cy), font(CONTOUR_LABEL).pos(centre)))?;
        }
        let (yr_start, yr_end) = (area[1], area[3] + 1);

        // The colour bar or the category legend, aligned with the plotting area.
        let (top, bottom) = (yr_start - head as i32, yr_end - head as i32);
        let title_lines = draw::wrap(&self.value_label, draw::LABEL_SIZE, side - 20);
        let mut ty = top;
        for l in &title_lines {
            bar.draw(&Text::new(l.clone(), (10, ty), font(draw::LABEL_SIZE)))?;
            ty += draw::LABEL_SIZE as i32 + 4;
        }
        let by0 = ty + 10;
        match &self.scale {
            Scale::Continuous => {
                let (bx0, bx1) = (14, 42);
                let (by1, span) = (bottom, (bottom - by0).max(1));
                // The ramp as one bitmap (one image in SVG, not a rectangle per pixel row).
                let bw = (bx1 - bx0) as usize;
                let mut rgb = Vec::with_capacity(bw * span as usize * 3);
                for k in 0..span {
                    let c = cmap(hi - (hi - lo) * (f64::from(k) + 0.5) / f64::from(span));
                    rgb.extend(std::iter::repeat_n([c.0, c.1, c.2], bw).flatten());
                }
                bar.draw(&Raster { at: (bx0, by0), size: (bw as u32, span as u32), rgb })?;
                bar.draw(&Rectangle::new([(bx0, by0), (bx1, by1)], line(BLACK, 1)))?;
                let y_of = |v: f64| by0 + ((hi - v) / (hi - lo) * span as f64).round() as i32;
                let fmt = draw::tick_formatter(lo, hi, 9);
                for v in draw::ticks(lo, hi, 9) {
                    let y = y_of(v);
                    bar.draw(&PathElement::new(vec![(bx1, y), (bx1 + 5, y)], line(BLACK, 1)))?;
                    bar.draw(&Text::new(
                        fmt(&v),
                        (bx1 + 9, y),
                        font(draw::TICK_SIZE).pos(Pos::new(HPos::Left, VPos::Center)),
                    ))?;
                }
                for &level in &self.contours {
                    if level > lo && level < hi {
                        let y = y_of(level);
                        bar.draw(&PathElement::new(vec![(bx0, y), (bx1, y)], line(BLACK, 1)))?;
                    }
                }
            }
            Scale::Categorical(names) => {
                let mut y = by0;
                for (name, c) in names {
                    bar.draw(&Rectangle::new([(14, y), (38, y + 20)], c.filled()))?;
                    bar.draw(&Rectangle::new([(14, y), (38, y + 20)], line(GUIDE, 1)))?;
                    // A long name wraps within the side column.
                    for l in draw::wrap(name, draw::LEGEND_SIZE, side - 56) {
                        bar.draw(&Text::new(
                            l,
                            (46, y + 10),
                            font(draw::LEGEND_SIZE).pos(Pos::new(HPos::Left, VPos::Center)),
                        ))?;
                        y += draw::LEGEND_SIZE as i32 + 4;
                    }
                    y += 30 - (draw::LEGEND_SIZE as i32 + 4);
                }
                if self.values.iter().any(|v| !v.is_finite()) {
                    bar.draw(&Rectangle::new([(14, y), (38, y + 20)], NO_DATA.filled()))?;
                    bar.draw(&Text::new(
                        "no data",
                        (46, y + 10),
                        font(draw::LEGEND_SIZE).pos(Pos::new(HPos::Left, VPos::Center)),
                    ))?;
                }
            }
        }
        Ok(Areas::plots(vec![area]))
    }
}
