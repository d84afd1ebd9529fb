//! Takagi–Sugeno fuzzy model of the robot and parallel distributed compensation (PDC).
//!
//! After Xu, Guo and Lee \[5\] of the paper's introduction (a Takagi–Sugeno fuzzy controller on a
//! two-wheeled mobile robot). Method: T. Takagi and M. Sugeno, "Fuzzy identification of systems
//! and its applications to modeling and control", IEEE SMC 15(1), 1985; H. O. Wang, K. Tanaka and
//! M. F. Griffin, "An approach to fuzzy control of nonlinear systems: stability and design
//! issues", IEEE TFS 4(1), 1996 (PDC); K. Tanaka and H. O. Wang, *Fuzzy Control Systems Design
//! and Analysis*, Wiley 2001, ch. 2 (sector nonlinearity, the inverted-pendulum example).
//!
//! # The fuzzy model
//!
//! Three rules on the premise variable `θ`, at `θ_1 = −θ_m`, `θ_2 = 0`, `θ_3 = +θ_m`:
//! `IF θ is about θ_i THEN s' = A_i s + B_i τ`. The tilted points are not equilibria, so the
//! Jacobian there is an *affine* model (a drift term that a linear rule consequent cannot carry).
//! twip uses the standard alternative, the **sector-nonlinearity** (quasi-LPV) form: write
//! `sin θ = φ(θ) θ` with `φ(θ) = sin θ / θ` (`φ(0) = 1`), drop the centripetal term
//! `π2 sin θ θ'²` (it vanishes with `θ'` at the operating points), and freeze the remaining
//! `θ`-dependence at `θ_i`:
//! ```text
//! M(θ_i) q'' = [τ/r, −τ + π4 φ(θ_i) θ]      ⇒  (A_i, B_i) = local_model(θ_i)   (local_model)
//! A_i[2][1] = −m12 π4 φ / det,   A_i[3][1] = π1 π4 φ / det
//! B_i       = [0, 0, (π3/r + m12) / det, −(π1 + m12/r) / det],   m12 = π2 cos θ_i, det = π1 π3 − m12²
//! ```
//! Each local model is linear through the origin and exact for the gravity term along the ray
//! through `θ_i`; at `θ_i = 0` it is the ordinary linearization. The models at `±θ_m` coincide
//! (`φ` and `cos` are even), so there are two distinct designs.
//!
//! # PDC law
//!
//! Local LQR gains `K_i = lqr(A_i, B_i, Q, r)` (designed at load time in `f64`) blended by the
//! normalized memberships `h_i(θ)` ([`memberships`]):
//! ```text
//! τ = −Σ h_i(θ) K_i (s − s_ref),   s_ref = [x_d, 0, x_d', 0],   Σ h_i = 1
//! ```
//! - [`Membership::Triangular`]: `h_2 = max(0, 1 − |θ|/θ_m)`, `h_3 = min(1, θ⁺/θ_m)`,
//!   `h_1 = min(1, θ⁻/θ_m)` (the end rules hold beyond `±θ_m`);
//! - [`Membership::Gaussian`]: `w_i = exp(−(θ − θ_i)² / (2 (θ_m/2)²))`, `h_i = w_i / Σ w_j`.
//!
//! No common-Lyapunov (LMI) certificate is computed; stability is checked by simulation.
//!
//! # Discretization
//!
//! None: the law is static.

use super::lqr::feedback_terms;
use super::write_signals;
use crate::design::{DesignError, LqrWeights};
use crate::validate::{Field, Range};
use crate::{Controller, Linearization, Model, ParamError, Real, Setpoint, State, Telemetry};

/// The settings of [`TakagiSugenoConfig`] with their allowed ranges.
pub mod fields {
    use super::{Field, Range};

    /// The tilt `θ_m` of the outer rules \[rad\], in (0, π/2).
    pub const THETA_M: Field = Field::new("theta_m", Range::TILT);
    /// Each entry of the local gains: any finite number.
    pub const GAINS: Field = Field::new("gains", Range::FINITE);
}

/// The membership functions of the three rules.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Membership {
    /// Triangles centred at `−θ_m, 0, θ_m`, saturating beyond the end centres.
    #[default]
    Triangular,
    /// Gaussians of width `θ_m / 2` at the same centres, normalized.
    Gaussian,
}

