//! `"takagi_sugeno"`: a Takagi–Sugeno model (local linearizations at `0, ±θ_m`) with parallel
//! distributed compensation (one LQR gain per rule, blended by the memberships).

use super::common::{key, model, n, nominal, tilt, weight};
use super::{ControllerConfig, KeyDoc, Kind, KindCx, KindEntry};
use crate::scenario::ScenarioError;
use crate::scenario::spec::ParamsSpec;
use serde::Deserialize;
use twip_core::control::takagi_sugeno::{
    Membership, TakagiSugeno, TakagiSugenoConfig, TakagiSugenoDesign, local_model,
};
use twip_core::design;
use twip_core::{ParamError, Params};

const KEYS: [KeyDoc; 5] = [
    key("q", "[10, 10, 1, 0.1]", "diagonal of Q of every local LQR design", false),
    key("r", "10", "input weight r of every local LQR design", true),
    key("theta_m", "1", "tilt of the outer rules [rad], in (0, π/2)", true),
    key("membership", "\"triangular\"", "\"triangular\" or \"gaussian\"", false),
    key("nominal.*", "[plant]", "the belief the local models are taken from", true),
];

/// Takagi–Sugeno.
pub(super) static ENTRY: KindEntry = KindEntry {
    name: "takagi_sugeno",
    summary: "Takagi–Sugeno fuzzy model (linearizations at 0 and ±θm) with parallel distributed compensation",
    key_groups: &[&KEYS],
    closed_loop: true,
    fully_actuated: false,
    validate,
};

/// `[controller]` with `kind = "takagi_sugeno"`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TakagiSugenoSpec {
    /// Diagonal of `Q` of every local LQR design.
    pub q: Option<Vec<f64>>,
    /// Input weight `r` of every local LQR design.
    pub r: Option<f64>,
    /// Tilt of the outer rules \[rad\], in (0, π/2).
    pub theta_m: Option<f64>,
    /// `"triangular"` or `"gaussian"`.
    pub membership: Option<String>,
    /// The controller's belief of the plant.
    pub nominal: Option<ParamsSpec>,
}

/// The validated settings of `"takagi_sugeno"`.
#[derive(Clone, Debug, PartialEq)]
pub struct TakagiSugenoSettings {
    /// The local gains and memberships.
    pub config: TakagiSugenoConfig<f64>,
    /// The controller's belief of the plant (what the local gains were designed on).
    pub nominal: Params<f64>,
    /// Diagonal of `Q` of the local designs.
    pub q: [f64; 4],
    /// Input weight of the local designs.
    pub r: f64,
}

fn validate(cx: &KindCx<'_, '_>, table: toml::Table) -> Result<ControllerConfig, ScenarioError> {
    let ctx = cx.ctx;
    let spec: TakagiSugenoSpec = cx.spec(table)?;
    let nominal = nominal(cx, spec.nominal.as_ref())?;
    let (q_diag, q) = weight(ctx, spec.q.as_deref())?;
    let defaults = TakagiSugenoDesign::default();
    let r = ctx.positive("controller.r", spec.r, defaults.weights.r)?;
    let theta_m = tilt(ctx, "theta_m", spec.theta_m, defaults.theta_m)?;
    let membership = match ctx.choice(
        "controller.membership",
        spec.membership.as_deref(),
        "triangular",
        &["triangular", "gaussian"],
    )? {
        "gaussian" => Membership::Gaussian,
        _ => Membership::Triangular,
    };
    let m = model(ctx, nominal)?;
    let local = |th: f64| {
        let l = local_model(&m, th);
        design::lqr(&l.a, &l.b, &q, r)
            .map(|d| d.k)
            .map_err(|e| ctx.err("controller.q", format!("local LQR design at theta = {th} rad: {e}")))
    };
    let gains = [local(-theta_m)?, local(0.0)?, local(theta_m)?];
    Ok(ControllerConfig::TakagiSugeno(TakagiSugenoSettings {
        config: TakagiSugenoConfig { theta_m, gains, membership },
        nominal,
        q: q_diag,
        r,
    }))
}

impl Kind for TakagiSugenoSettings {
    type Controller = TakagiSugeno<f64>;

    fn kind(&self) -> &'static str {
        ENTRY.name
    }

    fn build(&self) -> Result<Self::Controller, ParamError> {
        TakagiSugeno::try_new(self.config)
    }

    fn subtitle(&self) -> String {
        let q = self.q;
        format!(
            "takagi_sugeno: rules at 0, ±{} rad ({:?}), local LQR Q = diag({}, {}, {}, {}), r = {}",
            n(self.config.theta_m),
            self.config.membership,
            n(q[0]),
            n(q[1]),
            n(q[2]),
            n(q[3]),
            n(self.r)
        )
    }

    fn value(&self, key: &str) -> Option<f64> {
        match key {
            "theta_m" => Some(self.config.theta_m),
            "r" => Some(self.r),
            _ => None,
        }
    }

    fn nominal(&self) -> Option<&Params<f64>> {
        Some(&self.nominal)
    }
}
