//! `"fuzzy"`: the Table 1 Mamdani balance loop alone (no position loop).

use super::common::{FUZZY_KEYS, FuzzySpec, fuzzy, fuzzy_subtitle, fuzzy_value, key, nominal};
use super::{ControllerConfig, KeyDoc, Kind, KindCx, KindEntry};
use crate::scenario::ScenarioError;
use crate::scenario::spec::ParamsSpec;
use serde::Deserialize;
use twip_core::fuzzy::{FuzzyBalance, FuzzyBalanceConfig};
use twip_core::{ParamError, Params};

const NOMINAL: [KeyDoc; 1] =
    [key("nominal.*", "[plant]", "the controller's belief (accepted for comparisons, unused)", true)];

/// The Table 1 balance loop.
pub(super) static ENTRY: KindEntry = KindEntry {
    name: "fuzzy",
    summary: "the Table 1 Mamdani fuzzy balance loop alone (holds the tilt, does not drive to a target)",
    key_groups: &[&FUZZY_KEYS, &NOMINAL],
    closed_loop: true,
    fully_actuated: false,
    validate,
};

/// `[controller]` with `kind = "fuzzy"`: Table 1 balance only.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FuzzyOnlySpec {
    /// Scale factors and defuzzifier.
    pub fuzzy: Option<FuzzySpec>,
    /// The controller's belief of the plant (unused by this kind; accepted for comparisons).
    pub nominal: Option<ParamsSpec>,
}

/// The validated settings of `"fuzzy"`.
#[derive(Clone, Debug, PartialEq)]
pub struct FuzzySettings {
    /// Scale factors and defuzzifier.
    pub config: FuzzyBalanceConfig<f64>,
    /// The controller's belief of the plant (validated, unused).
    pub nominal: Params<f64>,
}

fn validate(cx: &KindCx<'_, '_>, table: toml::Table) -> Result<ControllerConfig, ScenarioError> {
    let spec: FuzzyOnlySpec = cx.spec(table)?;
    let nominal = nominal(cx, spec.nominal.as_ref())?;
    let config = fuzzy(cx.ctx, spec.fuzzy.as_ref(), FuzzyBalanceConfig::default())?;
    Ok(ControllerConfig::Fuzzy(FuzzySettings { config, nominal }))
}

impl Kind for FuzzySettings {
    type Controller = FuzzyBalance<f64>;

    fn kind(&self) -> &'static str {
        ENTRY.name
    }

    fn build(&self) -> Result<Self::Controller, ParamError> {
        FuzzyBalance::try_new(self.config)
    }

    fn subtitle(&self) -> String {
        format!("fuzzy balance: {}", fuzzy_subtitle(&self.config).trim_start_matches("fuzzy "))
    }

    fn value(&self, key: &str) -> Option<f64> {
        fuzzy_value(&self.config, key)
    }

    fn nominal(&self) -> Option<&Params<f64>> {
        Some(&self.nominal)
    }
}