/// The sector-nonlinearity local model `(A_i, B_i)` at tilt `theta` (module docs). At
/// `theta = 0` it equals [`crate::linearize()`].
#[must_use]
pub fn local_model<T: Real>(nominal: &Model<T>, theta: T) -> Linearization<T> {
    let pi = nominal.pi();
    let r = nominal.params().wheel_radius;
    let (p1, p2, p3, p4) = (pi.pi1(), pi.pi2(), pi.pi3(), pi.pi4());
    // φ = sin θ / θ, with its series where the quotient loses accuracy.
    let phi =
        if theta.abs() < T::of(1e-4) { T::one() - theta * theta / T::of(6.0) } else { theta.sin() / theta };
    let m12 = p2 * theta.cos();
    let det = p1 * p3 - m12 * m12;
    let (z, o) = (T::zero(), T::one());
    Linearization {
        a: [[z, z, o, z], [z, z, z, o], [z, -m12 * p4 * phi / det, z, z], [z, p1 * p4 * phi / det, z, z]],
        b: [z, z, (p3 / r + m12) / det, -(p1 + m12 / r) / det],
    }
}

/// The normalized rule weights `[h_1, h_2, h_3]` (rules at `−θ_m, 0, +θ_m`) at tilt `theta`;
/// they are non-negative and sum to 1 for any `theta` (a NaN tilt gives the upright rule).
#[must_use]
pub fn memberships<T: Real>(theta: T, theta_m: T, kind: Membership) -> [T; 3] {
    let (z, o) = (T::zero(), T::one());
    if theta.is_nan() {
        return [z, o, z];
    }
    match kind {
        Membership::Triangular => {
            let a = (theta.abs() / theta_m).min(o);
            if theta > z { [z, o - a, a] } else { [a, o - a, z] }
        }
        Membership::Gaussian => {
            let sigma = theta_m * T::of(0.5);
            let w = |c: T| {
                let d = (theta - c) / sigma;
                (-(d * d) * T::of(0.5)).exp()
            };
            let ws = [w(-theta_m), w(z), w(theta_m)];
            let sum = ws.iter().fold(z, |a, &v| a + v);
            if sum > z && sum.is_finite() {
                ws.map(|v| v / sum)
            } else if theta > z {
                // Far beyond the end centre every weight underflows: the nearest rule holds.
                [z, z, o]
            } else {
                [o, z, z]
            }
        }
    }
}

/// Settings of [`TakagiSugeno`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TakagiSugenoConfig<T> {
    /// Tilt `θ_m` \[rad\] of the outer rules, in (0, π/2).
    pub theta_m: T,
    /// Local gains `K_i` (rules at `−θ_m`, 0, `+θ_m`) for `τ = −K (s − s_ref)`.
    pub gains: [[T; 4]; 3],
    /// Membership functions.
    pub membership: Membership,
}

impl<T: Real> TakagiSugenoConfig<T> {
    /// Checks `θ_m` and that every gain is finite ([`fields`]).
    pub fn validate(&self) -> Result<(), ParamError> {
        fields::THETA_M.check(self.theta_m)?;
        self.gains.iter().try_for_each(|k| fields::GAINS.check_all(k))
    }
}

/// How [`TakagiSugenoConfig`] is designed: the local LQR weights, the tilt `θ_m` of the outer
/// rules and the memberships. [`Default`] is the design default (scenario kind
/// `"takagi_sugeno"`, the firmware): [`LqrWeights::default`], `θ_m = 1 rad`, triangular.
///
/// ```
/// use twip_core::control::takagi_sugeno::{TakagiSugeno, TakagiSugenoDesign};
/// use twip_core::{Model, Params};
///
/// let nominal = Model::try_new(Params::<f64>::paper()).unwrap();
/// let config = TakagiSugenoDesign::default().config::<f32>(&nominal)?;
/// assert_eq!(config.theta_m, 1.0);
/// assert!(TakagiSugeno::try_new(config).is_ok());
/// # Ok::<(), twip_core::design::DesignError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TakagiSugenoDesign {
    /// The weights of every local LQR design.
    pub weights: LqrWeights,
    /// The tilt of the outer rules `θ_m` \[rad\], in (0, π/2) ([`fields::THETA_M`]).
    pub theta_m: f64,
    /// The membership functions.
    pub membership: Membership,
}

impl Default for TakagiSugenoDesign {
    /// `Q = diag(10, 10, 1, 0.1)`, `r = 10`, `θ_m = 1 rad`, triangular memberships.
    fn default() -> Self {
        Self { weights: LqrWeights::default(), theta_m: 1.0, membership: Membership::Triangular }
    }
}

impl TakagiSugenoDesign {
    /// The local LQR gain at the rule tilt `theta` \[rad\] on the belief `nominal`.
    ///
    /// # Errors
    /// Those of [`crate::design::lqr`].
    pub fn local_gain(&self, nominal: &Model<f64>, theta: f64) -> Result<[f64; 4], DesignError> {
        Ok(self.weights.lqr(&local_model(nominal, theta))?.k)
    }

