//! Cascade PID: a PD position loop gives a bounded tilt reference, a PID tilt loop follows it.
//!
//! After Kim and Jung \[2\] of the paper's introduction (PID for the position and the balance of a
//! two-wheeled mobile robot, compared with fuzzy control); PID structure, derivative filter and
//! anti-windup as in Åström & Hägglund, *Advanced PID Control*, ISA 2006, ch. 3.
//!
//! # Equations
//!
//! **Outer loop** ([`TiltReference`]) — a PD on the position error gives the tilt to lean at:
//! ```text
//! θ_ref = clamp(k_p,x (x_d − x) + k_d,x (x_d' − x'), ±θ_max)
//! ```
//! Leaning forward is how the robot accelerates forward: holding a constant tilt `θ` needs
//! `x'' = π4 sin θ / (r π1 + π2 cos θ)` (row 1 of the dynamics times `r` plus row 2, with
//! `θ'' = θ' = 0`), so `θ_ref > 0` for a target ahead and the outer loop sees a double integrator
//! with gain `g_eff = π4 / (r π1 + π2)` (7.92 m/s² per rad on the paper's robot). `θ_max` bounds the
//! lean, hence the acceleration.
//!
//! **Inner loop** — PID on the tilt error `e = θ − θ_ref`:
//! ```text
//! τ_u = k_p e + I + k_d d                        (unsaturated)
//! d   : T_f d' + d = θ'                           (derivative of the measured tilt, filtered)
//! τ   = clamp(τ_u, ±τ_max)                        (if a limit is set)
//! I'  = k_i e                                     (+ anti-windup, below)
//! ```
//! **Sign.** Linearized, the tilt row is `θ'' = a θ + b τ` with `a = π1 π4 / det > 0` and
//! `b = −(π1 + π2/r) / det < 0` (`τ > 0` makes `θ'' < 0`). With `τ = k_p θ + k_d θ'`:
//! `θ'' = (a + b k_p) θ + b k_d θ'`, stable iff `k_p > a / |b|` (0.17 N·m/rad on the paper's
//! robot) and `k_d > 0`. The gains are therefore **positive** with `e = θ − θ_ref`; the tests check
//! the sign on the model, and that the opposite sign falls.
//!
//! **Derivative.** The D term acts on the measured tilt, not on the error, so that a step of
//! `θ_ref` gives no derivative kick, and — more important here — so that the inner loop does not
//! differentiate `θ_ref`, which contains `k_d,x x'` and hence `x''`, which responds to `τ` within
//! the same sample: differentiating it closes a one-sample algebraic loop that oscillates. The
//! backward difference of `θ` is low-passed with time constant `T_f` (backward Euler of
//! `T_f d' + d = θ'`): `d ← (T_f d + (θ − θ_prev)) / (T_f + dt)`; `T_f = 0` is the raw difference.
//! The first sample after a reset has no previous tilt and uses `d = 0`. With
//! [`DerivativeSource::MeasuredRate`] the filter is fed the measured rate instead,
//! `d ← (T_f d + dt θ') / (T_f + dt)` (a gyro).
//!
//! **Anti-windup** (only with a torque limit `τ_max`): [`AntiWindup::Clamping`] (conditional
//! integration) freezes `I` while the output is saturated and `e` would drive it further;
//! [`AntiWindup::BackCalculation`] integrates `I' = k_i e + (τ − τ_u) / T_t`. Both by explicit
//! Euler with the sample period.
//!
//! **Why a cascade works despite the non-minimum-phase wheel.** The position `x` responds to `τ`
//! with right-half-plane zeros (±5.46 rad/s, `cascade.rs`); the tilt does not. The inner loop is
//! closed on the tilt and the position loop is slow: with the defaults the linearized cascade
//! (integrator included, filter neglected) has poles at −30.3, −4.29, −1.89 ± 2.73j and
//! −1.85 rad/s, the slow ones well below the zero.

