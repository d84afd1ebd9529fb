//! The refinement: multi-step output-error minimization, consistent in closed loop.
//!
//! The log is cut into windows of `H` samples. In each, twip's plant (`unknowns::plant`) is
//! integrated from a free initial state `z_w` under the logged command, delayed, and held; the
//! residuals are the predicted minus the measured `x`, `theta` (with its bias) and gyro rate, each
//! divided by its noise level. The unknowns — the nine of [`crate::unknowns`] plus four per
//! window — minimize the sum of squares by Levenberg–Marquardt. The predictions depend on the
//! noise only through the commands, which depend on past noise alone, so with white measurement
//! noise the residual at a sample is independent of its prediction: the estimate is consistent in
//! closed loop (an equation-error estimate is not: its regressors carry the noise).
//!
//! The Jacobian is block-arrow shaped (every window sees the nine unknowns and its own four), so
//! each step is solved through the Schur complement on the nine: a dense solver would factor a
//! matrix of `3 H W` rows and `9 + 4 W` columns (for a 60 s, 200 Hz log in 0.2 s windows, 36,000
//! × 1,209) per step. Derivatives are forward differences.

use crate::prepared::Prepared;
use crate::unknowns::{N_UNKNOWNS, Unknowns, index, plant, step};
use nalgebra::{Matrix4, SMatrix, SVector, Vector4};
use rayon::prelude::*;
use twip_core::State;
use twip_sim::plant::Plant;

type PMat = SMatrix<f64, N_UNKNOWNS, N_UNKNOWNS>;
type PVec = SVector<f64, N_UNKNOWNS>;
type PZ = SMatrix<f64, N_UNKNOWNS, 4>;

/// A window: samples `start .. start + len`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Window {
    /// First sample.
    pub start: usize,
    /// Number of samples.
    pub len: usize,
}

/// Windows of `len` samples covering `first..n` (a short remainder joins the last window).
pub(crate) fn windows(first: usize, n: usize, len: usize) -> Vec<Window> {
    let mut out = Vec::new();
    let mut s = first;
    while s + len <= n {
        out.push(Window { start: s, len });
        s += len;
    }
    if let Some(last) = out.last_mut() {
        last.len = n - last.start;
    }
    out
}

/// The output-error problem of one log.
pub(crate) struct Problem<'a> {
    /// The log's signals.
    pub prep: &'a Prepared<'a>,
    /// The torque acting during each sample.
    pub applied: Vec<f64>,
    /// Wheel radius \[m\].
    pub r: f64,
    /// Coulomb smoothing width.
    pub smoothing: f64,
    /// RK4 steps per sample.
    pub substeps: usize,
    /// `1 / sigma` of `x`, `theta`, gyro (0: channel unused).
    pub weights: [f64; 3],
    /// The windows.
    pub windows: Vec<Window>,
}

#[derive(Clone, Copy)]
struct Blocks {
    ata: PMat,
    atb: PZ,
    btb: Matrix4<f64>,
    atr: PVec,
    btr: Vector4<f64>,
    rtr: f64,
}

/// The result of a minimization.
#[derive(Clone, Debug)]
pub(crate) struct Solution {
    /// The nine unknowns.
    pub u: Unknowns,
    /// Each window's initial state.
    pub z: Vec<State<f64>>,
    /// The weighted sum of squares.
    pub cost: f64,
    /// Covariance of the nine unknowns (residual variance times the inverse reduced normal matrix;
    /// zero rows for fixed unknowns).
    pub covariance: PMat,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
    /// Root-mean-square unweighted residual per channel.
    pub rms: [f64; 3],
}

/// The plant for `u`, the perturbed copies for the derivatives and their steps.
struct Plants {
    base: Plant,
    bias: f64,
    perturbed: Vec<(Plant, f64, f64)>,
}

