//! Region of attraction while spinning.

use super::{load, number, scenarios_dir, write};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;
use twip_sim::study::{Axis, exact};
use twip_sim::{Scenario, run_scenario};

/// The yaw rates of the region-of-attraction study [rad/s].
pub const ROA_YAW_RATES: [f64; 4] = [0.0, 1.0, 2.0, 4.0];

/// The `--set` overrides that make `scenarios/study-roa.toml` spin at `omega` from t = 0.
fn roa_overrides(omega: f64, ramp: f64) -> Vec<String> {
    vec![
        "plant.model=\"spatial\"".into(),
        format!("initial.psi_dot={}", exact(omega)),
        "heading.kind=\"spin\"".into(),
        format!("heading.rate={}", exact(omega)),
        "heading.start=0.0".into(),
        format!("heading.ramp={}", exact(ramp)),
    ]
}

/// One cell of the grid.
struct RoaCell {
    omega: f64,
    theta0: f64,
    theta_dot0: f64,
    fell: bool,
    /// `|θ| < 0.05` at the last sample (and not fallen).
    inside: bool,
    /// `|θ| < 0.05` over the last second (`twip roa`'s "recovered").
    held: bool,
    lift: Option<f64>,
    min_normal_force: f64,
    error: Option<String>,
}

impl RoaCell {
    /// Inside, and both wheels on the ground throughout.
    fn inside_grounded(&self) -> bool {
        self.inside && self.lift.is_none()
    }
}

fn roa_cell(base: &Scenario, omega: f64, theta0: f64, theta_dot0: f64) -> RoaCell {
    let mut cell = RoaCell {
        omega,
        theta0,
        theta_dot0,
        fell: false,
        inside: false,
        held: false,
        lift: None,
        min_normal_force: f64::NAN,
        error: None,
    };
    let sc = match base.edited(&[number("initial.theta", theta0), number("initial.theta_dot", theta_dot0)]) {
        Ok(sc) => sc,
        Err(e) => {
            cell.error = Some(e.to_string());
            return cell;
        }
    };
    let run = match run_scenario(&sc, true) {
        Ok(r) => r,
        Err(e) => {
            cell.error = Some(e.to_string());
            return cell;
        }
    };
    let turning = run.summary.turning.expect("a spatial run");
    cell.lift = turning.wheel_lift.map(|l| l.t);
    cell.min_normal_force = turning.min_normal_force;
    cell.fell = run.summary.fell;
    if cell.fell {
        return cell;
    }
    let tr = run.trajectory.expect("recorded");
    let (t, theta) = (tr.column("t").expect("t"), tr.column("theta").expect("theta"));
    let upright = twip_sim::metrics::UPRIGHT_ANGLE;
    cell.inside = theta.last().is_some_and(|th| th.abs() < upright);
    // As `study::roa` classifies with hold = 1 s: the final upright stretch starts by end - 1 s.
    let entry = theta.iter().rposition(|th| !(th.abs() < upright)).map_or(0, |j| j + 1);
    cell.held = t.get(entry).is_some_and(|&te| te <= run.summary.duration - 1.0 + 1e-9);
    cell
}

pub(super) fn roa(dir: &Path, ramp: f64) {
    let path = scenarios_dir().join("study-roa.toml");
    let theta0 = Axis { start: -1.2, end: 1.2, points: 25 }.values();
    let theta_dot0 = Axis { start: -4.0, end: 4.0, points: 17 }.values();
    let per = theta0.len() * theta_dot0.len();
    let bases: Vec<Scenario> = ROA_YAW_RATES.iter().map(|&w| load(&path, &roa_overrides(w, ramp))).collect();
    let cells: Vec<RoaCell> = (0..ROA_YAW_RATES.len() * per)
        .into_par_iter()
        .map(|n| {
            let (w, rest) = (n / per, n % per);
            let (i, j) = (rest / theta_dot0.len(), rest % theta_dot0.len());
            roa_cell(&bases[w], ROA_YAW_RATES[w], theta0[i], theta_dot0[j])
        })
        .collect();
    let mut csv = String::from(
        "psi_dot0,theta0,theta_dot0,outcome,inside,held_last_1s,wheel_lift_t,min_normal_force,error\n",
    );
    for c in &cells {
        let outcome = if c.error.is_some() {
            "error"
        } else if c.fell {
            "fell"
        } else if c.inside {
            "inside"
        } else {
            "not_upright"
        };
        let _ = writeln!(
            csv,
            "{},{},{},{outcome},{},{},{},{},{}",
            exact(c.omega),
            exact(c.theta0),
            exact(c.theta_dot0),
            c.inside,
            c.held,
            c.lift.map(exact).unwrap_or_default(),
            exact(c.min_normal_force),
            c.error.as_deref().unwrap_or("").replace([',', '\n'], ";"),
        );
    }
    write(dir, "roa.csv", &csv);
    println!(
        "## Region of attraction while spinning ({} × {} grid, 5 s runs)\n",
        theta0.len(),
        theta_dot0.len()
    );
    println!(
        "| ψ̇0 = ψ̇_ref [rad/s] | inside (ends \\|θ\\| < 0.05) | held over the last 1 s (`twip roa`) | fell | not upright | inside, both wheels down throughout | a wheel lifts (at t = 0) | errors |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    let mut summary = String::from(
        "psi_dot0,cells,inside,fraction_inside,held_last_1s,fraction_held,fell,not_upright,inside_grounded,fraction_inside_grounded,wheel_lift,wheel_lift_at_t0,errors\n",
    );
    for &w in &ROA_YAW_RATES {
        let mine: Vec<&RoaCell> = cells.iter().filter(|c| c.omega == w).collect();
        let n = mine.len();
        let count = |f: &dyn Fn(&RoaCell) -> bool| mine.iter().filter(|c| f(c)).count();
        let inside = count(&|c| c.inside);
        let held = count(&|c| c.held);
        let fell = count(&|c| c.fell);
        let errors = count(&|c| c.error.is_some());
        let not_upright = n - inside - fell - errors;
        let grounded = count(&|c| c.inside_grounded());
        let lift = count(&|c| c.lift.is_some());
        let lift0 = count(&|c| c.lift == Some(0.0));
        let f = |k: usize| 100.0 * k as f64 / n as f64;
        println!(
            "| {w} | {inside}/{n} ({:.1} %) | {held} ({:.1} %) | {fell} | {not_upright} | {grounded} ({:.1} %) | {lift} ({lift0}) | {errors} |",
            f(inside),
            f(held),
            f(grounded)
        );
        let _ = writeln!(
            summary,
            "{},{n},{inside},{},{held},{},{fell},{not_upright},{grounded},{},{lift},{lift0},{errors}",
            exact(w),
            exact(inside as f64 / n as f64),
            exact(held as f64 / n as f64),
            exact(grounded as f64 / n as f64)
        );
    }
    write(dir, "roa_summary.csv", &summary);
}
