//! Validation of `[excitation]`: the window, the PRBS, the multisine and the moves.

use super::error::ScenarioError;
use super::spec::{ExcitationSpec, MovesSpec, MultisineSpec, PrbsSpec};
use super::validate::Context;
use crate::excitation::{
    self, DEFAULT_ORDER, Excitation, MAX_ORDER, MIN_ORDER, Moves, Multisine, Prbs, Spacing,
};
use crate::simulate::SimConfig;
use twip_core::validate::Range;

/// What else in the scenario an excitation depends on.
pub(super) struct Around<'a> {
    /// Timing (the control period, the run's end).
    pub sim: &'a SimConfig,
    /// The scenario's seed (the default of `excitation.seed`).
    pub seed: u64,
    /// `[plant] model = "spatial"`.
    pub spatial: bool,
    /// `[plant] actuation = "fully_actuated"`.
    pub fully_actuated: bool,
    /// The controller applies its own torque signal (`kind = "open_loop"`).
    pub open_loop: bool,
}

/// Validates `[excitation]` (`None` when the scenario has none).
pub(super) fn excitation(
    ctx: &Context<'_>,
    spec: Option<&ExcitationSpec>,
    around: &Around<'_>,
) -> Result<Option<Excitation>, ScenarioError> {
    let Some(e) = spec else { return Ok(None) };
    if around.spatial {
        return Err(ctx.err(
            "excitation",
            "is for the planar model only: remove [excitation] or use `model = \"planar\"` in [plant]",
        ));
    }
    if around.fully_actuated {
        return Err(ctx.err("excitation", "the fully actuated twin takes no [excitation]"));
    }
    if around.open_loop {
        return Err(ctx.err(
            "excitation",
            "needs a closed-loop controller (`kind = \"open_loop\"` applies its own torque signal; add the excitation to that signal instead)",
        ));
    }
    if e.prbs.is_none() && e.multisine.is_none() && e.moves.is_none() {
        return Err(ctx.err(
            "excitation",
            "has no signal: add [excitation.prbs], [excitation.multisine] or [excitation.moves] (each with its `amplitude`)",
        ));
    }
    let sim = around.sim;
    let start = ctx.nonnegative("excitation.start", e.start, excitation::DEFAULT_START)?;
    let end = ctx.positive("excitation.end", e.end, sim.duration)?;
    if !(end > start) {
        let what = if e.end.is_some() { "excitation.end" } else { "the run's end (simulation.duration)" };
        return Err(ctx.err(
            if e.end.is_some() { "excitation.end" } else { "excitation.start" },
            format!("the excitation must start before it ends: start = {start} s, {what} = {end} s"),
        ));
    }
    let seed = match e.seed {
        None => around.seed,
        Some(v) if v >= 0 => v as u64,
        Some(v) => {
            return Err(ctx.err("excitation.seed", format!("must be a non-negative integer (got {v})")));
        }
    };
    Ok(Some(Excitation {
        start,
        end,
        seed,
        prbs: e.prbs.as_ref().map(|p| prbs(ctx, p, sim.control_period)).transpose()?,
        multisine: e.multisine.as_ref().map(|m| multisine(ctx, m, sim.control_period)).transpose()?,
        moves: e.moves.as_ref().map(|m| moves(ctx, m)).transpose()?,
    }))
}

/// The required `amplitude` of a signal's table, 0 or greater.
fn amplitude(ctx: &Context<'_>, key: &str, v: Option<f64>, what: &str) -> Result<f64, ScenarioError> {
    match v {
        None => Err(ctx.err(key, format!("is required: {what}, a finite number, 0 or greater"))),
        Some(_) => ctx.nonnegative(key, v, 0.0),
    }
}

/// A whole number in `lo..=hi` (or `default`).
fn whole(
    ctx: &Context<'_>,
    key: &str,
    v: Option<i64>,
    default: u32,
    lo: u32,
    hi: u32,
) -> Result<u32, ScenarioError> {
    let v = v.unwrap_or(i64::from(default));
    match u32::try_from(v) {
        Ok(n) if (lo..=hi).contains(&n) => Ok(n),
        _ => Err(ctx.err(key, format!("must be a whole number in {lo}..={hi} (got {v})"))),
    }
}

