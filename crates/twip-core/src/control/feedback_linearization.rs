//! Partial feedback linearization of the tilt (Spong's non-collocated form) with a linear outer
//! loop placed on the linearized remainder.
//!
//! Source: M. W. Spong, "Partial feedback linearization of underactuated mechanical systems",
//! Proc. IEEE/RSJ IROS 1994, pp. 314–321 (and "The swing up control problem for the Acrobot", IEEE
//! Control Systems 15(1), 1995); Grepl \[1\] of the paper's introduction compares feedback
//! linearization with LQR on a balancing wheeled robot.
//!
//! # Which output, and why
//!
//! In the coordinates `(α, θ)` with `α = x/r − θ` (the wheel's angle relative to the body) the
//! motor torque acts on `α` only: `α` is the actuated ("collocated") coordinate, `θ` the
//! unactuated one. Spong's *collocated* PFL linearizes `α`; it leaves the unstable tilt inside
//! the nonlinear zero dynamics, and balancing is then done by the outer loop through the weak
//! inertial coupling. The *non-collocated* PFL linearizes the tilt itself, which is what
//! balancing is about, and is possible here because the coupling is strong: the torque reaches
//! `θ''` with gain `g(θ) = −(π1 + π2 cos θ / r) / det(θ)`, which is non-zero for
//! `cos θ > −π1 r / π2` (|θ| < 1.81 rad on the paper's robot, beyond the fall angle). twip uses the
//! non-collocated form. Linearizing the balance point `y = x + h0 θ` instead is impossible by PFL:
//! `y` has relative degree 4 (τ does not appear in `y''`, see `cascade.rs`), which the outer loop
//! below exploits instead.
//!
//! # Equations
//!
//! Row 2 of `M(θ) q'' = [τ/r + π2 sin θ θ'², −τ + π4 sin θ]` solved for `θ''`:
//! ```text
//! θ'' = f(s) + g(θ) τ,   f = (π1 π4 sin θ − m12 π2 sin θ θ'²) / det,   g = −(π1 + m12 / r) / det
//! m12 = π2 cos θ,  det = π1 π3 − m12²
//! τ   = (v − f(s)) / g(θ)                       ⇒  θ'' = v exactly (for the nominal model)
//! ```
//! Under this law the position obeys, linearized at the upright,
//! `x'' = g_eff θ − h0 v` with `g_eff = π4 / (r π1 + π2)`, `h0 = (π3/r + π2) / (π1 + π2/r)`, so the
//! linearized remainder is `s' = A' s + B' v` with ([`pfl_model`])
//! ```text
//! A' = [[0, 0, 1, 0], [0, 0, 0, 1], [0, g_eff, 0, 0], [0, 0, 0, 0]],   B' = [0, 0, −h0, 1]
//! ```
//! — in the balance-point coordinate `y = x + h0 θ` this is the chain `y'''' = g_eff v`. The
//! **outer loop** is linear state feedback on it, `v = −K' (s − s_ref)`,
//! `s_ref = [x_d, 0, x_d', 0]`, with `K'` placed (Ackermann) at load time so that
//! `eig(A' − B' K')` are the requested poles. Near the upright the whole law is then a linear
//! state feedback on the plant with exactly those closed-loop poles (so with the poles of an LQR
//! design it coincides with that LQR to first order); away from it the tilt dynamics are
//! cancelled exactly, which is where it differs from `pole_placement`.
//!
//! Only the nominal model (the controller's belief) enters `f`, `g`, `g_eff`, `h0`: with a wrong
//! belief the cancellation is inexact and the loop is only approximately linear.
//!
//! # Discretization and guards
//!
//! None: the law is static (evaluated at each sample, held by the zero-order hold). Where
//! `|g(θ)|` is below `1e-6 |g(0)|` (the tilt cannot be influenced, |θ| ≈ 1.81 rad) or the result is
//! not finite, the torque is 0.

use super::lqr::feedback_terms;
use super::write_signals;
use crate::design::{DesignError, place};
use crate::validate::{Field, Range};
use crate::{Controller, Linearization, Model, ParamError, Params, Real, Setpoint, State, Telemetry, trig};

/// The settings of [`FeedbackLinearizationConfig`] with their allowed ranges.
pub mod fields {
    use super::{Field, Range};

    /// Each entry of the outer-loop gain `K'`: any finite number.
    pub const K: Field = Field::new("k", Range::FINITE);
}

/// The linearized remainder `(A', B')` after the tilt has been linearized (module docs), for
/// designing the outer loop on the controller's belief `nominal`.
#[must_use]
pub fn pfl_model<T: Real>(nominal: &Model<T>) -> Linearization<T> {
    let pi = nominal.pi();
    let r = nominal.params().wheel_radius;
    let (p1, p2, p3, p4) = (pi.pi1(), pi.pi2(), pi.pi3(), pi.pi4());
    let g_eff = p4 / (r * p1 + p2);
    let h0 = (p3 / r + p2) / (p1 + p2 / r);
    let (z, o) = (T::zero(), T::one());
    Linearization { a: [[z, z, o, z], [z, z, z, o], [z, g_eff, z, z], [z, z, z, z]], b: [z, z, -h0, o] }
}

