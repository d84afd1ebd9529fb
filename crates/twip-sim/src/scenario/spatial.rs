//! Validation of the spatial robot's keys: `[plant] model = "spatial"` and its four parameters,
//! `[initial]`'s pose, `[controller.heading]`, `[heading]` and `[path]` (docs/TURNING.md).

use super::error::ScenarioError;
use super::spec::{HeadingSpec, InitialSpec, ParamsSpec, PathSpec, ScenarioSpec};
use super::validate::Context;
use crate::effects::Event;
use crate::kinds::ControllerConfig;
use crate::kinds::common::quoted;
use crate::spatial::{
    HEADING_REFERENCE_KINDS, HeadingChoice, HeadingReference, PATH_KINDS, PathScenario, PathShape,
    SpatialEvent, SpatialScenario,
};
use std::path::PathBuf;
use twip_core::Params;
use twip_core::spatial::{SPATIAL_PARAM_NAMES, SpatialParams, SpatialState};
use twip_core::validate::Field;

/// The values of `[plant] model`.
pub const PLANT_MODELS: [&str; 2] = ["planar", "spatial"];

/// The spatial defaults for a robot of planar parameters `p`: the paper's robot's
/// (docs/TURNING.md) for the paper's robot; for another robot the paper's proportions: the track
/// as wide relative to the centre-of-mass height (`d = 1.07 l`), the roll inertia equal to the
/// pitch inertia, the yaw inertia the paper's fraction of it (`0.149 J_p`), thin-disc wheels
/// (`J_d = J_w / 2`). A guess, not a measurement: validation notes it when it is used.
#[must_use]
pub fn spatial_defaults(p: &Params<f64>) -> [f64; 4] {
    let paper = SpatialParams::<f64>::paper();
    if *p == Params::paper() {
        return paper.spatial_array();
    }
    let pp = paper.planar;
    [
        paper.track_width / pp.com_distance * p.com_distance,
        p.body_inertia,
        paper.body_yaw_inertia / pp.body_inertia * p.body_inertia,
        0.5 * p.wheel_inertia,
    ]
}

/// The spatial parameters of a `[plant]`-like table whose planar values are `planar`.
fn spatial_params(
    ctx: &Context<'_>,
    section: &str,
    spec: &ParamsSpec,
    planar: Params<f64>,
    defaults: [f64; 4],
) -> Result<SpatialParams<f64>, ScenarioError> {
    let given = spec.spatial_values();
    let mut v = [0.0; 4];
    for (j, name) in SPATIAL_PARAM_NAMES.iter().enumerate() {
        v[j] = ctx.positive(&format!("{section}.{name}"), given[j], defaults[j])?;
    }
    Ok(SpatialParams::with_defaults(planar, v))
}

/// Validates the spatial keys. `None` for a planar scenario (and an error naming the first
/// spatial key a planar scenario gives).
pub(super) fn spatial(
    ctx: &Context<'_>,
    spec: &ScenarioSpec,
    params: &Params<f64>,
    heading_table: Option<toml::Table>,
    controller: &ControllerConfig,
    nominal: Option<&ParamsSpec>,
    events: &[Event],
) -> Result<Option<SpatialScenario>, ScenarioError> {
    let (belief, open_loop) = (controller.nominal(), controller.open_loop_signal().is_some());
    let model = ctx.choice("plant.model", spec.plant.model.as_deref(), "planar", &PLANT_MODELS)?;
    if model == "planar" {
        if controller.open_loop_wheels().is_some() {
            return Err(ctx.err(
                "controller.torque_left",
                "needs the spatial model: add `model = \"spatial\"` to [plant] (a planar robot has one torque)",
            ));
        }
        reject_spatial_keys(ctx, spec, heading_table.is_some(), nominal)?;
        return Ok(None);
    }
    if spec.plant.actuation.as_deref() == Some("fully_actuated") {
        return Err(ctx.err("plant.model", "the spatial model has no fully actuated twin (plant.actuation)"));
    }
    let defaults = spatial_defaults(params);
    let truth = spatial_params(ctx, "plant", &spec.plant, *params, defaults)?;
    let missing: Vec<&str> = SPATIAL_PARAM_NAMES
        .iter()
        .zip(spec.plant.spatial_values())
        .filter_map(|(n, v)| v.is_none().then_some(*n))
        .collect();
    if *params != Params::paper() && !missing.is_empty() {
        ctx.note(format!(
            "[plant] gives no {}: scaled from the paper's robot (docs/TURNING.md, \"Parameters\"); measure them for your robot",
            missing.join(", ")
        ));
    }
    let initial = initial(ctx, &spec.initial)?;
    let belief_planar = belief.copied().unwrap_or(*params);
    let nominal_spec = nominal.cloned().unwrap_or_default();
    let base = match nominal_spec.from.as_deref() {
        Some("paper") => SpatialParams::<f64>::paper().spatial_array(),
        _ => truth.spatial_array(),
    };
    let belief = spatial_params(ctx, "controller.nominal", &nominal_spec, belief_planar, base)?;
    let heading = heading(ctx, heading_table, &belief, open_loop)?;
    let heading_reference = heading_reference(ctx, spec.heading.as_ref())?;
    let path = spec.path.as_ref().map(|p| path(ctx, p)).transpose()?;
    if path.is_some() && spec.heading.is_some() {
        return Err(ctx.err("heading", "a [path] steers the heading; give [heading] or [path], not both"));
    }
    let mut spatial_events = Vec::with_capacity(events.len());
    let mut prev = truth;
    for (i, (e, ev)) in events.iter().zip(&spec.event).enumerate() {
        let p = spatial_params(ctx, &format!("event[{i}].plant"), &ev.plant, e.params, prev.spatial_array())?;
        spatial_events.push(SpatialEvent { time: e.time, params: p });
        prev = p;
    }
    Ok(Some(SpatialScenario {
        params: truth,
        belief,
        initial,
        heading,
        heading_reference,
        path,
        events: spatial_events,
    }))
}