fn prbs(ctx: &Context<'_>, p: &PrbsSpec, cp: f64) -> Result<Prbs, ScenarioError> {
    let amplitude =
        amplitude(ctx, "excitation.prbs.amplitude", p.amplitude, "the torque's ±amplitude [N·m]")?;
    let default_hold = f64::from(excitation::DEFAULT_HOLD_PERIODS) * cp;
    let hold = ctx.positive("excitation.prbs.hold", p.hold, default_hold)?;
    let periods = hold / cp;
    if periods < 1.0 - 1e-9 || (periods - periods.round()).abs() > 1e-6 * periods {
        return Err(ctx.err(
            "excitation.prbs.hold",
            format!(
                "must be a whole number of control periods (hold = {hold} s is {periods:.4} × control_period = {cp} s)"
            ),
        ));
    }
    let order = whole(ctx, "excitation.prbs.order", p.order, DEFAULT_ORDER, MIN_ORDER, MAX_ORDER)?;
    Ok(Prbs { amplitude, hold, order })
}

fn multisine(ctx: &Context<'_>, m: &MultisineSpec, cp: f64) -> Result<Multisine, ScenarioError> {
    let amplitude =
        amplitude(ctx, "excitation.multisine.amplitude", m.amplitude, "the peak of the sum [N·m]")?;
    let count = whole(ctx, "excitation.multisine.count", m.count, excitation::DEFAULT_COUNT, 1, 1000)?;
    let f_min = ctx.positive("excitation.multisine.f_min", m.f_min, excitation::DEFAULT_F_MIN)?;
    let nyquist = 0.5 / cp;
    let f_max = ctx
        .ranged("excitation.multisine.f_max", m.f_max, excitation::DEFAULT_F_MAX, Range::open(0.0, nyquist))
        .map_err(|mut e| {
            e.message
                .push_str(&format!(" (below the Nyquist frequency 1 / (2 control_period) = {nyquist} Hz)"));
            e
        })?;
    let room = Multisine::max_count(f_min, f_max);
    if room == 0 {
        return Err(ctx.err(
            "excitation.multisine.f_max",
            format!("must be f_min = {f_min} Hz or above (got {f_max})"),
        ));
    }
    if count > room {
        return Err(ctx.err(
            "excitation.multisine.count",
            format!(
                "must be at most {room}: the lines are whole multiples of f_min = {f_min} Hz up to f_max = {f_max} Hz (so that the multisine repeats every 1 / f_min = {} s); got {count}",
                1.0 / f_min
            ),
        ));
    }
    let spacing =
        match ctx.choice("excitation.multisine.spacing", m.spacing.as_deref(), "log", &["log", "linear"])? {
            "linear" => Spacing::Linear,
            _ => Spacing::Log,
        };
    Ok(Multisine { amplitude, f_min, f_max, count, spacing })
}

fn moves(ctx: &Context<'_>, m: &MovesSpec) -> Result<Moves, ScenarioError> {
    let amplitude = amplitude(
        ctx,
        "excitation.moves.amplitude",
        m.amplitude,
        "how far the setpoint moves either side of the reference [m]",
    )?;
    let period = ctx.positive("excitation.moves.period", m.period, excitation::DEFAULT_MOVES_PERIOD)?;
    let transition = ctx
        .ranged(
            "excitation.moves.transition",
            m.transition,
            excitation::DEFAULT_TRANSITION_SHARE * period,
            Range { lo: Range::POSITIVE.lo, hi: Range::closed(0.0, 0.5 * period).hi },
        )
        .map_err(|mut e| {
            e.message.push_str(" (at most half the period: one move ends before the next begins)");
            e
        })?;
    Ok(Moves { amplitude, period, transition })
}
