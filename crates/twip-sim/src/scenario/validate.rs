//! Range checks and defaults: [`ScenarioSpec`] into a [`Scenario`].

use super::Scenario;
use super::error::ScenarioError;
use super::locate::line_of;
use super::spec::{
    AdaptSpec, CascadeSpec, FuzzyOnlySpec, FuzzySpec, GainSpec, OpenLoopSpec, ParamsSpec, RobustSpec,
    ScenarioSpec, TorqueSpec,
};
use crate::controllers::ControllerConfig;
use crate::plant::Actuation;
use crate::signal::{TorqueSignal, parse_torque_csv};
use crate::simulate::SimConfig;
use serde::Deserialize;
use std::path::PathBuf;
use twip_core::control::cascade::CascadeConfig;
use twip_core::control::literal::{Mode, RobustConfig};
use twip_core::control::spong::{AdaptiveBound, RobustGains};
use twip_core::fuzzy::{Defuzzifier, FuzzyBalanceConfig};
use twip_core::{Integrator, Params, Reference, ReferenceKind, State};

/// Largest number of integrator steps a scenario may ask for (guards against accidental hangs).
pub const MAX_STEPS: f64 = 1e8;
/// Largest number of control samples (rows of `trajectory.csv`) a scenario may ask for.
pub const MAX_SAMPLES: f64 = 1e7;

/// The controller kinds a scenario may name.
pub const CONTROLLER_KINDS: &[&str] = &[
    "adaptive_robust_fuzzy",
    "slotine_li",
    "robust",
    "fuzzy",
    "lqr",
    "dlqr",
    "pole_placement",
    "pid",
    "pd_fuzzy",
    "feedback_linearization",
    "takagi_sugeno",
    "open_loop",
];
/// The controller used when `[controller]` is absent or has no `kind`: the paper's cascade.
pub const DEFAULT_CONTROLLER: &str = "adaptive_robust_fuzzy";

pub(crate) struct Context<'a> {
    pub origin: &'a str,
    pub text: &'a str,
    pub overrides: &'a [String],
    pub dir: Option<PathBuf>,
}

impl Context<'_> {
    /// An error about `key`, located in the file or attributed to the `--set` that supplied it.
    pub(crate) fn err(&self, key: &str, message: impl Into<String>) -> ScenarioError {
        let mut e = ScenarioError::at_key(self.origin, key, message);
        let from_set = self.overrides.iter().rev().find(|o| {
            let k = o.split_once('=').map_or(o.as_str(), |(k, _)| k).trim();
            k == key || key.starts_with(&format!("{k}.")) || k.starts_with(&format!("{key}."))
        });
        match from_set {
            Some(o) => e.from_override = Some(o.clone()),
            None => e.line = line_of(self.text, key),
        }
        e
    }

    pub(crate) fn finite(&self, key: &str, v: Option<f64>, default: f64) -> Result<f64, ScenarioError> {
        let v = v.unwrap_or(default);
        if v.is_finite() { Ok(v) } else { Err(self.err(key, format!("must be a finite number (got {v})"))) }
    }

    pub(crate) fn nonnegative(&self, key: &str, v: Option<f64>, default: f64) -> Result<f64, ScenarioError> {
        let v = self.finite(key, v, default)?;
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(key, format!("must be a finite number, 0 or greater (got {v})")))
        }
    }

    pub(crate) fn positive(&self, key: &str, v: Option<f64>, default: f64) -> Result<f64, ScenarioError> {
        let v = self.finite(key, v, default)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(key, format!("must be a finite number greater than 0 (got {v})")))
        }
    }

    pub(crate) fn choice<'s>(
        &self,
        key: &str,
        v: Option<&'s str>,
        default: &'s str,
        allowed: &[&str],
    ) -> Result<&'s str, ScenarioError> {
        let v = v.unwrap_or(default);
        if allowed.contains(&v) {
            Ok(v)
        } else {
            Err(self.err(key, format!("unknown value `{v}`; allowed: {}", quoted(allowed))))
        }
    }
}

