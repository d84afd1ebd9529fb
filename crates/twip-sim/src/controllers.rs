//! The controllers a scenario can name, built from their validated configuration.
//!
//! One enum picks the controller and forwards to the generic code in `twip-core`; the loop is
//! generic over [`Controller`], so there is no dynamic dispatch on the hot path.

use crate::signal::TorqueSignal;
use twip_core::{Controller, Setpoint, State};

/// A validated controller configuration (the `[controller]` table of a scenario).
#[derive(Clone, Debug, PartialEq)]
pub enum ControllerConfig {
    /// No feedback: the torque is a function of time.
    OpenLoop(TorqueSignal),
}

impl ControllerConfig {
    /// The scenario's `kind` string of this controller.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Self::OpenLoop(_) => "open_loop",
        }
    }

    /// Builds a fresh controller.
    #[must_use]
    pub fn build(&self) -> AnyController {
        match self {
            Self::OpenLoop(sig) => AnyController::OpenLoop(OpenLoop {
                signal: sig.clone(),
            }),
        }
    }

    /// The open-loop torque signal, evaluated at every integrator stage, if this is open loop.
    #[must_use]
    pub fn open_loop_signal(&self) -> Option<&TorqueSignal> {
        match self {
            Self::OpenLoop(sig) => Some(sig),
        }
    }
}

/// An open-loop "controller": reports `tau(t)` at each sample (the loop evaluates the signal at
/// every integrator stage itself).
#[derive(Clone, Debug, PartialEq)]
pub struct OpenLoop {
    /// The torque signal.
    pub signal: TorqueSignal,
}

impl Controller<f64> for OpenLoop {
    fn control(&mut self, t: f64, _dt: f64, _s: &State<f64>, _sp: &Setpoint<f64>) -> f64 {
        self.signal.at(t)
    }
    fn reset(&mut self) {}
}

/// Any controller twip can simulate.
#[derive(Clone, Debug)]
pub enum AnyController {
    /// See [`OpenLoop`].
    OpenLoop(OpenLoop),
}

macro_rules! forward {
    ($self:ident, $c:ident => $e:expr) => {
        match $self {
            AnyController::OpenLoop($c) => $e,
        }
    };
}

impl Controller<f64> for AnyController {
    #[inline]
    fn control(&mut self, t: f64, dt: f64, s: &State<f64>, sp: &Setpoint<f64>) -> f64 {
        forward!(self, c => c.control(t, dt, s, sp))
    }
    fn reset(&mut self) {
        forward!(self, c => c.reset())
    }
    fn theta_ref(&self) -> f64 {
        forward!(self, c => c.theta_ref())
    }
    fn signal_names(&self) -> &'static [&'static str] {
        forward!(self, c => c.signal_names())
    }
    fn signals(&self, out: &mut [f64]) {
        forward!(self, c => c.signals(out))
    }
}
