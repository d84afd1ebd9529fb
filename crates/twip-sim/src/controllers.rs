//! The controllers a scenario can name, built from their validated configuration.
//!
//! One enum picks the controller and forwards to the generic code in `twip-core`; the loop is
//! generic over [`Controller`], so there is no dynamic dispatch on the hot path.

use crate::signal::TorqueSignal;
use twip_core::control::cascade::{AdaptiveRobustFuzzy, CascadeConfig};
use twip_core::control::literal::{RobustConfig, RobustController};
use twip_core::fuzzy::{FuzzyBalance, FuzzyBalanceConfig};
use twip_core::{Controller, ParamError, Params, Setpoint, State};

/// A validated controller configuration (the `[controller]` table of a scenario).
#[derive(Clone, Debug, PartialEq)]
pub enum ControllerConfig {
    /// No feedback: the torque is a function of time.
    OpenLoop(TorqueSignal),
    /// The adaptive-robust + fuzzy cascade (`"adaptive_robust_fuzzy"`, or `"slotine_li"` with
    /// parameter adaptation instead of the robust term).
    Cascade {
        /// Settings.
        config: CascadeConfig<f64>,
        /// The controller's belief of the plant.
        nominal: Params<f64>,
        /// The scenario kind string.
        kind: &'static str,
    },
    /// The paper's law applied literally (`"robust"`).
    Robust {
        /// Settings.
        config: RobustConfig<f64>,
        /// The controller's belief of the plant.
        nominal: Params<f64>,
        /// Fuzzy term of the additive combination.
        fuzzy: FuzzyBalanceConfig<f64>,
    },
    /// Table 1 fuzzy balance only (`"fuzzy"`).
    Fuzzy(FuzzyBalanceConfig<f64>),
}

impl ControllerConfig {
    /// The scenario's `kind` string of this controller.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Self::OpenLoop(_) => "open_loop",
            Self::Cascade { kind, .. } => kind,
            Self::Robust { .. } => "robust",
            Self::Fuzzy(_) => "fuzzy",
        }
    }

    /// Builds a fresh controller (configurations were validated at load time).
    pub fn build(&self) -> Result<AnyController, ParamError> {
        Ok(match self {
            Self::OpenLoop(sig) => AnyController::OpenLoop(OpenLoop { signal: sig.clone() }),
            Self::Cascade { config, nominal, .. } => {
                AnyController::Cascade(AdaptiveRobustFuzzy::try_new(*config, *nominal)?)
            }
            Self::Robust { config, nominal, fuzzy } => AnyController::Robust(RobustController::try_new(
                *config,
                *nominal,
                FuzzyBalance::try_new(*fuzzy)?,
            )?),
            Self::Fuzzy(c) => AnyController::Fuzzy(FuzzyBalance::try_new(*c)?),
        })
    }

    /// The open-loop torque signal, evaluated at every integrator stage, if this is open loop.
    #[must_use]
    pub fn open_loop_signal(&self) -> Option<&TorqueSignal> {
        match self {
            Self::OpenLoop(sig) => Some(sig),
            _ => None,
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
    /// See [`AdaptiveRobustFuzzy`].
    Cascade(AdaptiveRobustFuzzy<f64>),
    /// See [`RobustController`].
    Robust(RobustController<f64>),
    /// See [`FuzzyBalance`].
    Fuzzy(FuzzyBalance<f64>),
}

macro_rules! forward {
    ($self:ident, $c:ident => $e:expr) => {
        match $self {
            AnyController::OpenLoop($c) => $e,
            AnyController::Cascade($c) => $e,
            AnyController::Robust($c) => $e,
            AnyController::Fuzzy($c) => $e,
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
    fn generalized_force(&self) -> Option<[f64; 2]> {
        forward!(self, c => c.generalized_force())
    }
}
