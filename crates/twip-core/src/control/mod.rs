//! The controller interface shared by simulation and firmware, and the paper's controllers.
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

pub mod cascade;
pub mod feedback_linearization;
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
/// Adaptive estimates live inside the implementor and are advanced with the `dt` passed in, so the
/// same code runs in the simulator and on the robot.
pub trait Controller<T: Real> {
    /// The motor torque [N·m] for the sample at time `t` \[s\], `dt` \[s\] after the previous sample.
    fn control(&mut self, t: T, dt: T, state: &State<T>, setpoint: &Setpoint<T>) -> T;

    /// Returns the controller to its initial internal state.
    fn reset(&mut self);

    /// The tilt reference the controller used at its last sample \[rad\] (0 if it has none).
    fn theta_ref(&self) -> T {
        T::zero()
    }

    /// Names of the internal signals reported by [`Controller::signals`], in order.
    fn signal_names(&self) -> &'static [&'static str] {
        &[]
    }

    /// Writes the internal signals of the last sample into `out` (as many as fit).
    fn signals(&self, out: &mut [T]) {
        let _ = out;
    }

    /// For a controller of the fully actuated twin: the generalized force `[f_x, f_theta]` of the
    /// last sample, which the plant then receives instead of the motor torque.
    fn generalized_force(&self) -> Option<[T; 2]> {
        None
    }
}

/// Copies `values` into the front of `out`, as many as fit (a panic-free `copy_from_slice`).
pub fn write_signals<T: Copy>(out: &mut [T], values: &[T]) {
    for (o, v) in out.iter_mut().zip(values) {
        *o = *v;
    }
}
