//! The controller that balances the real robot and drives it to the target: adaptive-robust
//! position loop on the balance point, Table 1 fuzzy balance loop (the paper's Conclusion:
//! "adaptive-robust controller for position control, fuzzy logic controller for balancing").
//!
//! **Balance point.** `y = x + h0 θ` with `h0 = (π2 + π3/r) / (π1 + π2/r)`: row 1 of the dynamics
//! plus row 2 divided by `r` eliminates τ, so `y` responds to tilt only and the right-half-plane
//! zero of `x/τ` (±5.46 rad/s on the paper's robot) disappears from the outer loop.
//!
//! **Outer loop** — Spong's law (eqs 2.3–2.8) on the x-row with the reduced regressor
//! `Y = ÿ_r`, with `λ = Λ11 / N`, `k = g K11 / N` (time-scale `N`, gain factor `g`):
//! ```text
//! ỹ = x + h0 θ - x_d,   ỹ' = x' + h0 θ' - x_d',   ÿ_r = x_d'' - λ ỹ',   σ = ỹ' + λ ỹ
//! w = ÿ_r σ,   u = -ρ̂ sign(w) if |w| > ε else -ρ̂ w / ε
//! F = ÿ_r (π1 + u) - k σ                                   (a force \[N\])
//! v = (F / π1) (r π1 + π2 cos θ) / π4,   θ_ref = asin(clamp(v, ±sin θ_max))
//! ```
//! **Inner loop** — `τ = U F_fuzzy(clamp(e/E), clamp(de/DE))`, `e = θ - θ_ref`, `de = θ'`.
//!
//! **Adaptive bound** — `ρ̂ ← min(ρ_max, ρ̂ + dt (γ |w| - leak (ρ̂ - ρ0)))`.
//!
//! All `π` are the controller's nominal belief, never the plant's true values.

use super::spong::AdaptiveBound;
use super::write_signals;
use crate::fuzzy::{Activation, FuzzyBalanceConfig, FuzzyBalanceLaw, FuzzyEval, FuzzyOutput};
use crate::real::{clamp, sign};
use crate::validate::{Field, Range};
use crate::{Controller, Model, ParamError, Params, Pi, Real, Setpoint, State, Telemetry, linearize, trig};

/// The settings of [`CascadeConfig`] with their allowed ranges (names as in scenario files;
/// the fuzzy loop's are [`crate::fuzzy::fields`], the adaptive bound's
/// [`super::spong::fields`]).
pub mod fields {
    use super::{Field, Range};

    /// `Λ11` [1/s], > 0.
    pub const LAMBDA: Field = Field::new("lambda", Range::POSITIVE);
    /// `K11`, > 0.
    pub const K: Field = Field::new("k", Range::POSITIVE);
    /// The time-scale `N`, > 0.
    pub const TIME_SCALE: Field = Field::new("time_scale", Range::POSITIVE);
    /// The gain factor `g`, > 0.
    pub const GAIN_FACTOR: Field = Field::new("gain_factor", Range::POSITIVE);
    /// The fixed uncertainty bound `ρ` \[kg\], ≥ 0.
    pub const RHO: Field = Field::new("rho", Range::NONNEGATIVE);
    /// The boundary layer `ε` [m²/s³], > 0.
    pub const EPS: Field = Field::new("eps", Range::POSITIVE);
    /// The largest tilt reference `θ_max` \[rad\], in (0, π/2).
    pub const THETA_MAX: Field = Field::new("theta_max", Range::TILT);
    /// The Slotine–Li gain of `π1`, ≥ 0 (when set).
    pub const PARAMETER_ADAPTATION: Field = Field::new("parameter_adaptation", Range::NONNEGATIVE);
}