impl Problem<'_> {
    /// The same problem on every `every`-th window only.
    #[must_use]
    pub fn thinned(mut self, every: usize) -> Self {
        self.windows = self.windows.into_iter().step_by(every.max(1)).collect();
        self
    }

    fn channels(&self) -> usize {
        self.weights.iter().filter(|w| **w > 0.0).count()
    }

    /// Appends the weighted residuals of window `w` from `z` to `out`; `None` if the prediction
    /// is not finite.
    fn residuals(
        &self,
        plant: &Plant,
        bias: f64,
        w: Window,
        z: &State<f64>,
        out: &mut Vec<f64>,
    ) -> Option<()> {
        let log = self.prep.log;
        let [wx, wt, wg] = self.weights;
        let mut s = *z;
        for k in w.start..w.start + w.len {
            if wx > 0.0 {
                out.push((s.x - log.x[k]) * wx);
            }
            if wt > 0.0 {
                out.push((s.theta + bias - log.theta[k]) * wt);
            }
            if wg > 0.0
                && let Some(g) = &log.theta_dot
            {
                out.push((s.theta_dot - g[k]) * wg);
            }
            s = step(plant, &s, self.applied[k], self.prep.h, self.substeps);
            if !s.is_finite() || s.theta.abs() > 10.0 {
                return None;
            }
        }
        Some(())
    }

    /// `∂r/∂bias`: the tilt channel's weight in its rows, zero elsewhere.
    fn bias_column(&self, w: Window, a: &mut [[f64; N_UNKNOWNS]], j: usize) {
        let used: Vec<usize> = (0..3).filter(|c| self.weights[*c] > 0.0).collect();
        let theta_row = used.iter().position(|c| *c == 1);
        for (i, row) in a.iter_mut().enumerate().take(w.len * used.len()) {
            row[j] = match theta_row {
                Some(t) if i % used.len() == t => self.weights[1],
                _ => 0.0,
            };
        }
    }

    fn plants(&self, u: &Unknowns, scales: &[f64; N_UNKNOWNS], fixed: bool) -> Option<Plants> {
        let base = plant(u, self.r, self.smoothing)?;
        let mut perturbed = Vec::new();
        if !fixed {
            for (j, scale) in scales.iter().enumerate() {
                let h = 1e-6 * scale.max(u.values[j].abs());
                let mut v = *u;
                v.values[j] += h;
                let p = if j == index::BIAS { base.clone() } else { plant(&v, self.r, self.smoothing)? };
                perturbed.push((p, v.theta_bias(), h));
            }
        }
        Some(Plants { base, bias: u.theta_bias(), perturbed })
    }

    fn cost(&self, plants: &Plants, z: &[State<f64>]) -> Option<f64> {
        self.windows
            .par_iter()
            .zip(z)
            .map(|(w, z)| {
                let mut r = Vec::with_capacity(w.len * 3);
                self.residuals(&plants.base, plants.bias, *w, z, &mut r)?;
                Some(r.iter().map(|v| v * v).sum::<f64>())
            })
            .sum()
    }

    fn blocks(&self, plants: &Plants, w: Window, z: &State<f64>) -> Option<Blocks> {
        let mut r0 = Vec::with_capacity(w.len * 3);
        self.residuals(&plants.base, plants.bias, w, z, &mut r0)?;
        let m = r0.len();
        let mut a = vec![[0.0; N_UNKNOWNS]; m];
        let mut b = vec![[0.0; 4]; m];
        let mut rj = Vec::with_capacity(m);
        for (j, (p, bias, h)) in plants.perturbed.iter().enumerate() {
            if j == index::BIAS {
                // The bias only shifts the tilt channel: its column is that channel's weight.
                self.bias_column(w, &mut a, j);
                continue;
            }
            rj.clear();
            self.residuals(p, *bias, w, z, &mut rj)?;
            for i in 0..m {
                a[i][j] = (rj[i] - r0[i]) / h;
            }
        }
        let zs = z_steps(z);
        for (i, hz) in zs.iter().enumerate() {
            let mut arr = z.to_array();
            arr[i] += hz;
            rj.clear();
            self.residuals(&plants.base, plants.bias, w, &State::from_array(arr), &mut rj)?;
            for k in 0..m {
                b[k][i] = (rj[k] - r0[k]) / hz;
            }
        }
        let mut bl = Blocks {
            ata: PMat::zeros(),
            atb: PZ::zeros(),
            btb: Matrix4::zeros(),
            atr: PVec::zeros(),
            btr: Vector4::zeros(),
            rtr: 0.0,
        };
        for i in 0..m {
            let av = PVec::from_row_slice(&a[i]);
            let bv = Vector4::from_row_slice(&b[i]);
            bl.ata += av * av.transpose();
            bl.atb += av * bv.transpose();
            bl.btb += bv * bv.transpose();
            bl.atr += av * r0[i];
            bl.btr += bv * r0[i];
            bl.rtr += r0[i] * r0[i];
        }
        Some(bl)
    }

    /// Minimizes over the unknowns (all nine, or none when `fixed`: then only the windows'
    /// initial states move) from `u` and `z`.
    pub fn solve(
        &self,
        mut u: Unknowns,
        mut z: Vec<State<f64>>,
        scales: &[f64; N_UNKNOWNS],
        fixed: bool,
        max_iterations: usize,
    ) -> Result<Solution, String> {
        let mut lambda = 1e-3;
        let mut iterations = 0;
        let mut blocks;
        loop {
            let plants = self.plants(&u, scales, fixed).ok_or("the estimate is not a physical robot")?;
            blocks = self.all_blocks(&plants, &z).ok_or("the prediction diverged")?;
            let cost: f64 = blocks.iter().map(|b| b.rtr).sum();
            if iterations >= max_iterations {
                break;
            }
            iterations += 1;
            let mut improved = None;
            while lambda < 1e12 {
                if let Some((du, dz)) = damped_step(&blocks, lambda, fixed) {
                    let mut cand = u;
                    for (v, d) in cand.values.iter_mut().zip(du.iter()) {
                        *v += d;
                    }
                    let cz: Vec<State<f64>> =
                        z.iter().zip(&dz).map(|(s, d)| State::from_array(add4(s.to_array(), *d))).collect();
                    if let Some(c) = self.plants(&cand, scales, true).and_then(|p| self.cost(&p, &cz))
                        && c < cost
                    {
                        improved = Some((cand, cz, c));
                        lambda = (lambda / 3.0).max(1e-12);
                        break;
                    }
                }
                lambda *= 4.0;
            }
            match improved {
                Some((cand, cz, c)) => {
                    u = cand;
                    z = cz;
                    if cost - c <= 1e-7 * cost {
                        break;
                    }
                }
                None => break,
            }
        }
        let plants = self.plants(&u, scales, fixed).ok_or("the estimate is not a physical robot")?;
        let blocks = self.all_blocks(&plants, &z).ok_or("the prediction diverged")?;
        let cost: f64 = blocks.iter().map(|b| b.rtr).sum();
        let residuals = self.windows.iter().map(|w| w.len).sum::<usize>() * self.channels();
        let dof =
            residuals.saturating_sub(4 * self.windows.len() + if fixed { 0 } else { N_UNKNOWNS }).max(1);
        let covariance = if fixed {
            PMat::zeros()
        } else {
            schur(&blocks, 0.0).0.try_inverse().map_or(PMat::zeros(), |inv| inv * (cost / dof as f64))
        };
        let rms = self.channel_rms(&plants, &z);
        Ok(Solution { u, z, cost, covariance, iterations, rms })
    }

    fn all_blocks(&self, plants: &Plants, z: &[State<f64>]) -> Option<Vec<Blocks>> {
        self.windows.par_iter().zip(z).map(|(w, z)| self.blocks(plants, *w, z)).collect()
    }

    /// Root-mean-square unweighted residual of each channel.
    fn channel_rms(&self, plants: &Plants, z: &[State<f64>]) -> [f64; 3] {
        let mut sums = [0.0; 3];
        let mut count = 0usize;
        let used: Vec<usize> = (0..3).filter(|c| self.weights[*c] > 0.0).collect();
        for (w, z) in self.windows.iter().zip(z) {
            let mut r = Vec::new();
            if self.residuals(&plants.base, plants.bias, *w, z, &mut r).is_none() {
                return [f64::INFINITY; 3];
            }
            for row in r.chunks_exact(used.len()) {
                for (v, c) in row.iter().zip(&used) {
                    sums[*c] += (v / self.weights[*c]).powi(2);
                }
                count += 1;
            }
        }
        sums.map(|s| (s / count.max(1) as f64).sqrt())
    }

    /// The predicted state at every sample of every window (the multi-step prediction).
    pub fn trajectory(&self, u: &Unknowns, z: &[State<f64>]) -> Option<Vec<(usize, State<f64>)>> {
        let p = plant(u, self.r, self.smoothing)?;
        let mut out = Vec::new();
        for (w, z) in self.windows.iter().zip(z) {
            let mut s = *z;
            for k in w.start..w.start + w.len {
                out.push((k, s));
                s = step(&p, &s, self.applied[k], self.prep.h, self.substeps);
            }
        }
        Some(out)
    }
}

