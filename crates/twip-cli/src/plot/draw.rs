//! Shared drawing helpers: the look (colours, fonts, line widths), axis ranges and tick labels,
//! decimation of long series, and the panel frame.

use super::font::FAMILY;
use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The result type of drawing on backend `DB`.
pub type DResult<DB, T = ()> = Result<T, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// What a figure drew where, as pixel rectangles `[x0, y0, x1, y1]` (inclusive).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Areas {
    /// The plotting areas: data are drawn only inside them.
    pub plots: Vec<[i32; 4]>,
    /// The keys (legends and notes) drawn outside them.
    pub keys: Vec<[i32; 4]>,
}

impl Areas {
    /// Plotting areas only.
    #[must_use]
    pub fn plots(plots: Vec<[i32; 4]>) -> Self {
        Self { plots, keys: Vec::new() }
    }
}

/// Draws the black frame of a chart's plotting area on `root` and returns the area.
pub fn frame<
    DB: DrawingBackend,
    X: plotters::coord::ranged1d::Ranged,
    Y: plotters::coord::ranged1d::Ranged,
>(
    root: &DrawingArea<DB, Shift>,
    chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
) -> DResult<DB, [i32; 4]> {
    // Data map onto [start, end] inclusive (the range's end is where its maximum lands).
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let r = [xr.start, yr.start, xr.end, yr.end];
    root.draw(&Rectangle::new([(r[0], r[1]), (r[2], r[3])], line(BLACK, 1)))?;
    Ok(r)
}

/// Line colours (Okabe–Ito, readable in grey and by colour-blind readers), in the order series
/// of a panel take them.
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
];
/// Grid lines.
pub const GRID: RGBColor = RGBColor(221, 221, 221);
/// Reference lines (targets, guides).
pub const GUIDE: RGBColor = RGBColor(110, 110, 110);

/// Font sizes \[px\].
pub const TITLE_SIZE: u32 = 25;
pub const SUBTITLE_SIZE: u32 = 16;
pub const LABEL_SIZE: u32 = 17;
pub const TICK_SIZE: u32 = 15;
pub const LEGEND_SIZE: u32 = 15;

/// A text style of the embedded family.
pub fn font(size: u32) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size).into_font()).color(&BLACK)
}

/// A series' line style.
pub fn line(color: RGBColor, width: u32) -> ShapeStyle {
    ShapeStyle { color: color.to_rgba(), filled: false, stroke_width: width }
}

