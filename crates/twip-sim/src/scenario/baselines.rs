//! The baseline controllers of the paper's related work: their `[controller]` keys, validation
//! and load-time design (`docs/CONTROLLERS.md`).
//!
//! | kind | keys (defaults) | design at load time |
//! | --- | --- | --- |
//! | `"lqr"` | `q = [10, 10, 1, 0.1]` (diagonal of `Q`), `r = 10` | `design::lqr` on the belief's linearization |
//! | `"dlqr"` | as `"lqr"` (cost per sample) | `design::dlqr` on `zoh(A, B, control_period)` |
//! | `"pole_placement"` | `poles = [-5, -5.5, -6, -6.5]` (numbers or `[re, im]` pairs) | `design::place` |
//! | `"pid"` | `kp = 1.5`, `ki = 2`, `kd = 0.2`, `derivative_filter = 0.005`, `derivative = "difference"` or `"rate"`, `tau_max` (none), `anti_windup = "clamping"` or `"back_calculation"`, `tracking_time = 0.05`, `position_kp = 0.5`, `position_kd = 0.2`, `theta_max = 0.3` | — |
//! | `"pd_fuzzy"` | `kp = 1`, `kd = 0.1`, `position_kp = 0.5`, `position_kd = 0.3`, `theta_max = 0.3`, `[controller.fuzzy]` | — |
//! | `"feedback_linearization"` | `poles = [-5, -5.5, -6, -6.5]` | `design::place` on the remainder after linearizing the tilt |
//! | `"takagi_sugeno"` | `q`, `r` as `"lqr"`, `theta_m = 1.0`, `membership = "triangular"` or `"gaussian"` | `design::lqr` on the local models at `0, ±theta_m` |
//!
//! Every kind also takes `[controller.nominal]`, the controller's belief of the plant (the paper's
//! robot unless given; never `[plant]`): the model-based designs use it, `"pid"` and `"pd_fuzzy"`
//! accept it (so that `twip compare` can keep it for every kind) and ignore it.

use super::Scenario;
use super::error::ScenarioError;
use super::overrides::toml_error;
use super::spec::{FuzzySpec, ParamsSpec};
use super::validate::{CONTROLLER_KINDS, Context, fuzzy, kind_spec, nominal};
use crate::controllers::ControllerConfig;
use serde::Deserialize;
use std::path::Path;
use twip_core::control::feedback_linearization::{FeedbackLinearizationConfig, pfl_model};
use twip_core::control::lqr::StateFeedbackConfig;
use twip_core::control::pd_fuzzy::PdFuzzyConfig;
use twip_core::control::pid::{AntiWindup, DerivativeSource, PidConfig, TiltReference};
use twip_core::control::takagi_sugeno::{Membership, TakagiSugenoConfig, local_model};
use twip_core::design::{self, DesignError, Mat4};
use twip_core::fuzzy::FuzzyBalanceConfig;
use twip_core::{Model, Params, linearize};

/// The kinds this module validates.
pub const BASELINE_KINDS: &[&str] =
    &["lqr", "dlqr", "pole_placement", "pid", "pd_fuzzy", "feedback_linearization", "takagi_sugeno"];

/// Default diagonal of the LQR state weight `Q` (state order `[x, θ, x', θ']`).
pub const DEFAULT_Q: [f64; 4] = [10.0, 10.0, 1.0, 0.1];
/// Default LQR input weight `r`.
pub const DEFAULT_R: f64 = 10.0;
/// Default closed-loop poles of `"pole_placement"` and `"feedback_linearization"` [rad/s].
pub const DEFAULT_POLES: [f64; 4] = [-5.0, -5.5, -6.0, -6.5];
/// Default tilt of the outer Takagi–Sugeno rules \[rad\].
pub const DEFAULT_THETA_M: f64 = 1.0;
/// Default back-calculation tracking time of `"pid"` \[s\].
pub const DEFAULT_TRACKING_TIME: f64 = 0.05;

