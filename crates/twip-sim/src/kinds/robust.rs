//! `"robust"`: the paper's law (Spong's robust law on the regressor, eqs 2.3–2.8) applied
//! literally — a tested negative result on the real, underactuated robot, and the exact theorem
//! on the fully actuated twin.

use super::common::{
    AdaptSpec, FUZZY_KEYS, FuzzySpec, GainSpec, adapt, adapt_value, fuzzy, fuzzy_subtitle, fuzzy_value, gain,
    key, n, nominal,
};
use super::{ControllerConfig, KeyDoc, Kind, KindCx, KindEntry};
use crate::plant::Actuation;
use crate::scenario::ScenarioError;
use crate::scenario::spec::ParamsSpec;
use serde::Deserialize;
use twip_core::control::literal::{Mode, RobustConfig, RobustController};
use twip_core::control::spong::{AdaptiveBound, RobustGains};
use twip_core::fuzzy::{FuzzyBalance, FuzzyBalanceConfig};
use twip_core::{ParamError, Params};

const KEYS: [KeyDoc; 12] = [
    key("lambda", "20", "Λ = diag(a, b) (a number or [a, b])", false),
    key("k", "20", "K = diag(a, b) (a number or [a, b])", false),
    key("rho", "0.3", "uncertainty bound ρ", true),
    key("eps", "0.5", "boundary layer ε", true),
    key(
        "combine",
        "\"projection\"",
        "\"projection\" (the law's vector projected on the motor's input) or \"plus_fuzzy\"",
        false,
    ),
    key("slotine_li", "none", "Slotine–Li gains Γ = diag(..) of the four parameters", false),
    key(
        "adapt.enabled",
        "false",
        "adapt the bound ρ̂ (on when the table is given; its other keys as the cascade's)",
        false,
    ),
    key("adapt.gamma", "1 (when on)", "adaptation gain γ", false),
    key("adapt.leak", "0.1 (when on)", "leakage [1/s]", false),
    key("adapt.rho0", "rho", "initial and resting bound", false),
    key("adapt.rho_max", "max(rho, 1)", "cap on the bound", false),
    key("nominal.*", "[plant]", "the controller's belief of the plant", true),
];

/// The literal law.
pub(super) static ENTRY: KindEntry = KindEntry {
    name: "robust",
    summary: "the paper's robust law applied literally (fails on the underactuated robot; Spong's theorem on the fully actuated twin)",
    key_groups: &[&KEYS, &FUZZY_KEYS],
    closed_loop: true,
    fully_actuated: true,
    validate,
};

/// `[controller]` with `kind = "robust"`: the paper's law applied literally.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobustSpec {
    /// `Λ`.
    pub lambda: Option<GainSpec>,
    /// `K`.
    pub k: Option<GainSpec>,
    /// Bound `ρ`.
    pub rho: Option<f64>,
    /// Boundary layer `ε`.
    pub eps: Option<f64>,
    /// `"projection"` (default) or `"plus_fuzzy"`; on a fully actuated plant the vector is applied.
    pub combine: Option<String>,
    /// Slotine–Li gains `Γ = diag(..)` for the four parameters.
    pub slotine_li: Option<[f64; 4]>,
    /// Fuzzy controller of the `"plus_fuzzy"` combination.
    pub fuzzy: Option<FuzzySpec>,
    /// Adaptive bound (off unless given).
    pub adapt: Option<AdaptSpec>,
    /// The controller's belief of the plant.
    pub nominal: Option<ParamsSpec>,
}

/// The validated settings of `"robust"`.
#[derive(Clone, Debug, PartialEq)]
pub struct RobustSettings {
    /// Settings.
    pub config: RobustConfig<f64>,
    /// The controller's belief of the plant.
    pub nominal: Params<f64>,
    /// Fuzzy term of the additive combination.
    pub fuzzy: FuzzyBalanceConfig<f64>,
}

fn validate(cx: &KindCx<'_, '_>, table: toml::Table) -> Result<ControllerConfig, ScenarioError> {
    let ctx = cx.ctx;
    let spec: RobustSpec = cx.spec(table)?;
    let nominal = nominal(cx, spec.nominal.as_ref())?;
    let gains = RobustGains {
        lambda: gain(ctx, "controller.lambda", spec.lambda, 20.0)?,
        k: gain(ctx, "controller.k", spec.k, 20.0)?,
        rho: ctx.nonnegative("controller.rho", spec.rho, 0.3)?,
        eps: ctx.positive("controller.eps", spec.eps, 0.5)?,
    };
    let combine = ctx.choice(
        "controller.combine",
        spec.combine.as_deref(),
        "projection",
        &["projection", "plus_fuzzy"],
    )?;
    let mode = match (cx.actuation, combine) {
        (Actuation::FullyActuated, "plus_fuzzy") => {
            return Err(ctx.err("controller.combine", "\"plus_fuzzy\" needs the real (underactuated) plant"));
        }
        (Actuation::FullyActuated, _) => Mode::FullyActuated,
        (_, "plus_fuzzy") => Mode::PlusFuzzy,
        _ => Mode::Projection,
    };
    if let Some(g) = spec.slotine_li {
        for v in g {
            ctx.nonnegative("controller.slotine_li", Some(v), 0.0)?;
        }
    }
    let base = AdaptiveBound { rho0: gains.rho, rho_max: gains.rho.max(1.0), ..AdaptiveBound::paper() };
    let config = RobustConfig {
        gains,
        adapt: adapt(ctx, spec.adapt.as_ref(), base, false)?,
        slotine_li: spec.slotine_li,
        mode,
    };
    let fuzzy = fuzzy(ctx, spec.fuzzy.as_ref(), FuzzyBalanceConfig::default())?;
    Ok(ControllerConfig::Robust(RobustSettings { config, nominal, fuzzy }))
}

impl Kind for RobustSettings {
    type Controller = RobustController<f64>;

    fn kind(&self) -> &'static str {
        ENTRY.name
    }

    fn build(&self) -> Result<Self::Controller, ParamError> {
        RobustController::try_new(self.config, self.nominal, FuzzyBalance::try_new(self.fuzzy)?)
    }

    fn subtitle(&self) -> String {
        let c = &self.config;
        let g = &c.gains;
        format!(
            "robust ({:?}): Λ = diag({}, {}), K = diag({}, {}), ρ = {}, ε = {} · {}",
            c.mode,
            n(g.lambda[0]),
            n(g.lambda[1]),
            n(g.k[0]),
            n(g.k[1]),
            n(g.rho),
            n(g.eps),
            fuzzy_subtitle(&self.fuzzy)
        )
    }

    fn value(&self, key: &str) -> Option<f64> {
        let c = &self.config;
        match key {
            "rho" => Some(c.gains.rho),
            "eps" => Some(c.gains.eps),
            r => fuzzy_value(&self.fuzzy, r).or_else(|| adapt_value(c.adapt.as_ref(), r)),
        }
    }

    fn nominal(&self) -> Option<&Params<f64>> {
        Some(&self.nominal)
    }
}
