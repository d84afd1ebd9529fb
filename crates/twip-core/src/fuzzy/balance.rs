//! The paper's fuzzy balance controller (section 3, Table 1).

use super::aggregate::Defuzzifier;
use super::engine::{Activation, Mamdani};
use super::partition::normalize;
use crate::validate::{Field, Range};
use crate::{Controller, ParamError, Real, Setpoint, State, Telemetry};

/// Settings of [`FuzzyBalance`]: the scale factors `E`, `DE`, `U` and the defuzzifier.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FuzzyBalanceConfig<T> {
    /// Tilt-error scale `E`: `e_n = clamp(e / E, -1, 1)` \[rad\].
    pub e_scale: T,
    /// Tilt-rate-error scale `DE`: `de_n = clamp(de / DE, -1, 1)` \[rad/s\].
    pub de_scale: T,
    /// Torque scale `U`: `tau = U u_n` \[N·m\].
    pub u_scale: T,
    /// How the aggregated output set is made crisp.
    pub defuzzifier: Defuzzifier,
}

impl<T: Real> Default for FuzzyBalanceConfig<T> {
    /// `E = 0.5 rad`, `DE = 2.5 rad/s`, `U = 1 N·m`, exact centroid.
    fn default() -> Self {
        Self {
            e_scale: T::of(0.5),
            de_scale: T::of(2.5),
            u_scale: T::one(),
            defuzzifier: Defuzzifier::Centroid,
        }
    }
}

/// The settings of [`FuzzyBalanceConfig`] with their allowed ranges.
pub mod fields {
    use super::{Field, Range};

    /// `E` \[rad\], > 0.
    pub const E_SCALE: Field = Field::new("e_scale", Range::POSITIVE);
    /// `DE` \[rad/s\], > 0.
    pub const DE_SCALE: Field = Field::new("de_scale", Range::POSITIVE);
    /// `U` \[N·m\], > 0.
    pub const U_SCALE: Field = Field::new("u_scale", Range::POSITIVE);
}

impl<T: Real> FuzzyBalanceConfig<T> {
    /// The names of the scale fields, as used in errors and scenario files.
    pub const SCALE_NAMES: [&'static str; 3] =
        [fields::E_SCALE.name, fields::DE_SCALE.name, fields::U_SCALE.name];

    /// Checks that every scale factor is finite and strictly positive ([`fields`]); the error
    /// names the first bad field.
    pub fn validate(&self) -> Result<(), ParamError> {
        fields::E_SCALE.check(self.e_scale)?;
        fields::DE_SCALE.check(self.de_scale)?;
        fields::U_SCALE.check(self.u_scale)?;
        Ok(())
    }
}

/// What one evaluation of [`FuzzyBalance`] produced, without the rule activation: the normalized
/// inputs, the normalized output and the torque.
///
/// Controllers keep this after each sample and derive the activation from `e_n`, `de_n` only
/// when it is read out ([`FuzzyBalance::expand`]), so the control step does not pay for logging.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FuzzyOutput<T> {
    /// Normalized tilt error `e_n in [-1, 1]`.
    pub e_n: T,
    /// Normalized tilt-rate error `de_n in [-1, 1]`.
    pub de_n: T,
    /// Normalized output `u_n in [-1, 1]`.
    pub u_n: T,
    /// Motor torque `tau = U u_n` \[N·m\].
    pub tau: T,
}

/// Everything one evaluation of [`FuzzyBalance`] computed.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FuzzyEval<T> {
    /// Normalized tilt error `e_n in [-1, 1]`.
    pub e_n: T,
    /// Normalized tilt-rate error `de_n in [-1, 1]`.
    pub de_n: T,
    /// Normalized output `u_n in [-1, 1]`.
    pub u_n: T,
    /// Motor torque `tau = U u_n` \[N·m\].
    pub tau: T,
    /// The candidate rules and their firing strengths.
    pub activation: Activation<T>,
}

/// Names of the signals [`FuzzyBalance`] reports through [`Telemetry::signals`]:
/// the normalized inputs and output, then the four candidate firing strengths, strongest first.
pub const SIGNAL_NAMES: [&str; 7] = ["e_n", "de_n", "u_n", "w1", "w2", "w3", "w4"];

