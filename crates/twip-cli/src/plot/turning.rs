//! The turning figure of a spatial run: path errors, heading, heading rate, the two wheel torques
//! and the two wheels' normal forces on a shared time axis, the instant a wheel would lift marked
//! and the time it is off the ground shaded in every panel.
//!
//! Everything comes from the recorded columns ([`SPATIAL_COLUMNS`], [`PATH_COLUMNS`]) and the
//! summary's [`WheelLift`]; nothing is recomputed from the model.

use super::draw::{GUIDE, PALETTE};
use super::legend::Dash;
use super::stack::{self, PanelBuilder, col, time_range};
use super::{Figure, Meta};
use anyhow::Result;
use plotters::style::{BLACK, RGBColor};
use twip_sim::kinds::display_number;
use twip_sim::spatial::{PATH_COLUMNS, SPATIAL_COLUMNS, WheelLift};
use twip_sim::trajectory::Trajectory;

/// World `X` of the axle midpoint \[m\].
pub(super) const X: &str = SPATIAL_COLUMNS[0];
/// World `Y` of the axle midpoint \[m\].
pub(super) const Y: &str = SPATIAL_COLUMNS[1];
/// Heading ψ \[rad\].
pub(super) const PSI: &str = SPATIAL_COLUMNS[2];
/// Heading rate \[rad/s\].
const PSI_DOT: &str = SPATIAL_COLUMNS[3];
/// Left wheel torque \[N·m\].
const TAU_LEFT: &str = SPATIAL_COLUMNS[4];
/// Right wheel torque \[N·m\].
const TAU_RIGHT: &str = SPATIAL_COLUMNS[5];
/// Heading setpoint \[rad\].
const PSI_REF: &str = SPATIAL_COLUMNS[6];
/// Heading-rate setpoint \[rad/s\].
const PSI_DOT_REF: &str = SPATIAL_COLUMNS[7];
/// Left wheel's normal force \[N\].
const N_LEFT: &str = SPATIAL_COLUMNS[8];
/// Right wheel's normal force \[N\].
const N_RIGHT: &str = SPATIAL_COLUMNS[9];
/// The path's reference point `X` \[m\].
pub(super) const X_REF: &str = PATH_COLUMNS[0];
/// The path's reference point `Y` \[m\].
pub(super) const Y_REF: &str = PATH_COLUMNS[1];
/// Signed cross-track error \[m\].
const CROSS_TRACK: &str = PATH_COLUMNS[2];
/// Heading error against the path \[rad\].
const HEADING_ERROR: &str = PATH_COLUMNS[3];

/// Colour of a wheel lifting: its cross, label, line and shading.
pub(super) const LIFT: RGBColor = RGBColor(200, 30, 30);

/// `true` for the trajectory of a spatial run (it has the column `X` of [`SPATIAL_COLUMNS`]).
#[must_use]
pub fn is_spatial(tr: &Trajectory) -> bool {
    tr.columns().iter().any(|c| c == X)
}

/// `true` when the trajectory has every column of [`PATH_COLUMNS`] (a run following a `[path]`).
#[must_use]
pub fn has_path(tr: &Trajectory) -> bool {
    PATH_COLUMNS.iter().all(|p| tr.columns().iter().any(|c| c == p))
}

/// The words for a wheel lifting: "left wheel lifts at t = 2.5 s".
#[must_use]
pub fn lift_label(lift: &WheelLift) -> String {
    format!("{} wheel lifts at t = {} s", lift.wheel, display_number(lift.t))
}

/// The time intervals during which either normal force is below zero: from the first sample with
/// a negative force to the first sample after it with both non-negative (or the last sample).
#[must_use]
pub fn lift_spans(t: &[f64], left: &[f64], right: &[f64]) -> Vec<(f64, f64)> {
    let mut spans = Vec::new();
    let mut since: Option<f64> = None;
    for ((&t, &l), &r) in t.iter().zip(left).zip(right) {
        let lifted = l < 0.0 || r < 0.0;
        match (since, lifted) {
            (None, true) => since = Some(t),
            (Some(a), false) => {
                spans.push((a, t));
                since = None;
            }
            _ => {}
        }
    }
    if let (Some(a), Some(&b)) = (since, t.last()) {
        spans.push((a, b));
    }
    spans
}