/// `[lo, hi]` covering the finite values of `ys` with a 5 % margin; a flat or empty series gets a
/// sensible span around its value.
#[must_use]
pub fn padded_range<'a>(ys: impl IntoIterator<Item = &'a f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &y in ys {
        if y.is_finite() {
            lo = lo.min(y);
            hi = hi.max(y);
        }
    }
    if !(lo <= hi) {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    let scale = lo.abs().max(hi.abs());
    if span <= 1e-12 * scale.max(1e-300) || span < 1e-300 {
        let pad = if scale > 0.0 { 0.1 * scale } else { 1.0 };
        return (lo - pad, hi + pad);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// The tick positions plotters will use for `n` labels on `[lo, hi]`.
#[must_use]
pub fn ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    RangedCoordf64::from(lo..hi).key_points(n)
}

/// A tick-label formatter with as many decimals as the tick step needs (scientific notation for
/// very small or large steps), and no "-0".
pub fn tick_formatter(lo: f64, hi: f64, n: usize) -> impl Fn(&f64) -> String {
    let t = ticks(lo, hi, n);
    let step = if t.len() >= 2 { (t[1] - t[0]).abs() } else { (hi - lo).abs().max(1e-300) };
    let big = lo.abs().max(hi.abs());
    let sci = step < 1e-3 || big >= 1e5;
    let decimals = if step >= 1.0 { 0 } else { (-step.log10().floor()) as usize };
    let mant_decimals = {
        // Digits the mantissa needs so that neighbouring ticks differ.
        let e = big.log10().floor();
        let rel = step / 10f64.powf(e);
        if rel >= 1.0 { 0 } else { (-rel.log10().floor()) as usize }
    };
    move |v: &f64| {
        let v = *v;
        if v.abs() <= step * 1e-9 {
            return "0".into();
        }
        if sci { format!("{v:.mant_decimals$e}") } else { format!("{v:.decimals$}") }
    }
}

/// Reduces `(t, y)` to at most about four points per pixel column of a `columns`-pixel-wide panel
/// (first, minimum, maximum and last of each column, in time order), so a line through the result
/// looks like a line through all points. Non-finite values split the series into segments.
#[must_use]
pub fn decimate(t: &[f64], y: &[f64], t0: f64, t1: f64, columns: usize) -> Vec<Vec<(f64, f64)>> {
    let mut segments = Vec::new();
    let mut seg: Vec<(f64, f64)> = Vec::new();
    let n = t.len().min(y.len());
    let cols = columns.max(1) as f64;
    let span = (t1 - t0).abs().max(1e-300);
    let col_of = |tt: f64| (((tt - t0) / span) * cols).floor() as i64;
    let mut i = 0;
    while i < n {
        if !(t[i].is_finite() && y[i].is_finite()) {
            if seg.len() > 1 || (seg.len() == 1 && segments.is_empty()) {
                segments.push(std::mem::take(&mut seg));
            }
            seg.clear();
            i += 1;
            continue;
        }
        let c = col_of(t[i]);
        let mut j = i;
        let (mut imin, mut imax) = (i, i);
        while j < n && t[j].is_finite() && y[j].is_finite() && col_of(t[j]) == c {
            if y[j] < y[imin] {
                imin = j;
            }
            if y[j] > y[imax] {
                imax = j;
            }
            j += 1;
        }
        let mut keep = [i, imin, imax, j - 1];
        keep.sort_unstable();
        let mut last = usize::MAX;
        for k in keep {
            if k != last {
                seg.push((t[k], y[k]));
                last = k;
            }
        }
        i = j;
    }
    if !seg.is_empty() {
        segments.push(seg);
    }
    segments
}

/// A round step of about `span / n`: 1, 2 or 5 times a power of ten.
#[must_use]
pub fn nice_step(span: f64, n: f64) -> f64 {
    let raw = (span / n).max(1e-300);
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    p * if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }
}

/// Drops the points of a polyline that lie within `tol` pixels of the line through their kept
/// neighbours (Ramer–Douglas–Peucker in pixel units: `sx`, `sy` pixels per data unit). Long thick
/// lines then render as few clean segments instead of many sub-pixel ones; peaks survive.
#[must_use]
pub fn simplify(points: &[(f64, f64)], sx: f64, sy: f64, tol: f64) -> Vec<(f64, f64)> {
    let n = points.len();
    if n <= 2 {
        return points.to_vec();
    }
    let px = |p: (f64, f64)| (p.0 * sx, p.1 * sy);
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    let mut stack = vec![(0usize, n - 1)];
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (pa, pb) = (px(points[a]), px(points[b]));
        let (dx, dy) = (pb.0 - pa.0, pb.1 - pa.1);
        let len = (dx * dx + dy * dy).sqrt();
        let mut worst = (0.0, a);
        for (k, &p) in points.iter().enumerate().take(b).skip(a + 1) {
            let q = px(p);
            let d = if len > 0.0 {
                ((q.0 - pa.0) * dy - (q.1 - pa.1) * dx).abs() / len
            } else {
                ((q.0 - pa.0).powi(2) + (q.1 - pa.1).powi(2)).sqrt()
            };
            if d > worst.0 {
                worst = (d, k);
            }
        }
        if worst.0 > tol {
            keep[worst.1] = true;
            stack.push((a, worst.1));
            stack.push((worst.1, b));
        }
    }
    points.iter().zip(keep).filter(|(_, k)| *k).map(|(p, _)| *p).collect()
}

/// Splits `text` into lines of at most about `max_px` pixels at font size `size`, preferring
/// breaks at ` · ` separators, then at spaces.
#[must_use]
pub fn wrap(text: &str, size: u32, max_px: u32) -> Vec<String> {
    // DejaVu Sans averages about 0.55 em per character.
    let max_chars = ((max_px as f64) / (0.55 * size as f64)).max(10.0) as usize;
    let len = |s: &str| s.chars().count();
    let mut lines: Vec<String> = Vec::new();
    let mut cur = String::new();
    for part in text.split(" · ") {
        if !cur.is_empty() && len(&cur) + 3 + len(part) <= max_chars {
            cur.push_str(" · ");
            cur.push_str(part);
            continue;
        }
        if !cur.is_empty() {
            lines.push(std::mem::take(&mut cur));
        }
        // A part longer than a line breaks at spaces.
        for word in part.split(' ') {
            if !cur.is_empty() && len(&cur) + 1 + len(word) > max_chars {
                lines.push(std::mem::take(&mut cur));
            }
            if !cur.is_empty() {
                cur.push(' ');
            }
            cur.push_str(word);
        }
    }
    if !cur.is_empty() {
        lines.push(cur);
    }
    lines
}

