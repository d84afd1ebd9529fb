//! Spong's robust control law with a boundary layer (paper eqs 2.3–2.8, corrected as in
//! docs/CONVENTIONS.md), its adaptive uncertainty bound, and Slotine–Li parameter adaptation.
//!
//! With `q = [x, theta]`, `q_d = [x_d, 0]`:
//! ```text
//! q~ = q - q_d,  q~' = q' - q_d',  q_r' = q_d' - Λ q~,  q_r'' = q_d'' - Λ q~',  σ = q~' + Λ q~
//! w = Yᵀ σ            (Y = Y(q, q', q_r', q_r''), the 2×4 regressor)
//! u = -ρ w / |w|      if |w| >  ε
//! u = -ρ w / ε        if |w| <= ε          (the paper's eq 2.8 misprints ρ² here)
//! τ_vec = Y (π0 + u) - K σ
//! ```
//! Adaptive bound (the paper's `ρ̂`, never defined there): `ρ̂ ← min(ρ_max, ρ̂ + dt (γ |w| - leak (ρ̂ - ρ0)))`,
//! explicit Euler with the sample period. Slotine–Li: `π̂' = -Γ Yᵀ σ`, same discretization.
//!
//! Source: M. W. Spong, "On the robust control of robot manipulators", IEEE TAC 37(11), 1992;
//! J.-J. Slotine and W. Li, "On the adaptive control of robot manipulators", IJRR 6(3), 1987.

use crate::model::regressor_times;
use crate::validate::{Field, Limit, Range};
use crate::{Model, ParamError, Pi, Real, Setpoint, State};

/// The settings of [`RobustGains`] and [`AdaptiveBound`] with their allowed ranges (names as in
/// scenario files).
pub mod fields {
    use super::{Field, Range};

    /// Each diagonal entry of `Λ` [1/s], > 0.
    pub const LAMBDA: Field = Field::new("lambda", Range::POSITIVE);
    /// Each diagonal entry of `K`, > 0.
    pub const K: Field = Field::new("k", Range::POSITIVE);
    /// The uncertainty bound `ρ`, ≥ 0.
    pub const RHO: Field = Field::new("rho", Range::NONNEGATIVE);
    /// The boundary-layer width `ε`, > 0.
    pub const EPS: Field = Field::new("eps", Range::POSITIVE);
    /// The adaptation gain `γ` of the bound, ≥ 0.
    pub const GAMMA: Field = Field::new("gamma", Range::NONNEGATIVE);
    /// The leakage rate [1/s], ≥ 0.
    pub const LEAK: Field = Field::new("leak", Range::NONNEGATIVE);
    /// The initial and resting bound `ρ0`, ≥ 0.
    pub const RHO0: Field = Field::new("rho0", Range::NONNEGATIVE);
    /// The cap `ρ_max`, ≥ 0 and at least `ρ0` ([`super::AdaptiveBound::rho_max_range`]).
    pub const RHO_MAX: Field = Field::new("rho_max", Range::NONNEGATIVE);
}

/// Gains of the robust law: `Λ = diag(lambda)`, `K = diag(k)`, bound `ρ` [parameter units] and
/// boundary-layer width `ε` [units of `|Yᵀσ|`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobustGains<T> {
    /// Diagonal of `Λ` [1/s].
    pub lambda: [T; 2],
    /// Diagonal of `K`.
    pub k: [T; 2],
    /// Uncertainty bound `ρ` (the initial `ρ̂` when adaptive).
    pub rho: T,
    /// Boundary-layer width `ε`.
    pub eps: T,
}

impl<T: Real> RobustGains<T> {
    /// `Λ = K = diag(g, g)`, `ρ = 0.3`, `ε = 0.5`.
    #[must_use]
    pub fn diag(g: T) -> Self {
        Self { lambda: [g, g], k: [g, g], rho: T::of(0.3), eps: T::of(0.5) }
    }

