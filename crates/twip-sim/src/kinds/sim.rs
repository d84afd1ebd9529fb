//! How the simulator's loop drives a controller: [`SimController`], the core's
//! [`Controller`](twip_core::Controller) plus what only a simulation has.
//!
//! The core's controllers see the sample period, the measured state and the setpoint, nothing
//! else (what a robot gives them). The loop also knows the sample's time, which the open-loop
//! torque signal reads, and can apply a generalized force to the fully actuated twin, which the
//! literal law in `Mode::FullyActuated` produces. Both live here, on the simulator's side.

use twip_core::control::cascade::AdaptiveRobustFuzzy;
use twip_core::control::feedback_linearization::FeedbackLinearization;
use twip_core::control::literal::RobustController;
use twip_core::control::lqr::StateFeedback;
use twip_core::control::pd_fuzzy::PdFuzzy;
use twip_core::control::pid::CascadePid;
use twip_core::control::takagi_sugeno::TakagiSugeno;
use twip_core::fuzzy::FuzzyBalance;
use twip_core::{Controller, Setpoint, State, Telemetry};

/// A controller as the simulator's loop drives it: the sample's time (read only by
/// [`super::OpenLoop`]), [`Telemetry`] for the trajectory's columns, and the fully actuated twin's
/// generalized force.
///
/// Every core controller the registry builds implements it by forwarding to
/// [`Controller::control`] (the time is dropped); a custom kind's controller implements it
/// directly.
pub trait SimController: Telemetry<f64> {
    /// The motor torque [N·m] for the sample at time `t` \[s\], `dt` \[s\] after the previous one.
    fn control(&mut self, t: f64, dt: f64, state: &State<f64>, setpoint: &Setpoint<f64>) -> f64;

    /// Returns the controller to its initial state.
    fn reset(&mut self);

    /// For a controller of the fully actuated twin: the generalized force `[f_x, f_theta]` of the
    /// last sample, which the plant then receives instead of the motor torque.
    fn generalized_force(&self) -> Option<[f64; 2]> {
        None
    }
}

/// The core controllers without a generalized force: the time is dropped.
macro_rules! core_controllers {
    ($($ty:ty),* $(,)?) => {$(
        impl SimController for $ty {
            #[inline]
            fn control(&mut self, _t: f64, dt: f64, s: &State<f64>, sp: &Setpoint<f64>) -> f64 {
                Controller::control(self, dt, s, sp)
            }
            fn reset(&mut self) {
                Controller::reset(self);
            }
        }
    )*};
}

core_controllers!(
    AdaptiveRobustFuzzy<f64>,
    FuzzyBalance<f64>,
    StateFeedback<f64>,
    CascadePid<f64>,
    PdFuzzy<f64>,
    FeedbackLinearization<f64>,
    TakagiSugeno<f64>,
);

/// The literal law: on the fully actuated twin its generalized force replaces the torque.
impl SimController for RobustController<f64> {
    #[inline]
    fn control(&mut self, _t: f64, dt: f64, s: &State<f64>, sp: &Setpoint<f64>) -> f64 {
        Controller::control(self, dt, s, sp)
    }
    fn reset(&mut self) {
        Controller::reset(self);
    }
    fn generalized_force(&self) -> Option<[f64; 2]> {
        RobustController::generalized_force(self)
    }
}
