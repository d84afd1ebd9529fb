//! Figures of the studies: histograms and the settling-time ECDF of a sweep, one outcome map per
//! controller of a region-of-attraction study.

use crate::plot::{Distribution, Heatmap, OUTCOME, Scale, ecdf, heatmap, histogram};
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

/// The outcome map's categories, in the order of their values (0 recovered, 1 not upright, 2
/// fell, 3 error), coloured by severity: a fall is the strong colour, a run that stayed up but
/// did not settle upright a calm one.
fn outcome_scale() -> Scale {
    let [recovered, not_upright, fell, error] = OUTCOME;
    Scale::Categorical(vec![
        ("recovered".into(), recovered),
        ("not upright".into(), not_upright),
        ("fell".into(), fell),
        ("error".into(), error),
    ])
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
                "recovered {recovered} of {} cells ({:.1} %) · not upright: did not fall, but not held upright at the end",
                block.len(),
                100.0 * recovered as f64 / block.len() as f64
            ),
            x_label: "initial tilt θ0 [rad]".into(),
            y_label: "initial tilt rate θ'0 [rad/s]".into(),
            value_label: "outcome".into(),
            xs: theta0.to_vec(),
            ys: theta_dot0.to_vec(),
            values,
            scale: outcome_scale(),
            contours: Vec::new(),
            guides_x: vec![0.0],
            guides_y: vec![0.0],
        };
        let [png, _] = heatmap(h)?.save_pair(dir, &format!("roa-{}", first.controller))?;
        written.push(png);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative luminance (sRGB weights, no gamma): lower is darker.
    fn luminance(c: plotters::style::RGBColor) -> f64 {
        0.2126 * f64::from(c.0) + 0.7152 * f64::from(c.1) + 0.0722 * f64::from(c.2)
    }

    fn chroma(c: plotters::style::RGBColor) -> u8 {
        c.0.max(c.1).max(c.2) - c.0.min(c.1).min(c.2)
    }

    #[test]
    fn a_fall_stands_out_and_not_upright_is_calm() {
        let Scale::Categorical(cats) = outcome_scale() else { panic!("not categorical") };
        let names: Vec<&str> = cats.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["recovered", "not upright", "fell", "error"]);
        let (recovered, not_upright, fell) = (cats[0].1, cats[1].1, cats[2].1);
        // Fell: red, the darkest and most saturated; not upright: light, like recovered.
        assert!(fell.0 > 150 && fell.1 < 60 && fell.2 < 60, "{fell:?}");
        for other in [recovered, not_upright] {
            assert!(luminance(fell) < 0.5 * luminance(other) && chroma(fell) > chroma(other));
        }
        assert!(luminance(not_upright) > 200.0 && luminance(recovered) > 180.0);
        // The four are told apart.
        for (i, a) in cats.iter().enumerate() {
            assert!(cats[i + 1..].iter().all(|b| b.1 != a.1));
        }
    }
}