    /// Checks that every gain is finite and > 0 (ρ may be 0): the ranges of [`fields`].
    pub fn validate(&self) -> Result<(), ParamError> {
        fields::LAMBDA.check_all(&self.lambda)?;
        fields::K.check_all(&self.k)?;
        fields::EPS.check(self.eps)?;
        fields::RHO.check(self.rho)?;
        Ok(())
    }
}

/// The adaptive uncertainty bound `ρ̂' = γ |w| - leak (ρ̂ - ρ0)`, capped at `ρ_max`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveBound<T> {
    /// Adaptation gain `γ`.
    pub gamma: T,
    /// Leakage rate toward `ρ0` [1/s].
    pub leak: T,
    /// Initial and resting value `ρ0`.
    pub rho0: T,
    /// Cap `ρ_max`.
    pub rho_max: T,
}

impl<T: Real> AdaptiveBound<T> {
    /// The cascade's defaults for the paper's robot: `γ = 1`, `leak = 0.1`, `ρ0 = 0.3`, `ρ_max = 1`.
    #[must_use]
    pub fn paper() -> Self {
        Self { gamma: T::one(), leak: T::of(0.1), rho0: T::of(0.3), rho_max: T::one() }
    }

    /// Checks that all fields are finite and non-negative and `ρ0 <= ρ_max` (the ranges of
    /// [`fields`] and [`rho_max_range`](Self::rho_max_range)).
    pub fn validate(&self) -> Result<(), ParamError> {
        fields::GAMMA.check(self.gamma)?;
        fields::LEAK.check(self.leak)?;
        fields::RHO0.check(self.rho0)?;
        fields::RHO_MAX.check(self.rho_max)?;
        self.rho_max_range().check(fields::RHO_MAX.name, self.rho_max)?;
        Ok(())
    }

    /// The values `ρ_max` may take with this `ρ0`: `ρ0` or greater.
    #[must_use]
    pub fn rho_max_range(&self) -> Range {
        Range { lo: Some(Limit::inclusive(self.rho0.to_f64()).named("rho0")), hi: None }
    }

    /// One update of `ρ̂` over `dt` given `|w|`; never below 0, never above `ρ_max`.
    #[inline]
    #[must_use]
    pub fn step(&self, rho_hat: T, w_abs: T, dt: T) -> T {
        let next = rho_hat + dt * (self.gamma * w_abs - self.leak * (rho_hat - self.rho0));
        if next.is_finite() { next.max(T::zero()).min(self.rho_max) } else { self.rho_max }
    }
}

/// The robust term `u` of eq 2.8 (corrected): `-ρ w/|w|` outside the boundary layer,
/// `-ρ w/ε` inside. Works for any length of `w`.
#[inline]
pub fn robust_term<T: Real, const P: usize>(w: &[T; P], rho: T, eps: T) -> [T; P] {
    let norm = w.iter().fold(T::zero(), |a, &v| a + v * v).sqrt();
    let scale = if norm > eps { rho / norm } else { rho / eps };
    let mut u = [T::zero(); P];
    for (ui, &wi) in u.iter_mut().zip(w) {
        *ui = -scale * wi;
    }
    u
}

/// Everything one evaluation of the law computed.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpongTerms<T> {
    /// Position error `q~ = [x - x_d, theta]`.
    pub q_tilde: [T; 2],
    /// Velocity error `q~'`.
    pub q_tilde_dot: [T; 2],
    /// `σ = q~' + Λ q~`.
    pub sigma: [T; 2],
    /// `w = Yᵀ σ`.
    pub w: [T; 4],
    /// `|w|`.
    pub w_norm: T,
    /// The robust term `u`.
    pub u: [T; 4],
    /// The generalized force `τ_vec = Y (π0 + u) - K σ` `[N, N·m]`.
    pub tau_vec: [T; 2],
}