/// Settings of [`AdaptiveRobustFuzzy`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CascadeConfig<T> {
    /// `Λ11` [1/s] (the paper's Λ = diag(20, 20) gives 20).
    pub lambda: T,
    /// `K11` (the paper's K = diag(20, 20) gives 20).
    pub k: T,
    /// Time-scale `N`: the outer loop uses `λ = Λ11/N`, `k = g K11/N` (25 for the paper's robot).
    pub time_scale: T,
    /// Gain factor `g` multiplying `k` (1 for the paper's robot; `π1/0.714 kg` with auto scaling).
    pub gain_factor: T,
    /// Uncertainty bound `ρ` \[kg\] (fixed bound; the initial value is `adapt.rho0` when adaptive).
    pub rho: T,
    /// Boundary layer `ε` [m²/s³] (the units of `w`).
    pub eps: T,
    /// Largest tilt reference `θ_max` \[rad\], in (0, π/2).
    pub theta_max: T,
    /// The inner fuzzy loop.
    pub fuzzy: FuzzyBalanceConfig<T>,
    /// The adaptive bound; `None` keeps `ρ` fixed.
    pub adapt: Option<AdaptiveBound<T>>,
    /// Slotine–Li adaptation of `π1` (`π̂1' = -γ ÿ_r σ`) instead of a robust term, with this gain
    /// [kg·s²/m²·s]; `None` for the robust law.
    pub parameter_adaptation: Option<T>,
}

impl<T: Real> CascadeConfig<T> {
    /// The reference design for the paper's robot with `Λ11 = lambda`, `K11 = k`: `N = 25`,
    /// `ρ = 0.3`, `ε = 0.5`, `θ_max = 0.4`, `E = 0.5`, `DE = 2.5`, `U = 1`, adaptive bound
    /// `γ = 1, leak = 0.1, ρ0 = 0.3, ρ_max = 1`.
    #[must_use]
    pub fn paper(lambda: T, k: T) -> Self {
        Self {
            lambda,
            k,
            time_scale: T::of(25.0),
            gain_factor: T::one(),
            rho: T::of(0.3),
            eps: T::of(0.5),
            theta_max: T::of(0.4),
            fuzzy: FuzzyBalanceConfig::default(),
            adapt: Some(AdaptiveBound::paper()),
            parameter_adaptation: None,
        }
    }

    /// The size-independent rule (`scaling = "auto"`): the paper constants rescaled from the
    /// controller's belief `nominal`. `U = 5.89 τ_h` with `τ_h = π1 π4 / (π1 + π2/r)`; `k`, `ρ`,
    /// `ρ0`, `ρ_max`, `γ` times `π1 / 0.714 kg`; `N = max(25, Λ11 / (0.45 z))` with
    /// `z = sqrt(a - π2 π4 / (h0 det))` the x/τ zero (`a = π1 π4 / det`, `det = π1 π3 - π2²`).
    /// For the paper's robot (exactly [`Params::paper`]) it returns [`paper`](Self::paper) itself
    /// (the rule gives it up to rounding: U = 1.000, N = 25), so that the paper's robot runs the
    /// paper's constants whichever scaling a scenario names.
    #[must_use]
    pub fn auto(nominal: &Params<T>, lambda: T, k: T) -> Self {
        if *nominal == Params::paper() {
            return Self::paper(lambda, k);
        }
        let pi = nominal.pi();
        let r = nominal.wheel_radius;
        let (p1, p2, p3, p4) = (pi.pi1(), pi.pi2(), pi.pi3(), pi.pi4());
        let tau_h = p1 * p4 / (p1 + p2 / r);
        let g = p1 / T::of(0.714);
        let det = p1 * p3 - p2 * p2;
        let h0 = balance_offset(&pi, r);
        let a = p1 * p4 / det;
        let z = (a - p2 * p4 / (h0 * det)).max(T::zero()).sqrt();
        let n_min = T::of(25.0);
        let n = if z > T::zero() { (lambda / (T::of(0.45) * z)).max(n_min) } else { n_min };
        let mut c = Self::paper(lambda, k);
        c.time_scale = n;
        c.gain_factor = g;
        c.rho = c.rho * g;
        c.fuzzy.u_scale = T::of(5.89) * tau_h;
        c.adapt = c.adapt.map(|ad| AdaptiveBound {
            gamma: ad.gamma * g,
            leak: ad.leak,
            rho0: ad.rho0 * g,
            rho_max: ad.rho_max * g,
        });
        c
    }

