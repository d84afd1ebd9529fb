//! `"feedback_linearization"`: partial feedback linearization of the tilt, with an outer loop
//! placing the poles of what remains.

use super::common::{design_error, key, model, nominal, poles, poles_subtitle};
use super::state_feedback::PolesSpec;
use super::{ControllerConfig, KeyDoc, Kind, KindCx, KindEntry};
use crate::scenario::ScenarioError;
use twip_core::control::feedback_linearization::{
    FeedbackLinearization, FeedbackLinearizationConfig, pfl_model,
};
use twip_core::design;
use twip_core::{ParamError, Params};

const KEYS: [KeyDoc; 2] = [
    key("poles", "[-5, -5.5, -6, -6.5]", "poles of the outer loop after linearizing the tilt [rad/s]", false),
    key("nominal.*", "[plant]", "the belief the linearization and the design use", true),
];

/// Partial feedback linearization.
pub(super) static ENTRY: KindEntry = KindEntry {
    name: "feedback_linearization",
    summary: "partial feedback linearization of the tilt (on the belief) with a pole-placed outer loop",
    key_groups: &[&KEYS],
    closed_loop: true,
    fully_actuated: false,
    validate,
};

/// The validated settings of `"feedback_linearization"`.
#[derive(Clone, Debug, PartialEq)]
pub struct FeedbackLinearizationSettings {
    /// The designed outer-loop gain.
    pub config: FeedbackLinearizationConfig<f64>,
    /// The controller's belief of the plant.
    pub nominal: Params<f64>,
    /// The outer loop's poles `(re, im)`.
    pub poles: [(f64, f64); 4],
}

fn validate(cx: &KindCx<'_, '_>, table: toml::Table) -> Result<ControllerConfig, ScenarioError> {
    let ctx = cx.ctx;
    let spec: PolesSpec = cx.spec(table)?;
    let nominal = nominal(cx, spec.nominal.as_ref())?;
    let poles = poles(ctx, spec.poles.as_deref())?;
    let lin = pfl_model(&model(ctx, nominal)?);
    let k = design::place(&lin.a, &lin.b, poles).map_err(|e| design_error(ctx, e))?;
    Ok(ControllerConfig::FeedbackLinearization(FeedbackLinearizationSettings {
        config: FeedbackLinearizationConfig { k },
        nominal,
        poles,
    }))
}

impl Kind for FeedbackLinearizationSettings {
    type Controller = FeedbackLinearization<f64>;

    fn kind(&self) -> &'static str {
        ENTRY.name
    }

    fn build(&self) -> Result<Self::Controller, ParamError> {
        FeedbackLinearization::try_new(self.config, self.nominal)
    }

    fn subtitle(&self) -> String {
        format!("feedback_linearization: outer poles {}", poles_subtitle(&self.poles))
    }

    fn value(&self, _key: &str) -> Option<f64> {
        None
    }

    fn nominal(&self) -> Option<&Params<f64>> {
        Some(&self.nominal)
    }
}