/// The scaled Table 1 law without state: `tau = U F(clamp(e / E), clamp(de / DE))`.
///
/// What [`FuzzyBalance`] evaluates, and what the controllers that contain a fuzzy term (the
/// cascade, PD + fuzzy, the literal law's additive mode) hold: the settings and the engine, both
/// fixed once built. A NaN error is treated as 0 after normalization, so the torque is always
/// finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FuzzyBalanceLaw<T> {
    config: FuzzyBalanceConfig<T>,
    engine: Mamdani<T, 5>,
}

impl<T: Real> FuzzyBalanceLaw<T> {
    /// The law with the given settings; fails if a scale factor is not finite and > 0.
    pub fn try_new(config: FuzzyBalanceConfig<T>) -> Result<Self, ParamError> {
        config.validate()?;
        Ok(Self { config, engine: Mamdani::table1() })
    }

    /// The paper's law with the default settings of [`FuzzyBalanceConfig`].
    #[must_use]
    pub fn paper() -> Self {
        Self { config: FuzzyBalanceConfig::default(), engine: Mamdani::table1() }
    }

    /// The settings.
    #[must_use]
    pub fn config(&self) -> &FuzzyBalanceConfig<T> {
        &self.config
    }

    /// The underlying Table 1 engine (normalized units).
    #[must_use]
    pub fn engine(&self) -> &Mamdani<T, 5> {
        &self.engine
    }

    /// The normalized inputs `(e_n, de_n)` for the errors `e` \[rad\] and `de` \[rad/s\].
    #[must_use]
    pub fn normalize(&self, e: T, de: T) -> (T, T) {
        (normalize(e / self.config.e_scale), normalize(de / self.config.de_scale))
    }

    /// The torque \[N·m\] for the tilt error `e = theta - theta_ref` \[rad\] and its rate
    /// `de = theta_dot - theta_dot_ref` \[rad/s\].
    #[inline]
    #[must_use]
    pub fn torque(&self, e: T, de: T) -> T {
        let (e_n, de_n) = self.normalize(e, de);
        self.config.u_scale * self.engine.evaluate(e_n, de_n, self.config.defuzzifier)
    }

    /// The torque \[N·m\] for tracking a tilt reference: [`torque`](Self::torque) of
    /// `theta - theta_ref`, `theta_dot - theta_dot_ref`.
    #[must_use]
    pub fn torque_tracking(&self, theta: T, theta_dot: T, theta_ref: T, theta_dot_ref: T) -> T {
        self.torque(theta - theta_ref, theta_dot - theta_dot_ref)
    }

    /// The torque with the normalized inputs and output, but not the activation (the hot path
    /// of the controllers; [`expand`](Self::expand) adds the activation).
    #[inline]
    #[must_use]
    pub fn output(&self, e: T, de: T) -> FuzzyOutput<T> {
        let (e_n, de_n) = self.normalize(e, de);
        let u_n = self.engine.evaluate(e_n, de_n, self.config.defuzzifier);
        FuzzyOutput { e_n, de_n, u_n, tau: self.config.u_scale * u_n }
    }

    /// The full evaluation behind `out`: the activation is a function of `e_n`, `de_n` alone,
    /// so it is exactly the one [`evaluate`](Self::evaluate) reports for the same inputs.
    #[must_use]
    pub fn expand(&self, out: &FuzzyOutput<T>) -> FuzzyEval<T> {
        FuzzyEval {
            e_n: out.e_n,
            de_n: out.de_n,
            u_n: out.u_n,
            tau: out.tau,
            activation: self.engine.activation(out.e_n, out.de_n),
        }
    }

    /// The torque with every intermediate value, for logging.
    #[must_use]
    pub fn evaluate(&self, e: T, de: T) -> FuzzyEval<T> {
        self.expand(&self.output(e, de))
    }
}

/// The state of [`FuzzyBalance`]: the last sample's output. `Default` (no sample yet) is the reset.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FuzzyBalanceState<T> {
    /// The last sample's output; `None` before the first sample and after a reset.
    pub last: Option<FuzzyOutput<T>>,
}