fn quoted(items: &[&str]) -> String {
    items.iter().map(|s| format!("\"{s}\"")).collect::<Vec<_>>().join(", ")
}

/// Validates physical parameters under `section` (`plant` or `controller.nominal`).
pub(crate) fn params(ctx: &Context<'_>, section: &str, p: &ParamsSpec) -> Result<Params<f64>, ScenarioError> {
    let d = Params::<f64>::paper();
    let k = |f: &str| format!("{section}.{f}");
    Ok(Params {
        wheel_mass: ctx.positive(&k("wheel_mass"), p.wheel_mass, d.wheel_mass)?,
        wheel_inertia: ctx.positive(&k("wheel_inertia"), p.wheel_inertia, d.wheel_inertia)?,
        body_mass: ctx.positive(&k("body_mass"), p.body_mass, d.body_mass)?,
        body_inertia: ctx.positive(&k("body_inertia"), p.body_inertia, d.body_inertia)?,
        com_distance: ctx.positive(&k("com_distance"), p.com_distance, d.com_distance)?,
        wheel_radius: ctx.positive(&k("wheel_radius"), p.wheel_radius, d.wheel_radius)?,
        gravity: ctx.positive(&k("gravity"), p.gravity, d.gravity)?,
    })
}

pub(super) fn validate(ctx: &Context<'_>, spec: ScenarioSpec) -> Result<Scenario, ScenarioError> {
    let params = params(ctx, "plant", &spec.plant)?;
    let actuation = match ctx.choice(
        "plant.actuation",
        spec.plant.actuation.as_deref(),
        "underactuated",
        &["underactuated", "fully_actuated"],
    )? {
        "fully_actuated" => Actuation::FullyActuated,
        _ => Actuation::Underactuated,
    };

    let s = &spec.simulation;
    let duration = ctx.positive("simulation.duration", s.duration, 20.0)?;
    let dt = ctx.positive("simulation.dt", s.dt, 1e-3)?;
    let control_period = ctx.positive("simulation.control_period", s.control_period, dt.max(1e-3))?;
    let ratio = control_period / dt;
    if ratio < 1.0 - 1e-9 || (ratio - ratio.round()).abs() > 1e-6 * ratio {
        return Err(ctx.err(
            "simulation.control_period",
            format!(
                "must be a whole multiple of simulation.dt (got control_period = {control_period}, dt = {dt})"
            ),
        ));
    }
    if duration / dt > MAX_STEPS {
        return Err(ctx.err("simulation.duration", format!("asks for {:.3e} integrator steps; at most {MAX_STEPS:e} are allowed (raise dt or shorten the run)", duration / dt)));
    }
    if duration / control_period > MAX_SAMPLES {
        return Err(ctx.err(
            "simulation.duration",
            format!(
                "asks for {:.3e} control samples; at most {MAX_SAMPLES:e} are allowed",
                duration / control_period
            ),
        ));
    }
    let integrator = match ctx.choice(
        "simulation.integrator",
        s.integrator.as_deref(),
        "rk4",
        &["rk4", "euler", "dopri5"],
    )? {
        "euler" => Integrator::Euler,
        "dopri5" => Integrator::Dopri5,
        _ => Integrator::Rk4,
    };
    let fall_angle = ctx.positive("simulation.fall_angle", s.fall_angle, core::f64::consts::FRAC_PI_2)?;
    if fall_angle > core::f64::consts::PI {
        return Err(ctx.err("simulation.fall_angle", format!("must be in (0, pi] rad (got {fall_angle})")));
    }
    let sim = SimConfig { duration, dt, control_period, integrator, fall_angle };

    let i = &spec.initial;
    let initial = State::new(
        ctx.finite("initial.x", i.x, 0.0)?,
        ctx.finite("initial.theta", i.theta, 0.0)?,
        ctx.finite("initial.x_dot", i.x_dot, 0.0)?,
        ctx.finite("initial.theta_dot", i.theta_dot, 0.0)?,
    );
    if initial.theta.abs() >= fall_angle {
        return Err(ctx.err(
            "initial.theta",
            format!("|theta| = {} must be below simulation.fall_angle = {fall_angle}", initial.theta.abs()),
        ));
    }

    let r = &spec.reference;
    let kind =
        match ctx.choice("reference.kind", r.kind.as_deref(), "min_jerk", &["min_jerk", "step", "hold"])? {
            "step" => ReferenceKind::Step,
            "hold" => ReferenceKind::Hold,
            _ => ReferenceKind::MinJerk,
        };
    let reference = Reference {
        kind,
        start: initial.x,
        target: if kind == ReferenceKind::Hold {
            initial.x
        } else {
            ctx.finite("reference.target", r.target, 10.0)?
        },
        duration: ctx.positive("reference.duration", r.duration, 8.0)?,
    };

    let effects = super::effects::effects(
        ctx,
        spec.friction.as_ref(),
        &spec.disturbance,
        spec.actuator.as_ref(),
        spec.sensors.as_ref(),
        &spec.event,
        &params,
    )?;
    if actuation == Actuation::FullyActuated && (!effects.actuator.is_ideal() || !effects.sensors.is_ideal())
    {
        return Err(ctx.err("plant.actuation", "the fully actuated twin takes no [actuator] or [sensors]"));
    }
    let controller = controller(ctx, spec.controller.unwrap_or_default(), actuation, sim.control_period)?;
    let name = spec.name.unwrap_or_else(|| ctx.origin.to_string());
    let seed = match spec.seed {
        None => 0,
        Some(v) if v >= 0 => v as u64,
        Some(v) => return Err(ctx.err("seed", format!("must be a non-negative integer (got {v})"))),
    };
    Ok(Scenario {
        name,
        origin: ctx.origin.to_string(),
        text: ctx.text.to_string(),
        overrides: ctx.overrides.to_vec(),
        params,
        actuation,
        initial,
        sim,
        reference,
        controller,
        effects,
        seed,
        noise_stream: 0,
    })
}