/// Settings of [`FeedbackLinearization`]: the outer-loop gain `K'`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FeedbackLinearizationConfig<T> {
    /// `K'` for `v = −K' (s − s_ref)` [1/s² per state unit], designed on [`pfl_model`].
    pub k: [T; 4],
}

impl<T: Real> FeedbackLinearizationConfig<T> {
    /// The outer loop placed (in `f64`, Ackermann's formula) at `poles` [rad/s] on the remainder
    /// [`pfl_model`] of the belief `nominal`, in this float type. With
    /// [`crate::design::DEFAULT_POLES`] this is the design default.
    ///
    /// ```
    /// use twip_core::control::feedback_linearization::FeedbackLinearizationConfig;
    /// use twip_core::design::DEFAULT_POLES;
    /// use twip_core::{Model, Params};
    ///
    /// let nominal = Model::try_new(Params::<f64>::paper()).unwrap();
    /// let c = FeedbackLinearizationConfig::<f32>::place(&nominal, DEFAULT_POLES)?;
    /// assert!(c.validate().is_ok());
    /// # Ok::<(), twip_core::design::DesignError>(())
    /// ```
    ///
    /// # Errors
    /// Those of [`place`].
    pub fn place(nominal: &Model<f64>, poles: [(f64, f64); 4]) -> Result<Self, DesignError> {
        let lin = pfl_model(nominal);
        Ok(Self { k: place(&lin.a, &lin.b, poles)?.map(T::of) })
    }

    /// Checks that every gain is finite ([`fields::K`]).
    pub fn validate(&self) -> Result<(), ParamError> {
        fields::K.check_all(&self.k)
    }
}

/// Names of the signals [`FeedbackLinearization`] reports: the commanded tilt acceleration `v`
/// [rad/s²], the drift `f` [rad/s²] and the input gain `g` [rad/(s²·N·m)].
pub const SIGNAL_NAMES: [&str; 3] = ["v", "f", "g"];

/// The state of [`FeedbackLinearization`]: only the last sample's terms (the law is static).
/// `Default` (all zero) is the reset.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FeedbackLinearizationState<T> {
    /// `[v, f, g]` of the last sample ([`SIGNAL_NAMES`]).
    pub terms: [T; 3],
}

/// Non-collocated partial feedback linearization with a linear outer loop; see the module docs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FeedbackLinearization<T> {
    config: FeedbackLinearizationConfig<T>,
    model: Model<T>,
    g_min: T,
    state: FeedbackLinearizationState<T>,
}

impl<T: Real> FeedbackLinearization<T> {
    /// The controller with outer gain `config.k` and belief `nominal`.
    pub fn try_new(config: FeedbackLinearizationConfig<T>, nominal: Params<T>) -> Result<Self, ParamError> {
        config.validate()?;
        let model = Model::try_new(nominal)?;
        let mut c = Self { config, model, g_min: T::zero(), state: FeedbackLinearizationState::default() };
        let (_, g0) = c.drift_and_gain(&State::upright());
        c.g_min = T::of(1e-6) * g0.abs();
        Ok(c)
    }

    /// The settings.
    #[must_use]
    pub fn config(&self) -> &FeedbackLinearizationConfig<T> {
        &self.config
    }

    /// The state (what [`Controller::reset`] clears).
    #[must_use]
    pub fn state(&self) -> &FeedbackLinearizationState<T> {
        &self.state
    }

    /// `(f(s), g(θ))` of `θ'' = f + g τ` for the nominal model.
    #[must_use]
    pub fn drift_and_gain(&self, s: &State<T>) -> (T, T) {
        let pi = self.model.pi();
        let r = self.model.params().wheel_radius;
        let (p1, p2, p3, p4) = (pi.pi1(), pi.pi2(), pi.pi3(), pi.pi4());
        let (sn, cs) = trig::sin_cos(s.theta);
        let m12 = p2 * cs;
        let det = p1 * p3 - m12 * m12;
        let f = (p1 * p4 * sn - m12 * p2 * sn * s.theta_dot * s.theta_dot) / det;
        let g = -(p1 + m12 / r) / det;
        (f, g)
    }
}

impl<T: Real> Controller<T> for FeedbackLinearization<T> {
    #[inline]
    fn control(&mut self, _dt: T, s: &State<T>, sp: &Setpoint<T>) -> T {
        let v = -feedback_terms(&self.config.k, s, sp).iter().fold(T::zero(), |a, &t| a + t);
        let (f, g) = self.drift_and_gain(s);
        self.state.terms = [v, f, g];
        if !(g.abs() > self.g_min) {
            return T::zero();
        }
        let tau = (v - f) / g;
        if tau.is_finite() { tau } else { T::zero() }
    }

    fn reset(&mut self) {
        self.state = FeedbackLinearizationState::default();
    }
}

