//! The paper's law applied literally (a documented negative result), and on the fully actuated twin.
//!
//! Eqs 2.3–2.8 produce a generalized force `τ_vec` for a manipulator with one actuator per degree
//! of freedom. The Segway has one motor entering through `B = [1/r, -1]ᵀ`, so the only literal
//! reading is the least-squares projection `τ = Bᵀ τ_vec / (Bᵀ B)`. That closed loop has an unstable
//! real pole (the wheel position is non-minimum phase) and the robot falls within about a second
//! (`docs/PAPER.md`); adding the fuzzy torque (`τ = fuzzy + projection`) falls as well.
//!
//! On the *fully actuated twin* (both generalized forces applied directly) Spong's theorem holds:
//! [`Mode::FullyActuated`] hands `τ_vec` to the plant: [`RobustController::generalized_force`] (the
//! simulator reads it; a real robot has no such input, and [`Controller::control`] returns 0).

use super::spong::{AdaptiveBound, RobustGains, SpongTerms, slotine_li_step, spong_law};
use super::write_signals;
use crate::fuzzy::{FuzzyBalance, FuzzyBalanceLaw};
use crate::validate::{Field, Range};
use crate::{Controller, Model, ParamError, Params, Pi, Real, Setpoint, State, Telemetry};

/// The settings of [`RobustConfig`] beyond [`RobustGains`] and [`AdaptiveBound`] (whose ranges are
/// [`super::spong::fields`]).
pub mod fields {
    use super::{Field, Range};

    /// Each Slotine–Li adaptation gain (the diagonal of `Γ`), ≥ 0.
    pub const SLOTINE_LI: Field = Field::new("slotine_li", Range::NONNEGATIVE);
}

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

impl<T: Real> RobustConfig<T> {
    /// Checks the gains, the adaptive bound and the Slotine–Li gains ([`fields`]); the error
    /// names the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.gains.validate()?;
        if let Some(a) = &self.adapt {
            a.validate()?;
        }
        if let Some(g) = &self.slotine_li {
            fields::SLOTINE_LI.check_all(g)?;
        }
        Ok(())
    }
}

/// The state of [`RobustController`]: the estimates and the last evaluation of the law.
/// [`RobustState::initial`] is the reset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobustState<T> {
    /// The bound estimate `ρ̂` (fixed at `ρ` without an adaptive bound).
    pub rho_hat: T,
    /// The parameter estimate `π̂` (fixed at the nominal `π` without Slotine–Li adaptation).
    pub pi_hat: Pi<T>,
    /// The terms of the last evaluation (all zero before the first).
    pub last: SpongTerms<T>,
}

impl<T: Real> RobustState<T> {
    /// The state before the first sample: `ρ̂ = ρ0` of the adaptive bound (`ρ` without one),
    /// `π̂` the nominal `π`, no terms yet.
    #[must_use]
    pub fn initial(config: &RobustConfig<T>, nominal: &Pi<T>) -> Self {
        Self {
            rho_hat: config.adapt.map_or(config.gains.rho, |a| a.rho0),
            pi_hat: *nominal,
            last: SpongTerms::default(),
        }
    }
}

/// Names of the signals [`RobustController`] reports.
pub const SIGNAL_NAMES: [&str; 8] =
    ["sigma_x", "sigma_theta", "w_norm", "rho_hat", "f_x", "f_theta", "pi1_hat", "pi4_hat"];

/// Spong's robust law (optionally adaptive) as a controller; see the module docs.
///
/// Its settings ([`RobustConfig`]), the belief of the plant and the fuzzy law of
/// [`Mode::PlusFuzzy`], and its [`RobustState`].
#[derive(Clone, Debug, PartialEq)]
pub struct RobustController<T: Real> {
    config: RobustConfig<T>,
    nominal: Model<T>,
    fuzzy: FuzzyBalanceLaw<T>,
    state: RobustState<T>,
}

impl<T: Real> RobustController<T> {
    /// Builds the controller from its settings, the controller's belief of the plant, and the
    /// fuzzy controller whose law [`Mode::PlusFuzzy`] adds (its state is not used).
    pub fn try_new(
        config: RobustConfig<T>,
        nominal: Params<T>,
        fuzzy: FuzzyBalance<T>,
    ) -> Result<Self, ParamError> {
        config.validate()?;
        let nominal = Model::try_new(nominal)?;
        let state = RobustState::initial(&config, nominal.pi());
        Ok(Self { config, nominal, fuzzy: *fuzzy.law(), state })
    }

    /// The terms of the last evaluation.
    #[must_use]
    pub fn last_terms(&self) -> &SpongTerms<T> {
        &self.state.last
    }

    /// The current bound estimate `ρ̂`.
    #[must_use]
    pub fn rho_hat(&self) -> T {
        self.state.rho_hat
    }

    /// The settings.
    #[must_use]
    pub fn config(&self) -> &RobustConfig<T> {
        &self.config
    }

    /// The state (what [`Controller::reset`] restores to [`RobustState::initial`]).
    #[must_use]
    pub fn state(&self) -> &RobustState<T> {
        &self.state
    }

    /// For [`Mode::FullyActuated`] (the fully actuated twin, a simulation): the generalized force
    /// `[f_x, f_theta]` `[N, N·m]` of the last sample, which the plant receives instead of the
    /// motor torque; `None` in the other modes.
    #[must_use]
    pub fn generalized_force(&self) -> Option<[T; 2]> {
        (self.config.mode == Mode::FullyActuated).then_some(self.state.last.tau_vec)
    }

    /// `Bᵀ τ_vec / (Bᵀ B)` with the nominal wheel radius.
    fn projection(&self, f: [T; 2]) -> T {
        let [b0, b1] = self.nominal.input_vector();
        (b0 * f[0] + b1 * f[1]) / (b0 * b0 + b1 * b1)
    }
}

impl<T: Real> Controller<T> for RobustController<T> {
    fn control(&mut self, dt: T, s: &State<T>, sp: &Setpoint<T>) -> T {
        let st = &mut self.state;
        let terms = spong_law(&self.config.gains, &st.pi_hat, st.rho_hat, s, sp);
        st.last = terms;
        if let Some(a) = &self.config.adapt {
            st.rho_hat = a.step(st.rho_hat, terms.w_norm, dt);
        }
        if let Some(g) = &self.config.slotine_li {
            st.pi_hat = slotine_li_step(&st.pi_hat, g, &terms.w, dt);
        }
        match self.config.mode {
            Mode::Projection => self.projection(terms.tau_vec),
            Mode::PlusFuzzy => self.fuzzy.torque(s.theta, s.theta_dot) + self.projection(terms.tau_vec),
            Mode::FullyActuated => T::zero(),
        }
    }

    fn reset(&mut self) {
        self.state = RobustState::initial(&self.config, self.nominal.pi());
    }
}

impl<T: Real> Telemetry<T> for RobustController<T> {
    fn signal_names(&self) -> &'static [&'static str] {
        &SIGNAL_NAMES
    }

    fn signals(&self, out: &mut [T]) {
        let st = &self.state;
        let l = &st.last;
        write_signals(
            out,
            &[
                l.sigma[0],
                l.sigma[1],
                l.w_norm,
                st.rho_hat,
                l.tau_vec[0],
                l.tau_vec[1],
                st.pi_hat.pi1(),
                st.pi_hat.pi4(),
            ],
        );
    }
}
