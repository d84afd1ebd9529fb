//! The paper's law applied literally (a documented negative result), and on the fully actuated twin.
//!
//! Eqs 2.3–2.8 produce a generalized force `τ_vec` for a manipulator with one actuator per degree
//! of freedom. The Segway has one motor entering through `B = [1/r, -1]ᵀ`, so the only literal
//! reading is the least-squares projection `τ = Bᵀ τ_vec / (Bᵀ B)`. That closed loop has an unstable
//! real pole (the wheel position is non-minimum phase) and the robot falls within about a second
//! (`docs/PAPER.md`); adding the fuzzy torque (`τ = fuzzy + projection`) falls as well.
//!
//! On the *fully actuated twin* (both generalized forces applied directly) Spong's theorem holds:
//! [`Mode::FullyActuated`] hands `τ_vec` to the plant through [`Controller::generalized_force`].

use super::spong::{AdaptiveBound, RobustGains, SpongTerms, slotine_li_step, spong_law};
use super::write_signals;
use crate::fuzzy::FuzzyBalance;
use crate::{Controller, Model, ParamError, Params, Pi, Real, Setpoint, State};

/// How the vector law is turned into a command.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// `τ = Bᵀ τ_vec / (Bᵀ B)`, the literal single-motor reading.
    Projection,
    /// `τ = fuzzy(θ, θ') + Bᵀ τ_vec / (Bᵀ B)`, the additive combination.
    PlusFuzzy,
    /// `τ_vec` applied directly to the fully actuated twin.
    FullyActuated,
}

/// Settings of [`RobustController`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobustConfig<T> {
    /// `Λ`, `K`, `ρ`, `ε`.
    pub gains: RobustGains<T>,
    /// Adaptive bound; `None` keeps `ρ` fixed.
    pub adapt: Option<AdaptiveBound<T>>,
    /// Slotine–Li adaptation gains `Γ = diag(..)`; `None` keeps `π̂ = π0`.
    pub slotine_li: Option<[T; 4]>,
    /// Command mode.
    pub mode: Mode,
}

/// Names of the signals [`RobustController`] reports.
pub const SIGNAL_NAMES: [&str; 8] =
    ["sigma_x", "sigma_theta", "w_norm", "rho_hat", "f_x", "f_theta", "pi1_hat", "pi4_hat"];

/// Spong's robust law (optionally adaptive) as a controller; see the module docs.
#[derive(Clone, Debug, PartialEq)]
pub struct RobustController<T: Real> {
    config: RobustConfig<T>,
    nominal: Model<T>,
    fuzzy: FuzzyBalance<T>,
    rho_hat: T,
    pi_hat: Pi<T>,
    last: SpongTerms<T>,
}

impl<T: Real> RobustController<T> {
    /// Builds the controller from its settings, the controller's belief of the plant, and the
    /// fuzzy controller used by [`Mode::PlusFuzzy`].
    pub fn try_new(
        config: RobustConfig<T>,
        nominal: Params<T>,
        fuzzy: FuzzyBalance<T>,
    ) -> Result<Self, ParamError> {
        config.gains.validate()?;
        if let Some(a) = &config.adapt {
            a.validate()?;
        }
        let nominal = Model::try_new(nominal)?;
        let rho0 = config.adapt.map_or(config.gains.rho, |a| a.rho0);
        Ok(Self { config, nominal, fuzzy, rho_hat: rho0, pi_hat: *nominal.pi(), last: SpongTerms::default() })
    }

    /// The terms of the last evaluation.
    #[must_use]
    pub fn last_terms(&self) -> &SpongTerms<T> {
        &self.last
    }

    /// The current bound estimate `ρ̂`.
    #[must_use]
    pub fn rho_hat(&self) -> T {
        self.rho_hat
    }

    /// The settings.
    #[must_use]
    pub fn config(&self) -> &RobustConfig<T> {
        &self.config
    }

    /// `Bᵀ τ_vec / (Bᵀ B)` with the nominal wheel radius.
    fn projection(&self, f: [T; 2]) -> T {
        let [b0, b1] = self.nominal.input_vector();
        (b0 * f[0] + b1 * f[1]) / (b0 * b0 + b1 * b1)
    }
}

impl<T: Real> Controller<T> for RobustController<T> {
    fn control(&mut self, _t: T, dt: T, s: &State<T>, sp: &Setpoint<T>) -> T {
        let terms = spong_law(&self.config.gains, &self.pi_hat, self.rho_hat, s, sp);
        self.last = terms;
        if let Some(a) = &self.config.adapt {
            self.rho_hat = a.step(self.rho_hat, terms.w_norm, dt);
        }
        if let Some(g) = &self.config.slotine_li {
            self.pi_hat = slotine_li_step(&self.pi_hat, g, &terms.w, dt);
        }
        match self.config.mode {
            Mode::Projection => self.projection(terms.tau_vec),
            Mode::PlusFuzzy => self.fuzzy.torque(s.theta, s.theta_dot) + self.projection(terms.tau_vec),
            Mode::FullyActuated => T::zero(),
        }
    }

    fn reset(&mut self) {
        self.rho_hat = self.config.adapt.map_or(self.config.gains.rho, |a| a.rho0);
        self.pi_hat = *self.nominal.pi();
        self.last = SpongTerms::default();
    }

    fn signal_names(&self) -> &'static [&'static str] {
        &SIGNAL_NAMES
    }

    fn signals(&self, out: &mut [T]) {
        let l = &self.last;
        write_signals(
            out,
            &[
                l.sigma[0],
                l.sigma[1],
                l.w_norm,
                self.rho_hat,
                l.tau_vec[0],
                l.tau_vec[1],
                self.pi_hat.pi1(),
                self.pi_hat.pi4(),
            ],
        );
    }

    fn generalized_force(&self) -> Option<[T; 2]> {
        (self.config.mode == Mode::FullyActuated).then_some(self.last.tau_vec)
    }
}
