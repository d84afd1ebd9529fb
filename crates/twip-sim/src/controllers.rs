//! The controllers a scenario can name, built from their validated configuration.
//!
//! One enum picks the controller and forwards to the generic code in `twip-core`; the loop is
//! generic over [`Controller`], so there is no dynamic dispatch on the hot path.

use crate::signal::TorqueSignal;
use twip_core::control::cascade::{AdaptiveRobustFuzzy, CascadeConfig};
use twip_core::control::feedback_linearization::{FeedbackLinearization, FeedbackLinearizationConfig};
use twip_core::control::literal::{RobustConfig, RobustController};
use twip_core::control::lqr::{StateFeedback, StateFeedbackConfig};
use twip_core::control::pd_fuzzy::{PdFuzzy, PdFuzzyConfig};
use twip_core::control::pid::{CascadePid, PidConfig};
use twip_core::control::takagi_sugeno::{TakagiSugeno, TakagiSugenoConfig};
use twip_core::fuzzy::{FuzzyBalance, FuzzyBalanceConfig};
use twip_core::{Controller, ParamError, Params, Setpoint, State, Telemetry};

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
    /// Linear state feedback `τ = −K (s − s_ref)` with `K` designed at load time (`"lqr"`,
    /// `"dlqr"`, `"pole_placement"`).
    StateFeedback {
        /// The designed gain.
        config: StateFeedbackConfig<f64>,
        /// The controller's belief of the plant (what `K` was designed on).
        nominal: Params<f64>,
        /// The scenario kind string.
        kind: &'static str,
    },
    /// Cascade PID (`"pid"`).
    Pid(PidConfig<f64>),
    /// PD + Table 1 fuzzy with a position loop (`"pd_fuzzy"`).
    PdFuzzy(PdFuzzyConfig<f64>),
    /// Partial feedback linearization of the tilt with a placed outer loop
    /// (`"feedback_linearization"`).
    FeedbackLinearization {
        /// The designed outer-loop gain.
        config: FeedbackLinearizationConfig<f64>,
        /// The controller's belief of the plant.
        nominal: Params<f64>,
    },
    /// Takagi–Sugeno model with parallel distributed compensation (`"takagi_sugeno"`).
    TakagiSugeno {
        /// The local gains and memberships.
        config: TakagiSugenoConfig<f64>,
        /// The controller's belief of the plant (what the local gains were designed on).
        nominal: Params<f64>,
    },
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
            Self::StateFeedback { kind, .. } => kind,
            Self::Pid(_) => "pid",
            Self::PdFuzzy(_) => "pd_fuzzy",
            Self::FeedbackLinearization { .. } => "feedback_linearization",
            Self::TakagiSugeno { .. } => "takagi_sugeno",
        }
    }

    /// The controller's belief of the plant, for the kinds that have one in their configuration
    /// (`None` for `"open_loop"`, `"fuzzy"`, `"pid"`, `"pd_fuzzy"`, which use no model).
    #[must_use]
    pub fn nominal(&self) -> Option<&Params<f64>> {
        match self {
            Self::Cascade { nominal, .. }
            | Self::Robust { nominal, .. }
            | Self::StateFeedback { nominal, .. }
            | Self::FeedbackLinearization { nominal, .. }
            | Self::TakagiSugeno { nominal, .. } => Some(nominal),
            Self::OpenLoop(_) | Self::Fuzzy(_) | Self::Pid(_) | Self::PdFuzzy(_) => None,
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
            Self::StateFeedback { config, .. } => {
                AnyController::StateFeedback(StateFeedback::try_new(*config)?)
            }
            Self::Pid(c) => AnyController::Pid(CascadePid::try_new(*c)?),
            Self::PdFuzzy(c) => AnyController::PdFuzzy(PdFuzzy::try_new(*c)?),
            Self::FeedbackLinearization { config, nominal } => {
                AnyController::FeedbackLinearization(FeedbackLinearization::try_new(*config, *nominal)?)
            }
            Self::TakagiSugeno { config, .. } => AnyController::TakagiSugeno(TakagiSugeno::try_new(*config)?),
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
/// every integrator stage itself). The one controller that reads the clock, so it is driven only
/// through [`SimController`].
#[derive(Clone, Debug, PartialEq)]
pub struct OpenLoop {
    /// The torque signal.
    pub signal: TorqueSignal,
}

impl Telemetry<f64> for OpenLoop {}

impl SimController for OpenLoop {
    fn control(&mut self, t: f64, _dt: f64, _s: &State<f64>, _sp: &Setpoint<f64>) -> f64 {
        self.signal.at(t)
    }
    fn reset(&mut self) {}
}

/// A controller as the simulator's loop drives it: the core's [`Controller`] with the sample's
/// time (which only [`OpenLoop`] reads), [`Telemetry`] for the trajectory's columns, and the fully
/// actuated twin's generalized force (which only the literal law in `Mode::FullyActuated`
/// produces). The core's controllers never see the time or the twin.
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
    /// See [`StateFeedback`].
    StateFeedback(StateFeedback<f64>),
    /// See [`CascadePid`].
    Pid(CascadePid<f64>),
    /// See [`PdFuzzy`].
    PdFuzzy(PdFuzzy<f64>),
    /// See [`FeedbackLinearization`].
    FeedbackLinearization(FeedbackLinearization<f64>),
    /// See [`TakagiSugeno`].
    TakagiSugeno(TakagiSugeno<f64>),
}

/// `$e` with `$c` bound to the core controller inside `$self` (every kind but open loop), or
/// `$open` with `$c` bound to the [`OpenLoop`].
macro_rules! forward {
    ($self:ident, $c:ident => $e:expr, open => $open:expr) => {
        match $self {
            AnyController::OpenLoop($c) => $open,
            AnyController::Cascade($c) => $e,
            AnyController::Robust($c) => $e,
            AnyController::Fuzzy($c) => $e,
            AnyController::StateFeedback($c) => $e,
            AnyController::Pid($c) => $e,
            AnyController::PdFuzzy($c) => $e,
            AnyController::FeedbackLinearization($c) => $e,
            AnyController::TakagiSugeno($c) => $e,
        }
    };
    ($self:ident, $c:ident => $e:expr) => {
        forward!($self, $c => $e, open => $e)
    };
}

impl Telemetry<f64> for AnyController {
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

impl SimController for AnyController {
    #[inline]
    fn control(&mut self, t: f64, dt: f64, s: &State<f64>, sp: &Setpoint<f64>) -> f64 {
        forward!(self, c => Controller::control(c, dt, s, sp), open => SimController::control(c, t, dt, s, sp))
    }
    fn reset(&mut self) {
        forward!(self, c => Controller::reset(c), open => SimController::reset(c))
    }
    fn generalized_force(&self) -> Option<[f64; 2]> {
        match self {
            Self::Robust(c) => c.generalized_force(),
            _ => None,
        }
    }
}