/// A planar scenario may not give a spatial key: the error names the first one and says how to
/// turn the spatial model on.
fn reject_spatial_keys(
    ctx: &Context<'_>,
    spec: &ScenarioSpec,
    heading_controller: bool,
    nominal: Option<&ParamsSpec>,
) -> Result<(), ScenarioError> {
    let need = "needs the spatial model: add `model = \"spatial\"` to [plant]";
    for (name, v) in SPATIAL_PARAM_NAMES.iter().zip(spec.plant.spatial_values()) {
        if v.is_some() {
            return Err(ctx.err(&format!("plant.{name}"), need));
        }
    }
    if let Some(n) = nominal {
        for (name, v) in SPATIAL_PARAM_NAMES.iter().zip(n.spatial_values()) {
            if v.is_some() {
                return Err(ctx.err(&format!("controller.nominal.{name}"), need));
            }
        }
    }
    let i = &spec.initial;
    for (name, v) in [("X", i.px), ("Y", i.py), ("psi", i.psi), ("psi_dot", i.psi_dot)] {
        if v.is_some() {
            return Err(ctx.err(&format!("initial.{name}"), need));
        }
    }
    if heading_controller {
        return Err(ctx.err("controller.heading", need));
    }
    if spec.heading.is_some() {
        return Err(ctx.err("heading", need));
    }
    if spec.path.is_some() {
        return Err(ctx.err("path", need));
    }
    for (i, e) in spec.event.iter().enumerate() {
        for (name, v) in SPATIAL_PARAM_NAMES.iter().zip(e.plant.spatial_values()) {
            if v.is_some() {
                return Err(ctx.err(&format!("event[{i}].plant.{name}"), need));
            }
        }
    }
    Ok(())
}

/// `[initial]` of a spatial run: the planar values and the pose.
fn initial(ctx: &Context<'_>, i: &InitialSpec) -> Result<SpatialState<f64>, ScenarioError> {
    Ok(SpatialState {
        px: ctx.finite("initial.X", i.px, 0.0)?,
        py: ctx.finite("initial.Y", i.py, 0.0)?,
        psi: ctx.finite("initial.psi", i.psi, 0.0)?,
        x: ctx.finite("initial.x", i.x, 0.0)?,
        theta: ctx.finite("initial.theta", i.theta, 0.0)?,
        x_dot: ctx.finite("initial.x_dot", i.x_dot, 0.0)?,
        theta_dot: ctx.finite("initial.theta_dot", i.theta_dot, 0.0)?,
        psi_dot: ctx.finite("initial.psi_dot", i.psi_dot, 0.0)?,
    })
}

