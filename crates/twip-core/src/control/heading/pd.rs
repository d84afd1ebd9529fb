//! Computed-torque PD on the heading.
//!
//! # Law
//!
//! ```text
//! e = ψ − ψ_d,   ė = ψ̇ − ψ̇_d
//! Δτ = ( J_b(θ) (ψ̈_d − 2ζω_n ė − ω_n² e) + C_b ψ̇ ) / (d/2r)_b
//! ```
//! with `J_b`, `C_b` and the lever `(d/2r)_b` of the controller's belief ([`YawBelief`]). On a
//! plant equal to the belief the yaw row becomes `ë + 2ζω_n ė + ω_n² e = 0` exactly, at any tilt,
//! speed and yaw rate (the inverse-dynamics or computed-torque method: Spong, Hutchinson &
//! Vidyasagar, *Robot Modeling and Control*, Wiley 2006, §8.3; Craig, *Introduction to
//! Robotics*, 3rd ed. 2005, §10.5).
//!
//! # Defaults
//!
//! [`HeadingPdConfig::paper`]: `ω_n = 6 rad/s`, `ζ = 1` (critically damped: a heading step is
//! taken without overshoot, 2 % settling in `5.8/ω_n ≈ 1 s`). Why 6 rad/s on the paper's robot
//! (`J = a = 2.75e-3 kg·m²`, lever `d/2r = 2.67`):
//! - the path follower's guidance loop closes at `v/Δ ≈ 1.7 rad/s` (0.5 m/s, 0.3 m look-ahead,
//!   [`crate::path`]) with a reference filter at 8 rad/s; a heading loop 3.5× faster than the
//!   guidance keeps the cascade's time scales apart;
//! - the torque is small: a 90° step asks at most `J ω_n² π/2 / lever = 0.058 N·m` of `Δτ`
//!   (±0.029 N·m per wheel, a few percent of what balancing uses), so the difference channel does
//!   not eat the sum channel's torque budget;
//! - `ω_n dt = 0.006` at 1 kHz: the sampled law is the continuous one to within a fraction of a
//!   percent, with a wide margin for the gyro noise the `2ζω_n` derivative gain amplifies.

use super::{HeadingController, HeadingSetpoint, YawBelief, fields, finite_or_zero};
use crate::control::write_signals;
use crate::spatial::{SpatialParams, SpatialState};
use crate::{ParamError, Real, Telemetry};

/// Settings of [`HeadingPd`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingPdConfig<T> {
    /// Natural frequency `ω_n` of the heading error [rad/s] ([`fields::OMEGA_N`]).
    pub omega_n: T,
    /// Damping ratio `ζ` ([`fields::ZETA`]).
    pub zeta: T,
    /// The controller's belief of the robot.
    pub belief: SpatialParams<T>,
}

impl<T: Real> HeadingPdConfig<T> {
    /// [`paper`](Self::paper)'s settings with `belief`: the computed torque scales itself with the
    /// belief, so `ω_n` and `ζ` carry over unchanged.
    #[must_use]
    pub fn for_belief(belief: SpatialParams<T>) -> Self {
        Self { belief, ..Self::paper() }
    }

    /// `ω_n = 6 rad/s`, `ζ = 1` on the paper's robot (module docs).
    #[must_use]
    pub fn paper() -> Self {
        Self { omega_n: T::of(6.0), zeta: T::one(), belief: SpatialParams::paper() }
    }

    /// Checks every setting against its range ([`fields`]) and the belief; the error names the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        fields::OMEGA_N.check(self.omega_n)?;
        fields::ZETA.check(self.zeta)?;
        self.belief.validate()
    }
}

/// Names of the signals [`HeadingPd`] reports: heading error \[rad\], yaw-rate error [rad/s], the
/// commanded yaw acceleration [rad/s²] and `Δτ` \[N·m\].
pub const PD_SIGNAL_NAMES: [&str; 4] = ["psi_err", "psi_dot_err", "psi_ddot_cmd", "delta_tau"];

/// The state of [`HeadingPd`]: the last sample's terms (the law is static). `Default` (all zero)
/// is the reset.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HeadingPdState<T> {
    /// The last sample's signals, in the order of [`PD_SIGNAL_NAMES`].
    pub last: [T; 4],
}

/// Computed-torque PD on the heading; see the module docs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingPd<T> {
    config: HeadingPdConfig<T>,
    belief: YawBelief<T>,
    state: HeadingPdState<T>,
}

impl<T: Real> HeadingPd<T> {
    /// The controller with the given settings; fails (naming the field) if one is out of range.
    pub fn try_new(config: HeadingPdConfig<T>) -> Result<Self, ParamError> {
        config.validate()?;
        let belief = YawBelief::try_new(&config.belief)?;
        Ok(Self { config, belief, state: HeadingPdState::default() })
    }

    /// The settings.
    #[must_use]
    pub const fn config(&self) -> &HeadingPdConfig<T> {
        &self.config
    }

    /// The belief the law computes with.
    #[must_use]
    pub const fn belief(&self) -> &YawBelief<T> {
        &self.belief
    }

    /// The state (what [`HeadingController::reset`] clears).
    #[must_use]
    pub const fn state(&self) -> &HeadingPdState<T> {
        &self.state
    }
}

impl<T: Real> HeadingController<T> for HeadingPd<T> {
    #[inline]
    fn control(&mut self, _dt: T, s: &SpatialState<T>, sp: &HeadingSetpoint<T>) -> T {
        let (w, z) = (self.config.omega_n, self.config.zeta);
        let e = s.psi - sp.psi;
        let e_dot = s.psi_dot - sp.psi_dot;
        let acc = sp.psi_ddot - T::of(2.0) * z * w * e_dot - w * w * e;
        let (j, c) = self.belief.inertia_and_damping(s);
        let d_tau = finite_or_zero((j * acc + c * s.psi_dot) / self.belief.lever());
        self.state.last = [e, e_dot, acc, d_tau];
        d_tau
    }

    fn reset(&mut self) {
        self.state = HeadingPdState::default();
    }
}

impl<T: Real> Telemetry<T> for HeadingPd<T> {
    fn signal_names(&self) -> &'static [&'static str] {
        &PD_SIGNAL_NAMES
    }

    fn signals(&self, out: &mut [T]) {
        write_signals(out, &self.state.last);
    }
}
