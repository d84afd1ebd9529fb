//! PD + fuzzy balance on the tilt, with a bounded-tilt position loop.
//!
//! After Goher, Tokhi and Siddique \[9\] of the paper's introduction (proportional-derivative and
//! fuzzy logic control of a two-wheeled robotic vehicle) and the paper's own Table 1 controller:
//! a linear PD and the Table 1 fuzzy term act in parallel on the tilt error, and the position
//! loop of [`super::pid`] supplies the tilt reference so that the robot also travels.
//!
//! # Equations
//!
//! ```text
//! θ_ref = clamp(k_p,x (x_d − x) + k_d,x (x_d' − x'), ±θ_max)         (outer loop, TiltReference)
//! e = θ − θ_ref,   de = θ'
//! τ = k_p e + k_d de + U F(clamp(e / E), clamp(de / DE))              (F: Table 1, exact centroid)
//! ```
//! The derivative acts on the measured rate `θ'` (no kick from `θ_ref`), as in the paper's
//! cascade. Near the origin the Table 1 surface rises with slope 1 to 1.5 in each input
//! (`u_n(0.01, 0) = 0.0146`, `u_n(0.25, 0) = 0.25`) but is not additive
//! (`u_n(0.01, 0.01) = u_n(0.01, 0)`), so the fuzzy term alone is a nonlinear PD of gains about
//! `U/E = 2 N·m/rad` and `U/DE = 0.4 N·m·s/rad`. The linear PD adds stiffness that does not
//! saturate where the fuzzy torque does (`|e| > E`, `|de| > DE`, `|τ_fuzzy| ≤ 5U/6`), and smooths
//! the kinks of the max–min surface on its axes. Signs as in [`super::pid`]: positive gains with
//! `e = θ − θ_ref` are stabilizing (`τ > 0` makes `θ'' < 0`), and `τ = +U u_n` is the stabilizing
//! sign of Table 1 (docs/CONVENTIONS.md).
//!
//! # Discretization
//!
//! None: the law is static; the position loop is the same static map. The sample period is not
//! used.

use super::pid::TiltReference;
use super::write_signals;
use crate::fuzzy::{FuzzyBalanceConfig, FuzzyBalanceLaw, FuzzyEval};
use crate::validate::{Field, Range};
use crate::{Controller, ParamError, Real, Setpoint, State, Telemetry};

/// The settings of [`PdFuzzyConfig`] with their allowed ranges (the position loop's are
/// [`super::pid::fields`], the fuzzy term's [`crate::fuzzy::fields`]).
pub mod fields {
    use super::{Field, Range};

    /// The proportional gain `k_p` [N·m/rad], ≥ 0.
    pub const KP: Field = Field::new("kp", Range::NONNEGATIVE);
    /// The derivative gain `k_d` [N·m·s/rad], ≥ 0.
    pub const KD: Field = Field::new("kd", Range::NONNEGATIVE);
}

/// Settings of [`PdFuzzy`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PdFuzzyConfig<T> {
    /// The outer position loop.
    pub position: TiltReference<T>,
    /// Proportional gain `k_p` [N·m/rad], ≥ 0.
    pub kp: T,
    /// Derivative gain `k_d` [N·m·s/rad], ≥ 0.
    pub kd: T,
    /// The Table 1 fuzzy term (`E`, `DE`, `U`, defuzzifier).
    pub fuzzy: FuzzyBalanceConfig<T>,
}

impl<T: Real> PdFuzzyConfig<T> {
    /// The defaults for the paper's robot: `k_p = 1 N·m/rad`, `k_d = 0.1 N·m·s/rad`, the paper's
    /// fuzzy scales (`E = 0.5`, `DE = 2.5`, `U = 1`), outer `k_p,x = 0.5 rad/m`,
    /// `k_d,x = 0.3 rad·s/m`, `θ_max = 0.3 rad`: on the Fig. 4 task it settles in 9.45 s with
    /// 0.16 m overshoot; settling is insensitive to `k_p`, `k_d` (9.4–10.4 s for `k_p` in 0..2,
    /// `k_d` in 0..0.2) and set by the position loop (`docs/CONTROLLERS.md`).
    #[must_use]
    pub fn paper() -> Self {
        Self {
            position: TiltReference { kp: T::of(0.5), kd: T::of(0.3), theta_max: T::of(0.3) },
            kp: T::one(),
            kd: T::of(0.1),
            fuzzy: FuzzyBalanceConfig::default(),
        }
    }

    /// Checks every setting against its range ([`fields`]); the error names the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.position.validate()?;
        fields::KP.check(self.kp)?;
        fields::KD.check(self.kd)?;
        self.fuzzy.validate()
    }
}

/// Names of the signals [`PdFuzzy`] reports: the PD part and the fuzzy part of the torque, and
/// the fuzzy controller's normalized inputs and output.
pub const SIGNAL_NAMES: [&str; 5] = ["tau_pd", "tau_fuzzy", "e_n", "de_n", "u_n"];

