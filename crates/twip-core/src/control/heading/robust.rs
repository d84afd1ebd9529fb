//! The paper's adaptive-robust law on the yaw row: Spong's robust control with a boundary layer
//! and the adaptive bound (paper eqs 2.3–2.8, [`crate::control::spong`]) on the one, fully
//! actuated, turning degree of freedom.
//!
//! # Law
//!
//! ```text
//! e = ψ − ψ_d,  ė = ψ̇ − ψ̇_d,  σ = ė + λ e,  ψ̇_r = ψ̇_d − λ e,  ψ̈_r = ψ̈_d − λ ė
//! Y  = yaw_regressor(state, ψ̇_r, ψ̈_r)             (1×3:  Y · [a, k, π2] = J ψ̈_r + ½ J̇ (ψ̇ + ψ̇_r) + π2 s ẋ ψ̇)
//! w  = Yᵀ σ                                        (a 3-vector: one row)
//! u  = robust_term(w, ρ̂, ε)                       (−ρ̂ w/|w| outside the layer |w| ≤ ε, −ρ̂ w/ε inside)
//! f_ψ = Y (π0 + u) − k σ,     Δτ = f_ψ / (d/2r)_b   (π0 = [a, k, π2] of the belief)
//! ρ̂ ← AdaptiveBound::step(ρ̂, |w|, dt)             (after the torque is computed)
//! ```
//!
//! # Why it works (Spong 1992, on this row)
//!
//! The yaw row `J ψ̈ + (J̇ + π2 s ẋ) ψ̇ = (d/2r) Δτ` is linear in `π = [a, k, π2]` and has
//! `J̇/2 = k s c θ̇`. With the regressor's split of the Coriolis term, the closed loop is
//! ```text
//! J σ̇ + ½ J̇ σ = Y (π0 − π + u) − k σ,      V = ½ J σ²,      V̇ = wᵀ (π0 − π + u) − k σ²
//! ```
//! If `‖π − π0‖ ≤ ρ̂`: outside the layer `wᵀ(π0 − π) − ρ̂ |w| ≤ 0`, so `V̇ ≤ −k σ²`; inside it
//! `V̇ ≤ −k σ² + ρ̂ |w| − ρ̂ |w|²/ε ≤ −k σ² + ρ̂ ε / 4`. Hence `σ` enters and stays in
//! `σ² ≤ (J_max / J_min) ρ̂ ε / (4 k)` (uniform ultimate boundedness), and the heading error, the
//! output of `ė = −λ e + σ`, in `|e| ≤ |σ|_max / λ`. With `ρ̂ = 0` and a belief equal to the
//! plant, `V̇ = −k σ²` exactly.
//!
//! **A wrong lever** `(d/2r)_b ≠ d/2r` is a parameter error too: the plant applies
//! `β f_ψ`, `β = (d/2r) / (d/2r)_b`, and dividing its row by `β` gives the same row with
//! `π / β`; the bound needed is `ρ ≥ ‖π/β − π0‖`.
//!
//! The bound estimate `ρ̂` starts at `ρ0` and never falls below it (the leak pulls it back to
//! `ρ0`; `γ |w| ≥ 0`), so `ρ0 ≥ ‖π/β − π0‖` is enough for the guarantee.
//!
//! # Defaults
//!
//! [`HeadingRobustConfig::paper`]: `λ = 6 /s` (the bandwidth of [`super::HeadingPd`]),
//! `k = 0.04 N·m·s/rad` (the `σ` loop's own pole `k/a = 14.6 /s`, about `2.4 λ`), `ε = 0.5`, and
//! the bound `γ = 0.05, leak = 0.5 /s, ρ0 = 0.03, ρ_max = 0.1` [parameter units]: `ρ0` is 30 % of
//! `‖π‖ = 0.094` on the paper's robot, what a ±30 % error in every parameter needs.
//!
//! **Sampling and chattering.** Inside the layer the robust term is an extra gain `ρ̂ |Y|² / ε`
//! on `σ`, and the paper robot's yaw inertia is small: a sampled gain `G` needs `G dt / J < 2`,
//! so at 1 kHz `(k + ρ̂ |Y|²/ε) < 5.5 N·m·s/rad`, i.e. `|Y| < 9.5 rad/s²` with `ρ̂ = ρ0`. Smooth
//! references (the path follower's, `|ψ̈_r| ≲ 2 rad/s²`) are far inside that. A heading *step*
//! is not: the sliding surface asks for `ψ̇ = λ |e|` at once, `|Y| ≈ λ |ė|` reaches tens of
//! rad/s², and the switching term chatters with an amplitude of about `ρ̂ |Y| dt / J` in `σ`.
//! The ball `‖π − π0‖ ≤ ρ` is also isotropic while `π` is not (`π2 = 0.09` dominates, `a` is
//! 2.7e-3), so near `ρ ≈ ‖π‖/3` the robust term can outweigh the nominal inertia term. Give this
//! law smooth references, or widen `ε` to about `ρ̂ |Y|² dt / (2J)` for the largest `|Y|` expected.
//!
//! Source: M. W. Spong, "On the robust control of robot manipulators", IEEE TAC 37(11), 1992;
//! J.-J. Slotine and W. Li, "On the adaptive control of robot manipulators", IJRR 6(3), 1987.

