//! Linear state feedback at the upright: LQR (continuous or discrete) and pole placement.
//!
//! # Law
//!
//! ```text
//! s     = [x, θ, x', θ']
//! s_ref = [x_d, 0, x_d', 0]                  (the position reference; tilt and tilt rate 0)
//! τ     = −K (s − s_ref) = −(K_x (x − x_d) + K_θ θ + K_v (x' − x_d') + K_ω θ')
//! ```
//!
//! The gain `K` is designed once, at load time, on the linearization `s' = A s + B τ` of the
//! controller's *belief* of the plant ([`crate::linearize()`] at `θ = 0`):
//!
//! - **LQR** ([`crate::design::lqr`]): minimizes `∫ sᵀ Q s + r τ² dt`; `K = Bᵀ P / r` with `P` the
//!   stabilizing solution of the continuous Riccati equation (Anderson & Moore, *Optimal Control:
//!   Linear Quadratic Methods*, 1990, ch. 2–3). Applied at the sample instants with a zero-order
//!   hold, which at 1 kHz is within a fraction of a percent of the continuous design.
//! - **Discrete LQR** ([`crate::design::dlqr`]): minimizes `Σ sₖᵀ Q sₖ + r τₖ²` (per sample, not
//!   scaled by the period) on the exact ZOH model `(Ad, Bd) = zoh(A, B, control_period)`;
//!   `K = (r + Bdᵀ P Bd)⁻¹ Bdᵀ P Ad`.
//! - **Pole placement** ([`crate::design::place`], Ackermann's formula): `eig(A − B K)` equal to
//!   the requested poles. With one input the gain is unique, so this is what any placement method
//!   returns (Kailath, *Linear Systems*, 1980, §3.2). This is the "state space controller" of
//!   Grasser, D'Arrigo, Colombi and Rufer \[10\] ("JOE: a mobile, inverted pendulum", IEEE TIE
//!   49(1), 2002), who place the poles of the pitch/position subsystem; Grepl \[1\] compares LQR with
//!   feedback linearization.
//!
//! # Discretization
//!
//! None is needed: the law is static. The controller is the same code at any sample rate; only the
//! gain changes with the design (continuous or per-sample).
//!
//! # Signs
//!
//! With the conventions (`τ > 0` gives `θ'' < 0`), a stabilizing `K` has `K_θ < 0` and `K_ω < 0`
//! (a forward lean is answered by a forward torque) and, because the wheel position is
//! non-minimum phase, `K_x < 0` as well: to move forward the robot first rolls back, so that the
//! body leans forward. For `Q = diag(10, 10, 1, 0.1)`, `r = 10` on the paper's robot
//! `K = [−1, −2.351, −0.8066, −0.3861]`.

use super::write_signals;
use crate::validate::{Field, Range};
use crate::{Controller, ParamError, Real, Setpoint, State, Telemetry};

/// The settings of [`StateFeedbackConfig`] with their allowed ranges.
pub mod fields {
    use super::{Field, Range};

    /// Each entry of the gain `K`: any finite number.
    pub const K: Field = Field::new("k", Range::FINITE);
}

/// Settings of [`StateFeedback`]: the gain row `K`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateFeedbackConfig<T> {
    /// `K` for `τ = −K (s − s_ref)`, state order `[x, θ, x', θ']`
    /// (N·m/m, N·m/rad, N·m·s/m, N·m·s/rad).
    pub k: [T; 4],
}

impl<T: Real> StateFeedbackConfig<T> {
    /// A gain row designed in `f64` (by [`crate::design`]) in this float type.
    #[must_use]
    pub fn from_f64(k: [f64; 4]) -> Self {
        Self { k: k.map(T::of) }
    }

    /// Checks that every gain is finite ([`fields::K`]); the error names the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        fields::K.check_all(&self.k)
    }
}

/// The reference state `s_ref = [x_d, 0, x_d', 0]` of a position setpoint.
#[inline]
#[must_use]
pub fn reference_state<T: Real>(sp: &Setpoint<T>) -> [T; 4] {
    [sp.x, T::zero(), sp.x_dot, T::zero()]
}

/// `K (s − s_ref)` term by term: the four contributions `K_i (s_i − s_ref,i)`.
#[inline]
#[must_use]
pub fn feedback_terms<T: Real>(k: &[T; 4], s: &State<T>, sp: &Setpoint<T>) -> [T; 4] {
    let r = reference_state(sp);
    let s = s.to_array();
    let mut out = [T::zero(); 4];
    for (((o, &ki), si), ri) in out.iter_mut().zip(k).zip(s).zip(r) {
        *o = ki * (si - ri);
    }
    out
}

