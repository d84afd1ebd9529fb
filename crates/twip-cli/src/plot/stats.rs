//! Distributions of a sample: histogram and empirical CDF (Monte Carlo sweeps).

use super::draw::{self, Areas, DResult, GRID, PALETTE, font, line};
use super::{Figure, Kind};
use anyhow::{Result, bail};
use plotters::coord::Shift;
use plotters::prelude::*;

/// One or more samples of the same quantity.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Distribution {
    /// Title.
    pub title: String,
    /// Subtitle (may be empty).
    pub subtitle: String,
    /// The quantity, with unit.
    pub x_label: String,
    /// `(label, values)` per sample; non-finite values are left out (and counted in the legend).
    pub samples: Vec<(String, Vec<f64>)>,
    /// Vertical marker lines `(label, x)`, e.g. a threshold.
    pub markers: Vec<(String, f64)>,
    /// Number of histogram bins (default: Freedman–Diaconis, 5..=100).
    pub bins: Option<usize>,
}

#[derive(Clone, Debug)]
enum Body {
    /// Bin edges and, per sample, the counts.
    Histogram { edges: Vec<f64>, counts: Vec<Vec<u64>> },
    /// Per sample, the sorted finite values.
    Ecdf { sorted: Vec<Vec<f64>> },
}

#[derive(Clone, Debug)]
pub(super) struct Plot {
    d: Distribution,
    labels: Vec<String>,
    body: Body,
    x: (f64, f64),
    y: (f64, f64),
}

const WIDTH: u32 = 1000;
const HEIGHT_BODY: u32 = 560;

fn finite(v: &[f64]) -> Vec<f64> {
    let mut f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    f.sort_by(f64::total_cmp);
    f
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let (i, s) = (pos.floor() as usize, pos - pos.floor());
    if i + 1 < sorted.len() { sorted[i] + s * (sorted[i + 1] - sorted[i]) } else { sorted[i] }
}

/// Per sample its sorted finite values, the legend labels, and the range of values and markers.
type Prepared = (Vec<Vec<f64>>, Vec<String>, (f64, f64));

fn prepare(d: &Distribution) -> Result<Prepared> {
    if d.samples.is_empty() {
        bail!("no sample to plot");
    }
    let sorted: Vec<Vec<f64>> = d.samples.iter().map(|(_, v)| finite(v)).collect();
    let all = finite(&sorted.concat());
    if all.is_empty() {
        bail!("no finite value to plot");
    }
    let labels = d
        .samples
        .iter()
        .zip(&sorted)
        .map(|((l, v), f)| {
            let left = v.len() - f.len();
            if left > 0 { format!("{l} ({left} non-finite left out)") } else { l.clone() }
        })
        .collect();
    let (lo, hi) = (all[0], all[all.len() - 1]);
    let mut span = (lo, hi);
    for (_, m) in &d.markers {
        if m.is_finite() {
            span = (span.0.min(*m), span.1.max(*m));
        }
    }
    Ok((sorted, labels, span))
}

/// A histogram of each sample over shared bins (translucent bars when there are several).
pub fn histogram(d: &Distribution) -> Result<Figure> {
    let (sorted, labels, (lo, hi)) = prepare(d)?;
    let all = finite(&sorted.concat());
    let bins = d.bins.unwrap_or_else(|| {
        let iqr = quantile(&all, 0.75) - quantile(&all, 0.25);
        let w = 2.0 * iqr / (all.len() as f64).cbrt();
        if w > 0.0 && hi > lo {
            ((hi - lo) / w).ceil() as usize
        } else {
            (all.len() as f64).sqrt().ceil() as usize
        }
    });
    let bins = bins.clamp(1, 100);
    let (a, b) = if hi > lo {
        (lo, hi)
    } else {
        let pad = if lo != 0.0 { 0.05 * lo.abs() } else { 0.5 };
        (lo - pad, hi + pad)
    };
    let width = (b - a) / bins as f64;
    let edges: Vec<f64> = (0..=bins).map(|k| a + k as f64 * width).collect();
    let counts: Vec<Vec<u64>> = sorted
        .iter()
        .map(|s| {
            let mut c = vec![0u64; bins];
            for &v in s {
                let k = (((v - a) / width).floor().max(0.0) as usize).min(bins - 1);
                c[k] += 1;
            }
            c
        })
        .collect();
    let top = counts.iter().flatten().copied().max().unwrap_or(1).max(1) as f64;
    let x = draw::padded_range(&[a, b]);
    let plot =
        Plot { d: d.clone(), labels, body: Body::Histogram { edges, counts }, x, y: (0.0, top * 1.08) };
    Ok(figure(plot))
}

