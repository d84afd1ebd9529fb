//! `"adaptive_robust_fuzzy"` (the paper's cascade: adaptive-robust position loop over the Table 1
//! fuzzy balance loop) and `"slotine_li"` (the same cascade adapting `π1` instead of the bound).

use super::common::{
    AdaptSpec, FUZZY_KEYS, FuzzySpec, GainSpec, adapt, adapt_value, fuzzy, fuzzy_subtitle, fuzzy_value, gain,
    key, n, nominal, theta_max,
};
use super::{ControllerConfig, KeyDoc, Kind, KindCx, KindEntry};
use crate::scenario::ScenarioError;
use crate::scenario::spec::ParamsSpec;
use serde::Deserialize;
use twip_core::control::cascade::{AdaptiveRobustFuzzy, CascadeConfig};
use twip_core::control::spong::AdaptiveBound;
use twip_core::{ParamError, Params};

/// The keys both cascade kinds take.
const SHARED: [KeyDoc; 8] = [
    key("lambda", "20", "Λ11 [1/s] of the position loop (a number or [a, b]; only Λ11 is used)", true),
    key("k", "20", "K11 of the position loop (a number or [a, b]; only K11 is used)", true),
    key(
        "scaling",
        "\"paper\"",
        "\"paper\" (constants for the paper's robot) or \"auto\" (derived from the belief; keys given here still win)",
        false,
    ),
    key("time_scale", "25", "time-scale N: the outer loop uses Λ11/N and K11/N", true),
    key("rho", "0.3", "uncertainty bound ρ [kg] (fixed bound; ρ̂(0) with [controller.adapt])", true),
    key("eps", "0.5", "boundary layer ε [m²/s³]", true),
    key("theta_max", "0.4", "largest tilt reference [rad], in (0, π/2)", true),
    key(
        "nominal.*",
        "[plant]",
        "the controller's belief of the plant ([controller.nominal]; from = \"paper\" for the paper's robot)",
        true,
    ),
];

/// `[controller.adapt]` of the robust cascade.
const ADAPT_KEYS: [KeyDoc; 5] = [
    key("adapt.enabled", "true", "adapt the bound ρ̂", false),
    key("adapt.gamma", "1", "adaptation gain γ", true),
    key("adapt.leak", "0.1", "leakage [1/s] back toward ρ0", true),
    key("adapt.rho0", "0.3", "initial and resting bound [kg]", true),
    key("adapt.rho_max", "1", "cap on the bound [kg]", true),
];

/// The Slotine–Li gain.
const GAMMA_KEY: [KeyDoc; 1] = [key("gamma", "1", "Slotine–Li adaptation gain of π̂1", true)];

/// The paper's controller.
pub(super) static ADAPTIVE_ROBUST_FUZZY: KindEntry = KindEntry {
    name: "adaptive_robust_fuzzy",
    summary: "the paper's cascade: adaptive-robust position loop (Spong's law, eqs 2.3–2.8, with an adaptive bound) over the Table 1 fuzzy balance loop",
    key_groups: &[&SHARED, &FUZZY_KEYS, &ADAPT_KEYS],
    closed_loop: true,
    fully_actuated: false,
    validate,
};

/// The cascade with Slotine–Li parameter adaptation.
pub(super) static SLOTINE_LI: KindEntry = KindEntry {
    name: "slotine_li",
    summary: "the cascade with Slotine–Li adaptation of π1 in the position loop instead of the robust term",
    key_groups: &[&SHARED, &GAMMA_KEY, &FUZZY_KEYS],
    closed_loop: true,
    fully_actuated: false,
    validate,
};

