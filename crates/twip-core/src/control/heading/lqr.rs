//! LQR on the heading, with an inertia feedforward.
//!
//! # Law
//!
//! ```text
//! Δτ = −k1 (ψ − ψ_d) − k2 (ψ̇ − ψ̇_d) + J_b(θ) ψ̈_d / (d/2r)_b
//! ```
//!
//! # Design
//!
//! The gains `[k1, k2]` minimize `∫ q_ψ e² + q_ψ̇ ė² + r Δτ² dt` on the yaw block of the
//! belief's linearization at rest ([`linearize_spatial`] at `v0 = w0 = 0`), where the heading is
//! the double integrator
//! ```text
//! [ψ, ψ̇]' = [[0, 1], [0, 0]] [ψ, ψ̇] + [0, b] Δτ,     b = (d/2r) / a     (yaw_input_gain)
//! ```
//! (`Δτ = τ_right − τ_left` enters as `τ_right = Δτ/2`, `τ_left = −Δτ/2`). They are computed by
//! [`crate::design::lqr`] (CARE by the matrix sign function, Newton–Kleinman refinement), the
//! 2-state problem padded to the design module's 4 states with two decoupled stable states of zero
//! weight (they add nothing to the cost and leave the yaw block of `P` and the gain unchanged).
//! The CARE of this problem has the closed form ([`double_integrator_lqr`]); writing
//! `P = [[p11, p12], [p12, p22]]`, its three scalar equations are
//! ```text
//! (1,1): q_ψ − b² p12² / r = 0            ⇒  p12 = sqrt(q_ψ r) / b
//! (2,2): 2 p12 + q_ψ̇ − b² p22² / r = 0    ⇒  p22 = sqrt(r (q_ψ̇ + 2 p12)) / b
//! (1,2): p11 − b² p12 p22 / r = 0          (p11 follows, P ≻ 0)
//! K = b [p12, p22] / r:   k1 = sqrt(q_ψ / r),   k2 = sqrt(q_ψ̇ / r + 2 k1 / b)
//! ```
//! (the double-integrator example of Anderson & Moore, *Optimal Control: Linear Quadratic
//! Methods*, 1990, and Bryson & Ho, *Applied Optimal Control*, 1975, ch. 5). Closed loop on the
//! linear model: `ë + b k2 ė + b k1 e = 0`, natural frequency `sqrt(b k1)`, damping
//! `b k2 / (2 sqrt(b k1))` (`1/√2` for `q_ψ̇ = 0`). Should the numerical design ever fail (it does
//! not for validated weights), the closed form is used: it is the same solution.
//!
//! The equivalent two-wheel problem: `r (τ_left² + τ_right²) = (r/2) (Σ² + Δτ²)`, so a per-wheel
//! weight `r_w` is `r = r_w / 2` here (the tests check this against the 6-state, 2-input LQR).
//!
//! # Defaults
//!
//! [`HeadingLqrConfig::paper`]: `q_ψ = 1 /rad²`, `q_ψ̇ = 0`, `r = 1000 /(N·m)²` (Bryson's rule: a
//! 1 rad heading error is worth `1/√1000 = 0.032 N·m` of `Δτ`): `k1 = 0.0316 N·m/rad`,
//! `k2 = 8.07e-3 N·m·s/rad`, closed-loop `ω = 5.5 rad/s`, `ζ = 0.71` on the paper's robot — the
//! bandwidth of [`super::HeadingPd`]'s default.

use super::{HeadingController, HeadingSetpoint, YawBelief, fields, finite_or_zero};
use crate::control::write_signals;
use crate::design::{Mat4, lqr};
use crate::spatial::{SpatialModel, SpatialParams, SpatialState, linearize_spatial};
use crate::{ParamError, Real, Telemetry};