use super::{HeadingController, HeadingSetpoint, YawBelief, fields, finite_or_zero};
use crate::control::spong::{AdaptiveBound, robust_term};
use crate::control::write_signals;
use crate::spatial::{SpatialModel, SpatialParams, SpatialState};
use crate::{ParamError, Real, Telemetry};

/// Settings of [`HeadingRobust`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingRobustConfig<T> {
    /// Sliding-surface slope `λ` [1/s] ([`fields::LAMBDA`]).
    pub lambda: T,
    /// Gain `k` on `σ` [N·m·s/rad] ([`fields::K`]).
    pub k: T,
    /// Boundary-layer width `ε` in units of `|Yᵀσ|` ([`fields::EPS`]).
    pub eps: T,
    /// The adaptive bound `ρ̂` [kg·m², the units of `π`]; a fixed bound has `γ = 0`.
    pub bound: AdaptiveBound<T>,
    /// The controller's belief of the robot (`π0` and the lever).
    pub belief: SpatialParams<T>,
}

impl<T: Real> HeadingRobustConfig<T> {
    /// [`paper`](Self::paper)'s settings carried over to the robot of `belief`: the gain `k` in
    /// proportion to the yaw inertia at rest `a` (the `σ` loop keeps its pole `k/a`), the bound
    /// `γ, ρ0, ρ_max` in proportion to `‖π‖` (`ρ0` stays 30 % of it); `λ`, `ε` and the leak are
    /// rates and stay. On the paper's robot this is `paper()` with that belief.
    ///
    /// ```
    /// use twip_core::control::heading::HeadingRobustConfig;
    /// use twip_core::spatial::SpatialParams;
    /// let paper = SpatialParams::<f64>::paper();
    /// let c = HeadingRobustConfig::for_belief(paper);
    /// assert!((c.k - HeadingRobustConfig::<f64>::paper().k).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn for_belief(belief: SpatialParams<T>) -> Self {
        let base = Self::paper();
        let norm = |p: &SpatialParams<T>| p.yaw_pi().0.iter().fold(T::zero(), |a, &v| a + v * v).sqrt();
        let paper = SpatialParams::<T>::paper();
        let inertia = belief.yaw_pi().a() / paper.yaw_pi().a();
        let size = norm(&belief) / norm(&paper);
        let b = base.bound;
        Self {
            k: base.k * inertia,
            bound: AdaptiveBound {
                gamma: b.gamma * size,
                rho0: b.rho0 * size,
                rho_max: b.rho_max * size,
                ..b
            },
            belief,
            ..base
        }
    }

    /// `λ = 6`, `k = 0.04`, `ε = 0.5`, bound `γ = 0.05, leak = 0.5, ρ0 = 0.03, ρ_max = 0.1` on the
    /// paper's robot (module docs).
    #[must_use]
    pub fn paper() -> Self {
        Self {
            lambda: T::of(6.0),
            k: T::of(0.04),
            eps: T::of(0.5),
            bound: AdaptiveBound {
                gamma: T::of(0.05),
                leak: T::of(0.5),
                rho0: T::of(0.03),
                rho_max: T::of(0.1),
            },
            belief: SpatialParams::paper(),
        }
    }

    /// Checks every setting against its range ([`fields`], the bound's
    /// [`crate::control::spong::fields`]) and the belief; the error names the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        fields::LAMBDA.check(self.lambda)?;
        fields::K.check(self.k)?;
        fields::EPS.check(self.eps)?;
        self.bound.validate()?;
        self.belief.validate()
    }
}