/// Every closed-loop controller kind a scenario may name (all but `"open_loop"`), in the order
/// of `CONTROLLER_KINDS`: what `twip compare --controllers all` runs.
#[must_use]
pub fn closed_loop_kinds() -> Vec<&'static str> {
    CONTROLLER_KINDS.iter().copied().filter(|k| *k != "open_loop").collect()
}

/// `[controller]` with `kind = "lqr"` or `"dlqr"`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LqrSpec {
    /// Diagonal of the state weight `Q` (four entries, ≥ 0).
    pub q: Option<Vec<f64>>,
    /// Input weight `r` (> 0).
    pub r: Option<f64>,
    /// The controller's belief of the plant.
    pub nominal: Option<ParamsSpec>,
}

/// `[controller]` with `kind = "pole_placement"` or `"feedback_linearization"`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PolesSpec {
    /// Four closed-loop poles: numbers (real poles) or `[re, im]` pairs (conjugates included).
    pub poles: Option<Vec<toml::Value>>,
    /// The controller's belief of the plant.
    pub nominal: Option<ParamsSpec>,
}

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

/// Validates a baseline kind's `[controller]` table (without `kind`) and designs its gains.
/// `control_period` \[s\] is the sample period of the discrete design.
pub(super) fn controller(
    ctx: &Context<'_>,
    kind: &str,
    table: toml::Table,
    control_period: f64,
) -> Result<ControllerConfig, ScenarioError> {
    match kind {
        "lqr" | "dlqr" => {
            let spec: LqrSpec = kind_spec(ctx, kind, table)?;
            let nominal = nominal(ctx, spec.nominal.as_ref())?;
            let q = weight(ctx, spec.q.as_deref())?;
            let r = ctx.positive("controller.r", spec.r, DEFAULT_R)?;
            let lin = linearize(&model(ctx, nominal)?);
            let (design, kind) = if kind == "dlqr" {
                let d = design::zoh(&lin.a, &lin.b, control_period)
                    .map_err(|e| ctx.err("simulation.control_period", e.to_string()))?;
                (design::dlqr(&d.a, &d.b, &q, r), "dlqr")
            } else {
                (design::lqr(&lin.a, &lin.b, &q, r), "lqr")
            };
            let k = design.map_err(|e| design_error(ctx, e))?.k;
            Ok(ControllerConfig::StateFeedback { config: StateFeedbackConfig { k }, nominal, kind })
        }
        "pole_placement" => {
            let spec: PolesSpec = kind_spec(ctx, kind, table)?;
            let nominal = nominal(ctx, spec.nominal.as_ref())?;
            let poles = poles(ctx, spec.poles.as_deref())?;
            let lin = linearize(&model(ctx, nominal)?);
            let k = design::place(&lin.a, &lin.b, poles).map_err(|e| design_error(ctx, e))?;
            Ok(ControllerConfig::StateFeedback {
                config: StateFeedbackConfig { k },
                nominal,
                kind: "pole_placement",
            })
        }
        "feedback_linearization" => {
            let spec: PolesSpec = kind_spec(ctx, kind, table)?;
            let nominal = nominal(ctx, spec.nominal.as_ref())?;
            let poles = poles(ctx, spec.poles.as_deref())?;
            let lin = pfl_model(&model(ctx, nominal)?);
            let k = design::place(&lin.a, &lin.b, poles).map_err(|e| design_error(ctx, e))?;
            Ok(ControllerConfig::FeedbackLinearization { config: FeedbackLinearizationConfig { k }, nominal })
        }
        "pid" => {
            let spec: PidSpec = kind_spec(ctx, kind, table)?;
            nominal(ctx, spec.nominal.as_ref())?;
            let base = PidConfig::<f64>::paper();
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
            let tau_max =
                spec.tau_max.map(|v| ctx.positive("controller.tau_max", Some(v), 1.0)).transpose()?;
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
            Ok(ControllerConfig::Pid(config))
        }
        "pd_fuzzy" => {
            let spec: PdFuzzySpec = kind_spec(ctx, kind, table)?;
            nominal(ctx, spec.nominal.as_ref())?;
            let base = PdFuzzyConfig::<f64>::paper();
            let config = PdFuzzyConfig {
                position: position(ctx, spec.position_kp, spec.position_kd, spec.theta_max, base.position)?,
                kp: ctx.nonnegative("controller.kp", spec.kp, base.kp)?,
                kd: ctx.nonnegative("controller.kd", spec.kd, base.kd)?,
                fuzzy: fuzzy(ctx, spec.fuzzy.as_ref(), FuzzyBalanceConfig::default())?,
            };
            config.validate().map_err(|e| ctx.err(&format!("controller.{}", e.field()), e.to_string()))?;
            Ok(ControllerConfig::PdFuzzy(config))
        }
        "takagi_sugeno" => {
            let spec: TakagiSugenoSpec = kind_spec(ctx, kind, table)?;
            let nominal = nominal(ctx, spec.nominal.as_ref())?;
            let q = weight(ctx, spec.q.as_deref())?;
            let r = ctx.positive("controller.r", spec.r, DEFAULT_R)?;
            let theta_m = ctx.positive("controller.theta_m", spec.theta_m, DEFAULT_THETA_M)?;
            if theta_m >= core::f64::consts::FRAC_PI_2 {
                return Err(
                    ctx.err("controller.theta_m", format!("must be in (0, pi/2) rad (got {theta_m})"))
                );
            }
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
                design::lqr(&l.a, &l.b, &q, r).map(|d| d.k).map_err(|e| {
                    ctx.err("controller.q", format!("local LQR design at theta = {th} rad: {e}"))
                })
            };
            let gains = [local(-theta_m)?, local(0.0)?, local(theta_m)?];
            Ok(ControllerConfig::TakagiSugeno {
                config: TakagiSugenoConfig { theta_m, gains, membership },
                nominal,
            })
        }
        other => Err(ctx.err("controller.kind", format!("`{other}` is not a baseline kind"))),
    }
}

