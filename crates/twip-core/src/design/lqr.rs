//! Linear-quadratic regulators from the Riccati solutions.

use super::eig::eig4;
use super::la::{mat, varr, vector};
use super::riccati::{care, dare};
use super::{DesignError, Eigenvalues, Mat4, Vec4};
use crate::Linearization;

/// The weights of an LQR design: `Q = diag(q)` on the state `[x, θ, x', θ']` and `r` on the
/// torque. [`Default`] is the design default of every LQR-based controller (kinds `"lqr"`,
/// `"dlqr"`, `"takagi_sugeno"`, `twip lqr`, the firmware): `Q = diag(10, 10, 1, 0.1)`, `r = 10`.
///
/// ```
/// use twip_core::design::LqrWeights;
/// use twip_core::{Model, Params, linearize};
///
/// let w = LqrWeights::default();
/// assert_eq!((w.q, w.r), ([10.0, 10.0, 1.0, 0.1], 10.0));
/// let lin = linearize(&Model::try_new(Params::<f64>::paper()).unwrap());
/// let k = w.lqr(&lin)?.k;
/// assert!((k[1] + 2.351).abs() < 1e-3, "{k:?}");
/// # Ok::<(), twip_core::design::DesignError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LqrWeights {
    /// The diagonal of the state weight `Q` (each entry ≥ 0), state order `[x, θ, x', θ']`.
    pub q: Vec4,
    /// The input weight `r` (> 0).
    pub r: f64,
}

impl Default for LqrWeights {
    /// `Q = diag(10, 10, 1, 0.1)`, `r = 10`.
    fn default() -> Self {
        Self { q: [10.0, 10.0, 1.0, 0.1], r: 10.0 }
    }
}

impl LqrWeights {
    /// The state weight `Q = diag(q)`.
    #[must_use]
    pub fn q_matrix(&self) -> Mat4 {
        let mut m = [[0.0; 4]; 4];
        for (i, (row, v)) in m.iter_mut().zip(self.q).enumerate() {
            if let Some(x) = row.get_mut(i) {
                *x = v;
            }
        }
        m
    }

    /// The continuous-time [`lqr`] design with these weights on the linearization `lin`.
    ///
    /// # Errors
    /// Those of [`lqr`].
    pub fn lqr(&self, lin: &Linearization<f64>) -> Result<LqrDesign, DesignError> {
        lqr(&lin.a, &lin.b, &self.q_matrix(), self.r)
    }
}

/// A state-feedback design `tau = −K s` with its certificate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LqrDesign {
    /// Gain `K` for `tau = −K (s − s_ref)`, state order `[x, theta, x_dot, theta_dot]`
    /// (units N·m per state unit).
    pub k: Vec4,
    /// The Riccati solution `P` (row-major); `sᵀ P s` is the optimal cost-to-go.
    pub p: Mat4,
    /// Closed-loop eigenvalues of `A − B K` as `(re, im)`, sorted by real part
    /// (continuous: rad/s; discrete: multipliers per sample).
    pub eigenvalues: Eigenvalues,
    /// Absolute Frobenius norm of the Riccati residual.
    pub residual: f64,
    /// Residual relative to the size of the equation's terms (see [`super::RiccatiSolution`]).
    pub relative_residual: f64,
}

impl LqrDesign {
    /// The gain rounded to `f32`, for firmware on a single-precision FPU.
    #[must_use]
    pub fn gain_f32(&self) -> [f32; 4] {
        self.k.map(|k| k as f32)
    }
}

/// Continuous-time LQR: minimizes `∫ sᵀQs + r tau² dt` for `s_dot = A s + b tau`;
/// `K = bᵀP / r` with `P` from [`care`].
///
/// # Errors
/// Those of [`care`].
pub fn lqr(a: &Mat4, b: &Vec4, q: &Mat4, r: f64) -> Result<LqrDesign, DesignError> {
    let sol = care(a, b, q, r)?;
    let (am, bm, p) = (mat(a), vector(b), mat(&sol.p));
    let k = bm.transpose() * p / r;
    let eigenvalues = eig4(&(am - bm * k), "a")?;
    Ok(LqrDesign {
        k: varr(&k.transpose()),
        p: sol.p,
        eigenvalues,
        residual: sol.residual,
        relative_residual: sol.relative_residual,
    })
}

/// Discrete-time LQR: minimizes `Σ sₖᵀQsₖ + r tauₖ²` for `sₖ₊₁ = Ad sₖ + bd tauₖ`;
/// `K = (r + bdᵀPbd)⁻¹ bdᵀ P Ad` with `P` from [`dare`].
///
/// # Errors
/// Those of [`dare`].
pub fn dlqr(ad: &Mat4, bd: &Vec4, q: &Mat4, r: f64) -> Result<LqrDesign, DesignError> {
    let sol = dare(ad, bd, q, r)?;
    let (am, bm, p) = (mat(ad), vector(bd), mat(&sol.p));
    let s = r + (bm.transpose() * p * bm).x;
    if s <= 0.0 {
        return Err(DesignError::NoConvergence("DARE: solution not stabilizing"));
    }
    let k = bm.transpose() * p * am / s;
    let eigenvalues = eig4(&(am - bm * k), "a")?;
    Ok(LqrDesign {
        k: varr(&k.transpose()),
        p: sol.p,
        eigenvalues,
        residual: sol.residual,
        relative_residual: sol.relative_residual,
    })
}