/// The turning figure of a spatial run (`None` for a planar one): cross-track error \[cm\] and
/// heading error \[deg\] when the run follows a path, the heading ψ with its setpoint, the heading
/// rate with its setpoint, the two wheel torques and the two normal forces with the zero line
/// drawn heavy (below it the wheel would lift). Every panel shades the time a normal force is
/// negative; with `lift` (the summary's), every panel also marks that instant with a red line and
/// the force panel says which wheel lifts when. The title is the run's; "turning" leads the subtitle.
pub fn turning(tr: &Trajectory, meta: &Meta, lift: Option<&WheelLift>) -> Result<Option<Figure>> {
    if !is_spatial(tr) {
        return Ok(None);
    }
    let t = col(tr, "t")?;
    let span = time_range(&t)?;
    let [c0, c1, ..] = PALETTE;
    let mut panels = Vec::new();
    if has_path(tr) {
        let mut p = PanelBuilder::new("cross-track error [cm]", span);
        p.caption = Some("distance from the path, positive: left of it (seen along the path)".into());
        let e: Vec<f64> = col(tr, CROSS_TRACK)?.iter().map(|v| 100.0 * v).collect();
        p.add(None, &t, &e, c0, 2, Dash::Solid);
        p.hline("path", 0.0, GUIDE, Dash::Dashed);
        panels.push(p.build());
        let mut p = PanelBuilder::new("heading error [deg]", span);
        p.caption = Some("ψ − ψ_path, wrapped to (−180°, 180°]".into());
        let e: Vec<f64> = col(tr, HEADING_ERROR)?.iter().map(|v| v.to_degrees()).collect();
        p.add(None, &t, &e, c0, 2, Dash::Solid);
        panels.push(p.build());
    }
    let mut pair =
        |ylabel: &str, caption: &str, a: (&str, &str), b: (&str, &str), dash: Dash| -> Result<()> {
            let mut p = PanelBuilder::new(ylabel, span);
            p.caption = Some(caption.into());
            p.add(Some(a.1), &t, &col(tr, a.0)?, c0, 2, Dash::Solid);
            p.add(Some(b.1), &t, &col(tr, b.0)?, c1, 2, dash);
            panels.push(p.build());
            Ok(())
        };
    pair("ψ [rad]", "heading, counter-clockwise from X", (PSI, "ψ"), (PSI_REF, "ψ_ref"), Dash::Dashed)?;
    pair("dψ/dt [rad/s]", "heading rate", (PSI_DOT, "dψ/dt"), (PSI_DOT_REF, "dψ/dt_ref"), Dash::Dashed)?;
    pair("τ [N·m]", "wheel torques", (TAU_LEFT, "τ_L left"), (TAU_RIGHT, "τ_R right"), Dash::Solid)?;
    let (nl, nr) = (col(tr, N_LEFT)?, col(tr, N_RIGHT)?);
    let mut p = PanelBuilder::new("N [N]", span);
    p.caption = Some("normal forces of the wheels on the ground".into());
    p.add(Some("N_L left"), &t, &nl, c0, 2, Dash::Solid);
    p.add(Some("N_R right"), &t, &nr, c1, 2, Dash::Solid);
    p.hline_width("0: below, the wheel lifts", 0.0, BLACK, 2, Dash::Solid);
    let spans = lift_spans(&t, &nl, &nr);
    if let Some(l) = lift {
        p.notes.push(format!("{} (red line; shaded while a normal force is below zero)", lift_label(l)));
    }
    panels.push(p.build());
    let subtitle = if meta.subtitle.is_empty() {
        "turning".to_string()
    } else {
        format!("turning · {}", meta.subtitle)
    };
    let meta = Meta { subtitle, ..meta.clone() };
    let marks = lift.map(|l| vec![l.t]).unwrap_or_default();
    Ok(Some(stack::marked(&meta, span, panels, spans, marks)))
}