/// `[heading]`.
fn heading_reference(ctx: &Context<'_>, h: Option<&HeadingSpec>) -> Result<HeadingReference, ScenarioError> {
    let Some(h) = h else { return Ok(HeadingReference::Hold) };
    let kind = ctx.choice("heading.kind", h.kind.as_deref(), "hold", &HEADING_REFERENCE_KINDS)?;
    let only = |key: &str, v: Option<f64>, kinds: &str| match v {
        Some(_) => Err(ctx.err(&format!("heading.{key}"), format!("is a key of kind {kinds} only"))),
        None => Ok(()),
    };
    let start = ctx.nonnegative("heading.start", h.start, 0.0)?;
    Ok(match kind {
        "turn" => {
            only("rate", h.rate, "\"spin\"")?;
            only("ramp", h.ramp, "\"spin\"")?;
            HeadingReference::Turn {
                start,
                angle: ctx.finite("heading.angle", h.angle, core::f64::consts::FRAC_PI_2)?,
                duration: ctx.positive("heading.duration", h.duration, 2.0)?,
            }
        }
        "spin" => {
            only("angle", h.angle, "\"turn\"")?;
            only("duration", h.duration, "\"turn\"")?;
            HeadingReference::Spin {
                start,
                rate: ctx.finite("heading.rate", h.rate, 1.0)?,
                ramp: ctx.positive("heading.ramp", h.ramp, 1.0)?,
            }
        }
        _ => {
            for (k, v) in [
                ("angle", h.angle),
                ("rate", h.rate),
                ("start", h.start),
                ("duration", h.duration),
                ("ramp", h.ramp),
            ] {
                only(k, v, "\"turn\" or \"spin\"")?;
            }
            HeadingReference::Hold
        }
    })
}

/// Reads a path file: CSV with a header naming columns `X` and `Y` (any order, others ignored).
fn path_file(ctx: &Context<'_>, key: &str, file: &str) -> Result<Vec<[f64; 2]>, ScenarioError> {
    let p = match &ctx.dir {
        Some(d) => d.join(file),
        None => PathBuf::from(file),
    };
    let text = std::fs::read_to_string(&p)
        .map_err(|e| ctx.err(key, format!("cannot read `{}`: {e}", p.display())))?;
    let bad = |line: usize, what: String| ctx.err(key, format!("`{}` line {line}: {what}", p.display()));
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else { return Err(bad(1, "is empty".into())) };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let col = |n: &str| names.iter().position(|c| *c == n);
    let (Some(ix), Some(iy)) = (col("X"), col("Y")) else {
        return Err(bad(1, format!("the header must name columns X and Y (got `{header}`)")));
    };
    let mut points = Vec::new();
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let num = |j: usize, n: &str| -> Result<f64, ScenarioError> {
            let c = cells.get(j).ok_or_else(|| bad(i + 1, format!("has no {n} value")))?;
            c.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(i + 1, format!("{n} = `{c}` is not a finite number")))
        };
        points.push([num(ix, "X")?, num(iy, "Y")?]);
    }
    Ok(points)
}

/// The default heading law: the paper's adaptive-robust law on the yaw row.
pub const DEFAULT_HEADING_KIND: &str = "adaptive_robust";

/// Reads the number at `field`'s name in `table` (removing it), `default` when absent, checked
/// against the field's range; the error names `controller.heading.<name>`.
fn take(
    ctx: &Context<'_>,
    table: &mut toml::Table,
    field: Field,
    default: f64,
) -> Result<f64, ScenarioError> {
    let key = format!("controller.heading.{}", field.name);
    let v = match table.remove(field.name) {
        None => None,
        Some(toml::Value::Float(f)) => Some(f),
        Some(toml::Value::Integer(i)) => Some(i as f64),
        Some(other) => return Err(ctx.err(&key, format!("must be a number (got {other})"))),
    };
    ctx.ranged(&key, v, default, field.range)
}