/// Settings of [`HeadingLqr`]: the LQR weights and the belief the gains are designed on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingLqrConfig<T> {
    /// Weight of the heading error `q_ψ` [1/rad²] ([`fields::Q_PSI`]).
    pub q_psi: T,
    /// Weight of the yaw-rate error `q_ψ̇` [s²/rad²] ([`fields::Q_PSI_DOT`]).
    pub q_psi_dot: T,
    /// Weight of `Δτ²` [1/(N·m)²] ([`fields::R`]).
    pub r: T,
    /// The controller's belief of the robot.
    pub belief: SpatialParams<T>,
}

impl<T: Real> HeadingLqrConfig<T> {
    /// [`paper`](Self::paper)'s weights carried over to the robot of `belief`: `r` in proportion
    /// to the square of the yaw input gain `b = (d/2r)/a` ([`yaw_input_gain`]), so the closed
    /// loop's poles (which depend on `b² / r`) stay the paper robot's.
    #[must_use]
    pub fn for_belief(belief: SpatialParams<T>) -> Self {
        let base = Self::paper();
        let gain = |p: &SpatialParams<T>| {
            let yaw = p.yaw_pi();
            p.track_width / (T::of(2.0) * p.planar.wheel_radius) / yaw.a()
        };
        let ratio = gain(&belief) / gain(&SpatialParams::paper());
        Self { r: base.r * ratio * ratio, belief, ..base }
    }

    /// `q_ψ = 1`, `q_ψ̇ = 0`, `r = 1000` on the paper's robot (module docs).
    #[must_use]
    pub fn paper() -> Self {
        Self { q_psi: T::one(), q_psi_dot: T::zero(), r: T::of(1000.0), belief: SpatialParams::paper() }
    }

    /// Checks every setting against its range ([`fields`]) and the belief; the error names the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        fields::Q_PSI.check(self.q_psi)?;
        fields::Q_PSI_DOT.check(self.q_psi_dot)?;
        fields::R.check(self.r)?;
        self.belief.validate()
    }

    /// The gains `[k1, k2]` by [`crate::design::lqr`] on the yaw block of the belief's
    /// linearization at rest (module docs), in `f64`.
    ///
    /// # Errors
    /// An invalid setting ([`validate`](Self::validate)); [`ParamError`] does not describe a
    /// failed design, so a design failure returns the closed form ([`double_integrator_lqr`]).
    pub fn gains(&self) -> Result<[f64; 2], ParamError> {
        self.validate()?;
        let belief = self.belief.cast::<f64>();
        let model = SpatialModel::try_new(belief)?;
        let lin = linearize_spatial(&model, 0.0, 0.0);
        // Reduced state [x, θ, ψ, ẋ, θ̇, ψ̇]: the yaw block is rows/columns 2 and 5; Δτ enters as
        // τ_right = Δτ/2, τ_left = −Δτ/2.
        let input = |row: [f64; 2]| (row[1] - row[0]) * 0.5;
        let [a_pp, a_pw, a_wp, a_ww] = [lin.a[2][2], lin.a[2][5], lin.a[5][2], lin.a[5][5]];
        let (b_p, b_w) = (input(lin.b[2]), input(lin.b[5]));
        let a: Mat4 =
            [[a_pp, a_pw, 0.0, 0.0], [a_wp, a_ww, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0], [0.0, 0.0, 0.0, -2.0]];
        let mut q = [[0.0; 4]; 4];
        q[0][0] = self.q_psi.to_f64();
        q[1][1] = self.q_psi_dot.to_f64();
        let r = self.r.to_f64();
        Ok(match lqr(&a, &[b_p, b_w, 0.0, 0.0], &q, r) {
            Ok(d) => [d.k[0], d.k[1]],
            Err(_) => double_integrator_lqr(b_w, [q[0][0], q[1][1]], r),
        })
    }
}

/// `b = (d/2r) / a` [rad/s² per N·m]: the yaw acceleration of a unit `Δτ` at rest.
#[must_use]
pub fn yaw_input_gain<T: Real>(model: &SpatialModel<T>) -> T {
    model.yaw_lever() / model.yaw_pi().a()
}