fn add4(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]]
}

/// Finite-difference steps for the initial state `[x, theta, x_dot, theta_dot]`.
fn z_steps(z: &State<f64>) -> [f64; 4] {
    [1e-7 * (1.0 + z.x.abs()), 1e-7, 1e-6, 1e-6]
}

/// `S = U − Σ W V⁻¹ Wᵀ` and `rhs = −g + Σ W V⁻¹ g_w` with Marquardt's damping `lambda`.
fn schur(blocks: &[Blocks], lambda: f64) -> (PMat, PVec) {
    let mut s = PMat::zeros();
    let mut rhs = PVec::zeros();
    for b in blocks {
        s += b.ata;
        rhs -= b.atr;
        if let Some(vinv) = damp4(&b.btb, lambda).try_inverse() {
            let wv = b.atb * vinv;
            s -= wv * b.atb.transpose();
            rhs += wv * b.btr;
        }
    }
    let floor = 1e-14 * s.diagonal().max().max(1e-300);
    for i in 0..N_UNKNOWNS {
        s[(i, i)] += lambda * s[(i, i)].max(floor) + if lambda > 0.0 { floor } else { 0.0 };
    }
    (s, rhs)
}

fn damp4(v: &Matrix4<f64>, lambda: f64) -> Matrix4<f64> {
    let mut d = *v;
    let floor = 1e-14 * v.diagonal().max().max(1e-300);
    for i in 0..4 {
        d[(i, i)] += lambda * d[(i, i)].max(floor) + floor;
    }
    d
}

/// The damped Gauss–Newton step for the unknowns and every window's initial state.
fn damped_step(blocks: &[Blocks], lambda: f64, fixed: bool) -> Option<(PVec, Vec<[f64; 4]>)> {
    let du = if fixed {
        PVec::zeros()
    } else {
        let (s, rhs) = schur(blocks, lambda);
        s.cholesky()?.solve(&rhs)
    };
    let dz = blocks
        .iter()
        .map(|b| {
            let v = damp4(&b.btb, lambda).try_inverse()?;
            let d = v * (-b.btr - b.atb.transpose() * du);
            Some([d[0], d[1], d[2], d[3]])
        })
        .collect::<Option<Vec<_>>>()?;
    Some((du, dz))
}
