//! Pieces several kinds share: the belief, the fuzzy table, the adaptive bound, gains, the outer
//! position loop, LQR weights and poles, and the subtitle's number format.

use super::KindCx;
use crate::scenario::ScenarioError;
use crate::scenario::spec::ParamsSpec;
use crate::scenario::validate::{Context, params};
use serde::Deserialize;
use twip_core::control::pid::TiltReference;
use twip_core::control::spong::AdaptiveBound;
use twip_core::design::{DEFAULT_POLES, DesignError, LqrWeights, Mat4};
use twip_core::fuzzy::{Defuzzifier, FuzzyBalanceConfig};
use twip_core::validate::Range;
use twip_core::{Model, Params};

/// `"a", "b"`: a list of allowed values for a message.
pub(crate) fn quoted(items: &[&str]) -> String {
    items.iter().map(|s| format!("\"{s}\"")).collect::<Vec<_>>().join(", ")
}

/// A number for display: its shortest exact form when that is short (`20`, `0.3`, `3.42e-5`),
/// else rounded to 4 significant digits (`1.5714285714285714` shows as `1.571`).
///
/// ```
/// use twip_sim::kinds::display_number as n;
/// assert_eq!((n(20.0), n(0.3), n(1.5714285714285714), n(0.0134)), ("20".into(), "0.3".into(), "1.571".into(), "0.0134".into()));
/// ```
#[must_use]
pub fn display_number(v: f64) -> String {
    let exact = format!("{v}");
    if exact.len() <= 7 || !v.is_finite() {
        return exact;
    }
    let rounded: f64 = format!("{v:.3e}").parse().unwrap_or(v);
    format!("{rounded}")
}

/// [`display_number`], short.
pub(crate) fn n(v: f64) -> String {
    display_number(v)
}

/// The fuzzy table's scale factors, for subtitles.
pub(crate) fn fuzzy_subtitle(f: &FuzzyBalanceConfig<f64>) -> String {
    format!("fuzzy E = {} rad, DE = {} rad/s, U = {} N·m", n(f.e_scale), n(f.de_scale), n(f.u_scale))
}

/// `fuzzy.e_scale` etc. of a fuzzy table.
pub(crate) fn fuzzy_value(f: &FuzzyBalanceConfig<f64>, key: &str) -> Option<f64> {
    match key.strip_prefix("fuzzy.")? {
        "e_scale" => Some(f.e_scale),
        "de_scale" => Some(f.de_scale),
        "u_scale" => Some(f.u_scale),
        _ => None,
    }
}

/// `adapt.gamma` etc. of an adaptive bound.
pub(crate) fn adapt_value(a: Option<&AdaptiveBound<f64>>, key: &str) -> Option<f64> {
    let a = a?;
    match key.strip_prefix("adapt.")? {
        "gamma" => Some(a.gamma),
        "leak" => Some(a.leak),
        "rho0" => Some(a.rho0),
        "rho_max" => Some(a.rho_max),
        _ => None,
    }
}

/// `position_kp`, `position_kd`, `theta_max` of an outer position loop.
pub(crate) fn position_value(p: &TiltReference<f64>, key: &str) -> Option<f64> {
    match key {
        "position_kp" => Some(p.kp),
        "position_kd" => Some(p.kd),
        "theta_max" => Some(p.theta_max),
        _ => None,
    }
}

/// Deserializes the rest of a controller table into the spec of its kind.
pub(crate) fn kind_spec<T: for<'de> Deserialize<'de>>(
    ctx: &Context<'_>,
    kind: &str,
    table: toml::Table,
) -> Result<T, ScenarioError> {
    T::deserialize(toml::Value::Table(table)).map_err(|e| {
        let msg = e.message().trim().to_string();
        // Point at the offending key when serde names it (`unknown field `foo``).
        let key = msg
            .split('`')
            .nth(1)
            .filter(|_| msg.starts_with("unknown field"))
            .map_or("controller".to_string(), |f| format!("controller.{f}"));
        ctx.err(&key, format!("{msg} (controller kind \"{kind}\")"))
    })
}

/// `[controller.nominal]`: the controller's belief. Values not given come from the simulated
/// robot (`[plant]`: describe your robot once), or from the paper's robot with `from = "paper"`
/// (the paper's unknown-parameter studies: the true robot differs, the controller keeps
/// believing the paper's).
pub(crate) fn nominal(cx: &KindCx<'_, '_>, spec: Option<&ParamsSpec>) -> Result<Params<f64>, ScenarioError> {
    let ctx = cx.ctx;
    let mut spec = spec.cloned().unwrap_or_default();
    if spec.actuation.is_some() {
        return Err(ctx.err("controller.nominal.actuation", "is a key of [plant] only"));
    }
    let base =
        match ctx.choice("controller.nominal.from", spec.from.as_deref(), "plant", &["plant", "paper"])? {
            "paper" => Params::paper(),
            _ => cx.plant,
        };
    spec.fill(base.to_array());
    params(ctx, "controller.nominal", &spec)
}

