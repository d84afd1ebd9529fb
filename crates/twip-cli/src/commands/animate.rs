//! `twip animate DIR`: the robot from the side as a GIF, from a run directory's `trajectory.csv`
//! (for a spatial run, with its top view beside the side view).

use crate::BadInput;
use crate::cli::AnimateArgs;
use crate::output::write_file;
use crate::plot::robot::{self, Animation};
use anyhow::{Context, Result};
use std::path::Path;
use twip_sim::Scenario;
use twip_sim::spatial::WheelLift;

/// A CSV table of numbers: the header's column names and the rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names.
    pub columns: Vec<String>,
    /// Rows, one value per column.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// The values of the named column.
    #[must_use]
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[j]).collect())
    }
}

/// Parses CSV text: a header line, then rows of numbers (blank lines skipped). Errors name the
/// line.
pub fn parse_csv(text: &str, origin: &str) -> Result<Table, BadInput> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        return Err(BadInput(format!("{origin}: empty file (expected a header line and rows)")));
    };
    let columns: Vec<String> = header.split(',').map(|c| c.trim().to_string()).collect();
    let mut rows = Vec::new();
    for (i, line) in lines {
        let row: Result<Vec<f64>, _> = line.split(',').map(|v| v.trim().parse::<f64>()).collect();
        match row {
            Ok(r) if r.len() == columns.len() => rows.push(r),
            Ok(r) => {
                return Err(BadInput(format!(
                    "{origin}:{}: {} values, but the header has {} columns",
                    i + 1,
                    r.len(),
                    columns.len()
                )));
            }
            Err(e) => return Err(BadInput(format!("{origin}:{}: not a number ({e}): `{line}`", i + 1))),
        }
    }
    Ok(Table { columns, rows })
}

/// `(r, l)` of the run's robot and its track width (if the scenario states one) from
/// `dir/scenario.toml` with the overrides in `dir/summary.json`, if both load.
fn geometry(dir: &Path, summary: Option<&serde_json::Value>) -> Option<(f64, f64, Option<f64>)> {
    let path = dir.join("scenario.toml");
    if !path.exists() {
        return None;
    }
    let overrides: Vec<String> = summary
        .and_then(|s| s.get("overrides"))
        .and_then(|o| o.as_array())
        .map(|a| a.iter().filter_map(|v| v.as_str().map(str::to_string)).collect())
        .unwrap_or_default();
    let sc = Scenario::from_file(&path, &overrides).ok()?;
    Some((sc.params.wheel_radius, sc.params.com_distance, super::figures::track_width(&sc)))
}

/// The first wheel lift of a spatial run's `summary.json` (`turning.wheel_lift`), if any.
fn wheel_lift(summary: Option<&serde_json::Value>) -> Option<WheelLift> {
    let l = summary?.get("turning")?.get("wheel_lift")?;
    let wheel = match l.get("wheel")?.as_str()? {
        "left" => "left",
        "right" => "right",
        _ => return None,
    };
    Some(WheelLift { t: l.get("t")?.as_f64()?, wheel })
}

/// `twip animate`.
pub fn run(a: AnimateArgs) -> Result<()> {
    if let Some(o) = &a.out
        && !o.extension().is_some_and(|e| e.eq_ignore_ascii_case("gif"))
    {
        return Err(BadInput(format!(
            "--out {}: the animation is a GIF; give a file name ending in .gif",
            o.display()
        ))
        .into());
    }
    let csv_path = a.dir.join("trajectory.csv");
    let text = std::fs::read_to_string(&csv_path)
        .map_err(|e| BadInput(format!("cannot read {}: {e}", csv_path.display())))?;
    let table = parse_csv(&text, &csv_path.display().to_string())?;
    let need = |name: &str| {
        table
            .column(name)
            .ok_or_else(|| BadInput(format!("{}: no column `{name}` in the header", csv_path.display())))
    };
    let (t, x, theta) = (need("t")?, need("x")?, need("theta")?);
    if t.is_empty() {
        return Err(BadInput(format!("{}: no rows to animate", csv_path.display())).into());
    }
    let summary: Option<serde_json::Value> =
        std::fs::read_to_string(a.dir.join("summary.json")).ok().and_then(|s| serde_json::from_str(&s).ok());
    let (r0, l0, track_width) = geometry(&a.dir, summary.as_ref()).unwrap_or((0.03, 0.15, None));
    let positive = |v: f64, flag: &str| {
        if v > 0.0 && v.is_finite() {
            Ok(v)
        } else {
            Err(BadInput(format!("{flag} must be a positive length in metres (got {v})")))
        }
    };
    let mut anim = Animation::new(t, x, theta);
    // An open-loop run follows no reference and has no target.
    let closed = summary
        .as_ref()
        .and_then(|s| s.get("controller"))
        .and_then(serde_json::Value::as_str)
        .is_none_or(super::outcome::closes_loop);
    anim.x_ref = table.column("x_ref").filter(|_| closed);
    anim.target =
        summary.as_ref().and_then(|s| s.get("target")).and_then(serde_json::Value::as_f64).filter(|_| closed);
    anim.title = summary
        .as_ref()
        .and_then(|s| s.get("name"))
        .and_then(|n| n.as_str())
        .map_or_else(|| a.dir.display().to_string(), str::to_string);
    anim.wheel_radius = positive(a.wheel_radius.unwrap_or(r0), "--wheel-radius")?;
    anim.com_distance = positive(a.body_length.unwrap_or(l0), "--body-length")?;
    if !(a.speed > 0.0 && a.speed.is_finite()) {
        return Err(BadInput(format!("--speed must be positive (got {})", a.speed)).into());
    }
    if !(1e-3..=1e3).contains(&a.speed) {
        return Err(BadInput(format!(
            "--speed must be between 0.001 (slow motion) and 1000 simulated seconds per second (got {})",
            a.speed
        ))
        .into());
    }
    if !(1..=50).contains(&a.fps) {
        return Err(BadInput(format!("--fps must be between 1 and 50 (got {})", a.fps)).into());
    }
    anim.speed = a.speed;
    anim.fps = a.fps;
    // A spatial run: its top view beside the side view.
    anim.top = super::figures::top_track(|c| table.column(c), track_width, wheel_lift(summary.as_ref()));
    anim.size = super::figures::animation_size(anim.top.is_some());
    let out = a.out.unwrap_or_else(|| a.dir.join("robot.gif"));
    let bytes = robot::gif(&anim)?;
    write_file(&out, &bytes).with_context(|| format!("writing {}", out.display()))?;
    println!("animation:    {} ({} kB)", out.display(), bytes.len().div_ceil(1024));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_with_header_and_rows() {
        let t = parse_csv("t,x\n0,1\n\n0.5,2e-3\n", "f").unwrap();
        assert_eq!(t.columns, ["t", "x"]);
        assert_eq!(t.column("x").unwrap(), [1.0, 2e-3]);
        assert!(t.column("y").is_none());
        let e = parse_csv("t,x\n0,1\n1\n", "f.csv").unwrap_err().0;
        assert!(e.contains("f.csv:3") && e.contains("header has 2"), "{e}");
        let e = parse_csv("t,x\n0,abc\n", "f.csv").unwrap_err().0;
        assert!(e.contains("f.csv:2") && e.contains("abc"), "{e}");
        assert!(parse_csv("", "f").is_err());
    }
}