/// `[controller.heading]`: the kind (default [`DEFAULT_HEADING_KIND`]) and its gains, whose
/// defaults are the paper robot's carried over to the belief (`for_belief` of each config).
fn heading(
    ctx: &Context<'_>,
    table: Option<toml::Table>,
    belief: &SpatialParams<f64>,
    open_loop: bool,
) -> Result<HeadingChoice, ScenarioError> {
    use twip_core::control::heading::{
        HEADING_KINDS, HeadingKind, HeadingLaw, HeadingLqr, HeadingLqrConfig, HeadingPd, HeadingPdConfig,
        HeadingRobust, HeadingRobustConfig, fields as hf,
    };
    use twip_core::control::spong::fields as sf;
    if open_loop {
        if table.is_some() {
            return Err(ctx.err("controller.heading", "an open-loop run has no heading controller"));
        }
        return Ok(HeadingChoice { kind: "none", law: None });
    }
    let mut table = table.unwrap_or_default();
    let names: Vec<&str> = HEADING_KINDS.iter().map(|k| k.name).collect();
    let kind_name = match table.remove("kind") {
        None => None,
        Some(toml::Value::String(s)) => Some(s),
        Some(other) => {
            return Err(ctx.err("controller.heading.kind", format!("must be a string (got {other})")));
        }
    };
    let name = ctx.choice("controller.heading.kind", kind_name.as_deref(), DEFAULT_HEADING_KIND, &names)?;
    let kind = HeadingKind::from_name(name).unwrap_or_default();
    let design =
        |e: twip_core::ParamError| ctx.err(&format!("controller.heading.{}", e.field()), e.to_string());
    let (law, allowed): (HeadingLaw<f64>, &[&str]) = match kind {
        HeadingKind::Pd => {
            let d = HeadingPdConfig::for_belief(*belief);
            let c = HeadingPdConfig {
                omega_n: take(ctx, &mut table, hf::OMEGA_N, d.omega_n)?,
                zeta: take(ctx, &mut table, hf::ZETA, d.zeta)?,
                ..d
            };
            (HeadingPd::try_new(c).map_err(design)?.into(), &["omega_n", "zeta"])
        }
        HeadingKind::Lqr => {
            let d = HeadingLqrConfig::for_belief(*belief);
            let c = HeadingLqrConfig {
                q_psi: take(ctx, &mut table, hf::Q_PSI, d.q_psi)?,
                q_psi_dot: take(ctx, &mut table, hf::Q_PSI_DOT, d.q_psi_dot)?,
                r: take(ctx, &mut table, hf::R, d.r)?,
                ..d
            };
            (HeadingLqr::try_new(c).map_err(design)?.into(), &["q_psi", "q_psi_dot", "r"])
        }
        HeadingKind::AdaptiveRobust => {
            let d = HeadingRobustConfig::for_belief(*belief);
            let mut bound = d.bound;
            bound.gamma = take(ctx, &mut table, sf::GAMMA, bound.gamma)?;
            bound.leak = take(ctx, &mut table, sf::LEAK, bound.leak)?;
            bound.rho0 = take(ctx, &mut table, sf::RHO0, bound.rho0)?;
            bound.rho_max = take(ctx, &mut table, sf::RHO_MAX, bound.rho_max)?;
            if !bound.rho_max_range().contains(bound.rho_max) {
                return Err(ctx.err(
                    "controller.heading.rho_max",
                    format!("must be rho0 = {} or greater (got {})", bound.rho0, bound.rho_max),
                ));
            }
            let c = HeadingRobustConfig {
                lambda: take(ctx, &mut table, hf::LAMBDA, d.lambda)?,
                k: take(ctx, &mut table, hf::K, d.k)?,
                eps: take(ctx, &mut table, hf::EPS, d.eps)?,
                bound,
                ..d
            };
            (
                HeadingRobust::try_new(c).map_err(design)?.into(),
                &["lambda", "k", "eps", "gamma", "leak", "rho0", "rho_max"],
            )
        }
    };
    if let Some(key) = table.keys().next() {
        return Err(ctx.err(
            &format!("controller.heading.{key}"),
            format!("is not a key of heading kind `{name}`; allowed: kind, {}", allowed.join(", ")),
        ));
    }
    let kind = HEADING_KINDS.iter().find(|k| k.kind == kind).map_or(DEFAULT_HEADING_KIND, |k| k.name);
    Ok(HeadingChoice { kind, law: Some(law) })
}