    /// The configuration: the local gains at `−θ_m, 0, +θ_m` designed in `f64` on the belief
    /// `nominal`, in this float type (check it with [`TakagiSugenoConfig::validate`] or
    /// [`TakagiSugeno::try_new`]).
    ///
    /// # Errors
    /// Those of [`crate::design::lqr`] at the first rule whose design fails.
    pub fn config<T: Real>(&self, nominal: &Model<f64>) -> Result<TakagiSugenoConfig<T>, DesignError> {
        let th = self.theta_m;
        let k = |theta: f64| self.local_gain(nominal, theta).map(|k| k.map(T::of));
        Ok(TakagiSugenoConfig {
            theta_m: T::of(th),
            gains: [k(-th)?, k(0.0)?, k(th)?],
            membership: self.membership,
        })
    }
}

/// Names of the signals [`TakagiSugeno`] reports: the three normalized rule weights.
pub const SIGNAL_NAMES: [&str; 3] = ["h_neg", "h_zero", "h_pos"];

/// The state of [`TakagiSugeno`]: the last sample's rule weights (the law is static).
/// [`Default`] is the reset: the weights at the upright, `[0, 1, 0]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TakagiSugenoState<T> {
    /// The normalized weights `[h_1, h_2, h_3]` of the last sample ([`SIGNAL_NAMES`]).
    pub weights: [T; 3],
}

impl<T: Real> Default for TakagiSugenoState<T> {
    /// The weights at the upright: the rule at 0 alone, `[0, 1, 0]`.
    fn default() -> Self {
        Self { weights: [T::zero(), T::one(), T::zero()] }
    }
}

/// Parallel distributed compensation on the three-rule T–S model; see the module docs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TakagiSugeno<T> {
    config: TakagiSugenoConfig<T>,
    state: TakagiSugenoState<T>,
}

impl<T: Real> TakagiSugeno<T> {
    /// The controller with the given settings.
    pub fn try_new(config: TakagiSugenoConfig<T>) -> Result<Self, ParamError> {
        config.validate()?;
        Ok(Self { config, state: TakagiSugenoState::default() })
    }

    /// The settings.
    #[must_use]
    pub fn config(&self) -> &TakagiSugenoConfig<T> {
        &self.config
    }

    /// The state (what [`Controller::reset`] restores to its default).
    #[must_use]
    pub fn state(&self) -> &TakagiSugenoState<T> {
        &self.state
    }

    /// The blended gain `Σ h_i(θ) K_i` at tilt `theta`.
    #[must_use]
    pub fn gain_at(&self, theta: T) -> [T; 4] {
        let h = memberships(theta, self.config.theta_m, self.config.membership);
        let mut k = [T::zero(); 4];
        for (hi, ki) in h.iter().zip(&self.config.gains) {
            for (kj, &g) in k.iter_mut().zip(ki) {
                *kj = *kj + *hi * g;
            }
        }
        k
    }
}

impl<T: Real> Controller<T> for TakagiSugeno<T> {
    #[inline]
    fn control(&mut self, _dt: T, s: &State<T>, sp: &Setpoint<T>) -> T {
        self.state.weights = memberships(s.theta, self.config.theta_m, self.config.membership);
        let k = self.gain_at(s.theta);
        let tau = -feedback_terms(&k, s, sp).iter().fold(T::zero(), |a, &t| a + t);
        if tau.is_finite() { tau } else { T::zero() }
    }

    fn reset(&mut self) {
        self.state = TakagiSugenoState::default();
    }
}

