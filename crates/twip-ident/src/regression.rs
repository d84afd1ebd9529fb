//! The first estimate: least squares on the regressor form of the equations of motion.
//!
//! Eqs 4.3/4.4 with the friction of `[friction]` and the tilt bias `b` (`θ_m = θ + b`), the
//! wheel row multiplied by `r` so that both rows are in N·m, are linear in
//! `p = [π1, π2, π3, π4, π4 b, c_wv, c_wc, c_bv, c_bc]` (the second-order terms of the bias
//! dropped; the refinement has them):
//! ```text
//! [ r ẍ, r (cos θ θ̈ − sin θ θ̇²), 0, 0,      0,      r ẋ, r tanh(ẋ/s),  ω,  tanh(ω/s)] p =  τ
//! [ 0,   cos θ ẍ,                θ̈, −sin θ, cos θ,  0,   0,           −ω, −tanh(ω/s)] p = −τ
//! ```
//! with `ω = ẋ/r − θ̇`. Every signal is the zero-phase filtered one (`Prepared`), the torque
//! included: the same filter on both sides, so the filter's own lag and gain cancel. The torque
//! acting at the sampling instant is the mean of the held torques before and after it.

use crate::prepared::Prepared;
use crate::unknowns::{N_UNKNOWNS, Unknowns};
use nalgebra::{SMatrix, SVector};

type Mat = SMatrix<f64, N_UNKNOWNS, N_UNKNOWNS>;
type Vector = SVector<f64, N_UNKNOWNS>;

/// A least-squares fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LsFit {
    /// The estimate.
    pub unknowns: Unknowns,
    /// Root-mean-square equation error \[N·m\].
    pub rms: f64,
}

/// The least-squares estimate for an actuation delay of `delay` samples (`None` if singular).
pub(crate) fn least_squares(p: &Prepared, delay: usize, r: f64, smoothing: f64) -> Option<LsFit> {
    let applied = p.applied(delay);
    let n = applied.len();
    let mid: Vec<f64> =
        (0..n).map(|k| 0.5 * (applied[k] + if k > 0 { applied[k - 1] } else { 0.0 })).collect();
    let tau = crate::filter::zero_phase(&p.filter, &mid, p.pad);
    let first = p.pad.max(delay + 1).max(n / 50);
    let last = n.saturating_sub(p.pad.max(n / 50));
    if last <= first + 2 * N_UNKNOWNS {
        return None;
    }
    let mut ata = Mat::zeros();
    let mut atb = Vector::zeros();
    let rows = |k: usize, f: &mut dyn FnMut(&[f64; N_UNKNOWNS], f64)| {
        let ([_, xd, xdd], [th, thd, thdd]) =
            ([p.x[0][k], p.x[1][k], p.x[2][k]], [p.theta[0][k], p.theta[1][k], p.theta[2][k]]);
        let (sn, cs) = th.sin_cos();
        let w = xd / r - thd;
        let (tv, tw) = ((xd / smoothing).tanh(), (w / smoothing).tanh());
        f(&[r * xdd, r * (cs * thdd - sn * thd * thd), 0.0, 0.0, 0.0, r * xd, r * tv, w, tw], tau[k]);
        f(&[0.0, cs * xdd, thdd, -sn, cs, 0.0, 0.0, -w, -tw], -tau[k]);
    };
    for k in first..last {
        rows(k, &mut |a, b| {
            let v = Vector::from_row_slice(a);
            ata += v * v.transpose();
            atb += v * b;
        });
    }
    // Column scaling, then a pseudo-inverse: columns differ by orders of magnitude.
    let d = Vector::from_iterator(ata.diagonal().iter().map(|v| if *v > 0.0 { 1.0 / v.sqrt() } else { 0.0 }));
    let scaled = Mat::from_fn(|i, j| ata[(i, j)] * d[i] * d[j]);
    let y = scaled.svd(true, true).solve(&atb.component_mul(&d), 1e-12).ok()?;
    let sol = y.component_mul(&d);
    let mut values = [0.0; N_UNKNOWNS];
    values.copy_from_slice(sol.as_slice());
    if !(values[3] > 0.0) {
        return None;
    }
    let mut ssr = 0.0;
    let mut count = 0usize;
    for k in first..last {
        rows(k, &mut |a, b| {
            let e = a.iter().zip(&values).map(|(x, y)| x * y).sum::<f64>() - b;
            ssr += e * e;
            count += 1;
        });
    }
    // The solution's column 4 is pi4 b; UNKNOWN_NAMES has the bias last.
    let v = values;
    let values = [v[0], v[1], v[2], v[3], v[5], v[6], v[7], v[8], v[4] / v[3]];
    Some(LsFit { unknowns: Unknowns { values }, rms: (ssr / count.max(1) as f64).sqrt() })
}