/// The belief as a model (for the designs).
pub(crate) fn model(ctx: &Context<'_>, nominal: Params<f64>) -> Result<Model<f64>, ScenarioError> {
    Model::try_new(nominal).map_err(|e| ctx.err(&format!("controller.nominal.{}", e.field()), e.to_string()))
}

/// A gain given as one number or as the diagonal `[a, b]` of a 2×2 matrix.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(untagged)]
pub enum GainSpec {
    /// `lambda = 20` means `diag(20, 20)`.
    Scalar(f64),
    /// `lambda = [20, 20]`.
    Diagonal([f64; 2]),
}

impl GainSpec {
    /// The diagonal.
    #[must_use]
    pub fn diagonal(self) -> [f64; 2] {
        match self {
            Self::Scalar(v) => [v, v],
            Self::Diagonal(d) => d,
        }
    }
}

/// A diagonal gain, each entry a finite number greater than 0.
pub(crate) fn gain(
    ctx: &Context<'_>,
    key: &str,
    spec: Option<GainSpec>,
    default: f64,
) -> Result<[f64; 2], ScenarioError> {
    let [a, b] = spec.map_or([default, default], GainSpec::diagonal);
    Ok([ctx.positive(key, Some(a), default)?, ctx.positive(key, Some(b), default)?])
}

/// `[controller.fuzzy]`: the Table 1 controller's scale factors and defuzzifier.
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FuzzySpec {
    /// `E` \[rad\].
    pub e_scale: Option<f64>,
    /// `DE` [rad/s].
    pub de_scale: Option<f64>,
    /// `U` [N·m].
    pub u_scale: Option<f64>,
    /// `"centroid"`, `"bisector"` or `"mom"`.
    pub defuzz: Option<String>,
}

/// Validates `[controller.fuzzy]` on top of `base`.
pub(crate) fn fuzzy(
    ctx: &Context<'_>,
    spec: Option<&FuzzySpec>,
    base: FuzzyBalanceConfig<f64>,
) -> Result<FuzzyBalanceConfig<f64>, ScenarioError> {
    let f = spec.cloned().unwrap_or_default();
    let defuzzifier = match ctx.choice(
        "controller.fuzzy.defuzz",
        f.defuzz.as_deref(),
        "centroid",
        &["centroid", "bisector", "mom"],
    )? {
        "bisector" => Defuzzifier::Bisector,
        "mom" => Defuzzifier::MeanOfMaximum,
        _ => Defuzzifier::Centroid,
    };
    Ok(FuzzyBalanceConfig {
        e_scale: ctx.positive("controller.fuzzy.e_scale", f.e_scale, base.e_scale)?,
        de_scale: ctx.positive("controller.fuzzy.de_scale", f.de_scale, base.de_scale)?,
        u_scale: ctx.positive("controller.fuzzy.u_scale", f.u_scale, base.u_scale)?,
        defuzzifier,
    })
}

/// `[controller.adapt]`: the adaptive uncertainty bound.
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AdaptSpec {
    /// Turn the adaptation on or off.
    pub enabled: Option<bool>,
    /// `γ`.
    pub gamma: Option<f64>,
    /// Leakage [1/s].
    pub leak: Option<f64>,
    /// Initial and resting bound.
    pub rho0: Option<f64>,
    /// Cap on the bound.
    pub rho_max: Option<f64>,
}

/// Validates `[controller.adapt]` on top of `base`; `None` when the adaptation is off.
pub(crate) fn adapt(
    ctx: &Context<'_>,
    spec: Option<&AdaptSpec>,
    base: AdaptiveBound<f64>,
    on_by_default: bool,
) -> Result<Option<AdaptiveBound<f64>>, ScenarioError> {
    let on = spec.map_or(on_by_default, |a| a.enabled.unwrap_or(true));
    if !on {
        return Ok(None);
    }
    let a = spec.cloned().unwrap_or_default();
    let rho0 = ctx.nonnegative("controller.adapt.rho0", a.rho0, base.rho0)?;
    let rho_max = ctx.nonnegative("controller.adapt.rho_max", a.rho_max, base.rho_max.max(rho0))?;
    if rho_max < rho0 {
        return Err(
            ctx.err("controller.adapt.rho_max", format!("must be at least rho0 = {rho0} (got {rho_max})"))
        );
    }
    Ok(Some(AdaptiveBound {
        gamma: ctx.nonnegative("controller.adapt.gamma", a.gamma, base.gamma)?,
        leak: ctx.nonnegative("controller.adapt.leak", a.leak, base.leak)?,
        rho0,
        rho_max,
    }))
}