    /// Checks every setting against its range ([`fields`]); the error names the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        fields::LAMBDA.check(self.lambda)?;
        fields::K.check(self.k)?;
        fields::TIME_SCALE.check(self.time_scale)?;
        fields::GAIN_FACTOR.check(self.gain_factor)?;
        fields::EPS.check(self.eps)?;
        fields::THETA_MAX.check(self.theta_max)?;
        fields::RHO.check(self.rho)?;
        if let Some(a) = &self.adapt {
            a.validate()?;
        }
        if let Some(g) = self.parameter_adaptation {
            fields::PARAMETER_ADAPTATION.check(g)?;
        }
        self.fuzzy.validate()
    }
}

/// The balance-point offset `h0 = (π2 + π3/r) / (π1 + π2/r)` \[m\].
#[must_use]
pub fn balance_offset<T: Real>(pi: &Pi<T>, r: T) -> T {
    (pi.pi2() + pi.pi3() / r) / (pi.pi1() + pi.pi2() / r)
}

/// The zero of the linearized `x/τ` transfer function, `sqrt(π4 / (π3 + π2 r))`... computed from
/// the linearization: `z² = a - π2 π4 / (h0 det)` [rad/s].
#[must_use]
pub fn position_zero<T: Real>(nominal: &Model<T>) -> T {
    let lin = linearize(nominal);
    let pi = nominal.pi();
    let det = pi.pi1() * pi.pi3() - pi.pi2() * pi.pi2();
    let h0 = balance_offset(pi, nominal.params().wheel_radius);
    (lin.a[3][1] - pi.pi2() * pi.pi4() / (h0 * det)).max(T::zero()).sqrt()
}

/// Everything one sample of the cascade computed.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CascadeTerms<T> {
    /// Balance-point error `ỹ` \[m\].
    pub y_tilde: T,
    /// `σ = ỹ' + λ ỹ` [m/s].
    pub sigma: T,
    /// `w = ÿ_r σ` [m²/s³].
    pub w: T,
    /// Robust term `u` \[kg\].
    pub u: T,
    /// Outer-loop force `F` \[N\].
    pub force: T,
    /// Tilt reference `θ_ref` \[rad\].
    pub theta_ref: T,
    /// The inner fuzzy evaluation (its rule activation: [`AdaptiveRobustFuzzy::last_fuzzy`]).
    pub fuzzy: FuzzyOutput<T>,
}

/// Names of the signals [`AdaptiveRobustFuzzy`] reports.
pub const SIGNAL_NAMES: [&str; 13] =
    ["y_tilde", "sigma", "w", "u", "force", "rho_hat", "pi1_hat", "e_n", "de_n", "u_n", "w1", "w2", "w3"];

/// The state of [`AdaptiveRobustFuzzy`]: the estimates and the last sample's terms.
/// [`CascadeState::initial`] is the reset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CascadeState<T> {
    /// The bound estimate `ρ̂` \[kg\].
    pub rho_hat: T,
    /// The estimate `π̂1` \[kg\] (Slotine–Li adaptation; the nominal `π1` otherwise).
    pub pi1_hat: T,
    /// The terms of the last sample (all zero before the first).
    pub last: CascadeTerms<T>,
    /// `false` before the first sample and after a reset (the readouts are then all zero).
    pub sampled: bool,
}

impl<T: Real> CascadeState<T> {
    /// The state before the first sample: `ρ̂ = ρ0` of the adaptive bound (`ρ` without one),
    /// `π̂1` the nominal `π1`, no terms yet.
    #[must_use]
    pub fn initial(config: &CascadeConfig<T>, nominal: &Pi<T>) -> Self {
        Self {
            rho_hat: config.adapt.map_or(config.rho, |a| a.rho0),
            pi1_hat: nominal.pi1(),
            last: CascadeTerms::default(),
            sampled: false,
        }
    }
}