fn model(ctx: &Context<'_>, nominal: Params<f64>) -> Result<Model<f64>, ScenarioError> {
    Model::try_new(nominal).map_err(|e| ctx.err(&format!("controller.nominal.{}", e.field()), e.to_string()))
}

/// A design error, attributed to the key that caused it.
fn design_error(ctx: &Context<'_>, e: DesignError) -> ScenarioError {
    let key = match e {
        DesignError::NonPositive("r") | DesignError::NonFinite("r") => "controller.r",
        DesignError::NotSymmetric(_)
        | DesignError::NotPositiveSemidefinite(_)
        | DesignError::NotDetectable => "controller.q",
        DesignError::PolesNotConjugate | DesignError::NonFinite("poles") => "controller.poles",
        _ => "controller.nominal",
    };
    ctx.err(key, e.to_string())
}

/// `q`: the diagonal of `Q`, four finite entries ≥ 0.
fn weight(ctx: &Context<'_>, q: Option<&[f64]>) -> Result<Mat4, ScenarioError> {
    let d = match q {
        None => DEFAULT_Q,
        Some(v) => <[f64; 4]>::try_from(v).map_err(|_| {
            ctx.err(
                "controller.q",
                format!(
                    "must list 4 numbers, the diagonal of Q for [x, theta, x_dot, theta_dot] (got {})",
                    v.len()
                ),
            )
        })?,
    };
    let mut m = [[0.0; 4]; 4];
    for (i, (row, v)) in m.iter_mut().zip(d).enumerate() {
        if !(v.is_finite() && v >= 0.0) {
            return Err(
                ctx.err("controller.q", format!("entry {i} must be a finite number, 0 or greater (got {v})"))
            );
        }
        if let Some(x) = row.get_mut(i) {
            *x = v;
        }
    }
    Ok(m)
}