/// A tilt limit `controller.<name>` in (0, π/2) rad (the core's `Range::TILT`).
pub(crate) fn tilt(
    ctx: &Context<'_>,
    name: &str,
    v: Option<f64>,
    default: f64,
) -> Result<f64, ScenarioError> {
    ctx.ranged(&format!("controller.{name}"), v, default, Range::TILT)
}

/// A largest tilt reference `controller.theta_max`.
pub(crate) fn theta_max(ctx: &Context<'_>, v: Option<f64>, default: f64) -> Result<f64, ScenarioError> {
    tilt(ctx, "theta_max", v, default)
}

/// The outer position loop of `"pid"` and `"pd_fuzzy"`.
pub(crate) fn position(
    ctx: &Context<'_>,
    kp: Option<f64>,
    kd: Option<f64>,
    theta_max_v: Option<f64>,
    base: TiltReference<f64>,
) -> Result<TiltReference<f64>, ScenarioError> {
    let theta_max = theta_max(ctx, theta_max_v, base.theta_max)?;
    Ok(TiltReference {
        kp: ctx.nonnegative("controller.position_kp", kp, base.kp)?,
        kd: ctx.nonnegative("controller.position_kd", kd, base.kd)?,
        theta_max,
    })
}

/// A design error, attributed to the key that caused it.
pub(crate) fn design_error(ctx: &Context<'_>, e: DesignError) -> ScenarioError {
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

/// `q`: the diagonal of `Q`, four finite entries ≥ 0 (the validated diagonal and the matrix).
pub(crate) fn weight(ctx: &Context<'_>, q: Option<&[f64]>) -> Result<([f64; 4], Mat4), ScenarioError> {
    let d = match q {
        None => LqrWeights::default().q,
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
    Ok((d, m))
}

/// `poles`: four numbers or `[re, im]` pairs.
pub(crate) fn poles(ctx: &Context<'_>, v: Option<&[toml::Value]>) -> Result<[(f64, f64); 4], ScenarioError> {
    let Some(v) = v else {
        return Ok(DEFAULT_POLES);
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

/// Poles for a subtitle: `-5, -5.5, -6 ± 1i`.
pub(crate) fn poles_subtitle(poles: &[(f64, f64); 4]) -> String {
    let mut parts = Vec::new();
    let mut skip_conjugate = false;
    for (i, &(re, im)) in poles.iter().enumerate() {
        if skip_conjugate {
            skip_conjugate = false;
            continue;
        }
        if im == 0.0 {
            parts.push(n(re));
        } else {
            parts.push(format!("{} ± {}i", n(re), n(im.abs())));
            skip_conjugate = poles.get(i + 1).is_some_and(|&(r2, i2)| r2 == re && i2 == -im);
        }
    }
    parts.join(", ")
}

/// The documented keys of `[controller.fuzzy]`.
pub(crate) const FUZZY_KEYS: [super::KeyDoc; 4] = [
    key("fuzzy.e_scale", "0.5", "tilt error scale E [rad] (normalizes e)", true),
    key("fuzzy.de_scale", "2.5", "tilt-rate error scale DE [rad/s]", true),
    key("fuzzy.u_scale", "1", "output scale U [N·m]", true),
    key("fuzzy.defuzz", "\"centroid\"", "\"centroid\", \"bisector\" or \"mom\" (mean of maximum)", false),
];

/// A [`super::KeyDoc`] (short constructor for the tables).
pub(crate) const fn key(
    key: &'static str,
    default: &'static str,
    doc: &'static str,
    numeric: bool,
) -> super::KeyDoc {
    super::KeyDoc { key, default, doc, numeric }
}

/// For the kinds whose default gains were tuned by hand for the paper's robot (`"pid"`,
/// `"pd_fuzzy"`): a note when they run with those defaults on a belief that is another robot.
pub(crate) fn note_paper_gains(cx: &KindCx<'_, '_>, nominal: &Params<f64>, any_gain_given: bool) {
    if !any_gain_given && *nominal != Params::paper() {
        cx.note(format!(
            "{}: its default gains were tuned by hand for the paper's 0.68 kg robot and are not \
             derived from the belief (this robot: body_mass = {} kg, com_distance = {} m); set its \
             gains (`twip controllers {}` lists them) before trusting its result",
            cx.kind,
            display_number(nominal.body_mass),
            display_number(nominal.com_distance),
            cx.kind
        ));
    }
}