/// The adaptive-robust + fuzzy cascade; see the module docs.
///
/// Its settings ([`CascadeConfig`]), the constants derived from them and from the belief of the
/// plant at construction, and its [`CascadeState`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveRobustFuzzy<T: Real> {
    config: CascadeConfig<T>,
    pi: Pi<T>,
    h0: T,
    lam: T,
    k: T,
    sin_max: T,
    /// `r / pi4` and `pi2 / (pi1 pi4)`: `v = F (r pi1 + pi2 cos theta) / (pi1 pi4)` without a
    /// division on the hot path.
    tilt_gain: [T; 2],
    /// `1 / eps` of the boundary layer.
    inv_eps: T,
    fuzzy: FuzzyBalanceLaw<T>,
    state: CascadeState<T>,
}

impl<T: Real> AdaptiveRobustFuzzy<T> {
    /// Builds the cascade from its settings and the controller's belief of the plant.
    pub fn try_new(config: CascadeConfig<T>, nominal: Params<T>) -> Result<Self, ParamError> {
        config.validate()?;
        let model = Model::try_new(nominal)?;
        let pi = *model.pi();
        let r = nominal.wheel_radius;
        Ok(Self {
            config,
            pi,
            h0: balance_offset(&pi, r),
            lam: config.lambda / config.time_scale,
            k: config.gain_factor * config.k / config.time_scale,
            sin_max: config.theta_max.sin(),
            tilt_gain: [r / pi.pi4(), pi.pi2() / (pi.pi1() * pi.pi4())],
            inv_eps: T::one() / config.eps,
            fuzzy: FuzzyBalanceLaw::try_new(config.fuzzy)?,
            state: CascadeState::initial(&config, &pi),
        })
    }

    /// The balance-point offset `h0` \[m\] this controller uses.
    #[must_use]
    pub fn h0(&self) -> T {
        self.h0
    }

    /// The current bound estimate `ρ̂` \[kg\].
    #[must_use]
    pub fn rho_hat(&self) -> T {
        self.state.rho_hat
    }

    /// The terms of the last sample.
    #[must_use]
    pub fn last_terms(&self) -> &CascadeTerms<T> {
        &self.state.last
    }

    /// The inner fuzzy evaluation of the last sample with its rule activation, recomputed from
    /// the stored normalized inputs (all zero before the first sample and after a reset).
    #[must_use]
    pub fn last_fuzzy(&self) -> FuzzyEval<T> {
        if self.state.sampled { self.fuzzy.expand(&self.state.last.fuzzy) } else { FuzzyEval::default() }
    }

    /// The settings.
    #[must_use]
    pub fn config(&self) -> &CascadeConfig<T> {
        &self.config
    }

    /// The state (what [`Controller::reset`] restores to [`CascadeState::initial`]).
    #[must_use]
    pub fn state(&self) -> &CascadeState<T> {
        &self.state
    }
}

