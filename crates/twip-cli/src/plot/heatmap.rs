//! A value grid over two axes as coloured cells, with contour lines (marching squares) and guide
//! lines: the fuzzy control surface, region-of-attraction maps.

use super::draw::{self, Areas, DResult, GUIDE, font, line};
use super::{Figure, Kind};
use anyhow::{Result, bail};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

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
fn color_map(values: &[f64]) -> (f64, f64, Box<dyn Fn(f64) -> RGBColor>) {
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
    for j in 0..ys.len().saturating_sub(1) {
        for i in 0..n.saturating_sub(1) {
            // Corners counter-clockwise from bottom-left.
            let c = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
            if c.iter().any(|x| !x.is_finite()) {
                continue;
            }
            let p = [(xs[i], ys[j]), (xs[i + 1], ys[j]), (xs[i + 1], ys[j + 1]), (xs[i], ys[j + 1])];
            let above: [bool; 4] = c.map(|x| x >= level);
            // Crossing points on edges k = (corner k, corner k+1).
            let cross = |k: usize| {
                let (a, b) = (k, (k + 1) % 4);
                let s = (level - c[a]) / (c[b] - c[a]);
                (p[a].0 + s * (p[b].0 - p[a].0), p[a].1 + s * (p[b].1 - p[a].1))
            };
            let ed: Vec<usize> = (0..4).filter(|&k| above[k] != above[(k + 1) % 4]).collect();
            match ed.len() {
                2 => out.push([cross(ed[0]), cross(ed[1])]),
                4 => {
                    let centre_above = c.iter().sum::<f64>() / 4.0 >= level;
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

impl Heatmap {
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
        chart.draw_series(self.values.iter().enumerate().map(|(k, &v)| {
            let (i, j) = (k % n, k / n);
            Rectangle::new([(ex[i], ey[j]), (ex[i + 1], ey[j + 1])], color(v).filled())
        }))?;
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
        if matches!(self.scale, Scale::Continuous) {
            for &level in &self.contours {
                let segs = contour_segments(&self.xs, &self.ys, &self.values, level);
                chart.draw_series(segs.into_iter().map(|s| PathElement::new(s.to_vec(), line(BLACK, 1))))?;
            }
        }
        let area = draw::frame(root, &chart)?;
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
                for k in 0..span {
                    let v = hi - (hi - lo) * (k as f64 + 0.5) / span as f64;
                    bar.draw(&Rectangle::new([(bx0, by0 + k), (bx1, by0 + k + 1)], cmap(v).filled()))?;
                }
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
