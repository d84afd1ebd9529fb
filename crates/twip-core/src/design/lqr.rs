//! Linear-quadratic regulators from the Riccati solutions.

use super::eig::eig4;
use super::la::{mat, varr, vector};
use super::riccati::{care, dare};
use super::{DesignError, Eigenvalues, Mat4, Vec4};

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