/// Names of the signals [`HeadingRobust`] reports: heading error \[rad\], `σ` [rad/s], `|w|`,
/// the bound `ρ̂` used, and the yaw torque `f_ψ` \[N·m\].
pub const ROBUST_SIGNAL_NAMES: [&str; 5] = ["psi_err", "sigma_psi", "w_norm_psi", "rho_hat_psi", "f_psi"];

/// The state of [`HeadingRobust`]: the bound estimate and the last sample's terms.
/// [`HeadingRobustState::initial`] is the reset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingRobustState<T> {
    /// The bound estimate `ρ̂` (starts at `ρ0`).
    pub rho_hat: T,
    /// The last sample's signals, in the order of [`ROBUST_SIGNAL_NAMES`].
    pub last: [T; 5],
}

impl<T: Real> HeadingRobustState<T> {
    /// The state after a reset: `ρ̂ = ρ0`, no sample yet.
    #[must_use]
    pub fn initial(bound: &AdaptiveBound<T>) -> Self {
        let z = T::zero();
        Self { rho_hat: bound.rho0, last: [z, z, z, bound.rho0, z] }
    }
}

/// Spong's adaptive-robust law on the yaw row; see the module docs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingRobust<T> {
    config: HeadingRobustConfig<T>,
    belief: YawBelief<T>,
    state: HeadingRobustState<T>,
}

impl<T: Real> HeadingRobust<T> {
    /// The controller with the given settings; fails (naming the field) if one is out of range.
    pub fn try_new(config: HeadingRobustConfig<T>) -> Result<Self, ParamError> {
        config.validate()?;
        let belief = YawBelief::try_new(&config.belief)?;
        Ok(Self { config, belief, state: HeadingRobustState::initial(&config.bound) })
    }

    /// The settings.
    #[must_use]
    pub const fn config(&self) -> &HeadingRobustConfig<T> {
        &self.config
    }

    /// The belief the law computes with.
    #[must_use]
    pub const fn belief(&self) -> &YawBelief<T> {
        &self.belief
    }

    /// The state (what [`HeadingController::reset`] restores to its initial value).
    #[must_use]
    pub const fn state(&self) -> &HeadingRobustState<T> {
        &self.state
    }
}

impl<T: Real> HeadingController<T> for HeadingRobust<T> {
    #[inline]
    fn control(&mut self, dt: T, s: &SpatialState<T>, sp: &HeadingSetpoint<T>) -> T {
        let c = &self.config;
        let e = s.psi - sp.psi;
        let e_dot = s.psi_dot - sp.psi_dot;
        let sigma = e_dot + c.lambda * e;
        let rate_r = sp.psi_dot - c.lambda * e;
        let accel_r = sp.psi_ddot - c.lambda * e_dot;
        let y = SpatialModel::yaw_regressor(s, rate_r, accel_r);
        let w = y.map(|yi| yi * sigma);
        let w_norm = w.iter().fold(T::zero(), |a, &v| a + v * v).sqrt();
        let rho = self.state.rho_hat;
        let u = robust_term(&w, rho, c.eps);
        let pi0 = self.belief.yaw_pi().0;
        let f_psi =
            y.iter().zip(pi0).zip(u).fold(T::zero(), |acc, ((yi, p), ui)| acc + *yi * (p + ui)) - c.k * sigma;
        let d_tau = finite_or_zero(f_psi / self.belief.lever());
        if w_norm.is_finite() {
            self.state.rho_hat = c.bound.step(rho, w_norm, dt);
        }
        self.state.last = [e, sigma, w_norm, rho, f_psi];
        d_tau
    }

    fn reset(&mut self) {
        self.state = HeadingRobustState::initial(&self.config.bound);
    }
}

impl<T: Real> Telemetry<T> for HeadingRobust<T> {
    fn signal_names(&self) -> &'static [&'static str] {
        &ROBUST_SIGNAL_NAMES
    }

    fn signals(&self, out: &mut [T]) {
        write_signals(out, &self.state.last);
    }
}