impl<T: Real> Telemetry<T> for FeedbackLinearization<T> {
    fn signal_names(&self) -> &'static [&'static str] {
        &SIGNAL_NAMES
    }

    fn signals(&self, out: &mut [T]) {
        write_signals(out, &self.state.terms);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::eigenvalues;
    use crate::integrate::rk4_step;
    use crate::linearize;

    fn gains() -> [f64; 4] {
        let model = Model::try_new(Params::<f64>::paper()).unwrap();
        let c =
            FeedbackLinearizationConfig::place(&model, [(-3.0, 0.0), (-3.5, 0.0), (-4.0, 0.0), (-4.5, 0.0)]);
        c.unwrap().k
    }

    #[test]
    fn tilt_acceleration_is_the_command() {
        // For the nominal plant, θ'' = v exactly, at any state where g ≠ 0.
        let p = Params::<f64>::paper();
        let model = Model::try_new(p).unwrap();
        let mut c = FeedbackLinearization::try_new(FeedbackLinearizationConfig { k: gains() }, p).unwrap();
        for s in [State::new(0.3, 0.7, -0.4, 1.3), State::new(-1.0, -1.2, 2.0, -3.0), State::upright()] {
            let sp = Setpoint { x: 1.0, x_dot: 0.2, x_ddot: 0.0 };
            let tau = c.control(1e-3, &s, &sp);
            let mut sig = [0.0; 3];
            c.signals(&mut sig);
            let theta_ddot = model.derivative(&s, tau).theta_dot;
            assert!((theta_ddot - sig[0]).abs() < 1e-9 * (1.0 + sig[0].abs()), "{theta_ddot} vs {}", sig[0]);
        }
    }

    #[test]
    fn near_the_upright_it_has_the_placed_poles() {
        // Jacobian of the closed loop (central differences) against the requested poles.
        let p = Params::<f64>::paper();
        let model = Model::try_new(p).unwrap();
        let c = FeedbackLinearization::try_new(FeedbackLinearizationConfig { k: gains() }, p).unwrap();
        let h = 1e-6;
        let mut a = [[0.0; 4]; 4];
        for j in 0..4 {
            let (mut sp_, mut sn_) = ([0.0; 4], [0.0; 4]);
            sp_[j] = h;
            sn_[j] = -h;
            let f = |x: [f64; 4]| {
                let s = State::from_array(x);
                let mut cc = c;
                let tau = cc.control(1e-3, &s, &Setpoint::default());
                model.derivative(&s, tau).to_array()
            };
            let (fp, fm) = (f(sp_), f(sn_));
            for i in 0..4 {
                a[i][j] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        let mut ev = eigenvalues(&a).unwrap().map(|e| e.0);
        ev.sort_by(|x, y| x.total_cmp(y));
        for (got, want) in ev.iter().zip([-4.5, -4.0, -3.5, -3.0]) {
            assert!((got - want).abs() < 1e-4, "{ev:?}");
        }
        // And the placed model is the plant's linearization under the linearizing law: its x row.
        let lin = linearize(&model);
        let pm = pfl_model(&model);
        assert!((pm.a[2][1] - (lin.a[2][1] - lin.b[2] * lin.a[3][1] / lin.b[3])).abs() < 1e-12);
        assert!((pm.b[2] - lin.b[2] / lin.b[3]).abs() < 1e-12);
    }

    #[test]
    fn f32_closed_loop_stays_upright() {
        let model = Model::try_new(Params::<f32>::paper()).unwrap();
        let k = gains().map(|v| v as f32);
        let mut c = FeedbackLinearization::try_new(FeedbackLinearizationConfig { k }, Params::<f32>::paper())
            .unwrap();
        let mut s = State::new(0.0f32, 0.5, 0.0, 0.0);
        let dt = 1e-3f32;
        for k in 0..3000 {
            let tau = c.control(dt, &s, &Setpoint::default());
            s = rk4_step(&|_t: f32, x: &State<f32>| model.derivative(x, tau), 0.0, &s, dt);
            assert!(s.theta.abs() < 0.6, "fell at step {k}: {s:?}");
        }
        assert!(s.theta.abs() < 0.01, "{s:?}");
    }

    #[test]
    fn guards() {
        let p = Params::<f64>::paper();
        let mut c = FeedbackLinearization::try_new(FeedbackLinearizationConfig { k: gains() }, p).unwrap();
        // cos θ = −π1 r / π2: the torque cannot reach the tilt; no command.
        let pi = p.pi();
        let th = (-pi.pi1() * p.wheel_radius / pi.pi2()).acos();
        assert_eq!(c.control(1e-3, &State::new(0.0, th, 0.0, 0.0), &Setpoint::default()), 0.0);
        assert_eq!(c.control(1e-3, &State::new(f64::NAN, 0.0, 0.0, 0.0), &Setpoint::default()), 0.0);
        let bad = FeedbackLinearizationConfig { k: [f64::INFINITY, 0.0, 0.0, 0.0] };
        assert_eq!(FeedbackLinearization::try_new(bad, p), Err(ParamError::NonFinite("k")));
    }
}