/// Evaluates the robust law for state `s`, position setpoint `sp` (tilt setpoint 0), nominal
/// parameters `pi0` and bound `rho`.
#[must_use]
pub fn spong_law<T: Real>(
    gains: &RobustGains<T>,
    pi0: &Pi<T>,
    rho: T,
    s: &State<T>,
    sp: &Setpoint<T>,
) -> SpongTerms<T> {
    let [l0, l1] = gains.lambda;
    let q_tilde = [s.x - sp.x, s.theta];
    let q_tilde_dot = [s.x_dot - sp.x_dot, s.theta_dot];
    let q_dot_r = [sp.x_dot - l0 * q_tilde[0], -l1 * q_tilde[1]];
    let q_ddot_r = [sp.x_ddot - l0 * q_tilde_dot[0], -l1 * q_tilde_dot[1]];
    let sigma = [q_tilde_dot[0] + l0 * q_tilde[0], q_tilde_dot[1] + l1 * q_tilde[1]];
    let y = Model::regressor(s.theta, s.theta_dot, q_dot_r, q_ddot_r);
    let [y0, y1] = y;
    let mut w = [T::zero(); 4];
    for ((wj, a), b) in w.iter_mut().zip(y0).zip(y1) {
        *wj = a * sigma[0] + b * sigma[1];
    }
    let w_norm = w.iter().fold(T::zero(), |a, &v| a + v * v).sqrt();
    let u = robust_term(&w, rho, gains.eps);
    let mut p = pi0.0;
    for (pj, uj) in p.iter_mut().zip(u) {
        *pj = *pj + uj;
    }
    let yp = regressor_times(&y, &Pi(p));
    let tau_vec = [yp[0] - gains.k[0] * sigma[0], yp[1] - gains.k[1] * sigma[1]];
    SpongTerms { q_tilde, q_tilde_dot, sigma, w, w_norm, u, tau_vec }
}

/// Slotine–Li parameter adaptation `π̂ ← π̂ - dt Γ Yᵀσ` (with `Γ = diag(gamma)`); returns the new `π̂`.
#[must_use]
pub fn slotine_li_step<T: Real>(pi_hat: &Pi<T>, gamma: &[T; 4], w: &[T; 4], dt: T) -> Pi<T> {
    let mut p = pi_hat.0;
    for ((pj, g), wj) in p.iter_mut().zip(gamma).zip(w) {
        *pj = *pj - dt * *g * *wj;
    }
    Pi(p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Params;

    #[test]
    fn both_branches_of_the_robust_term() {
        // Outside the layer u has norm rho; inside it is linear in w with slope rho/eps.
        let u = robust_term(&[3.0f64, 4.0], 2.0, 1.0);
        assert!((u[0] + 1.2).abs() < 1e-15 && (u[1] + 1.6).abs() < 1e-15);
        let u = robust_term(&[0.3f64, 0.4], 2.0, 1.0);
        assert!((u[0] + 0.6).abs() < 1e-15 && (u[1] + 0.8).abs() < 1e-15);
        // Continuous at |w| = eps.
        let a = robust_term(&[0.6f64, 0.8], 2.0, 1.0);
        assert!((a[0] + 1.2).abs() < 1e-15);
        assert_eq!(robust_term(&[0.0f64, 0.0], 2.0, 1.0), [0.0, 0.0]);
    }

    #[test]
    fn zero_error_on_the_reference_gives_the_nominal_feedforward() {
        // At rest upright on a resting reference: sigma = 0, w = 0, tau_vec = Y pi0 = G(0) = 0.
        let pi0 = Params::<f64>::paper().pi();
        let t = spong_law(&RobustGains::diag(20.0), &pi0, 0.3, &State::upright(), &Setpoint::default());
        assert_eq!(t.tau_vec, [0.0, 0.0]);
        assert_eq!(t.w_norm, 0.0);
    }

    #[test]
    fn adaptive_bound_is_capped_and_leaks() {
        let a = AdaptiveBound::<f64>::paper();
        assert_eq!(a.step(0.9, 1e6, 1.0), 1.0);
        let r = a.step(0.8, 0.0, 1.0);
        assert!((r - (0.8 - 0.1 * 0.5)).abs() < 1e-15);
        assert!(a.step(0.3, f64::NAN, 1e-3).is_finite());
    }
}