/// Deserializes the rest of a controller table into the spec of its kind.
pub(super) fn kind_spec<T: for<'de> Deserialize<'de>>(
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

fn controller(
    ctx: &Context<'_>,
    mut table: toml::Table,
    actuation: Actuation,
    control_period: f64,
) -> Result<ControllerConfig, ScenarioError> {
    let kind = match table.remove("kind") {
        None => DEFAULT_CONTROLLER.to_string(),
        Some(toml::Value::String(s)) => s,
        Some(other) => {
            return Err(ctx.err(
                "controller.kind",
                format!("must be a string (got {other}); allowed: {}", quoted(CONTROLLER_KINDS)),
            ));
        }
    };
    let kind = ctx.choice("controller.kind", Some(&kind), DEFAULT_CONTROLLER, CONTROLLER_KINDS)?;
    if actuation == Actuation::FullyActuated && kind != "robust" && kind != "open_loop" {
        return Err(ctx.err("plant.actuation", format!("\"fully_actuated\" works with controller kinds \"robust\" and \"open_loop\" only (got \"{kind}\")")));
    }
    match kind {
        "open_loop" => {
            let spec: OpenLoopSpec = kind_spec(ctx, kind, table)?;
            Ok(ControllerConfig::OpenLoop(torque(ctx, spec.torque)?))
        }
        "adaptive_robust_fuzzy" | "slotine_li" => {
            let spec: CascadeSpec = kind_spec(ctx, kind, table)?;
            cascade(ctx, kind, spec)
        }
        "robust" => {
            let spec: RobustSpec = kind_spec(ctx, kind, table)?;
            robust(ctx, spec, actuation)
        }
        "fuzzy" => {
            let spec: FuzzyOnlySpec = kind_spec(ctx, kind, table)?;
            nominal(ctx, spec.nominal.as_ref())?;
            Ok(ControllerConfig::Fuzzy(fuzzy(ctx, spec.fuzzy.as_ref(), FuzzyBalanceConfig::default())?))
        }
        k if super::baselines::BASELINE_KINDS.contains(&k) => {
            super::baselines::controller(ctx, k, table, control_period)
        }
        other => Err(ctx.err("controller.kind", format!("`{other}` is not implemented"))),
    }
}

/// `[controller.nominal]`: the controller's belief, defaulting to the paper's robot (never to `[plant]`).
pub(super) fn nominal(ctx: &Context<'_>, spec: Option<&ParamsSpec>) -> Result<Params<f64>, ScenarioError> {
    let spec = spec.cloned().unwrap_or_default();
    if spec.actuation.is_some() {
        return Err(ctx.err("controller.nominal.actuation", "is a key of [plant] only"));
    }
    params(ctx, "controller.nominal", &spec)
}

fn gain(
    ctx: &Context<'_>,
    key: &str,
    spec: Option<GainSpec>,
    default: f64,
) -> Result<[f64; 2], ScenarioError> {
    let [a, b] = spec.map_or([default, default], GainSpec::diagonal);
    Ok([ctx.positive(key, Some(a), default)?, ctx.positive(key, Some(b), default)?])
}

pub(super) fn fuzzy(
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

fn adapt(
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

fn cascade(ctx: &Context<'_>, kind: &str, spec: CascadeSpec) -> Result<ControllerConfig, ScenarioError> {
    let nominal = nominal(ctx, spec.nominal.as_ref())?;
    let [lambda, _] = gain(ctx, "controller.lambda", spec.lambda, 20.0)?;
    let [k, _] = gain(ctx, "controller.k", spec.k, 20.0)?;
    let base = match ctx.choice("controller.scaling", spec.scaling.as_deref(), "paper", &["paper", "auto"])? {
        "auto" => CascadeConfig::auto(&nominal, lambda, k),
        _ => CascadeConfig::paper(lambda, k),
    };
    let theta_max = ctx.positive("controller.theta_max", spec.theta_max, base.theta_max)?;
    if theta_max >= core::f64::consts::FRAC_PI_2 {
        return Err(ctx.err("controller.theta_max", format!("must be in (0, pi/2) rad (got {theta_max})")));
    }
    let slotine = kind == "slotine_li";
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
    Ok(ControllerConfig::Cascade {
        config,
        nominal,
        kind: if slotine { "slotine_li" } else { "adaptive_robust_fuzzy" },
    })
}

fn robust(
    ctx: &Context<'_>,
    spec: RobustSpec,
    actuation: Actuation,
) -> Result<ControllerConfig, ScenarioError> {
    let nominal = nominal(ctx, spec.nominal.as_ref())?;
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
    let mode = match (actuation, combine) {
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
    Ok(ControllerConfig::Robust { config, nominal, fuzzy })
}

fn torque(ctx: &Context<'_>, spec: Option<TorqueSpec>) -> Result<TorqueSignal, ScenarioError> {
    let key = |f: &str| format!("controller.torque.{f}");
    Ok(match spec {
        None => TorqueSignal::Constant { value: 0.0 },
        Some(TorqueSpec::Constant { value }) => {
            TorqueSignal::Constant { value: ctx.finite(&key("value"), Some(value), 0.0)? }
        }
        Some(TorqueSpec::Sine { amplitude, omega, phase }) => TorqueSignal::Sine {
            amplitude: ctx.finite(&key("amplitude"), Some(amplitude), 0.0)?,
            omega: ctx.finite(&key("omega"), Some(omega), 0.0)?,
            phase: ctx.finite(&key("phase"), Some(phase), 0.0)?,
        },
        Some(TorqueSpec::File { path }) => {
            let p = match &ctx.dir {
                Some(d) => d.join(&path),
                None => PathBuf::from(&path),
            };
            let text = std::fs::read_to_string(&p)
                .map_err(|e| ctx.err(&key("path"), format!("cannot read `{}`: {e}", p.display())))?;
            parse_torque_csv(&text).map_err(|e| ctx.err(&key("path"), format!("`{}`: {e}", p.display())))?
        }
    })
}