impl<T: Real> Telemetry<T> for TakagiSugeno<T> {
    fn signal_names(&self) -> &'static [&'static str] {
        &SIGNAL_NAMES
    }

    fn signals(&self, out: &mut [T]) {
        write_signals(out, &self.state.weights);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::lqr;
    use crate::integrate::rk4_step;
    use crate::{Params, linearize};

    fn config(theta_m: f64, membership: Membership) -> TakagiSugenoConfig<f64> {
        let model = Model::try_new(Params::<f64>::paper()).unwrap();
        let design = TakagiSugenoDesign { theta_m, membership, ..TakagiSugenoDesign::default() };
        design.config(&model).unwrap()
    }

    #[test]
    fn the_design_is_local_lqr_with_the_default_weights() {
        let model = Model::try_new(Params::<f64>::paper()).unwrap();
        let q = [[10.0, 0.0, 0.0, 0.0], [0.0, 10.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 0.1]];
        let k = |th: f64| {
            let m = local_model(&model, th);
            lqr(&m.a, &m.b, &q, 10.0).unwrap().k
        };
        let want = TakagiSugenoConfig {
            theta_m: 1.0,
            gains: [k(-1.0), k(0.0), k(1.0)],
            membership: Membership::Triangular,
        };
        assert_eq!(TakagiSugenoDesign::default().config(&model), Ok(want));
        let c32 = TakagiSugenoDesign::default().config::<f32>(&model).unwrap();
        assert_eq!(c32.gains[1], want.gains[1].map(|v| v as f32));
    }

    #[test]
    fn upright_rule_is_the_linearization() {
        let model = Model::try_new(Params::<f64>::paper()).unwrap();
        assert_eq!(local_model(&model, 0.0), linearize(&model));
        // The sector model reproduces the gravity acceleration exactly along its ray (θ' = 0, τ = 0).
        for th in [0.3, -0.8, 1.2] {
            let m = local_model(&model, th);
            let d = model.derivative(&State::new(0.0, th, 0.0, 0.0), 0.0);
            assert!((m.a[3][1] * th - d.theta_dot).abs() < 1e-12);
            assert!((m.a[2][1] * th - d.x_dot).abs() < 1e-12);
            let tau = 0.1;
            let dt = model.derivative(&State::new(0.0, th, 0.0, 0.0), tau);
            assert!((m.b[3] * tau - (dt.theta_dot - d.theta_dot)).abs() < 1e-12);
        }
        // Symmetric rules.
        assert_eq!(local_model(&model, 0.7), local_model(&model, -0.7));
    }

    #[test]
    fn memberships_are_a_partition() {
        for kind in [Membership::Triangular, Membership::Gaussian] {
            for i in -300..=300 {
                let th = i as f64 * 0.01;
                let h = memberships(th, 1.0, kind);
                assert!(h.iter().all(|&v| (0.0..=1.0).contains(&v)), "{h:?}");
                assert!((h.iter().sum::<f64>() - 1.0).abs() < 1e-12);
                let hm = memberships(-th, 1.0, kind);
                assert!((h[0] - hm[2]).abs() < 1e-15 && (h[1] - hm[1]).abs() < 1e-15);
            }
            assert_eq!(memberships(0.0, 1.0, Membership::Triangular), [0.0, 1.0, 0.0]);
            assert_eq!(memberships(f64::NAN, 1.0, kind), [0.0, 1.0, 0.0]);
            assert_eq!(memberships(1e6, 1.0, kind)[2], 1.0);
        }
        assert_eq!(memberships(0.25, 0.5, Membership::Triangular), [0.0, 0.5, 0.5]);
    }

    #[test]
    fn pdc_blends_the_local_gains() {
        let cfg = config(1.0, Membership::Triangular);
        let c = TakagiSugeno::try_new(cfg).unwrap();
        assert_eq!(c.gain_at(0.0), cfg.gains[1]);
        assert_eq!(c.gain_at(2.0), cfg.gains[2]);
        let mid = c.gain_at(0.5);
        for ((m, k0), k1) in mid.iter().zip(cfg.gains[1]).zip(cfg.gains[2]) {
            assert!((m - 0.5 * (k0 + k1)).abs() < 1e-12);
        }
        // The tilted design leans harder on the tilt.
        assert!(cfg.gains[2][1] < cfg.gains[1][1]);
        assert_eq!(
            TakagiSugeno::try_new(TakagiSugenoConfig { theta_m: 2.0, ..cfg }),
            Err(ParamError::OutOfRange { field: "theta_m", range: Range::TILT })
        );
    }

    #[test]
    fn f32_closed_loop_stays_upright() {
        let cfg = config(1.0, Membership::Gaussian);
        let cfg32 = TakagiSugenoConfig {
            theta_m: 1.0f32,
            gains: cfg.gains.map(|k| k.map(|v| v as f32)),
            membership: cfg.membership,
        };
        let model = Model::try_new(Params::<f32>::paper()).unwrap();
        let mut c = TakagiSugeno::try_new(cfg32).unwrap();
        let mut s = State::new(0.0f32, 0.8, 0.0, 0.0);
        let dt = 1e-3f32;
        for k in 0..4000 {
            let tau = c.control(dt, &s, &Setpoint::default());
            s = rk4_step(&|_t: f32, x: &State<f32>| model.derivative(x, tau), 0.0, &s, dt);
            assert!(s.theta.abs() < 0.9, "fell at step {k}: {s:?}");
        }
        assert!(s.theta.abs() < 0.01, "{s:?}");
    }
}
