//! The report's turning table: what `summary.json`'s `turning` object (a spatial run's) says
//! about the wheels' normal forces, the heading and the path, in words and the figures' units.

use super::words::{escape, number};
use serde_json::Value;
use std::fmt::Write as _;

/// The summary key of a spatial run's turning object (left out of the metrics table, which
/// shows the planar metrics, and shown by [`table`]).
pub(super) const KEY: &str = "turning";

/// One row: the key in `turning`, the words, the unit and the factor from the summary's SI unit.
const ROWS: [(&str, &str, &str, f64); 6] = [
    ("min_normal_force", "smallest normal force (negative: a wheel would lift)", "N", 1.0),
    ("max_abs_psi_dot", "max |dψ/dt|", "rad/s", 1.0),
    ("final_psi", "final heading ψ", "rad", 1.0),
    ("rms_cross_track", "RMS cross-track error", "cm", 100.0),
    ("max_abs_cross_track", "max |cross-track error|", "cm", 100.0),
    ("rms_heading_error", "RMS heading error", "deg", 180.0 / std::f64::consts::PI),
];

/// Writes the turning section's table for `summary` (a run's `summary.json`); `false`, and
/// nothing written, when it has no `turning` object (a planar run).
pub(super) fn table(html: &mut String, summary: &Value) -> bool {
    let Some(tu) = summary.get(KEY).filter(|v| v.is_object()) else { return false };
    let lift = match tu.get("wheel_lift") {
        Some(l) if l.is_object() => {
            let wheel = l.get("wheel").and_then(Value::as_str).unwrap_or("a");
            let t = l.get("t").and_then(Value::as_f64).map_or_else(|| "?".into(), number);
            format!("{} wheel at t = {t} s", escape(wheel))
        }
        _ => "none".into(),
    };
    html.push_str("<div class=\"hscroll\"><table class=\"metrics\"><thead><tr><th>metric</th><th>value</th><th>unit</th></tr></thead><tbody>\n");
    let row = |html: &mut String, key: &str, words: &str, value: &str, unit: &str| {
        let _ = writeln!(
            html,
            "<tr><td title=\"{KEY}.{key}\">{}</td><td class=\"num\">{value}</td><td>{unit}</td></tr>",
            escape(words)
        );
    };
    row(html, "wheel_lift", "first wheel lift", &lift, "");
    let mut path = false;
    for (key, words, unit, factor) in ROWS {
        let Some(v) = tu.get(key).and_then(Value::as_f64) else { continue };
        path |= key.contains("cross_track") || key.contains("heading_error");
        row(html, key, words, &number(v * factor), unit);
    }
    html.push_str("</tbody></table></div>\n");
    if !path {
        html.push_str("<p class=\"meta\">No path followed: no cross-track or heading error.</p>\n");
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turning_table_in_words_and_the_figures_units() {
        let s = serde_json::json!({"turning": {"min_normal_force": -0.8, "wheel_lift": {"t": 2.5, "wheel": "left"},
            "max_abs_psi_dot": 0.785, "final_psi": 6.1, "rms_cross_track": 0.0141, "max_abs_cross_track": 0.02,
            "rms_heading_error": 0.00707}});
        let mut html = String::new();
        assert!(table(&mut html, &s));
        for words in [
            ">left wheel at t = 2.5 s<",
            ">smallest normal force (negative: a wheel would lift)<",
            ">-0.8<",
            ">1.41<",
            ">2<",
            "title=\"turning.rms_heading_error\"",
            ">0.405081<",
        ] {
            assert!(html.contains(words), "{words}: {html}");
        }
        assert!(!html.contains("No path followed"));
        let s = serde_json::json!({"turning": {"min_normal_force": 5.0, "wheel_lift": null, "max_abs_psi_dot": 1.0,
            "final_psi": 0.5, "rms_cross_track": null, "max_abs_cross_track": null, "rms_heading_error": null}});
        let mut html = String::new();
        assert!(table(&mut html, &s));
        assert!(
            html.contains(">none<") && html.contains("No path followed") && !html.contains("RMS cross-track")
        );
        let mut html = String::new();
        assert!(!table(&mut html, &serde_json::json!({"rms_tau": 1.0})) && html.is_empty());
    }
}