/// `[controller]` with `kind = "adaptive_robust_fuzzy"` (the cascade) or `"slotine_li"`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CascadeSpec {
    /// `Λ` (only `Λ11` is used by the cascade).
    pub lambda: Option<GainSpec>,
    /// `K` (only `K11` is used by the cascade).
    pub k: Option<GainSpec>,
    /// Time-scale `N`.
    pub time_scale: Option<f64>,
    /// `"paper"` (the constants for the paper's robot) or `"auto"` (derived from the belief).
    pub scaling: Option<String>,
    /// Bound `ρ` \[kg\].
    pub rho: Option<f64>,
    /// Boundary layer `ε` [m²/s³].
    pub eps: Option<f64>,
    /// Largest tilt reference \[rad\].
    pub theta_max: Option<f64>,
    /// Slotine–Li adaptation gain for `π1` (kind `"slotine_li"` only).
    pub gamma: Option<f64>,
    /// Inner fuzzy loop.
    pub fuzzy: Option<FuzzySpec>,
    /// Adaptive bound.
    pub adapt: Option<AdaptSpec>,
    /// The controller's belief of the plant.
    pub nominal: Option<ParamsSpec>,
}

/// The validated settings of the cascade kinds.
#[derive(Clone, Debug, PartialEq)]
pub struct CascadeSettings {
    /// Settings.
    pub config: CascadeConfig<f64>,
    /// The controller's belief of the plant.
    pub nominal: Params<f64>,
    /// `"adaptive_robust_fuzzy"` or `"slotine_li"`.
    pub kind: &'static str,
}

fn validate(cx: &KindCx<'_, '_>, table: toml::Table) -> Result<ControllerConfig, ScenarioError> {
    let ctx = cx.ctx;
    let spec: CascadeSpec = cx.spec(table)?;
    let nominal = nominal(cx, spec.nominal.as_ref())?;
    let [lambda, _] = gain(ctx, "controller.lambda", spec.lambda, 20.0)?;
    let [k, _] = gain(ctx, "controller.k", spec.k, 20.0)?;
    let base = match scaling(cx, &spec, &nominal)? {
        Scaling::Auto => CascadeConfig::auto(&nominal, lambda, k),
        Scaling::Paper => CascadeConfig::paper(lambda, k),
    };
    let theta_max = theta_max(ctx, spec.theta_max, base.theta_max)?;
    let slotine = cx.kind == SLOTINE_LI.name;
    if !slotine && spec.gamma.is_some() {
        return Err(ctx.err(
            "controller.gamma",
            "is a key of kind \"slotine_li\" (the robust cascade adapts its bound with [controller.adapt])",
        ));
    }
    if slotine && spec.adapt.is_some() {
        return Err(
            ctx.err("controller.adapt", "kind \"slotine_li\" adapts pi1 (key `gamma`), not the bound")
        );
    }
    let default_bound = base.adapt.unwrap_or(AdaptiveBound::paper());
    let config = CascadeConfig {
        lambda,
        k,
        time_scale: ctx.positive("controller.time_scale", spec.time_scale, base.time_scale)?,
        gain_factor: base.gain_factor,
        rho: ctx.nonnegative("controller.rho", spec.rho, base.rho)?,
        eps: ctx.positive("controller.eps", spec.eps, base.eps)?,
        theta_max,
        fuzzy: fuzzy(ctx, spec.fuzzy.as_ref(), base.fuzzy)?,
        adapt: if slotine { None } else { adapt(ctx, spec.adapt.as_ref(), default_bound, true)? },
        parameter_adaptation: if slotine {
            Some(ctx.nonnegative("controller.gamma", spec.gamma, 1.0)?)
        } else {
            None
        },
    };
    config.validate().map_err(|e| ctx.err(&format!("controller.{}", e.field()), e.to_string()))?;
    Ok(ControllerConfig::Cascade(CascadeSettings { config, nominal, kind: cx.kind }))
}

/// Where the cascade's constants come from.
enum Scaling {
    /// The constants found for the paper's 0.68 kg robot.
    Paper,
    /// Derived from the belief (`CascadeConfig::auto`; the paper's constants on the paper's robot).
    Auto,
}

/// The keys whose values `scaling = "auto"` derives from the belief.
const DERIVED: [&str; 6] =
    ["time_scale", "rho", "fuzzy.u_scale", "adapt.gamma", "adapt.rho0", "adapt.rho_max"];

