//! The controller interface shared by simulation and firmware ([`Controller`], and
//! [`Telemetry`] for logging), and the paper's controllers.
//!
//! - [`spong`]: Spong's robust law (paper eqs 2.3–2.8) on the full regressor, its adaptive bound
//!   and Slotine–Li parameter adaptation; used literally ([`literal`]) and on the fully actuated twin.
//! - [`cascade`]: the design that balances the real (underactuated) robot: adaptive-robust position
//!   loop on the balance point, Table 1 fuzzy balance loop.
//!
//! The baselines of the paper's related work (`docs/CONTROLLERS.md` compares them):
//! - [`lqr`]: linear state feedback `τ = −K (s − s_ref)` (LQR, discrete LQR, pole placement);
//! - [`pid`]: cascade PID (bounded-tilt position PD, tilt PID with anti-windup);
//! - [`pd_fuzzy`]: PD + Table 1 fuzzy on the tilt, with the same position loop;
//! - [`feedback_linearization`]: Spong's partial feedback linearization of the tilt;
//! - [`takagi_sugeno`]: a Takagi–Sugeno fuzzy model with parallel distributed compensation.
//!
//! The spatial robot's second channel, the torque difference that turns it:
//! - [`heading`]: the [`heading::HeadingController`] interface and its laws (computed-torque PD,
//!   LQR, and the adaptive-robust law on the yaw row).

pub mod cascade;
pub mod feedback_linearization;
pub mod heading;
pub mod literal;
pub mod lqr;
pub mod pd_fuzzy;
pub mod pid;
pub mod spong;
pub mod takagi_sugeno;

pub use crate::reference::Setpoint;
use crate::{Real, State};

/// A sampled-data controller: called once per control period with the measured state.
///
/// What a robot needs and nothing more: [`control`](Self::control) and [`reset`](Self::reset).
/// Every controller of the core is a validated `Copy` configuration (gains and the constants
/// derived from them) plus a separate `Copy` state (estimates such as `ρ̂` and `π̂`, integrators,
/// filters, the last sample's terms) whose initial value is what [`reset`](Self::reset) restores.
/// Adaptive estimates are advanced with the `dt` passed in, so the same code runs in the simulator
/// and on the robot. A controller reads no clock: the law depends on the state, the setpoint and
/// the sample period only (a time-dependent feedforward belongs to the [`Setpoint`]).
///
/// ```
/// use twip_core::control::pid::{CascadePid, PidConfig};
/// use twip_core::{Controller, Setpoint, State, Telemetry};
///
/// let mut c = CascadePid::try_new(PidConfig::<f32>::paper()).unwrap();
/// let tau = c.control(1e-3, &State::new(0.0, 0.1, 0.0, 0.0), &Setpoint::default());
/// assert!(tau > 0.0, "a forward lean is answered by a forward torque");
/// assert_eq!(c.signal_names()[0], "e");
/// c.reset();
/// assert_eq!(c.state(), &Default::default());
/// ```
pub trait Controller<T: Real> {
    /// The motor torque [N·m] for the measured `state` and the `setpoint`, `dt` \[s\] after the
    /// previous sample.
    fn control(&mut self, dt: T, state: &State<T>, setpoint: &Setpoint<T>) -> T;

    /// Returns the controller to its initial state (the configuration is kept).
    fn reset(&mut self);
}

/// What a controller reports about its last sample, for logging and plots (not needed to control).
///
/// Kept apart from [`Controller`] so that a robot's control path does not depend on it.
pub trait Telemetry<T: Real> {
    /// The tilt reference the controller used at its last sample \[rad\] (0 if it has none).
    fn theta_ref(&self) -> T {
        T::zero()
    }

    /// Names of the internal signals reported by [`Telemetry::signals`], in order.
    fn signal_names(&self) -> &'static [&'static str] {
        &[]
    }

    /// Writes the internal signals of the last sample into `out` (as many as fit).
    fn signals(&self, out: &mut [T]) {
        let _ = out;
    }
}

/// Copies `values` into the front of `out`, as many as fit (a panic-free `copy_from_slice`).
pub fn write_signals<T: Copy>(out: &mut [T], values: &[T]) {
    for (o, v) in out.iter_mut().zip(values) {
        *o = *v;
    }
}
