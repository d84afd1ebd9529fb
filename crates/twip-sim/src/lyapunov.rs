//! The Lyapunov function of Spong's theorem, evaluated with the plant's *true* inertia, so a user
//! can watch the theorem hold on the fully actuated twin.
//!
//! Corrected forms (docs/PAPER.md), with `x = [q~, q~']`, `σ = q~' + Λ q~`, `Λ`, `K` diagonal:
//! ```text
//! V     = ½ σᵀ M(q) σ + q~ᵀ Λ K q~                 (eq 2.9 without the paper's ½ on the second term)
//! V'    = -xᵀ Q x + σᵀ Y (π~ + u),   Q = diag(Λ K Λ, K)            (eq 2.10)
//! V'   <= -xᵀ Q x + ε ρ / 4          whenever |π~| <= ρ             (eq 2.15; the paper has ε ρ / 2)
//! V' < 0 outside the ball |x| <= w,  w² = ε ρ / (4 λmin(Q))          (eq 2.12)
//! ```

use twip_core::control::spong::RobustGains;
use twip_core::{Model, Setpoint, State};

/// Evaluates `V`, the bound of eq 2.15 and the ultimate bound for one set of gains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LyapunovMonitor {
    model: Model<f64>,
    gains: RobustGains<f64>,
}

/// Column names the monitor adds to `trajectory.csv`.
pub const COLUMNS: [&str; 4] = ["V", "V_dot", "V_dot_bound", "x_norm"];

impl LyapunovMonitor {
    /// A monitor for the true plant `model` and the law's gains.
    #[must_use]
    pub fn new(model: Model<f64>, gains: RobustGains<f64>) -> Self {
        Self { model, gains }
    }

    /// `(q~, q~')` for state `s` and setpoint `sp` (tilt setpoint 0).
    fn errors(s: &State<f64>, sp: &Setpoint<f64>) -> ([f64; 2], [f64; 2]) {
        ([s.x - sp.x, s.theta], [s.x_dot - sp.x_dot, s.theta_dot])
    }

    /// `V(t)` with the true `M(q)`.
    #[must_use]
    pub fn v(&self, s: &State<f64>, sp: &Setpoint<f64>) -> f64 {
        let (q, qd) = Self::errors(s, sp);
        let [l0, l1] = self.gains.lambda;
        let [k0, k1] = self.gains.k;
        let sig = [qd[0] + l0 * q[0], qd[1] + l1 * q[1]];
        let m = self.model.mass_matrix(s.theta);
        let kin =
            0.5 * (m[0][0] * sig[0] * sig[0] + 2.0 * m[0][1] * sig[0] * sig[1] + m[1][1] * sig[1] * sig[1]);
        kin + l0 * k0 * q[0] * q[0] + l1 * k1 * q[1] * q[1]
    }

    /// `|x| = |[q~, q~']|`.
    #[must_use]
    pub fn x_norm(s: &State<f64>, sp: &Setpoint<f64>) -> f64 {
        let (q, qd) = Self::errors(s, sp);
        (q[0] * q[0] + q[1] * q[1] + qd[0] * qd[0] + qd[1] * qd[1]).sqrt()
    }

    /// The right-hand side of eq 2.15 (corrected): `-xᵀ Q x + ε ρ / 4`.
    #[must_use]
    pub fn v_dot_bound(&self, s: &State<f64>, sp: &Setpoint<f64>) -> f64 {
        let (q, qd) = Self::errors(s, sp);
        let g = &self.gains;
        let quad = g.lambda[0] * g.k[0] * g.lambda[0] * q[0] * q[0]
            + g.lambda[1] * g.k[1] * g.lambda[1] * q[1] * q[1]
            + g.k[0] * qd[0] * qd[0]
            + g.k[1] * qd[1] * qd[1];
        -quad + g.eps * g.rho / 4.0
    }

    /// `λmin(Q)` with `Q = diag(Λ K Λ, K)`.
    #[must_use]
    pub fn lambda_min_q(&self) -> f64 {
        let g = &self.gains;
        [g.lambda[0] * g.k[0] * g.lambda[0], g.lambda[1] * g.k[1] * g.lambda[1], g.k[0], g.k[1]]
            .into_iter()
            .fold(f64::INFINITY, f64::min)
    }

    /// Radius `w` of the ball outside which `V' < 0` (eq 2.12 corrected): `w² = ε ρ / (4 λmin(Q))`.
    #[must_use]
    pub fn ball_radius(&self) -> f64 {
        (self.gains.eps * self.gains.rho / (4.0 * self.lambda_min_q())).sqrt()
    }

