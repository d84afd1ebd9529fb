//! The controller interface shared by simulation and firmware.

pub use crate::reference::Setpoint;
use crate::{Real, State};

/// A sampled-data controller: called once per control period with the measured state.
///
/// Adaptive estimates live inside the implementor and are advanced with the `dt` passed in, so the
/// same code runs in the simulator and on the robot.
pub trait Controller<T: Real> {
    /// The motor torque [N·m] for the sample at time `t` [s], `dt` [s] after the previous sample.
    fn control(&mut self, t: T, dt: T, state: &State<T>, setpoint: &Setpoint<T>) -> T;

    /// Returns the controller to its initial internal state.
    fn reset(&mut self);

    /// The tilt reference the controller used at its last sample [rad] (0 if it has none).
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
}