use super::write_signals;
use crate::real::clamp;
use crate::validate::{Field, Range};
use crate::{Controller, ParamError, Real, Setpoint, State, Telemetry};

/// The settings of [`PidConfig`] and [`TiltReference`] with their allowed ranges (names as in
/// scenario files: the position loop's are prefixed `position_`).
pub mod fields {
    use super::{Field, Range};

    /// The position gain `k_p,x` [rad/m], ≥ 0.
    pub const POSITION_KP: Field = Field::new("position_kp", Range::NONNEGATIVE);
    /// The velocity gain `k_d,x` [rad·s/m], ≥ 0.
    pub const POSITION_KD: Field = Field::new("position_kd", Range::NONNEGATIVE);
    /// The largest tilt reference `θ_max` \[rad\], in (0, π/2).
    pub const THETA_MAX: Field = Field::new("theta_max", Range::TILT);
    /// The tilt proportional gain `k_p` [N·m/rad], > 0 (the stabilizing sign, module docs).
    pub const KP: Field = Field::new("kp", Range::POSITIVE);
    /// The tilt integral gain `k_i` [N·m/(rad·s)], ≥ 0.
    pub const KI: Field = Field::new("ki", Range::NONNEGATIVE);
    /// The tilt derivative gain `k_d` [N·m·s/rad], ≥ 0.
    pub const KD: Field = Field::new("kd", Range::NONNEGATIVE);
    /// The derivative filter's time constant `T_f` \[s\], ≥ 0.
    pub const DERIVATIVE_FILTER: Field = Field::new("derivative_filter", Range::NONNEGATIVE);
    /// The torque limit `τ_max` [N·m], > 0 (when set).
    pub const TAU_MAX: Field = Field::new("tau_max", Range::POSITIVE);
    /// The back-calculation tracking time `T_t` \[s\], > 0.
    pub const TRACKING_TIME: Field = Field::new("tracking_time", Range::POSITIVE);
}

/// The design default of the back-calculation tracking time `T_t` \[s\]
/// ([`AntiWindup::back_calculation`]).
pub const DEFAULT_TRACKING_TIME: f64 = 0.05;

/// The outer position loop shared by [`CascadePid`] and [`super::pd_fuzzy::PdFuzzy`]: a PD on
/// the position error whose output is a bounded tilt reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TiltReference<T> {
    /// Position gain `k_p,x` [rad/m].
    pub kp: T,
    /// Velocity gain `k_d,x` [rad·s/m].
    pub kd: T,
    /// Largest tilt reference `θ_max` \[rad\], in (0, π/2).
    pub theta_max: T,
}

impl<T: Real> TiltReference<T> {
    /// Checks the gains (finite, ≥ 0) and `θ_max` (in (0, π/2)); names are prefixed `position_`
    /// as in scenario files.
    pub fn validate(&self) -> Result<(), ParamError> {
        fields::POSITION_KP.check(self.kp)?;
        fields::POSITION_KD.check(self.kd)?;
        fields::THETA_MAX.check(self.theta_max)?;
        Ok(())
    }

    /// `θ_ref = clamp(k_p,x (x_d − x) + k_d,x (x_d' − x'), ±θ_max)` \[rad\].
    #[inline]
    #[must_use]
    pub fn theta_ref(&self, s: &State<T>, sp: &Setpoint<T>) -> T {
        let v = self.kp * (sp.x - s.x) + self.kd * (sp.x_dot - s.x_dot);
        clamp(v, -self.theta_max, self.theta_max)
    }
}

/// How the integrator is kept from winding up while the torque is limited.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AntiWindup<T> {
    /// Conditional integration: `I` is frozen while `τ` is saturated and `e` pushes it further.
    Clamping,
    /// Back-calculation: `I' = k_i e + (τ − τ_u) / T_t` with tracking time `T_t` \[s\].
    BackCalculation {
        /// Tracking time constant `T_t` \[s\], > 0.
        tracking_time: T,
    },
}