/// `scaling`: `"auto"` unless the scenario says `"paper"`, or (a scenario written before the
/// belief followed `[plant]`) pins a derived constant without naming a scaling: then the pinned
/// constants are the paper's scale, and a note says so when the belief is not the paper's robot.
/// `"auto"` with a pinned derived constant is an error naming it: one or the other.
fn scaling(cx: &KindCx<'_, '_>, spec: &CascadeSpec, nominal: &Params<f64>) -> Result<Scaling, ScenarioError> {
    let ctx = cx.ctx;
    let pinned: Vec<&str> = DERIVED
        .into_iter()
        .filter(|k| match *k {
            "time_scale" => spec.time_scale.is_some(),
            "rho" => spec.rho.is_some(),
            "fuzzy.u_scale" => spec.fuzzy.as_ref().is_some_and(|f| f.u_scale.is_some()),
            "adapt.gamma" => spec.adapt.as_ref().is_some_and(|a| a.gamma.is_some()),
            "adapt.rho0" => spec.adapt.as_ref().is_some_and(|a| a.rho0.is_some()),
            _ => spec.adapt.as_ref().is_some_and(|a| a.rho_max.is_some()),
        })
        .collect();
    let paper_robot = *nominal == Params::paper();
    let default = if pinned.is_empty() { "auto" } else { "paper" };
    let named = ctx.choice("controller.scaling", spec.scaling.as_deref(), default, &["paper", "auto"])?;
    if named == "auto" {
        if let (Some(first), false) = (pinned.first(), paper_robot) {
            return Err(ctx.err(
                &format!("controller.{first}"),
                format!(
                    "is pinned while scaling = \"auto\" derives it from the belief (pinned: {}); \
                     remove the pinned keys to use the derived values, or set scaling = \"paper\" \
                     to keep the constants found for the paper's robot",
                    pinned.join(", ")
                ),
            ));
        }
        return Ok(Scaling::Auto);
    }
    if !paper_robot {
        let why = if spec.scaling.is_some() {
            "scaling = \"paper\"".to_string()
        } else {
            format!("the pinned {} (scaling defaults to \"paper\" when they are given)", pinned.join(", "))
        };
        cx.note(format!(
            "{}: {why} keeps the constants found for the paper's 0.68 kg robot, but the controller \
             believes another robot; for constants derived from the belief remove the pinned keys \
             and scaling (or set scaling = \"auto\")",
            cx.kind
        ));
    }
    Ok(Scaling::Paper)
}

impl Kind for CascadeSettings {
    type Controller = AdaptiveRobustFuzzy<f64>;

    fn kind(&self) -> &'static str {
        self.kind
    }

    fn build(&self) -> Result<Self::Controller, ParamError> {
        AdaptiveRobustFuzzy::try_new(self.config, self.nominal)
    }

    fn subtitle(&self) -> String {
        let c = &self.config;
        let rho = match &c.adapt {
            Some(a) => format!("ρ̂(0) = {} (γ = {})", n(a.rho0), n(a.gamma)),
            None => format!("ρ = {}", n(c.rho)),
        };
        format!(
            "{}: Λ11 = {}, K11 = {}, N = {}, {rho}, ε = {}, θmax = {} rad · {}",
            self.kind,
            n(c.lambda),
            n(c.k),
            n(c.time_scale),
            n(c.eps),
            n(c.theta_max),
            fuzzy_subtitle(&c.fuzzy)
        )
    }

    fn value(&self, key: &str) -> Option<f64> {
        let c = &self.config;
        match key {
            "lambda" => Some(c.lambda),
            "k" => Some(c.k),
            "time_scale" => Some(c.time_scale),
            "rho" => Some(c.rho),
            "eps" => Some(c.eps),
            "theta_max" => Some(c.theta_max),
            "gamma" => c.parameter_adaptation,
            r => fuzzy_value(&c.fuzzy, r).or_else(|| adapt_value(c.adapt.as_ref(), r)),
        }
    }

    fn nominal(&self) -> Option<&Params<f64>> {
        Some(&self.nominal)
    }
}
