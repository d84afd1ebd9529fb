//! Range checks and defaults: [`ScenarioSpec`] into a [`Scenario`].

use super::Scenario;
use super::error::ScenarioError;
use super::locate::line_of;
use super::spec::{ParamsSpec, ScenarioSpec};
use crate::kinds::Registry;
use crate::kinds::common::quoted;
use crate::plant::Actuation;
use crate::simulate::SimConfig;
use std::path::PathBuf;
use twip_core::params::PARAM_NAMES;
use twip_core::validate::Range;
use twip_core::{Integrator, Params, Reference, ReferenceKind, State};

/// Largest number of integrator steps a scenario may ask for (guards against accidental hangs).
pub const MAX_STEPS: f64 = 1e8;
/// Largest number of control samples (rows of `trajectory.csv`) a scenario may ask for.
pub const MAX_SAMPLES: f64 = 1e7;

/// What validation knows besides the spec: where the scenario came from, for errors and paths.
pub(crate) struct Context<'a> {
    /// The file (or `<built-in ...>`), for errors.
    pub origin: &'a str,
    /// The text as read, to find a key's line.
    pub text: &'a str,
    /// The `--set` overrides applied, to blame a value on its argument.
    pub overrides: &'a [String],
    /// Where relative paths in the scenario resolve.
    pub dir: Option<PathBuf>,
    /// The controller kinds the scenario may name.
    pub registry: &'a Registry,
    /// What validation has to say about a valid scenario (see [`Scenario::notes`]).
    pub notes: std::cell::RefCell<Vec<String>>,
}

impl Context<'_> {
    /// Records a note about a valid but questionable setting (shown to the user, not an error).
    pub(crate) fn note(&self, message: impl Into<String>) {
        self.notes.borrow_mut().push(message.into());
    }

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

    /// `v` (or `default`), which must be in `range` (the core's description of the allowed
    /// values, the same one the core's configs check); the message says what is allowed.
    pub(crate) fn ranged(
        &self,
        key: &str,
        v: Option<f64>,
        default: f64,
        range: Range,
    ) -> Result<f64, ScenarioError> {
        let v = v.unwrap_or(default);
        if range.contains(v) {
            return Ok(v);
        }
        let allowed = match (range.lo, range.hi) {
            (None, None) => "a finite number".to_string(),
            (Some(lo), None) if lo.inclusive => format!("a finite number, {lo} or greater"),
            (Some(_), None) | (None, Some(_)) => format!("a finite number {range}"),
            (Some(_), Some(_)) => range.to_string(),
        };
        Err(self.err(key, format!("must be {allowed} (got {v})")))
    }

    pub(crate) fn finite(&self, key: &str, v: Option<f64>, default: f64) -> Result<f64, ScenarioError> {
        self.ranged(key, v, default, Range::FINITE)
    }

    pub(crate) fn nonnegative(&self, key: &str, v: Option<f64>, default: f64) -> Result<f64, ScenarioError> {
        self.ranged(key, v, default, Range::NONNEGATIVE)
    }

    pub(crate) fn positive(&self, key: &str, v: Option<f64>, default: f64) -> Result<f64, ScenarioError> {
        self.ranged(key, v, default, Range::POSITIVE)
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

/// Validates physical parameters under `section` (`plant` or `controller.nominal`).
pub(crate) fn params(ctx: &Context<'_>, section: &str, p: &ParamsSpec) -> Result<Params<f64>, ScenarioError> {
    let defaults = Params::<f64>::paper().to_array();
    let given = p.values();
    let mut v = [0.0; 7];
    for (j, name) in PARAM_NAMES.iter().enumerate() {
        v[j] = ctx.positive(&format!("{section}.{name}"), given[j], defaults[j])?;
    }
    Ok(Params::from_array(v))
}

pub(super) fn validate(
    ctx: &Context<'_>,
    spec: ScenarioSpec,
    source: super::Source,
) -> Result<Scenario, ScenarioError> {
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
    if ratio < 1.0 - 1e-9 {
        return Err(ctx.err(
            "simulation.control_period",
            format!(
                "is smaller than simulation.dt (control_period = {control_period} s < dt = {dt} s); the plant advances in steps of dt between control samples, so control_period must be dt or a whole multiple of it: lower dt or raise control_period"
            ),
        ));
    }
    if (ratio - ratio.round()).abs() > 1e-6 * ratio {
        return Err(ctx.err(
            "simulation.control_period",
            format!(
                "must be a whole multiple of simulation.dt (control_period = {control_period} s is {ratio:.4} × dt = {dt} s)"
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
    if spec.plant.from.is_some() {
        return Err(ctx.err("plant.from", "is a key of [controller.nominal] only"));
    }
    let mut controller_table = spec.controller.clone().unwrap_or_default();
    // `[controller.heading]` is the spatial model's second controller, not the kind's key.
    let heading_table = match controller_table.remove("heading") {
        None => None,
        Some(toml::Value::Table(t)) => Some(t),
        Some(other) => {
            return Err(ctx.err(
                "controller.heading",
                format!("must be a table `[controller.heading]` with `kind` and its gains (got {other})"),
            ));
        }
    };
    let nominal_spec = match controller_table.get("nominal") {
        Some(v) => Some(
            v.clone().try_into::<ParamsSpec>().map_err(|e| ctx.err("controller.nominal", e.to_string()))?,
        ),
        None => None,
    };
    let controller =
        crate::kinds::validate(ctx, ctx.registry, controller_table, actuation, sim.control_period, params)?;
    let spatial = super::spatial::spatial(
        ctx,
        &spec,
        &params,
        heading_table,
        &controller,
        nominal_spec.as_ref(),
        &effects.events,
    )?;
    let seed = match spec.seed {
        None => 0,
        Some(v) if v >= 0 => v as u64,
        Some(v) => return Err(ctx.err("seed", format!("must be a non-negative integer (got {v})"))),
    };
    let around = super::excitation::Around {
        sim: &sim,
        seed,
        spatial: spatial.is_some(),
        fully_actuated: actuation == Actuation::FullyActuated,
        open_loop: controller.open_loop_signal().is_some(),
    };
    let excitation = super::excitation::excitation(ctx, spec.excitation.as_ref(), &around)?;
    let name = spec.name.unwrap_or_else(|| ctx.origin.to_string());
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
        spatial,
        excitation,
        seed,
        noise_stream: 0,
        notes: ctx.notes.take(),
        source,
    })
}