impl<T: Real> AntiWindup<T> {
    /// Back-calculation with the default tracking time [`DEFAULT_TRACKING_TIME`] (0.05 s).
    #[must_use]
    pub fn back_calculation() -> Self {
        Self::BackCalculation { tracking_time: T::of(DEFAULT_TRACKING_TIME) }
    }
}

/// What the D term differentiates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DerivativeSource {
    /// The backward difference of the measured tilt `(θ − θ_prev) / dt` (a PID that sees only
    /// an angle), then the filter.
    #[default]
    TiltDifference,
    /// The measured tilt rate `θ'` (a gyro), through the same filter.
    MeasuredRate,
}

/// Settings of [`CascadePid`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidConfig<T> {
    /// The outer position loop.
    pub position: TiltReference<T>,
    /// Proportional gain `k_p` [N·m/rad], > 0.
    pub kp: T,
    /// Integral gain `k_i` [N·m/(rad·s)], ≥ 0.
    pub ki: T,
    /// Derivative gain `k_d` [N·m·s/rad], ≥ 0.
    pub kd: T,
    /// Derivative filter time constant `T_f` \[s\], ≥ 0.
    pub derivative_filter: T,
    /// What the D term differentiates.
    pub derivative: DerivativeSource,
    /// Torque limit `τ_max` [N·m] of the controller's output; `None` for no limit.
    pub tau_max: Option<T>,
    /// Anti-windup scheme (acts only with a torque limit).
    pub anti_windup: AntiWindup<T>,
}

impl<T: Real> PidConfig<T> {
    /// The defaults for the paper's robot: inner `k_p = 1.5`, `k_i = 2`, `k_d = 0.2`,
    /// `T_f = 5 ms`; outer `k_p,x = 0.5 rad/m`, `k_d,x = 0.2 rad·s/m`, `θ_max = 0.3 rad`; no torque
    /// limit, clamping anti-windup. Chosen on a grid of the linearized cascade as the stable gains
    /// with the fastest slowest pole among those damped ≥ 0.5 (slowest pole −1.85 rad/s,
    /// damping 0.57); see `docs/CONTROLLERS.md`.
    #[must_use]
    pub fn paper() -> Self {
        Self {
            position: TiltReference { kp: T::of(0.5), kd: T::of(0.2), theta_max: T::of(0.3) },
            kp: T::of(1.5),
            ki: T::of(2.0),
            kd: T::of(0.2),
            derivative_filter: T::of(0.005),
            derivative: DerivativeSource::TiltDifference,
            tau_max: None,
            anti_windup: AntiWindup::Clamping,
        }
    }

    /// Checks every setting against its range ([`fields`]); the error names the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.position.validate()?;
        fields::KP.check(self.kp)?;
        fields::KI.check(self.ki)?;
        fields::KD.check(self.kd)?;
        fields::DERIVATIVE_FILTER.check(self.derivative_filter)?;
        if let Some(m) = self.tau_max {
            fields::TAU_MAX.check(m)?;
        }
        if let AntiWindup::BackCalculation { tracking_time } = self.anti_windup {
            fields::TRACKING_TIME.check(tracking_time)?;
        }
        Ok(())
    }
}

/// Everything one sample of [`CascadePid`] computed.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PidTerms<T> {
    /// Tilt reference `θ_ref` \[rad\].
    pub theta_ref: T,
    /// Tilt error `e = θ − θ_ref` \[rad\].
    pub e: T,
    /// Proportional term `k_p e` [N·m].
    pub p: T,
    /// Integral term `I` [N·m] (before this sample's update).
    pub i: T,
    /// Derivative term `k_d d` [N·m].
    pub d: T,
    /// Unsaturated torque `τ_u` [N·m].
    pub tau_unsat: T,
}

