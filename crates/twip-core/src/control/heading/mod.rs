//! Heading control of the spatial robot: the torque difference `Δτ = τ_right − τ_left` that makes
//! the heading `ψ` follow a reference `(ψ_d, ψ̇_d, ψ̈_d)` ([`HeadingSetpoint`]).
//!
//! The yaw row of the spatial model ([`crate::spatial`]) is exact and fully actuated:
//! ```text
//! J(θ) ψ̈ + C ψ̇ = (d / 2r) Δτ,     J(θ) = a + k sin²θ,     C = 2 k s c θ̇ + π2 s ẋ
//! ```
//! (`s, c = sin θ, cos θ`, `π2 = M_p l`, `[a, k, π2]` = [`YawPi`], `d/2r` =
//! [`SpatialModel::yaw_lever`]). `J̇/2 = k s c θ̇`, so the row has the skew-symmetry Spong's and
//! Slotine–Li's Lyapunov proofs need ([`SpatialModel::yaw_regressor`]). The pitch and the speed
//! enter it only as the measured `θ`, `θ̇`, `ẋ`: the heading loop runs beside the balance loop,
//! which drives the sum `τ_left + τ_right`.
//!
//! Three laws, each a validated `Copy` configuration and a `Copy` state whose initial value is the
//! reset, computing on the controller's *belief* of the robot ([`YawBelief`]), never the plant:
//! - [`HeadingPd`]: computed torque with a PD on the heading error;
//! - [`HeadingLqr`]: LQR on the yaw block of the linearization at rest, with an inertia
//!   feedforward;
//! - [`HeadingRobust`]: Spong's robust law with the adaptive bound on the yaw row (the paper's
//!   adaptive-robust law, eqs 2.3–2.8, on the turning degree of freedom).
//!
//! [`HeadingLaw`] holds any of them (scenario files name them by [`HeadingKind`]).
//!
//! Angles are *unwrapped*: `e = ψ − ψ_d` is not reduced modulo 2π (a difference of 2π is a full
//! turn to make); the path follower ([`crate::path`]) keeps its reference on the robot's branch.
//!
//! ```
//! use twip_core::control::heading::{HeadingController, HeadingPd, HeadingPdConfig, HeadingSetpoint};
//! use twip_core::spatial::SpatialState;
//!
//! let mut c = HeadingPd::try_new(HeadingPdConfig::<f32>::paper()).unwrap();
//! let sp = HeadingSetpoint { psi: 0.5, ..HeadingSetpoint::default() };
//! let d_tau = c.control(1e-3, &SpatialState::default(), &sp);
//! assert!(d_tau > 0.0, "a heading to the left is turned to by a larger right torque");
//! ```

pub mod fields;
mod law;
mod lqr;
mod pd;
mod robust;

#[cfg(test)]
mod tests;

pub use law::{HEADING_KINDS, HeadingKind, HeadingKindInfo, HeadingLaw};
pub use lqr::{
    HeadingLqr, HeadingLqrConfig, HeadingLqrState, LQR_SIGNAL_NAMES, double_integrator_lqr, yaw_input_gain,
};
pub use pd::{HeadingPd, HeadingPdConfig, HeadingPdState, PD_SIGNAL_NAMES};
pub use robust::{HeadingRobust, HeadingRobustConfig, HeadingRobustState, ROBUST_SIGNAL_NAMES};

use crate::spatial::{SpatialModel, SpatialParams, SpatialState, YawPi};
use crate::{ParamError, Real, trig};

/// The heading reference at one instant: unwrapped heading \[rad\], its rate [rad/s] and its
/// acceleration [rad/s²].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HeadingSetpoint<T> {
    /// Desired heading `ψ_d` \[rad\], counter-clockwise from the world `X` axis, unwrapped.
    pub psi: T,
    /// Desired yaw rate `ψ̇_d` [rad/s].
    pub psi_dot: T,
    /// Desired yaw acceleration `ψ̈_d` [rad/s²].
    pub psi_ddot: T,
}

/// A sampled-data heading controller: called once per control period with the measured spatial
/// state, it returns the torque difference `Δτ = τ_right − τ_left` \[N·m\] (positive turns the
/// robot counter-clockwise). The counterpart of [`crate::Controller`] for the difference channel;
/// the same rules hold (no clock, estimates advanced with the `dt` passed in).
pub trait HeadingController<T: Real> {
    /// The torque difference `τ_right − τ_left` \[N·m\] for the measured `state` and the
    /// `setpoint`, `dt` \[s\] after the previous sample.
    fn control(&mut self, dt: T, state: &SpatialState<T>, setpoint: &HeadingSetpoint<T>) -> T;

    /// Returns the controller to its initial state (the configuration is kept).
    fn reset(&mut self);
}

/// What a heading law believes about the robot's yaw row: the lumped parameters `[a, k, π2]` and
/// the lever `d / (2 r)` of its belief, derived once from validated [`SpatialParams`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct YawBelief<T> {
    yaw: YawPi<T>,
    lever: T,
}

impl<T: Real> YawBelief<T> {
    /// The belief of `params` (validated: every field finite and > 0).
    pub fn try_new(params: &SpatialParams<T>) -> Result<Self, ParamError> {
        let model = SpatialModel::try_new(*params)?;
        Ok(Self { yaw: *model.yaw_pi(), lever: model.yaw_lever() })
    }

    /// The believed yaw parameters `[a, k, π2]`.
    #[must_use]
    pub const fn yaw_pi(&self) -> &YawPi<T> {
        &self.yaw
    }

    /// The believed lever `d / (2 r)` (yaw torque per N·m of `Δτ`).
    #[must_use]
    pub const fn lever(&self) -> T {
        self.lever
    }

    /// The believed yaw inertia `J(θ)` [kg·m²] and damping coefficient
    /// `C = 2 k s c θ̇ + π2 s ẋ` [kg·m²/s] (the factor of `ψ̇` in the yaw row) in `state`.
    #[must_use]
    #[inline]
    pub fn inertia_and_damping(&self, state: &SpatialState<T>) -> (T, T) {
        let (sn, cs) = trig::sin_cos(state.theta);
        let two = T::of(2.0);
        let c = two * self.yaw.k() * sn * cs * state.theta_dot + self.yaw.pi2() * sn * state.x_dot;
        (self.yaw.inertia(sn), c)
    }
}

/// `Δτ` if finite, else 0: a non-finite measurement commands no torque difference.
#[inline]
fn finite_or_zero<T: Real>(v: T) -> T {
    if v.is_finite() { v } else { T::zero() }
}