/// Names of the signals [`StateFeedback`] reports: the four torque contributions
/// `−K_i (s_i − s_ref,i)` [N·m] (they sum to `τ`).
pub const SIGNAL_NAMES: [&str; 4] = ["tau_x", "tau_theta", "tau_x_dot", "tau_theta_dot"];

/// The state of [`StateFeedback`]: only the last sample's torque contributions (the law is
/// static). `Default` (all zero) is the reset.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StateFeedbackState<T> {
    /// The contributions `−K_i (s_i − s_ref,i)` [N·m] of the last sample ([`SIGNAL_NAMES`]).
    pub terms: [T; 4],
}

/// Linear state feedback `τ = −K (s − s_ref)`; see the module docs. One type for LQR, discrete
/// LQR and pole placement (only the design of `K` differs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateFeedback<T> {
    config: StateFeedbackConfig<T>,
    state: StateFeedbackState<T>,
}

impl<T: Real> StateFeedback<T> {
    /// The controller with gain `config.k`; fails if a gain is not finite.
    pub fn try_new(config: StateFeedbackConfig<T>) -> Result<Self, ParamError> {
        config.validate()?;
        Ok(Self { config, state: StateFeedbackState::default() })
    }

    /// The settings.
    #[must_use]
    pub fn config(&self) -> &StateFeedbackConfig<T> {
        &self.config
    }

    /// The state (what [`Controller::reset`] clears).
    #[must_use]
    pub fn state(&self) -> &StateFeedbackState<T> {
        &self.state
    }

    /// The gain `K`.
    #[must_use]
    pub fn gain(&self) -> [T; 4] {
        self.config.k
    }
}

impl<T: Real> Controller<T> for StateFeedback<T> {
    #[inline]
    fn control(&mut self, _dt: T, s: &State<T>, sp: &Setpoint<T>) -> T {
        let terms = feedback_terms(&self.config.k, s, sp).map(|v| -v);
        self.state.terms = terms;
        terms.iter().fold(T::zero(), |a, &v| a + v)
    }

    fn reset(&mut self) {
        self.state = StateFeedbackState::default();
    }
}

impl<T: Real> Telemetry<T> for StateFeedback<T> {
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
    use crate::integrate::rk4_step;
    use crate::{Model, Params};

    /// The prototype's LQR gain for `Q = diag(10, 10, 1, 0.1)`, `r = 10` (the default weights).
    const K: [f64; 4] = [-1.0, -2.351_016_62, -0.806_564_35, -0.386_115_95];

    #[test]
    fn torque_is_minus_k_times_the_error() {
        let mut c = StateFeedback::try_new(StateFeedbackConfig { k: K }).unwrap();
        let sp = Setpoint { x: 1.0, x_dot: 0.5, x_ddot: 3.0 };
        let s = State::new(0.2, 0.1, -0.3, 0.4);
        let tau = c.control(1e-3, &s, &sp);
        let want = -(K[0] * (0.2 - 1.0) + K[1] * 0.1 + K[2] * (-0.3 - 0.5) + K[3] * 0.4);
        assert!((tau - want).abs() < 1e-15);
        let mut sig = [0.0; 4];
        c.signals(&mut sig);
        assert!((sig.iter().sum::<f64>() - tau).abs() < 1e-15);
        c.reset();
        c.signals(&mut sig);
        assert_eq!(sig, [0.0; 4]);
    }

    #[test]
    fn non_finite_gain_is_rejected() {
        let cfg = StateFeedbackConfig { k: [0.0, f64::NAN, 0.0, 0.0] };
        assert_eq!(StateFeedback::try_new(cfg), Err(ParamError::NonFinite("k")));
        assert_eq!(fields::K.range, Range::FINITE);
    }

    #[test]
    fn f32_closed_loop_stays_upright() {
        // Firmware precision: the gain rounded to f32, RK4 in f32, 1 kHz, 4 s from 0.2 rad.
        let model = Model::try_new(Params::<f32>::paper()).unwrap();
        let mut c = StateFeedback::try_new(StateFeedbackConfig::<f32>::from_f64(K)).unwrap();
        let mut s = State::new(0.0f32, 0.2, 0.0, 0.0);
        let dt = 1e-3f32;
        let sp = Setpoint::default();
        for k in 0..4000 {
            let tau = c.control(dt, &s, &sp);
            s = rk4_step(&|_t: f32, x: &State<f32>| model.derivative(x, tau), 0.0, &s, dt);
            assert!(s.theta.abs() < 0.3, "fell at step {k}: {s:?}");
        }
        assert!(s.theta.abs() < 1e-3 && s.x.abs() < 0.05, "{s:?}");
    }
}
