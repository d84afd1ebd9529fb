//! How well an identified model predicts a log: normalized root-mean-square errors.
//!
//! `NRMSE = RMS(measured − predicted) / RMS(measured − mean(measured))`: 0 is a perfect fit, 1
//! no better than the mean. Two predictions, both from the logged command (delayed, held):
//! *multi-step* — each window (0.2 s by default) integrated from its fitted initial state,
//! the parameters fixed; *one-step-ahead* — one sample ahead from the zero-phase filtered
//! measured state.

use crate::prepared::rms_about_mean;
use crate::refine::Problem;
use crate::unknowns::{Unknowns, plant, step};
use serde::Serialize;
use twip_core::State;

/// NRMSE per channel.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Nrmse {
    /// Wheel travel.
    pub x: f64,
    /// Tilt.
    pub theta: f64,
}

/// Fit quality on one log.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FitQuality {
    /// Windows integrated from fitted initial states (parameters fixed).
    pub multi_step: Nrmse,
    /// Horizon of the multi-step prediction \[s\].
    pub multi_step_horizon_s: f64,
    /// One sample ahead from the filtered measured state.
    pub one_step: Nrmse,
    /// RMS errors of the multi-step prediction (`x` \[m\], `theta` \[rad\]).
    pub multi_step_rms: [f64; 2],
}

/// The fit quality of `u` with window initial states `z` on `problem`'s log.
pub(crate) fn fit_quality(problem: &Problem, u: &Unknowns, z: &[State<f64>]) -> FitQuality {
    let log = problem.prep.log;
    let bias = u.theta_bias();
    let (mut ex, mut et, mut count) = (0.0, 0.0, 0usize);
    for (k, s) in problem.trajectory(u, z).unwrap_or_default() {
        ex += (s.x - log.x[k]).powi(2);
        et += (s.theta + bias - log.theta[k]).powi(2);
        count += 1;
    }
    let c = count.max(1) as f64;
    let rms = [(ex / c).sqrt(), (et / c).sqrt()];
    let (mut ox, mut ot, mut oc) = (0.0, 0.0, 0usize);
    if let Some(p) = plant(u, problem.r, problem.smoothing) {
        let first = problem.windows.first().map_or(0, |w| w.start);
        for k in first..log.len() - 1 {
            let s =
                step(&p, &problem.prep.state(k, bias), problem.applied[k], problem.prep.h, problem.substeps);
            ox += (s.x - log.x[k + 1]).powi(2);
            ot += (s.theta + bias - log.theta[k + 1]).powi(2);
            oc += 1;
        }
    }
    let o = oc.max(1) as f64;
    let spread = |v: &[f64]| rms_about_mean(v).max(1e-300);
    let (sx, st) = (spread(&log.x), spread(&log.theta));
    let horizon = problem.windows.first().map_or(0, |w| w.len) as f64 * problem.prep.h;
    FitQuality {
        multi_step: Nrmse { x: rms[0] / sx, theta: rms[1] / st },
        multi_step_horizon_s: horizon,
        one_step: Nrmse { x: (ox / o).sqrt() / sx, theta: (ot / o).sqrt() / st },
        multi_step_rms: rms,
    }
}