/// Names of the signals [`CascadePid`] reports.
pub const SIGNAL_NAMES: [&str; 6] = ["e", "p_term", "i_term", "d_term", "tau_unsat", "d_filtered"];

/// The state of [`CascadePid`]: the integrator, the derivative filter, the previous tilt and the
/// last sample's terms. `Default` (all zero, no previous tilt) is the reset.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PidState<T> {
    /// The integral term `I` [N·m].
    pub integral: T,
    /// The filtered derivative `d` [rad/s].
    pub d_filtered: T,
    /// The tilt of the previous sample \[rad\]; `None` before the first.
    pub prev_theta: Option<T>,
    /// The terms of the last sample.
    pub last: PidTerms<T>,
}

/// The cascade PID controller; see the module docs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CascadePid<T> {
    config: PidConfig<T>,
    state: PidState<T>,
}

impl<T: Real> CascadePid<T> {
    /// The controller with the given settings; fails if a setting is out of range.
    pub fn try_new(config: PidConfig<T>) -> Result<Self, ParamError> {
        config.validate()?;
        Ok(Self { config, state: PidState::default() })
    }

    /// The settings.
    #[must_use]
    pub fn config(&self) -> &PidConfig<T> {
        &self.config
    }

    /// The state (what [`Controller::reset`] clears).
    #[must_use]
    pub fn state(&self) -> &PidState<T> {
        &self.state
    }

    /// The terms of the last sample.
    #[must_use]
    pub fn last_terms(&self) -> &PidTerms<T> {
        &self.state.last
    }

    /// The integrator state `I` [N·m].
    #[must_use]
    pub fn integral(&self) -> T {
        self.state.integral
    }
}

impl<T: Real> Controller<T> for CascadePid<T> {
    fn control(&mut self, dt: T, s: &State<T>, sp: &Setpoint<T>) -> T {
        let c = &self.config;
        let st = &mut self.state;
        let theta_ref = c.position.theta_ref(s, sp);
        let e = s.theta - theta_ref;
        let step = dt.is_finite() && dt > T::zero();
        // The increment of the tilt over the sample, `dt θ'`.
        let increment = match c.derivative {
            DerivativeSource::TiltDifference => st.prev_theta.map(|prev| s.theta - prev),
            DerivativeSource::MeasuredRate => Some(dt * s.theta_dot),
        };
        if step && let Some(inc) = increment {
            // Backward Euler of T_f d' + d = θ': exact for T_f = 0 (the raw difference).
            let next = (c.derivative_filter * st.d_filtered + inc) / (c.derivative_filter + dt);
            st.d_filtered = if next.is_finite() { next } else { T::zero() };
        }
        st.prev_theta = Some(s.theta);
        let p = c.kp * e;
        let d = c.kd * st.d_filtered;
        let i = st.integral;
        let tau_unsat = p + i + d;
        let tau = match c.tau_max {
            Some(m) => clamp(tau_unsat, -m, m),
            None => tau_unsat,
        };
        if step {
            let rate = match (c.tau_max, c.anti_windup) {
                (None, _) => c.ki * e,
                (Some(_), AntiWindup::Clamping) => {
                    // Integrate unless saturated and the error pushes deeper into saturation.
                    let saturated = tau != tau_unsat;
                    if saturated && (c.ki * e) * tau_unsat > T::zero() { T::zero() } else { c.ki * e }
                }
                (Some(_), AntiWindup::BackCalculation { tracking_time }) => {
                    c.ki * e + (tau - tau_unsat) / tracking_time
                }
            };
            let next = st.integral + dt * rate;
            st.integral = if next.is_finite() { next } else { T::zero() };
        }
        st.last = PidTerms { theta_ref, e, p, i, d, tau_unsat };
        if tau.is_finite() { tau } else { T::zero() }
    }

    fn reset(&mut self) {
        self.state = PidState::default();
    }
}

impl<T: Real> Telemetry<T> for CascadePid<T> {
    fn theta_ref(&self) -> T {
        self.state.last.theta_ref
    }

