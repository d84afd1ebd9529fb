//! Figures of the studies: histograms and the settling-time ECDF of a sweep, one outcome map per
//! controller of a region-of-attraction study.

use crate::plot::{Distribution, Heatmap, Scale, ecdf, heatmap, histogram};
use anyhow::Result;
use std::path::{Path, PathBuf};
use twip_sim::study::roa::{Outcome, RoaCell};
use twip_sim::study::{RunMetrics, RunRow};

/// A metric drawn from a run: file stem, axis label, accessor.
type Metric = (&'static str, &'static str, fn(&RunMetrics) -> Option<f64>);

/// Writes `settling_time`, `max_abs_theta` and `peak_abs_tau` histograms and the settling-time
/// ECDF (PNG and SVG) of the successful runs; returns the PNG paths written.
pub fn sweep_figures(dir: &Path, rows: &[RunRow], title: &str) -> Result<Vec<PathBuf>> {
    let ok: Vec<&RunMetrics> =
        rows.iter().filter(|r| r.success()).filter_map(|r| r.result.as_ref().ok()).collect();
    let subtitle =
        format!("{} of {} runs successful (not fallen and settled within 1 cm)", ok.len(), rows.len());
    let mut written = Vec::new();
    if ok.is_empty() {
        return Ok(written);
    }
    let metrics: [Metric; 3] = [
        ("settling_time", "settling time (1 cm) [s]", |m| m.settling_time),
        ("max_abs_theta", "max |θ| [rad]", |m| Some(m.max_abs_theta)),
        ("peak_abs_tau", "peak |τ| [N·m]", |m| Some(m.peak_abs_tau)),
    ];
    for (stem, label, get) in metrics {
        let values: Vec<f64> = ok.iter().filter_map(|m| get(m)).collect();
        let d = Distribution {
            title: format!("{title}: {stem}"),
            subtitle: subtitle.clone(),
            x_label: label.to_string(),
            samples: vec![("successful runs".to_string(), values)],
            markers: Vec::new(),
            bins: None,
        };
        let [png, _] = histogram(&d)?.save_pair(dir, &format!("hist-{stem}"))?;
        written.push(png);
        if stem == "settling_time" {
            let [png, _] = ecdf(&d)?.save_pair(dir, "ecdf-settling_time")?;
            written.push(png);
        }
    }
    Ok(written)
}

/// Writes one outcome map per controller (`roa-<controller>.png/.svg`); `cells` are ordered
/// controller by controller, then theta0, then theta_dot0.
pub fn roa_figures(
    dir: &Path,
    cells: &[RoaCell],
    theta0: &[f64],
    theta_dot0: &[f64],
    title: &str,
) -> Result<Vec<PathBuf>> {
    let (nt, nd) = (theta0.len(), theta_dot0.len());
    let mut written = Vec::new();
    if nt < 2 || nd < 2 {
        return Ok(written); // a heatmap needs a grid in both directions
    }
    for block in cells.chunks(nt * nd) {
        let Some(first) = block.first() else { continue };
        let mut values = vec![f64::NAN; nt * nd];
        for (i, col) in block.chunks(nd).enumerate() {
            for (j, c) in col.iter().enumerate() {
                values[j * nt + i] = match c.outcome {
                    Outcome::Recovered => 0.0,
                    Outcome::NotUpright => 1.0,
                    Outcome::Fell => 2.0,
                    Outcome::Error => 3.0,
                };
            }
        }
        let recovered = block.iter().filter(|c| c.outcome == Outcome::Recovered).count();
        let h = Heatmap {
            title: format!("{title}: {}", first.controller),
            subtitle: format!(
                "recovered {recovered} of {} cells ({:.1} %)",
                block.len(),
                100.0 * recovered as f64 / block.len() as f64
            ),
            x_label: "initial tilt θ0 [rad]".into(),
            y_label: "initial tilt rate θ'0 [rad/s]".into(),
            value_label: "outcome".into(),
            xs: theta0.to_vec(),
            ys: theta_dot0.to_vec(),
            values,
            scale: Scale::Categorical(vec![
                "recovered".into(),
                "not upright".into(),
                "fell".into(),
                "error".into(),
            ]),
            contours: Vec::new(),
            guides_x: vec![0.0],
            guides_y: vec![0.0],
        };
        let [png, _] = heatmap(h)?.save_pair(dir, &format!("roa-{}", first.controller))?;
        written.push(png);
    }
    Ok(written)
}
