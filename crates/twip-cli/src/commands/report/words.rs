//! The report's words: HTML escaping, numbers for display, and metric keys (`settling_time`,
//! `rms_tau.p95`) as names in words with their units.

use serde_json::Value;

/// Escapes text for HTML content and attribute values.
#[must_use]
pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            c => o.push(c),
        }
    }
    o
}

/// A number for a table: integers as integers, others with six significant digits.
#[must_use]
pub fn number(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == v.trunc() && v.abs() < 1e15 {
        return format!("{v:.0}");
    }
    let a = v.abs();
    if (1e-3..1e6).contains(&a) {
        let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.decimals$}");
        let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
        if s == "-0" { "0".into() } else { s }
    } else {
        format!("{v:.4e}")
    }
}

pub(super) fn cell(v: &Value) -> String {
    match v {
        Value::Null => "—".into(),
        Value::Bool(b) => (if *b { "yes" } else { "no" }).into(),
        Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), number),
        Value::String(s) => escape(s),
        other => escape(&other.to_string()),
    }
}

/// Units of the known summary keys (a sweep's `metrics.<metric>.<statistic>` has its metric's).
pub(super) fn unit(key: &str) -> &'static str {
    if let Some(rest) = key.strip_prefix("metrics.") {
        return match rest.rsplit_once('.') {
            Some((_, "n")) | None => "",
            Some((metric, _)) => unit(metric),
        };
    }
    match key {
        "fall_time" | "duration" | "settling_time" | "time_to_upright" => "s",
        "target" | "overshoot" | "final_position_error" | "final_state.x" => "m",
        "max_abs_theta" | "final_state.theta" => "rad",
        "final_state.x_dot" => "m/s",
        "final_state.theta_dot" => "rad/s",
        "peak_abs_tau" | "rms_tau" => "N·m",
        "control_energy" => "N²·m²·s",
        _ => "",
    }
}

/// The words for one part of a JSON key (`None`: not a name twip writes).
fn word(part: &str) -> Option<&'static str> {
    Some(match part {
        "rank" => "rank",
        "controller" => "controller",
        "fell" => "fell",
        "fall_time" => "fall time",
        "duration" => "simulated time",
        "target" => "position target",
        "settling_time" => "settling time (1 cm band)",
        "overshoot" => "overshoot",
        "final_position_error" => "final position error",
        "max_abs_theta" => "max |θ|",
        "peak_abs_tau" => "peak |τ|",
        "rms_tau" => "RMS τ",
        "control_energy" => "control energy ∫τ² dt",
        "time_to_upright" => "time to upright (|θ| < 0.05 rad)",
        "steps" => "integrator steps",
        "final_state" => "final",
        "x" => "x",
        "theta" => "θ",
        "x_dot" => "dx/dt",
        "theta_dot" => "dθ/dt",
        "run" => "run",
        "seed" => "seed",
        "success" => "success",
        "error" => "error",
        "runs" => "runs",
        "vary" => "varied",
        "shard" => "shard",
        "index" => "index",
        "count" => "count",
        "run_range" => "run range",
        "rows" => "rows",
        "successes" => "successes",
        "not_settled" => "not settled",
        "errors" => "errors",
        "success_definition" => "success means",
        "success_rate" => "success rate",
        "success_interval_95" => "success rate, 95 % interval",
        "interval_method" => "interval method",
        "scenario_hash" => "scenario hash",
        "theta0" => "initial tilts θ0",
        "theta_dot0" => "initial tilt rates dθ/dt(0)",
        "hold" => "held upright for",
        "upright_angle" => "upright angle",
        "recovered_definition" => "recovered means",
        "controllers" => "per controller",
        "cells" => "cells",
        "recovered" => "recovered",
        "fraction_recovered" => "fraction recovered",
        "not_upright" => "not upright",
        _ => return None,
    })
}

/// A statistic of a sweep's metric, in words.
fn statistic(part: &str) -> Option<&'static str> {
    Some(match part {
        "n" => "runs with a value",
        "min" => "min",
        "p5" => "5th percentile",
        "p25" => "25th percentile",
        "p50" => "median",
        "p75" => "75th percentile",
        "p95" => "95th percentile",
        "max" => "max",
        "mean" => "mean",
        _ => return None,
    })
}

/// A (flattened) JSON key or CSV column in words, as HTML: `settling_time` is "settling time (1 cm
/// band)", `final_state.theta` "final θ", `metrics.rms_tau.p95` "RMS τ, 95th percentile". A key
/// twip does not name (a varied scenario key such as `plant.body_mass`) stays as written, in code.
#[must_use]
pub fn label(key: &str) -> String {
    let parts: Vec<&str> = key.split('.').collect();
    let words = match parts.as_slice() {
        ["metrics", m, st] => word(m).zip(statistic(st)).map(|(m, st)| format!("{m}, {st}")),
        ["final_state", c] => word(c).map(|c| format!("final {c}")),
        _ => parts.iter().map(|p| word(p)).collect::<Option<Vec<_>>>().map(|w| w.join(" ")),
    };
    words.map_or_else(|| format!("<code>{}</code>", escape(key)), |w| escape(&w))
}

/// ` title="key"` (the JSON key or CSV column, shown on hover) when the words differ from it.
pub(super) fn key_title(key: &str) -> String {
    if label(key) == escape(key) { String::new() } else { format!(" title=\"{}\"", escape(key)) }
}