/// `[path]`: the shape of its kind (the keys of other kinds are refused) and the follower's
/// settings (defaults: [`FollowerConfig::paper`]).
fn path(ctx: &Context<'_>, p: &PathSpec) -> Result<PathScenario, ScenarioError> {
    use twip_core::path::{FollowerConfig, PathFollower, fields as pf};
    let Some(kind_given) = p.kind.as_deref() else {
        return Err(ctx.err("path.kind", format!("is required; allowed: {}", quoted(&PATH_KINDS))));
    };
    let kind = ctx.choice("path.kind", Some(kind_given), "line", &PATH_KINDS)?;
    let kind: &'static str = PATH_KINDS.iter().find(|k| **k == kind).copied().unwrap_or("line");
    let keys: [(&str, bool, &[&str]); 8] = [
        ("start", p.start.is_some(), &["line", "circle", "figure_eight"]),
        ("heading", p.heading.is_some(), &["line", "circle", "figure_eight"]),
        ("length", p.length.is_some(), &["line"]),
        ("radius", p.radius.is_some(), &["circle", "figure_eight"]),
        ("turns", p.turns.is_some(), &["circle"]),
        ("direction", p.direction.is_some(), &["circle"]),
        ("points", p.points.is_some(), &["waypoints"]),
        ("file", p.file.is_some(), &["file"]),
    ];
    for (key, given, kinds) in keys {
        if given && !kinds.contains(&kind) {
            return Err(ctx.err(
                &format!("path.{key}"),
                format!("is not a key of path kind `{kind}` (it is one of {})", quoted(kinds)),
            ));
        }
    }
    let start = match p.start {
        Some([x, y]) => [ctx.finite("path.start", Some(x), 0.0)?, ctx.finite("path.start", Some(y), 0.0)?],
        None => [0.0, 0.0],
    };
    let heading = ctx.ranged("path.heading", p.heading, 0.0, pf::HEADING.range)?;
    let shape = match kind {
        "line" => PathShape::Line {
            start,
            heading,
            length: ctx.ranged("path.length", p.length, 10.0, pf::LENGTH.range)?,
        },
        "circle" => {
            let radius = ctx.ranged("path.radius", p.radius, 1.0, pf::RADIUS.range)?;
            let turns = ctx.ranged("path.turns", p.turns, 1.0, pf::TURNS.range)?;
            let ccw = ctx.choice("path.direction", p.direction.as_deref(), "ccw", &["ccw", "cw"])? == "ccw";
            PathShape::circle_from_start(start, heading, radius, turns, ccw)
        }
        "figure_eight" => PathShape::FigureEight {
            center: start,
            radius: ctx.ranged("path.radius", p.radius, 1.0, pf::RADIUS.range)?,
            heading,
        },
        "waypoints" => {
            let Some(points) = &p.points else {
                return Err(
                    ctx.err("path.points", "is required for path kind `waypoints`: [[X, Y], ...] in metres")
                );
            };
            for (i, q) in points.iter().enumerate() {
                if !q.iter().all(|v| v.is_finite()) {
                    return Err(ctx.err("path.points", format!("point {i} = {q:?} is not finite")));
                }
            }
            PathShape::Points(points.clone())
        }
        _ => {
            let Some(file) = &p.file else {
                return Err(ctx.err("path.file", "is required for path kind `file`: a CSV with columns X,Y"));
            };
            PathShape::Points(path_file(ctx, "path.file", file)?)
        }
    };
    let d = FollowerConfig::<f64>::paper();
    let follower = FollowerConfig {
        speed: ctx.ranged("path.speed", p.speed, d.speed, pf::SPEED.range)?,
        max_accel: ctx.ranged("path.max_accel", p.max_accel, d.max_accel, pf::MAX_ACCEL.range)?,
        max_lateral_accel: ctx.ranged(
            "path.max_lateral_accel",
            p.max_lateral_accel,
            d.max_lateral_accel,
            pf::MAX_LATERAL_ACCEL.range,
        )?,
        max_yaw_rate: ctx.ranged(
            "path.max_yaw_rate",
            p.max_yaw_rate,
            d.max_yaw_rate,
            pf::MAX_YAW_RATE.range,
        )?,
        lookahead: ctx.ranged("path.lookahead", p.lookahead, d.lookahead, pf::LOOKAHEAD.range)?,
        heading_bandwidth: ctx.ranged(
            "path.heading_bandwidth",
            p.heading_bandwidth,
            d.heading_bandwidth,
            pf::HEADING_BANDWIDTH.range,
        )?,
        window: ctx.ranged("path.window", p.window, d.window, pf::WINDOW.range)?,
        corner_radius: ctx.ranged(
            "path.corner_radius",
            p.corner_radius,
            d.corner_radius,
            pf::CORNER_RADIUS.range,
        )?,
    };
    // The shape's own checks (a polyline's points, segments and corners), named by the core.
    let key = if matches!(shape, PathShape::Points(_)) {
        if kind == "file" { "path.file" } else { "path.points" }
    } else {
        "path"
    };
    PathFollower::try_new(follower, shape.path()).map_err(|e| ctx.err(key, format!("{}: {e}", e.field())))?;
    Ok(PathScenario { kind, shape, follower })
}
