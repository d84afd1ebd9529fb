//! `"lqr"`, `"dlqr"` and `"pole_placement"`: linear state feedback `τ = −K (s − s_ref)`, `K`
//! designed at load time on the belief's linearization at the upright.

use super::common::{design_error, key, model, n, nominal, poles, poles_subtitle, weight};
use super::{ControllerConfig, KeyDoc, Kind, KindCx, KindEntry};
use crate::scenario::ScenarioError;
use crate::scenario::spec::ParamsSpec;
use serde::Deserialize;
use twip_core::control::lqr::{StateFeedback, StateFeedbackConfig};
use twip_core::design::{self, LqrWeights};
use twip_core::{ParamError, Params, linearize};

const LQR_KEYS: [KeyDoc; 3] = [
    key("q", "[10, 10, 1, 0.1]", "diagonal of the state weight Q for [x, θ, ẋ, θ̇]", false),
    key("r", "10", "input weight r", true),
    key("nominal.*", "[plant]", "the belief K is designed on", true),
];

const POLE_KEYS: [KeyDoc; 2] = [
    key(
        "poles",
        "[-5, -5.5, -6, -6.5]",
        "closed-loop poles [rad/s]: numbers or [re, im] pairs (with their conjugates)",
        false,
    ),
    key("nominal.*", "[plant]", "the belief K is designed on", true),
];

/// Continuous-time LQR.
pub(super) static LQR: KindEntry = KindEntry {
    name: "lqr",
    summary: "LQR on the belief's linearization at the upright (continuous-time Riccati equation)",
    key_groups: &[&LQR_KEYS],
    closed_loop: true,
    fully_actuated: false,
    validate,
};

/// Discrete-time LQR.
pub(super) static DLQR: KindEntry = KindEntry {
    name: "dlqr",
    summary: "discrete LQR on the zero-order-hold model at the control period (discrete Riccati equation)",
    key_groups: &[&LQR_KEYS],
    closed_loop: true,
    fully_actuated: false,
    validate,
};

/// Pole placement.
pub(super) static POLE_PLACEMENT: KindEntry = KindEntry {
    name: "pole_placement",
    summary: "state feedback placing the closed-loop poles of the belief's linearization",
    key_groups: &[&POLE_KEYS],
    closed_loop: true,
    fully_actuated: false,
    validate,
};

/// `[controller]` with `kind = "lqr"` or `"dlqr"`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LqrSpec {
    /// Diagonal of `Q` (four entries ≥ 0).
    pub q: Option<Vec<f64>>,
    /// Input weight `r` > 0.
    pub r: Option<f64>,
    /// The controller's belief of the plant.
    pub nominal: Option<ParamsSpec>,
}

/// `[controller]` with `kind = "pole_placement"` or `"feedback_linearization"`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PolesSpec {
    /// Four poles: numbers or `[re, im]` pairs.
    pub poles: Option<Vec<toml::Value>>,
    /// The controller's belief of the plant.
    pub nominal: Option<ParamsSpec>,
}

/// How a state-feedback gain was designed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StateFeedbackDesign {
    /// `"lqr"` or `"dlqr"` with the diagonal of `Q` and `r`.
    Lqr {
        /// Diagonal of `Q`.
        q: [f64; 4],
        /// Input weight.
        r: f64,
    },
    /// `"pole_placement"` with these poles `(re, im)`.
    Poles([(f64, f64); 4]),
}

/// The validated settings of the state-feedback kinds.
#[derive(Clone, Debug, PartialEq)]
pub struct StateFeedbackSettings {
    /// The designed gain.
    pub config: StateFeedbackConfig<f64>,
    /// The controller's belief of the plant (what `K` was designed on).
    pub nominal: Params<f64>,
    /// `"lqr"`, `"dlqr"` or `"pole_placement"`.
    pub kind: &'static str,
    /// What `K` was designed from.
    pub design: StateFeedbackDesign,
}

fn validate(cx: &KindCx<'_, '_>, table: toml::Table) -> Result<ControllerConfig, ScenarioError> {
    let ctx = cx.ctx;
    if cx.kind == POLE_PLACEMENT.name {
        let spec: PolesSpec = cx.spec(table)?;
        let nominal = nominal(cx, spec.nominal.as_ref())?;
        let poles = poles(ctx, spec.poles.as_deref())?;
        let lin = linearize(&model(ctx, nominal)?);
        let k = design::place(&lin.a, &lin.b, poles).map_err(|e| design_error(ctx, e))?;
        return Ok(ControllerConfig::StateFeedback(StateFeedbackSettings {
            config: StateFeedbackConfig { k },
            nominal,
            kind: cx.kind,
            design: StateFeedbackDesign::Poles(poles),
        }));
    }
    let spec: LqrSpec = cx.spec(table)?;
    let nominal = nominal(cx, spec.nominal.as_ref())?;
    let (q_diag, q) = weight(ctx, spec.q.as_deref())?;
    let r = ctx.positive("controller.r", spec.r, LqrWeights::default().r)?;
    let lin = linearize(&model(ctx, nominal)?);
    let design = if cx.kind == DLQR.name {
        let d = design::zoh(&lin.a, &lin.b, cx.control_period)
            .map_err(|e| ctx.err("simulation.control_period", e.to_string()))?;
        design::dlqr(&d.a, &d.b, &q, r)
    } else {
        design::lqr(&lin.a, &lin.b, &q, r)
    };
    let k = design.map_err(|e| design_error(ctx, e))?.k;
    Ok(ControllerConfig::StateFeedback(StateFeedbackSettings {
        config: StateFeedbackConfig { k },
        nominal,
        kind: cx.kind,
        design: StateFeedbackDesign::Lqr { q: q_diag, r },
    }))
}

impl Kind for StateFeedbackSettings {
    type Controller = StateFeedback<f64>;

    fn kind(&self) -> &'static str {
        self.kind
    }

    fn build(&self) -> Result<Self::Controller, ParamError> {
        StateFeedback::try_new(self.config)
    }

    fn subtitle(&self) -> String {
        let k = self.config.k;
        let gains = format!("K = [{:.3}, {:.3}, {:.3}, {:.3}]", k[0], k[1], k[2], k[3]);
        match self.design {
            StateFeedbackDesign::Lqr { q, r } => format!(
                "{}: Q = diag({}, {}, {}, {}), r = {}, {gains}",
                self.kind,
                n(q[0]),
                n(q[1]),
                n(q[2]),
                n(q[3]),
                n(r)
            ),
            StateFeedbackDesign::Poles(p) => format!("{}: poles {}, {gains}", self.kind, poles_subtitle(&p)),
        }
    }

    fn value(&self, key: &str) -> Option<f64> {
        match (key, self.design) {
            ("r", StateFeedbackDesign::Lqr { r, .. }) => Some(r),
            _ => None,
        }
    }

    fn nominal(&self) -> Option<&Params<f64>> {
        Some(&self.nominal)
    }
}