/// The paper's fuzzy balance controller: Table 1 on five sets, scaled by `E`, `DE`, `U`.
///
/// `e = theta - theta_ref`, `de = theta_dot - theta_dot_ref`, `e_n = clamp(e / E)`,
/// `de_n = clamp(de / DE)`, `tau = U F(e_n, de_n)`. A NaN error is treated as 0 after
/// normalization, so the torque is always finite. The law is a [`FuzzyBalanceLaw`]; the
/// evaluation methods below are its own.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FuzzyBalance<T> {
    law: FuzzyBalanceLaw<T>,
    state: FuzzyBalanceState<T>,
}

impl<T: Real> FuzzyBalance<T> {
    /// A controller with the given settings; fails if a scale factor is not finite and > 0.
    pub fn try_new(config: FuzzyBalanceConfig<T>) -> Result<Self, ParamError> {
        Ok(Self { law: FuzzyBalanceLaw::try_new(config)?, state: FuzzyBalanceState::default() })
    }

    /// The paper's controller with the default settings of [`FuzzyBalanceConfig`].
    #[must_use]
    pub fn paper() -> Self {
        Self { law: FuzzyBalanceLaw::paper(), state: FuzzyBalanceState::default() }
    }

    /// The law (settings and engine).
    #[must_use]
    pub fn law(&self) -> &FuzzyBalanceLaw<T> {
        &self.law
    }

    /// The settings.
    #[must_use]
    pub fn config(&self) -> &FuzzyBalanceConfig<T> {
        self.law.config()
    }

    /// The state (what [`Controller::reset`] clears).
    #[must_use]
    pub fn state(&self) -> &FuzzyBalanceState<T> {
        &self.state
    }

    /// The underlying Table 1 engine (normalized units).
    #[must_use]
    pub fn engine(&self) -> &Mamdani<T, 5> {
        self.law.engine()
    }

    /// [`FuzzyBalanceLaw::normalize`].
    #[must_use]
    pub fn normalize(&self, e: T, de: T) -> (T, T) {
        self.law.normalize(e, de)
    }

    /// [`FuzzyBalanceLaw::torque`].
    #[inline]
    #[must_use]
    pub fn torque(&self, e: T, de: T) -> T {
        self.law.torque(e, de)
    }

    /// [`FuzzyBalanceLaw::torque_tracking`].
    #[must_use]
    pub fn torque_tracking(&self, theta: T, theta_dot: T, theta_ref: T, theta_dot_ref: T) -> T {
        self.law.torque_tracking(theta, theta_dot, theta_ref, theta_dot_ref)
    }

    /// [`FuzzyBalanceLaw::output`].
    #[inline]
    #[must_use]
    pub fn output(&self, e: T, de: T) -> FuzzyOutput<T> {
        self.law.output(e, de)
    }

    /// [`FuzzyBalanceLaw::expand`].
    #[must_use]
    pub fn expand(&self, out: &FuzzyOutput<T>) -> FuzzyEval<T> {
        self.law.expand(out)
    }

    /// [`FuzzyBalanceLaw::evaluate`].
    #[must_use]
    pub fn evaluate(&self, e: T, de: T) -> FuzzyEval<T> {
        self.law.evaluate(e, de)
    }

    /// The evaluation of the last [`Controller::control`] call (zeros after a reset; the
    /// activation is recomputed from the stored normalized inputs).
    #[must_use]
    pub fn last(&self) -> FuzzyEval<T> {
        self.state.last.map_or_else(FuzzyEval::default, |out| self.law.expand(&out))
    }
}

/// Balance only: `theta_ref = 0`, `theta_dot_ref = 0`; the position setpoint and the sample
/// period are not used.
impl<T: Real> Controller<T> for FuzzyBalance<T> {
    fn control(&mut self, _dt: T, state: &State<T>, _setpoint: &Setpoint<T>) -> T {
        let out = self.law.output(state.theta, state.theta_dot);
        self.state.last = Some(out);
        out.tau
    }

    fn reset(&mut self) {
        self.state = FuzzyBalanceState::default();
    }
}

impl<T: Real> Telemetry<T> for FuzzyBalance<T> {
    fn signal_names(&self) -> &'static [&'static str] {
        &SIGNAL_NAMES
    }

    fn signals(&self, out: &mut [T]) {
        let l = self.last();
        let [w1, w2, w3, w4] = l.activation.strongest().map(|f| f.strength);
        for (o, v) in out.iter_mut().zip([l.e_n, l.de_n, l.u_n, w1, w2, w3, w4]) {
            *o = v;
        }
    }
}
