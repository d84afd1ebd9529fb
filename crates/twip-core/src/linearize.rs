//! Analytic linearization of the plant at the upright equilibrium.
//!
//! With `det0 = pi1 pi3 - pi2²` the small-angle equations give
//! ```text
//! A = | 0  0                 1  0 |      B = | 0                        |
//!     | 0  0                 0  1 |          | 0                        |
//!     | 0  -pi2 pi4 / det0   0  0 |          | (pi3/r + pi2) / det0     |
//!     | 0   pi1 pi4 / det0   0  0 |          | -(pi1 + pi2/r) / det0    |
//! ```
//! whose characteristic polynomial is `s² (s² - A[3][1])`: eigenvalues `0, 0, ±sqrt(pi1 pi4 / det0)`.

use crate::{Model, Real};

/// Continuous-time linearization `s_dot = A s + B tau` at the upright, at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linearization<T> {
    /// State matrix (state order `[x, theta, x_dot, theta_dot]`).
    pub a: [[T; 4]; 4],
    /// Input vector (response to the motor torque [N·m]).
    pub b: [T; 4],
}

/// Linearizes `model` at `theta = 0`, at rest, with zero torque.
#[must_use]
pub fn linearize<T: Real>(model: &Model<T>) -> Linearization<T> {
    let p = model.pi();
    let r = model.params().wheel_radius;
    let (p1, p2, p3, p4) = (p.pi1(), p.pi2(), p.pi3(), p.pi4());
    let det = p1 * p3 - p2 * p2;
    let (z, o) = (T::zero(), T::one());
    Linearization {
        a: [[z, z, o, z], [z, z, z, o], [z, -p2 * p4 / det, z, z], [z, p1 * p4 / det, z, z]],
        b: [z, z, (p3 / r + p2) / det, -(p1 + p2 / r) / det],
    }
}

impl<T: Real> Linearization<T> {
    /// Eigenvalues of `A` as `(re, im)` pairs: `0, 0, +sqrt(a), -sqrt(a)` with `a = A[3][1] > 0`,
    /// from the characteristic polynomial `s² (s² - a)` of this structure.
    #[must_use]
    pub fn eigenvalues(&self) -> [(T, T); 4] {
        let a = self.a[3][1];
        let z = T::zero();
        if a >= z {
            let s = a.sqrt();
            [(s, z), (-s, z), (z, z), (z, z)]
        } else {
            let s = (-a).sqrt();
            [(z, s), (z, -s), (z, z), (z, z)]
        }
    }

    /// The unstable open-loop pole `sqrt(pi1 pi4 / det0)` [rad/s].
    #[must_use]
    pub fn unstable_pole(&self) -> T {
        self.a[3][1].max(T::zero()).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Params, State};

    #[test]
    fn matches_finite_difference_jacobian() {
        // Independent check: central differences of the nonlinear derivative.
        let m = Model::try_new(Params::<f64>::paper()).unwrap();
        let lin = linearize(&m);
        let h = 1e-6;
        for j in 0..4 {
            let mut p = [0.0; 4];
            let mut n = [0.0; 4];
            p[j] = h;
            n[j] = -h;
            let fp = m.derivative(&State::from_array(p), 0.0).to_array();
            let fn_ = m.derivative(&State::from_array(n), 0.0).to_array();
            for i in 0..4 {
                let fd = (fp[i] - fn_[i]) / (2.0 * h);
                assert!(
                    (fd - lin.a[i][j]).abs() < 1e-6 * (1.0 + fd.abs()),
                    "A[{i}][{j}] {fd} vs {}",
                    lin.a[i][j]
                );
            }
        }
        let fp = m.derivative(&State::upright(), h).to_array();
        let fn_ = m.derivative(&State::upright(), -h).to_array();
        for i in 0..4 {
            let fd = (fp[i] - fn_[i]) / (2.0 * h);
            assert!((fd - lin.b[i]).abs() < 1e-6 * (1.0 + fd.abs()), "B[{i}]");
        }
    }

    #[test]
    fn unstable_pole_near_7_5() {
        // docs/CONVENTIONS.md sanity fact: the open-loop upright has an unstable pole near +7.5 rad/s.
        let lin = linearize(&Model::try_new(Params::<f64>::paper()).unwrap());
        let p = lin.unstable_pole();
        assert!((p - 7.53).abs() < 0.01, "{p}");
        // Eigenvalue check: det(A - s I) = s^2 (s^2 - a) vanishes at s = p.
        assert!((p * p - lin.a[3][1]).abs() < 1e-12);
    }
}
