//! `"pd_fuzzy"`: a PD tilt term plus the Table 1 fuzzy term, under a PD position loop.

use super::common::{
    FUZZY_KEYS, FuzzySpec, fuzzy, fuzzy_subtitle, fuzzy_value, key, n, nominal, note_paper_gains, position,
    position_value,
};
use super::{ControllerConfig, KeyDoc, Kind, KindCx, KindEntry};
use crate::scenario::ScenarioError;
use crate::scenario::spec::ParamsSpec;
use serde::Deserialize;
use twip_core::control::pd_fuzzy::{PdFuzzy, PdFuzzyConfig};
use twip_core::fuzzy::FuzzyBalanceConfig;
use twip_core::{ParamError, Params};

const KEYS: [KeyDoc; 6] = [
    key("kp", "1", "tilt proportional gain [N·m/rad]", true),
    key("kd", "0.1", "tilt-rate gain [N·m·s/rad]", true),
    key("position_kp", "0.5", "position loop gain [rad/m]", true),
    key("position_kd", "0.3", "velocity gain of the position loop [rad·s/m]", true),
    key("theta_max", "0.3", "largest tilt reference [rad], in (0, π/2)", true),
    key("nominal.*", "[plant]", "accepted for comparisons, unused", true),
];

/// PD + fuzzy.
pub(super) static ENTRY: KindEntry = KindEntry {
    name: "pd_fuzzy",
    summary: "PD tilt term plus the Table 1 fuzzy term under a PD position loop (gains tuned for the paper's robot)",
    key_groups: &[&KEYS, &FUZZY_KEYS],
    closed_loop: true,
    fully_actuated: false,
    validate,
};

/// `[controller]` with `kind = "pd_fuzzy"`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PdFuzzySpec {
    /// Tilt proportional gain [N·m/rad].
    pub kp: Option<f64>,
    /// Tilt-rate gain [N·m·s/rad].
    pub kd: Option<f64>,
    /// Position loop gain [rad/m].
    pub position_kp: Option<f64>,
    /// Velocity gain of the position loop [rad·s/m].
    pub position_kd: Option<f64>,
    /// Largest tilt reference \[rad\].
    pub theta_max: Option<f64>,
    /// The Table 1 fuzzy term.
    pub fuzzy: Option<FuzzySpec>,
    /// The controller's belief of the plant (accepted, unused).
    pub nominal: Option<ParamsSpec>,
}

/// The validated settings of `"pd_fuzzy"`.
#[derive(Clone, Debug, PartialEq)]
pub struct PdFuzzySettings {
    /// Gains.
    pub config: PdFuzzyConfig<f64>,
    /// The controller's belief of the plant (validated, unused).
    pub nominal: Params<f64>,
}

fn validate(cx: &KindCx<'_, '_>, table: toml::Table) -> Result<ControllerConfig, ScenarioError> {
    let ctx = cx.ctx;
    let spec: PdFuzzySpec = cx.spec(table)?;
    let nominal = nominal(cx, spec.nominal.as_ref())?;
    let base = PdFuzzyConfig::<f64>::paper();
    let gains = [spec.kp, spec.kd, spec.position_kp, spec.position_kd];
    note_paper_gains(cx, &nominal, gains.iter().any(Option::is_some));
    let config = PdFuzzyConfig {
        position: position(ctx, spec.position_kp, spec.position_kd, spec.theta_max, base.position)?,
        kp: ctx.nonnegative("controller.kp", spec.kp, base.kp)?,
        kd: ctx.nonnegative("controller.kd", spec.kd, base.kd)?,
        fuzzy: fuzzy(ctx, spec.fuzzy.as_ref(), FuzzyBalanceConfig::default())?,
    };
    config.validate().map_err(|e| ctx.err(&format!("controller.{}", e.field()), e.to_string()))?;
    Ok(ControllerConfig::PdFuzzy(PdFuzzySettings { config, nominal }))
}

impl Kind for PdFuzzySettings {
    type Controller = PdFuzzy<f64>;

    fn kind(&self) -> &'static str {
        ENTRY.name
    }

    fn build(&self) -> Result<Self::Controller, ParamError> {
        PdFuzzy::try_new(self.config)
    }

    fn subtitle(&self) -> String {
        let c = &self.config;
        format!(
            "pd_fuzzy: kp = {}, kd = {}, position kp = {}, kd = {}, θmax = {} rad · {}",
            n(c.kp),
            n(c.kd),
            n(c.position.kp),
            n(c.position.kd),
            n(c.position.theta_max),
            fuzzy_subtitle(&c.fuzzy)
        )
    }

    fn value(&self, key: &str) -> Option<f64> {
        let c = &self.config;
        match key {
            "kp" => Some(c.kp),
            "kd" => Some(c.kd),
            k => position_value(&c.position, k).or_else(|| fuzzy_value(&c.fuzzy, k)),
        }
    }

    fn nominal(&self) -> Option<&Params<f64>> {
        Some(&self.nominal)
    }
}