/// The LQR gains `[k1, k2]` of the double integrator `ẍ = b u` with weights `q = [q1, q2]` on
/// `[x, ẋ]` and `r` on `u`: `k1 = sqrt(q1/r)`, `k2 = sqrt(q2/r + 2 k1/b)` (module docs).
///
/// ```
/// use twip_core::control::heading::double_integrator_lqr;
/// // b = 1, q = [1, 0], r = 1: the classic k = [1, √2].
/// let k = double_integrator_lqr(1.0, [1.0, 0.0], 1.0);
/// assert!((k[0] - 1.0).abs() < 1e-15 && (k[1] - 2f64.sqrt()).abs() < 1e-15);
/// ```
#[must_use]
pub fn double_integrator_lqr(b: f64, q: [f64; 2], r: f64) -> [f64; 2] {
    let k1 = num_traits::Float::sqrt(q[0] / r);
    [k1, num_traits::Float::sqrt(q[1] / r + 2.0 * k1 / b)]
}

/// Names of the signals [`HeadingLqr`] reports: heading error \[rad\], yaw-rate error [rad/s],
/// and the feedback and feedforward parts of `Δτ` \[N·m\].
pub const LQR_SIGNAL_NAMES: [&str; 4] = ["psi_err", "psi_dot_err", "delta_tau_fb", "delta_tau_ff"];

/// The state of [`HeadingLqr`]: the last sample's terms (the law is static). `Default` (all
/// zero) is the reset.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HeadingLqrState<T> {
    /// The last sample's signals, in the order of [`LQR_SIGNAL_NAMES`].
    pub last: [T; 4],
}

/// LQR on the heading with an inertia feedforward; see the module docs.
///
/// ```
/// use twip_core::control::heading::{HeadingLqr, HeadingLqrConfig};
/// let c = HeadingLqr::try_new(HeadingLqrConfig::<f64>::paper()).unwrap();
/// let [k1, k2] = c.gains();
/// assert!((k1 - 1e-3f64.sqrt()).abs() < 1e-9 && k2 > 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingLqr<T> {
    config: HeadingLqrConfig<T>,
    belief: YawBelief<T>,
    gains: [T; 2],
    state: HeadingLqrState<T>,
}

impl<T: Real> HeadingLqr<T> {
    /// The controller with the given settings, its gains designed at once
    /// ([`HeadingLqrConfig::gains`]); fails (naming the field) if a setting is out of range.
    pub fn try_new(config: HeadingLqrConfig<T>) -> Result<Self, ParamError> {
        let gains = config.gains()?.map(T::of);
        let belief = YawBelief::try_new(&config.belief)?;
        Ok(Self { config, belief, gains, state: HeadingLqrState::default() })
    }

    /// The settings.
    #[must_use]
    pub const fn config(&self) -> &HeadingLqrConfig<T> {
        &self.config
    }

    /// The gains `[k1 (N·m/rad), k2 (N·m·s/rad)]`.
    #[must_use]
    pub const fn gains(&self) -> [T; 2] {
        self.gains
    }

    /// The state (what [`HeadingController::reset`] clears).
    #[must_use]
    pub const fn state(&self) -> &HeadingLqrState<T> {
        &self.state
    }
}

impl<T: Real> HeadingController<T> for HeadingLqr<T> {
    #[inline]
    fn control(&mut self, _dt: T, s: &SpatialState<T>, sp: &HeadingSetpoint<T>) -> T {
        let [k1, k2] = self.gains;
        let e = s.psi - sp.psi;
        let e_dot = s.psi_dot - sp.psi_dot;
        let fb = -k1 * e - k2 * e_dot;
        let (j, _) = self.belief.inertia_and_damping(s);
        let ff = j * sp.psi_ddot / self.belief.lever();
        let d_tau = finite_or_zero(fb + ff);
        self.state.last = [e, e_dot, fb, ff];
        d_tau
    }

    fn reset(&mut self) {
        self.state = HeadingLqrState::default();
    }
}

impl<T: Real> Telemetry<T> for HeadingLqr<T> {
    fn signal_names(&self) -> &'static [&'static str] {
        &LQR_SIGNAL_NAMES
    }

    fn signals(&self, out: &mut [T]) {
        write_signals(out, &self.state.last);
    }
}