    fn signal_names(&self) -> &'static [&'static str] {
        &SIGNAL_NAMES
    }

    fn signals(&self, out: &mut [T]) {
        let st = &self.state;
        let l = &st.last;
        write_signals(out, &[l.e, l.p, l.i, l.d, l.tau_unsat, st.d_filtered]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::rk4_step;
    use crate::{Model, Params, linearize};

    fn run<T: Real>(config: PidConfig<T>, theta0: T, steps: usize) -> (State<T>, T) {
        let model = Model::try_new(Params::<T>::paper()).unwrap();
        let mut c = CascadePid::try_new(config).unwrap();
        let mut s = State::new(T::zero(), theta0, T::zero(), T::zero());
        let dt = T::of(1e-3);
        let sp = Setpoint::default();
        let mut max_theta = T::zero();
        for _ in 0..steps {
            let tau = c.control(dt, &s, &sp);
            s = rk4_step(&|_t: T, x: &State<T>| model.derivative(x, tau), T::zero(), &s, dt);
            max_theta = max_theta.max(s.theta.abs());
            if max_theta > T::of(1.5) {
                break;
            }
        }
        (s, max_theta)
    }

    #[test]
    fn inner_gain_sign_is_stabilizing() {
        // Derivation in the module docs: θ'' = (a + b k_p) θ + b k_d θ' with b < 0, so k_p must be
        // positive and exceed a/|b|. Check the numbers on the linearization.
        let lin = linearize(&Model::try_new(Params::<f64>::paper()).unwrap());
        let (a, b) = (lin.a[3][1], lin.b[3]);
        assert!(a > 0.0 && b < 0.0);
        let c = PidConfig::<f64>::paper();
        assert!(a + b * c.kp < 0.0 && b * c.kd < 0.0, "the default inner PD is stabilizing");
        assert!((a / -b - 0.1697).abs() < 1e-3, "{}", a / -b);
        // In closed loop (nonlinear model) the default balances from 0.2 rad ...
        let (s, _) = run(c, 0.2, 5000);
        assert!(s.theta.abs() < 1e-3 && s.x.abs() < 0.05, "{s:?}");
        // ... and the opposite sign of the inner gains falls.
        let mut wrong = c;
        wrong.kp = -c.kp;
        wrong.kd = 0.0;
        wrong.ki = 0.0;
        assert!(wrong.validate().is_err());
        let mut cw = CascadePid::try_new(c).unwrap();
        cw.config.kp = -c.kp;
        cw.config.kd = -c.kd;
        cw.config.ki = -c.ki;
        let model = Model::try_new(Params::<f64>::paper()).unwrap();
        let mut s = State::new(0.0, 0.05, 0.0, 0.0);
        let sp = Setpoint::default();
        for _ in 0..1000 {
            let tau = cw.control(1e-3, &s, &sp);
            s = rk4_step(&|_t: f64, x: &State<f64>| model.derivative(x, tau), 0.0, &s, 1e-3);
        }
        assert!(s.theta.abs() > 1.0, "the wrong sign should fall: {s:?}");
    }

    #[test]
    fn f32_closed_loop_stays_upright() {
        let (s, max_theta) = run(PidConfig::<f32>::paper(), 0.2, 3000);
        assert!(max_theta < 0.3 && s.theta.abs() < 0.01, "{s:?}");
    }

    #[test]
    fn clamping_freezes_the_integrator_in_saturation() {
        let mut cfg = PidConfig::<f64>::paper();
        cfg.tau_max = Some(0.1);
        let mut c = CascadePid::try_new(cfg).unwrap();
        let s = State::new(0.0, 0.5, 0.0, 0.0);
        let sp = Setpoint::default();
        for _ in 0..100 {
            assert_eq!(c.control(1e-3, &s, &sp), 0.1);
        }
        assert_eq!(c.integral(), 0.0, "saturated with the error pushing further: frozen");
        // Back-calculation bleeds the excess: the integral goes negative toward the limit.
        cfg.anti_windup = AntiWindup::back_calculation();
        assert_eq!(cfg.anti_windup, AntiWindup::BackCalculation { tracking_time: 0.05 });
        let mut c = CascadePid::try_new(cfg).unwrap();
        for _ in 0..100 {
            c.control(1e-3, &s, &sp);
        }
        assert!(c.integral() < 0.0, "{}", c.integral());
        // Without a limit the integral grows.
        cfg.tau_max = None;
        let mut c = CascadePid::try_new(cfg).unwrap();
        for _ in 0..100 {
            c.control(1e-3, &s, &sp);
        }
        assert!((c.integral() - 2.0 * 0.5 * 0.1).abs() < 1e-9, "{}", c.integral());
    }

    #[test]
    fn derivative_is_filtered_and_kick_free() {
        let mut cfg = PidConfig::<f64>::paper();
        cfg.ki = 0.0;
        let mut c = CascadePid::try_new(cfg).unwrap();
        // A jump of the setpoint changes θ_ref but not the derivative term.
        let s = State::new(0.0, 0.0, 0.0, 0.0);
        c.control(1e-3, &s, &Setpoint::default());
        c.control(1e-3, &s, &Setpoint { x: 0.1, x_dot: 0.0, x_ddot: 0.0 });
        assert_eq!(c.last_terms().d, 0.0);
        assert!(c.theta_ref() > 0.0);
        // A ramp θ = ω t: the filtered derivative converges to ω with time constant T_f.
        let mut c = CascadePid::try_new(cfg).unwrap();
        for k in 0..200 {
            let th = 0.5 * k as f64 * 1e-3;
            c.control(1e-3, &State::new(0.0, th, 0.0, 0.5), &Setpoint::default());
        }
        assert!((c.state.d_filtered - 0.5).abs() < 1e-9, "{}", c.state.d_filtered);
        // From the measured rate: no previous sample needed, the same filter.
        cfg.derivative = DerivativeSource::MeasuredRate;
        let mut c = CascadePid::try_new(cfg).unwrap();
        c.control(1e-3, &State::new(0.0, 0.0, 0.0, 0.6), &Setpoint::default());
        assert!((c.state.d_filtered - 0.6 * 1e-3 / (cfg.derivative_filter + 1e-3)).abs() < 1e-15);
        for _ in 0..200 {
            c.control(1e-3, &State::new(0.0, 0.0, 0.0, 0.6), &Setpoint::default());
        }
        assert!((c.state.d_filtered - 0.6).abs() < 1e-9, "{}", c.state.d_filtered);
    }

    #[test]
    fn validation_names_the_field() {
        let ok = PidConfig::<f64>::paper();
        let out = |field, range| Err(ParamError::OutOfRange { field, range });
        assert_eq!(PidConfig { kp: 0.0, ..ok }.validate(), out("kp", Range::POSITIVE));
        assert_eq!(PidConfig { ki: -1.0, ..ok }.validate(), out("ki", Range::NONNEGATIVE));
        assert_eq!(
            PidConfig { tau_max: Some(f64::NAN), ..ok }.validate(),
            Err(ParamError::NonFinite("tau_max"))
        );
        let mut p = ok;
        p.position.theta_max = 2.0;
        assert_eq!(p.validate(), out("theta_max", Range::TILT));
        extern crate std;
        use std::string::ToString;
        assert_eq!(p.validate().unwrap_err().to_string(), "`theta_max` must be in (0, pi/2)");
        // Non-finite input gives a finite torque.
        let mut c = CascadePid::try_new(ok).unwrap();
        let s = State::new(f64::NAN, f64::NAN, 0.0, 0.0);
        assert!(c.control(1e-3, &s, &Setpoint::default()).is_finite());
    }
}
