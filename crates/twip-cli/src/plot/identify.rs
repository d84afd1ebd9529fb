//! The identification's figures: a log measured against its re-simulation by the identified
//! model (`fit`), and the residuals (`residuals`).

use super::draw::{Dash, PALETTE};
use super::stack::{PanelBuilder, marked};
use super::{Figure, Meta};

/// A log and the identified model's multi-step prediction of it (NaN where nothing is predicted).
pub struct FitSeries<'a> {
    /// Time \[s\].
    pub t: &'a [f64],
    /// Measured and predicted wheel travel \[m\].
    pub x: (&'a [f64], &'a [f64]),
    /// Measured and predicted tilt \[rad\].
    pub theta: (&'a [f64], &'a [f64]),
    /// The commanded torque and the torque acting (delayed) \[N·m\].
    pub tau: (&'a [f64], &'a [f64]),
}

impl FitSeries<'_> {
    /// The samples that have a prediction.
    fn span(&self) -> std::ops::Range<usize> {
        let first = self.x.1.iter().position(|v| v.is_finite()).unwrap_or(0);
        let last = self.x.1.iter().rposition(|v| v.is_finite()).map_or(self.t.len(), |k| k + 1);
        first..last.max(first)
    }
}

fn range(t: &[f64]) -> (f64, f64) {
    let a = t.first().copied().unwrap_or(0.0);
    let b = t.last().copied().unwrap_or(1.0);
    (a, if b > a { b } else { a + 1.0 })
}

/// Measured vs re-simulated `x` and `theta`, and the torque.
pub fn fit(s: &FitSeries, meta: &Meta) -> Figure {
    let k = s.span();
    let t = &s.t[k.clone()];
    let tr = range(t);
    let [c0, c1, ..] = PALETTE;
    let mut panels = Vec::new();
    for (label, (meas, pred)) in [("x [m]", s.x), ("θ [rad]", s.theta)] {
        let mut p = PanelBuilder::new(label, tr);
        // Width 1: plotters joins thick polylines with mitres, which spike at the sharp corners
        // of noisy data.
        p.add(Some("measured"), t, &meas[k.clone()], c0, 1, Dash::Solid);
        p.add(Some("re-simulated (identified model)"), t, &pred[k.clone()], c1, 1, Dash::Dashed);
        panels.push(p.build());
    }
    let mut p = PanelBuilder::new("τ [N·m]", tr);
    p.add(Some("commanded (logged)"), t, &s.tau.0[k.clone()], c0, 1, Dash::Solid);
    p.add(Some("acting (identified delay)"), t, &s.tau.1[k.clone()], c1, 1, Dash::Dashed);
    panels.push(p.build());
    marked(meta, tr, panels, Vec::new(), Vec::new())
}

/// Measured minus re-simulated `x` and `theta`.
pub fn residuals(s: &FitSeries, meta: &Meta) -> Figure {
    let k = s.span();
    let t = &s.t[k.clone()];
    let tr = range(t);
    let [c0, ..] = PALETTE;
    let mut panels = Vec::new();
    for (label, (meas, pred)) in [("x residual [m]", s.x), ("θ residual [rad]", s.theta)] {
        let r: Vec<f64> = meas[k.clone()].iter().zip(&pred[k.clone()]).map(|(m, p)| m - p).collect();
        let mut p = PanelBuilder::new(label, tr);
        p.add(None, t, &r, c0, 1, Dash::Solid);
        p.hline("", 0.0, super::draw::GUIDE, Dash::Dashed);
        panels.push(p.build());
    }
    marked(meta, tr, panels, Vec::new(), Vec::new())
}