    /// `V = xᵀ P(θ) x` with `P = [[½ΛMΛ + ΛK, ½ΛM], [½MΛ, ½M]]`: its extreme eigenvalues over
    /// `θ` (sampled on 721 points of `[-π, π]`), as `(min, max)`.
    #[must_use]
    pub fn p_eigen_range(&self) -> (f64, f64) {
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        for i in 0..=720 {
            let th = -core::f64::consts::PI + i as f64 * core::f64::consts::PI / 360.0;
            let p = self.p_matrix(th);
            let (a, b) = sym_eig_range(&p);
            lo = lo.min(a);
            hi = hi.max(b);
        }
        (lo, hi)
    }

    /// The ultimate bound: the smallest level `c` of `V` whose sub-level set contains the ball of
    /// radius `w` (`c = λmax(P) w²`), and the radius in `x` that level set reaches
    /// (`sqrt(c / λmin(P))`).
    #[must_use]
    pub fn ultimate_bound(&self) -> (f64, f64) {
        let (lo, hi) = self.p_eigen_range();
        let w = self.ball_radius();
        let c = hi * w * w;
        (c, (c / lo).sqrt())
    }

    fn p_matrix(&self, theta: f64) -> [[f64; 4]; 4] {
        let m = self.model.mass_matrix(theta);
        let l = [self.gains.lambda[0], self.gains.lambda[1]];
        let k = [self.gains.k[0], self.gains.k[1]];
        let mut p = [[0.0; 4]; 4];
        for i in 0..2 {
            for j in 0..2 {
                p[i][j] = 0.5 * l[i] * m[i][j] * l[j] + if i == j { l[i] * k[i] } else { 0.0 };
                p[i][j + 2] = 0.5 * l[i] * m[i][j];
                p[i + 2][j] = 0.5 * m[i][j] * l[j];
                p[i + 2][j + 2] = 0.5 * m[i][j];
            }
        }
        p
    }
}

/// Smallest and largest eigenvalue of a symmetric 4×4 matrix (cyclic Jacobi rotations).
fn sym_eig_range(a: &[[f64; 4]; 4]) -> (f64, f64) {
    let mut a = *a;
    for _sweep in 0..50 {
        let off: f64 = (0..4)
            .flat_map(|i| (0..4).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum();
        if off < 1e-30 {
            break;
        }
        for p in 0..4 {
            for q in p + 1..4 {
                if a[p][q].abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for row in a.iter_mut() {
                    let (akp, akq) = (row[p], row[q]);
                    row[p] = c * akp - s * akq;
                    row[q] = s * akp + c * akq;
                }
                let (rp, rq) = (a[p], a[q]);
                for k in 0..4 {
                    a[p][k] = c * rp[k] - s * rq[k];
                    a[q][k] = s * rp[k] + c * rq[k];
                }
            }
        }
    }
    let d = [a[0][0], a[1][1], a[2][2], a[3][3]];
    (d.iter().copied().fold(f64::INFINITY, f64::min), d.iter().copied().fold(f64::NEG_INFINITY, f64::max))
}

#[cfg(test)]
mod tests {
    use super::*;
    use twip_core::Params;

    #[test]
    fn jacobi_eigenvalues_of_a_known_matrix() {
        // diag(1, 2, 3, 4) rotated in the (0, 1) plane by 45°: eigenvalues unchanged.
        let a = [[1.5, 0.5, 0.0, 0.0], [0.5, 1.5, 0.0, 0.0], [0.0, 0.0, 3.0, 0.0], [0.0, 0.0, 0.0, 4.0]];
        let (lo, hi) = sym_eig_range(&a);
        assert!((lo - 1.0).abs() < 1e-12 && (hi - 4.0).abs() < 1e-12);
    }

    #[test]
    fn v_matches_its_quadratic_form() {
        // V computed from sigma must equal x^T P x.
        let m = LyapunovMonitor::new(Model::try_new(Params::paper()).unwrap(), RobustGains::diag(20.0));
        let s = State::new(0.3, -0.2, 0.5, 1.1);
        let sp = Setpoint { x: 0.1, x_dot: 0.2, x_ddot: 0.0 };
        let x = [0.2, -0.2, 0.3, 1.1];
        let p = m.p_matrix(s.theta);
        let quad: f64 = (0..4).map(|i| (0..4).map(|j| x[i] * p[i][j] * x[j]).sum::<f64>()).sum();
        assert!((m.v(&s, &sp) - quad).abs() < 1e-12);
    }
}
