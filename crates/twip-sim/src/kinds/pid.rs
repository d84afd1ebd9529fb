//! `"pid"`: cascade PID — a PD position loop giving the tilt reference, a PID tilt loop.

use super::common::{key, n, nominal, note_paper_gains, position, position_value};
use super::{ControllerConfig, KeyDoc, Kind, KindCx, KindEntry};
use crate::scenario::ScenarioError;
use crate::scenario::spec::ParamsSpec;
use serde::Deserialize;
use twip_core::control::pid::{AntiWindup, CascadePid, DEFAULT_TRACKING_TIME, DerivativeSource, PidConfig};
use twip_core::{ParamError, Params};

const KEYS: [KeyDoc; 12] = [
    key("kp", "1.5", "tilt proportional gain [N·m/rad]", true),
    key("ki", "2", "tilt integral gain [N·m/(rad·s)]", true),
    key("kd", "0.2", "tilt derivative gain [N·m·s/rad]", true),
    key("derivative_filter", "0.005", "time constant of the derivative filter [s]", true),
    key(
        "derivative",
        "\"difference\"",
        "\"difference\" (of the tilt) or \"rate\" (the measured tilt rate)",
        false,
    ),
    key("tau_max", "none", "torque limit of the output [N·m]", false),
    key("anti_windup", "\"clamping\"", "\"clamping\" or \"back_calculation\"", false),
    key("tracking_time", "0.05 (with back_calculation)", "back-calculation tracking time [s]", false),
    key("position_kp", "0.5", "position loop gain [rad/m]", true),
    key("position_kd", "0.2", "velocity gain of the position loop [rad·s/m]", true),
    key("theta_max", "0.3", "largest tilt reference [rad], in (0, π/2)", true),
    key("nominal.*", "[plant]", "accepted for comparisons, unused", true),
];

/// Cascade PID.
pub(super) static ENTRY: KindEntry = KindEntry {
    name: "pid",
    summary: "cascade PID: a PD position loop gives the tilt reference, a PID tilt loop the torque (gains tuned for the paper's robot)",
    key_groups: &[&KEYS],
    closed_loop: true,
    fully_actuated: false,
    validate,
};

/// `[controller]` with `kind = "pid"`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PidSpec {
    /// Tilt proportional gain [N·m/rad].
    pub kp: Option<f64>,
    /// Tilt integral gain [N·m/(rad·s)].
    pub ki: Option<f64>,
    /// Tilt derivative gain [N·m·s/rad].
    pub kd: Option<f64>,
    /// Time constant of the derivative filter \[s\].
    pub derivative_filter: Option<f64>,
    /// What the D term differentiates: `"difference"` (of the tilt) or `"rate"` (the measured
    /// tilt rate).
    pub derivative: Option<String>,
    /// Torque limit of the controller output [N·m] (none unless given).
    pub tau_max: Option<f64>,
    /// `"clamping"` or `"back_calculation"`.
    pub anti_windup: Option<String>,
    /// Back-calculation tracking time \[s\].
    pub tracking_time: Option<f64>,
    /// Position loop gain [rad/m].
    pub position_kp: Option<f64>,
    /// Velocity gain of the position loop [rad·s/m].
    pub position_kd: Option<f64>,
    /// Largest tilt reference \[rad\].
    pub theta_max: Option<f64>,
    /// The controller's belief of the plant (accepted, unused).
    pub nominal: Option<ParamsSpec>,
}

/// The validated settings of `"pid"`.
#[derive(Clone, Debug, PartialEq)]
pub struct PidSettings {
    /// Gains and limits.
    pub config: PidConfig<f64>,
    /// The controller's belief of the plant (validated, unused).
    pub nominal: Params<f64>,
}

fn validate(cx: &KindCx<'_, '_>, table: toml::Table) -> Result<ControllerConfig, ScenarioError> {
    let ctx = cx.ctx;
    let spec: PidSpec = cx.spec(table)?;
    let nominal = nominal(cx, spec.nominal.as_ref())?;
    let base = PidConfig::<f64>::paper();
    let gains = [spec.kp, spec.ki, spec.kd, spec.position_kp, spec.position_kd];
    note_paper_gains(cx, &nominal, gains.iter().any(Option::is_some));
    let anti_windup = match ctx.choice(
        "controller.anti_windup",
        spec.anti_windup.as_deref(),
        "clamping",
        &["clamping", "back_calculation"],
    )? {
        "back_calculation" => AntiWindup::BackCalculation {
            tracking_time: ctx.positive(
                "controller.tracking_time",
                spec.tracking_time,
                DEFAULT_TRACKING_TIME,
            )?,
        },
        _ => {
            if spec.tracking_time.is_some() {
                return Err(ctx.err(
                    "controller.tracking_time",
                    "is used with anti_windup = \"back_calculation\" only",
                ));
            }
            AntiWindup::Clamping
        }
    };
    let tau_max = spec.tau_max.map(|v| ctx.positive("controller.tau_max", Some(v), 1.0)).transpose()?;
    let config = PidConfig {
        position: position(ctx, spec.position_kp, spec.position_kd, spec.theta_max, base.position)?,
        kp: ctx.positive("controller.kp", spec.kp, base.kp)?,
        ki: ctx.nonnegative("controller.ki", spec.ki, base.ki)?,
        kd: ctx.nonnegative("controller.kd", spec.kd, base.kd)?,
        derivative_filter: ctx.nonnegative(
            "controller.derivative_filter",
            spec.derivative_filter,
            base.derivative_filter,
        )?,
        derivative: match ctx.choice(
            "controller.derivative",
            spec.derivative.as_deref(),
            "difference",
            &["difference", "rate"],
        )? {
            "rate" => DerivativeSource::MeasuredRate,
            _ => DerivativeSource::TiltDifference,
        },
        tau_max,
        anti_windup,
    };
    config.validate().map_err(|e| ctx.err(&format!("controller.{}", e.field()), e.to_string()))?;
    Ok(ControllerConfig::Pid(PidSettings { config, nominal }))
}

impl Kind for PidSettings {
    type Controller = CascadePid<f64>;

    fn kind(&self) -> &'static str {
        ENTRY.name
    }

    fn build(&self) -> Result<Self::Controller, ParamError> {
        CascadePid::try_new(self.config)
    }

    fn subtitle(&self) -> String {
        let c = &self.config;
        format!(
            "pid: kp = {}, ki = {}, kd = {} (filter {} s), position kp = {}, kd = {}, θmax = {} rad",
            n(c.kp),
            n(c.ki),
            n(c.kd),
            n(c.derivative_filter),
            n(c.position.kp),
            n(c.position.kd),
            n(c.position.theta_max)
        )
    }

    fn value(&self, key: &str) -> Option<f64> {
        let c = &self.config;
        match key {
            "kp" => Some(c.kp),
            "ki" => Some(c.ki),
            "kd" => Some(c.kd),
            "derivative_filter" => Some(c.derivative_filter),
            k => position_value(&c.position, k),
        }
    }

    fn nominal(&self) -> Option<&Params<f64>> {
        Some(&self.nominal)
    }
}