/// The empirical cumulative distribution of each sample (a step function from 0 to 1).
pub fn ecdf(d: &Distribution) -> Result<Figure> {
    let (sorted, labels, (lo, hi)) = prepare(d)?;
    let x = draw::padded_range(&[lo, hi]);
    Ok(figure(Plot { d: d.clone(), labels, body: Body::Ecdf { sorted }, x, y: (0.0, 1.04) }))
}

fn figure(p: Plot) -> Figure {
    let height = draw::header_height(WIDTH, &p.d.title, &p.d.subtitle) + HEIGHT_BODY;
    Figure { width: WIDTH, height, kind: Kind::Distribution(p) }
}

impl Plot {
    pub(super) fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DResult<DB, Areas> {
        let head = draw::header(root, &self.d.title, &self.d.subtitle)?;
        let (_, body) = root.split_vertically(head);
        let (x0, x1) = self.x;
        let (y0, y1) = self.y;
        let mut chart = ChartBuilder::on(&body)
            .margin_top(10)
            .margin_bottom(14)
            .margin_left(12)
            .margin_right(36)
            .x_label_area_size(62)
            .y_label_area_size(100)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        let xf = draw::tick_formatter(x0, x1, 10);
        let yf = draw::tick_formatter(y0, y1, 6);
        let count_fmt = |v: &f64| format!("{v:.0}");
        let ylabel = match self.body {
            Body::Histogram { .. } => "count",
            Body::Ecdf { .. } => "fraction ≤ value",
        };
        let mut mesh = chart.configure_mesh();
        mesh.x_labels(10)
            .y_labels(6)
            .max_light_lines(0)
            .bold_line_style(line(GRID, 1))
            .axis_style(line(BLACK, 1))
            .set_all_tick_mark_size(5)
            .label_style(font(draw::TICK_SIZE))
            .axis_desc_style(font(draw::LABEL_SIZE))
            .x_desc(self.d.x_label.as_str())
            .y_desc(ylabel)
            .x_label_formatter(&xf);
        if matches!(self.body, Body::Histogram { .. }) && y1 >= 6.0 {
            mesh.y_label_formatter(&count_fmt);
        } else {
            mesh.y_label_formatter(&yf);
        }
        mesh.draw()?;
        let several = self.labels.len() > 1;
        let mut entries = Vec::new();
        match &self.body {
            Body::Histogram { edges, counts } => {
                for (s, c) in counts.iter().enumerate() {
                    let color = PALETTE[s % PALETTE.len()];
                    let fill = if several { color.mix(0.35).filled() } else { color.mix(0.55).filled() };
                    chart.draw_series(
                        c.iter()
                            .enumerate()
                            .filter(|(_, n)| **n > 0)
                            .map(|(k, &n)| Rectangle::new([(edges[k], 0.0), (edges[k + 1], n as f64)], fill)),
                    )?;
                    chart.draw_series(c.iter().enumerate().filter(|(_, n)| **n > 0).map(|(k, &n)| {
                        Rectangle::new([(edges[k], 0.0), (edges[k + 1], n as f64)], line(color, 1))
                    }))?;
                    if several {
                        entries.push(draw::Entry {
                            label: self.labels[s].clone(),
                            color,
                            swatch: draw::Swatch::Box,
                            width: 1,
                        });
                    }
                }
            }
            Body::Ecdf { sorted } => {
                for (s, v) in sorted.iter().enumerate() {
                    let color = PALETTE[s % PALETTE.len()];
                    let n = v.len() as f64;
                    let mut pts = vec![(x0, 0.0)];
                    for (k, &x) in v.iter().enumerate() {
                        pts.push((x, k as f64 / n));
                        pts.push((x, (k + 1) as f64 / n));
                    }
                    pts.push((x1, 1.0));
                    chart.draw_series(LineSeries::new(pts, line(color, 2)))?;
                    if several {
                        entries.push(draw::Entry {
                            label: self.labels[s].clone(),
                            color,
                            swatch: draw::Swatch::Line,
                            width: 2,
                        });
                    }
                }
            }
        }
        for (k, (label, m)) in self.d.markers.iter().enumerate() {
            if m.is_finite() {
                let color = [BLACK, RGBColor(120, 120, 120)][k % 2];
                chart.draw_series(DashedLineSeries::new([(*m, y0), (*m, y1)], 10, 6, line(color, 2)))?;
                entries.push(draw::Entry {
                    label: label.clone(),
                    color,
                    swatch: draw::Swatch::Dashed,
                    width: 2,
                });
            }
        }
        let area = draw::frame(root, &chart)?;
        let corner = match self.body {
            Body::Ecdf { .. } => draw::Corner::LowerRight,
            Body::Histogram { .. } => draw::Corner::UpperRight,
        };
        draw::legend(root, area, corner, &entries)?;
        Ok(Areas::plots(vec![area]))
    }
}