/// Draws the title and the (wrapped) subtitle centred at the top of `area`; returns the height
/// used \[px\].
pub fn header<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    subtitle: &str,
) -> Result<u32, DrawingAreaErrorKind<DB::ErrorType>> {
    let (w, _) = area.dim_in_pixel();
    let cx = (w / 2) as i32;
    let mut y = 14;
    let center = Pos::new(HPos::Center, VPos::Top);
    for l in wrap(title, TITLE_SIZE, w - 80) {
        area.draw(&Text::new(l, (cx, y), font(TITLE_SIZE).pos(center)))?;
        y += TITLE_SIZE as i32 + 8;
    }
    if !subtitle.is_empty() {
        y += 2;
        for l in wrap(subtitle, SUBTITLE_SIZE, w - 60) {
            area.draw(&Text::new(l, (cx, y), font(SUBTITLE_SIZE).color(&RGBColor(60, 60, 60)).pos(center)))?;
            y += SUBTITLE_SIZE as i32 + 6;
        }
    }
    Ok(y as u32 + 6)
}

/// The height \[px\] [`header`] will use for these texts in a figure `w` pixels wide.
#[must_use]
pub fn header_height(w: u32, title: &str, subtitle: &str) -> u32 {
    let mut y = 14 + wrap(title, TITLE_SIZE, w - 80).len() as u32 * (TITLE_SIZE + 8);
    if !subtitle.is_empty() {
        y += 2 + wrap(subtitle, SUBTITLE_SIZE, w - 60).len() as u32 * (SUBTITLE_SIZE + 6);
    }
    y + 6
}

pub use super::legend::{Corner, Dash, Entry, Key, Swatch, kind_style, legend};

/// Where a clipped polyline leaves `[lo, hi]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Exit {
    /// Through the top at this point.
    Above((f64, f64)),
    /// Through the bottom at this point.
    Below((f64, f64)),
}

/// Cuts a polyline to the band `lo <= y <= hi`: the parts inside (with the crossing points
/// interpolated onto the band's edges) and every point where it leaves the band.
#[must_use]
pub fn clip_y(points: &[(f64, f64)], lo: f64, hi: f64) -> (Vec<Vec<(f64, f64)>>, Vec<Exit>) {
    let inside = |y: f64| (lo..=hi).contains(&y);
    let cross = |a: (f64, f64), b: (f64, f64), level: f64| {
        let s = (level - a.1) / (b.1 - a.1);
        (a.0 + s * (b.0 - a.0), level)
    };
    let (mut parts, mut exits, mut cur) = (Vec::new(), Vec::new(), Vec::new());
    for (k, &p) in points.iter().enumerate() {
        let prev = k.checked_sub(1).map(|j| points[j]);
        match (prev, inside(p.1)) {
            (None, true) => cur.push(p),
            (None, false) => {}
            (Some(q), true) => {
                if !inside(q.1) {
                    cur.push(cross(q, p, if q.1 > hi { hi } else { lo }));
                }
                cur.push(p);
            }
            (Some(q), false) => {
                let level = if p.1 > hi { hi } else { lo };
                if inside(q.1) {
                    let c = cross(q, p, level);
                    cur.push(c);
                    exits.push(if p.1 > hi { Exit::Above(c) } else { Exit::Below(c) });
                    parts.push(std::mem::take(&mut cur));
                } else if (q.1 > hi) != (p.1 > hi) {
                    // From above to below (or back) in one step: through the whole band.
                    let (a, b) = (cross(q, p, if q.1 > hi { hi } else { lo }), cross(q, p, level));
                    parts.push(vec![a, b]);
                    exits.push(if p.1 > hi { Exit::Above(b) } else { Exit::Below(b) });
                }
            }
        }
    }
    if !cur.is_empty() {
        parts.push(cur);
    }
    (parts, exits)
}