/// The state of [`PdFuzzy`]: the last sample's terms (the law is static). `Default` (all zero)
/// is the reset.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PdFuzzyState<T> {
    /// The tilt reference of the last sample \[rad\].
    pub theta_ref: T,
    /// The PD part of the last torque [N·m].
    pub tau_pd: T,
    /// The fuzzy part of the last sample, with its activation.
    pub last: FuzzyEval<T>,
}

/// PD + Table 1 fuzzy tilt controller with a position loop; see the module docs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PdFuzzy<T> {
    config: PdFuzzyConfig<T>,
    fuzzy: FuzzyBalanceLaw<T>,
    state: PdFuzzyState<T>,
}

impl<T: Real> PdFuzzy<T> {
    /// The controller with the given settings; fails if a setting is out of range.
    pub fn try_new(config: PdFuzzyConfig<T>) -> Result<Self, ParamError> {
        config.validate()?;
        Ok(Self { config, fuzzy: FuzzyBalanceLaw::try_new(config.fuzzy)?, state: PdFuzzyState::default() })
    }

    /// The settings.
    #[must_use]
    pub fn config(&self) -> &PdFuzzyConfig<T> {
        &self.config
    }

    /// The state (what [`Controller::reset`] clears).
    #[must_use]
    pub fn state(&self) -> &PdFuzzyState<T> {
        &self.state
    }
}

impl<T: Real> Controller<T> for PdFuzzy<T> {
    #[inline]
    fn control(&mut self, _dt: T, s: &State<T>, sp: &Setpoint<T>) -> T {
        let theta_ref = self.config.position.theta_ref(s, sp);
        let e = s.theta - theta_ref;
        let tau_pd = self.config.kp * e + self.config.kd * s.theta_dot;
        let fz = self.fuzzy.evaluate(e, s.theta_dot);
        let st = &mut self.state;
        st.theta_ref = theta_ref;
        st.tau_pd = if tau_pd.is_finite() { tau_pd } else { T::zero() };
        st.last = fz;
        st.tau_pd + fz.tau
    }

    fn reset(&mut self) {
        self.state = PdFuzzyState::default();
    }
}

impl<T: Real> Telemetry<T> for PdFuzzy<T> {
    fn theta_ref(&self) -> T {
        self.state.theta_ref
    }

    fn signal_names(&self) -> &'static [&'static str] {
        &SIGNAL_NAMES
    }

    fn signals(&self, out: &mut [T]) {
        let st = &self.state;
        let l = &st.last;
        write_signals(out, &[st.tau_pd, l.tau, l.e_n, l.de_n, l.u_n]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::rk4_step;
    use crate::{Model, Params};

    #[test]
    fn torque_is_pd_plus_fuzzy() {
        let cfg = PdFuzzyConfig::<f64>::paper();
        let mut c = PdFuzzy::try_new(cfg).unwrap();
        let s = State::new(0.0, 0.125, 0.0, 0.0);
        let tau = c.control(1e-3, &s, &Setpoint::default());
        // e_n = 0.25, de_n = 0: the fuzzy term is 0.25 N·m (fuzzy module docs).
        assert!((tau - (0.125 + 0.25)).abs() < 1e-12, "{tau}");
        let mut sig = [0.0; 5];
        c.signals(&mut sig);
        assert!((sig[0] + sig[1] - tau).abs() < 1e-15);
        // Odd symmetry.
        let tau_neg = c.control(1e-3, &State::new(0.0, -0.125, 0.0, 0.0), &Setpoint::default());
        assert!((tau + tau_neg).abs() < 1e-12);
        assert!(c.control(1e-3, &State::new(0.0, f64::NAN, 0.0, 0.0), &Setpoint::default()).is_finite());
    }

    #[test]
    fn f32_closed_loop_stays_upright() {
        let model = Model::try_new(Params::<f32>::paper()).unwrap();
        let mut c = PdFuzzy::try_new(PdFuzzyConfig::<f32>::paper()).unwrap();
        let mut s = State::new(0.0f32, 0.3, 0.0, 0.0);
        let dt = 1e-3f32;
        for k in 0..3000 {
            let tau = c.control(dt, &s, &Setpoint::default());
            s = rk4_step(&|_t: f32, x: &State<f32>| model.derivative(x, tau), 0.0, &s, dt);
            assert!(s.theta.abs() < 0.5, "fell at step {k}: {s:?}");
        }
        assert!(s.theta.abs() < 0.01, "{s:?}");
    }

    #[test]
    fn validation_names_the_field() {
        let ok = PdFuzzyConfig::<f64>::paper();
        let out = |field, range| Err(ParamError::OutOfRange { field, range });
        assert_eq!(PdFuzzyConfig { kd: -1.0, ..ok }.validate(), out("kd", Range::NONNEGATIVE));
        let mut f = ok;
        f.fuzzy.u_scale = 0.0;
        assert_eq!(f.validate(), out("u_scale", Range::POSITIVE));
    }
}