impl<T: Real> Controller<T> for AdaptiveRobustFuzzy<T> {
    #[inline]
    fn control(&mut self, dt: T, s: &State<T>, sp: &Setpoint<T>) -> T {
        let (lam, h0) = (self.lam, self.h0);
        let y_tilde = s.x + h0 * s.theta - sp.x;
        let y_tilde_dot = s.x_dot + h0 * s.theta_dot - sp.x_dot;
        let y_ddot_r = sp.x_ddot - lam * y_tilde_dot;
        let sigma = y_tilde_dot + lam * y_tilde;
        let w = y_ddot_r * sigma;
        let eps = self.config.eps;
        let adaptive_parameters = self.config.parameter_adaptation.is_some();
        let st = &mut self.state;
        let u = if adaptive_parameters {
            T::zero()
        } else if w.abs() > eps {
            -st.rho_hat * sign(w)
        } else {
            -st.rho_hat * w * self.inv_eps
        };
        let pi1 = st.pi1_hat;
        let force = y_ddot_r * (pi1 + u) - self.k * sigma;
        let p1 = self.pi.pi1();
        let [ga, gb] = self.tilt_gain;
        let v = force * (ga + gb * trig::cos(s.theta));
        // A non-finite measurement must not command a full lean: hold the upright instead.
        let v = if v.is_finite() { v } else { T::zero() };
        let theta_ref = clamp(v, -self.sin_max, self.sin_max).asin();
        // The activation is derived from the stored `e_n`, `de_n` only when read out (`signals`).
        let fz = self.fuzzy.output(s.theta - theta_ref, s.theta_dot);
        if let Some(a) = &self.config.adapt
            && !adaptive_parameters
            && w.is_finite()
        {
            st.rho_hat = a.step(st.rho_hat, w.abs(), dt);
        }
        if let Some(g) = self.config.parameter_adaptation {
            let next = st.pi1_hat - dt * g * w;
            // Keep the estimate physical (a mass) and finite.
            st.pi1_hat = if next.is_finite() { next.max(T::of(0.1) * p1) } else { p1 };
        }
        st.last = CascadeTerms { y_tilde, sigma, w, u, force, theta_ref, fuzzy: fz };
        st.sampled = true;
        fz.tau
    }

    fn reset(&mut self) {
        self.state = CascadeState::initial(&self.config, &self.pi);
    }
}

impl<T: Real> Telemetry<T> for AdaptiveRobustFuzzy<T> {
    fn theta_ref(&self) -> T {
        self.state.last.theta_ref
    }

    fn signal_names(&self) -> &'static [&'static str] {
        &SIGNAL_NAMES
    }

    fn signals(&self, out: &mut [T]) {
        let st = &self.state;
        let l = &st.last;
        let activation = if st.sampled {
            self.fuzzy.engine().activation(l.fuzzy.e_n, l.fuzzy.de_n)
        } else {
            Activation::default()
        };
        let [w1, w2, w3, _] = activation.strongest().map(|f| f.strength);
        write_signals(
            out,
            &[
                l.y_tilde,
                l.sigma,
                l.w,
                l.u,
                l.force,
                st.rho_hat,
                st.pi1_hat,
                l.fuzzy.e_n,
                l.fuzzy.de_n,
                l.fuzzy.u_n,
                w1,
                w2,
                w3,
            ],
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_position_holds_the_upright_and_the_bound() {
        let mut c = AdaptiveRobustFuzzy::try_new(CascadeConfig::paper(20.0, 20.0), Params::paper()).unwrap();
        let s = State::new(f64::NAN, 0.0, f64::NAN, 0.0);
        let tau = c.control(1e-3, &s, &Setpoint::default());
        assert!(tau.is_finite());
        assert_eq!(c.theta_ref(), 0.0);
        assert_eq!(c.rho_hat(), 0.3);
    }

    #[test]
    fn balance_offset_of_the_paper_robot() {
        // Issue value: h0 = 0.26566 m at the true parameters.
        let p = Params::<f64>::paper();
        let h0 = balance_offset(&p.pi(), p.wheel_radius);
        assert!((h0 - 0.26566).abs() < 5e-6, "{h0}");
    }

    #[test]
    fn position_zero_is_5_46() {
        // Issue value: zeros of x/tau at ±5.46 rad/s.
        let z = position_zero(&Model::try_new(Params::<f64>::paper()).unwrap());
        assert!((z - 5.46).abs() < 0.005, "{z}");
    }

    #[test]
    fn auto_scaling_reproduces_the_paper_constants() {
        let c = CascadeConfig::auto(&Params::<f64>::paper(), 20.0, 20.0);
        assert!((c.fuzzy.u_scale - 1.0).abs() < 5e-4, "U = {}", c.fuzzy.u_scale);
        assert_eq!(c.time_scale, 25.0);
        assert!((c.gain_factor - 1.0).abs() < 1e-4);
        let c50 = CascadeConfig::auto(&Params::<f64>::paper(), 50.0, 50.0);
        assert_eq!(c50.time_scale, 25.0);
    }
}