/// `poles`: four numbers or `[re, im]` pairs.
fn poles(ctx: &Context<'_>, v: Option<&[toml::Value]>) -> Result<[(f64, f64); 4], ScenarioError> {
    let Some(v) = v else {
        return Ok(DEFAULT_POLES.map(|p| (p, 0.0)));
    };
    let bad = |what: String| {
        ctx.err(
            "controller.poles",
            format!("{what}; allowed: 4 poles, each a number (real pole) or [re, im] (with its conjugate)"),
        )
    };
    let number = |x: &toml::Value| x.as_float().or_else(|| x.as_integer().map(|i| i as f64));
    let mut out = [(0.0, 0.0); 4];
    if v.len() != 4 {
        return Err(bad(format!("got {} poles", v.len())));
    }
    for (slot, p) in out.iter_mut().zip(v) {
        *slot = match (number(p), p.as_array().map(Vec::as_slice)) {
            (Some(re), _) => (re, 0.0),
            (None, Some([re, im])) => match (number(re), number(im)) {
                (Some(re), Some(im)) => (re, im),
                _ => return Err(bad(format!("`{p}` is not a pair of numbers"))),
            },
            _ => return Err(bad(format!("`{p}` is not a pole"))),
        };
        if !(slot.0.is_finite() && slot.1.is_finite()) {
            return Err(bad(format!("`{p}` is not finite")));
        }
    }
    Ok(out)
}

/// The outer position loop of `"pid"` and `"pd_fuzzy"`.
fn position(
    ctx: &Context<'_>,
    kp: Option<f64>,
    kd: Option<f64>,
    theta_max: Option<f64>,
    base: TiltReference<f64>,
) -> Result<TiltReference<f64>, ScenarioError> {
    let theta_max = ctx.positive("controller.theta_max", theta_max, base.theta_max)?;
    if theta_max >= core::f64::consts::FRAC_PI_2 {
        return Err(ctx.err("controller.theta_max", format!("must be in (0, pi/2) rad (got {theta_max})")));
    }
    Ok(TiltReference {
        kp: ctx.nonnegative("controller.position_kp", kp, base.kp)?,
        kd: ctx.nonnegative("controller.position_kd", kd, base.kd)?,
        theta_max,
    })
}

impl Scenario {
    /// The scenario at `path` run with controller `kind` and that kind's defaults: the file's
    /// `[controller]` table is replaced by `{ kind, nominal }` (only `[controller.nominal]`, the
    /// belief, is kept, so one kind's keys never reach another), then the `--set` overrides apply.
    /// Everything else (plant, start, reference, effects, seed) is the file's. This is what
    /// `twip compare` runs. The scenario's `text` is the rewritten table, so that it reproduces
    /// the run.
    pub fn from_file_for_kind(path: &Path, overrides: &[String], kind: &str) -> Result<Self, ScenarioError> {
        let (text, origin) = super::read_text(path)?;
        Self::load_for_kind(&text, &origin, path.parent(), overrides, kind)
    }

    /// [`from_file_for_kind`](Self::from_file_for_kind) for the built-in default scenario.
    pub fn default_for_kind(overrides: &[String], kind: &str) -> Result<Self, ScenarioError> {
        Self::load_for_kind(super::DEFAULT_SCENARIO, "<built-in default scenario>", None, overrides, kind)
    }

    fn load_for_kind(
        text: &str,
        origin: &str,
        dir: Option<&Path>,
        overrides: &[String],
        kind: &str,
    ) -> Result<Self, ScenarioError> {
        let replaced = Self::text_for_kind(text, origin, kind)?;
        Self::load(&replaced, origin, dir, overrides)
    }

    /// The scenario text with its `[controller]` table replaced by `{ kind, nominal }` (see
    /// [`from_file_for_kind`](Self::from_file_for_kind)).
    pub fn text_for_kind(text: &str, origin: &str, kind: &str) -> Result<String, ScenarioError> {
        let mut table: toml::Table = toml::from_str(text).map_err(|e| toml_error(origin, text, &e))?;
        let nominal = table.get("controller").and_then(|c| c.get("nominal")).cloned();
        let mut ctl = toml::Table::new();
        ctl.insert("kind".into(), toml::Value::String(kind.to_string()));
        if let Some(n) = nominal {
            ctl.insert("nominal".into(), n);
        }
        table.insert("controller".into(), toml::Value::Table(ctl));
        toml::to_string(&table).map_err(|e| {
            ScenarioError::at_key(origin, "controller", format!("cannot rewrite the table: {e}"))
        })
    }
}
