//! The identification experiment of issue 15's "Done means", simulated by twip with its own
//! effects (shared by `tests/twip_effects.rs` and `examples/identify_study.rs`): encoder 2048
//! counts/rev, tilt noise 0.002 rad and bias 0.003 rad, gyro noise 0.02 rad/s, a 1–2 sample delay,
//! rolling and bearing friction, a 200 Hz LQR designed on a model 20–25 % wrong, closed loop, with
//! `[excitation]`; the log is what firmware streams (`x_meas, theta_meas, theta_dot_meas, tau_cmd`).

#![allow(dead_code)]

use twip_core::Params;
use twip_ident::{ExperimentLog, LogError};
use twip_sim::{Scenario, run_scenario};

/// A robot and its experiment.
pub struct Robot {
    pub name: &'static str,
    pub params: Params<f64>,
    /// [wheel_viscous, wheel_coulomb, bearing_viscous, bearing_coulomb]
    pub friction: [f64; 4],
    pub delay: usize,
    /// PRBS and multisine amplitudes [N·m], moves [m] and their period [s].
    pub excitation: [f64; 4],
}

/// The paper's robot, the person-sized Segway and a hobby robot.
pub fn robots() -> [Robot; 3] {
    let p = |mw, jw, mp, jp, l, r| Params {
        wheel_mass: mw,
        wheel_inertia: jw,
        body_mass: mp,
        body_inertia: jp,
        com_distance: l,
        wheel_radius: r,
        gravity: 9.81,
    };
    [
        Robot {
            name: "paper",
            params: Params::paper(),
            friction: [0.05, 0.02, 5e-4, 0.002],
            delay: 2,
            excitation: [0.07, 0.06, 0.5, 8.0],
        },
        Robot {
            name: "segway",
            params: p(10.0, 0.3, 80.0, 10.0, 0.9, 0.24),
            friction: [5.0, 2.0, 0.5, 0.5],
            delay: 1,
            excitation: [40.0, 30.0, 2.0, 16.0],
        },
        Robot {
            name: "hobby",
            params: p(0.12, 6e-5, 1.1, 4e-3, 0.07, 0.0325),
            friction: [0.03, 0.01, 3e-4, 1e-3],
            delay: 2,
            excitation: [0.07, 0.06, 0.5, 8.0],
        },
    ]
}

/// How an experiment departs from the one `robots()` describes: each signal's amplitude scaled
/// (the moves' period kept) and the seed of the noise and of the PRBS.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variant {
    /// Factor on the PRBS amplitude.
    pub prbs: f64,
    /// Factor on the multisine amplitude.
    pub multisine: f64,
    /// Factor on the moves' amplitude.
    pub moves: f64,
    /// The scenario's `seed`.
    pub seed: u64,
}

impl Variant {
    /// The experiment as `robots()` describes it (seed 3).
    pub const BASE: Variant = Variant { prbs: 1.0, multisine: 1.0, moves: 1.0, seed: 3 };

    /// All three signals scaled by `s`, with `seed`.
    pub fn scaled(s: f64, seed: u64) -> Self {
        Variant { prbs: s, multisine: s, moves: s, seed }
    }
}

/// The scenario of `r`'s experiment, `duration` seconds long.
pub fn scenario(r: &Robot, duration: f64) -> String {
    scenario_with(r, duration, Variant::BASE)
}

/// The scenario of `r`'s experiment, `duration` seconds long, varied by `v`.
pub fn scenario_with(r: &Robot, duration: f64, v: Variant) -> String {
    let p = r.params;
    let [wv, wc, bv, bc] = r.friction;
    let [prbs, sine, moves, period] = r.excitation;
    let (prbs, sine, moves, seed) = (v.prbs * prbs, v.multisine * sine, v.moves * moves, v.seed);
    // The belief: masses and inertias off by +20..25 %, the centre of mass by -20 %.
    format!(
        r#"
name = "identification experiment, {name}"
seed = {seed}
[simulation]
duration = {duration}
control_period = 0.005
[plant]
wheel_mass = {mw}
wheel_inertia = {jw}
body_mass = {mp}
body_inertia = {jp}
com_distance = {l}
wheel_radius = {rr}
[controller]
kind = "lqr"
[controller.nominal]
wheel_mass = {nmw}
wheel_inertia = {njw}
body_mass = {nmp}
body_inertia = {njp}
com_distance = {nl}
wheel_radius = {rr}
[reference]
kind = "hold"
[friction]
wheel_viscous = {wv}
wheel_coulomb = {wc}
bearing_viscous = {bv}
bearing_coulomb = {bc}
[actuator]
encoder_counts = 2048
[sensors]
delay = {delay}
noise = {{ theta = 0.002, theta_dot = 0.02 }}
bias = {{ theta = 0.003 }}
[excitation.prbs]
amplitude = {prbs}
[excitation.multisine]
amplitude = {sine}
[excitation.moves]
amplitude = {moves}
period = {period}
"#,
        name = r.name,
        mw = p.wheel_mass,
        jw = p.wheel_inertia,
        mp = p.body_mass,
        jp = p.body_inertia,
        l = p.com_distance,
        rr = p.wheel_radius,
        nmw = 1.2 * p.wheel_mass,
        njw = 1.25 * p.wheel_inertia,
        nmp = 1.22 * p.body_mass,
        njp = 1.25 * p.body_inertia,
        nl = 0.8 * p.com_distance,
        delay = r.delay,
    )
}

/// Runs `r`'s experiment; the log and the largest true tilt.
pub fn log(r: &Robot, duration: f64) -> (ExperimentLog, f64) {
    try_log(r, duration, Variant::BASE).unwrap_or_else(|e| panic!("{}: {e}", r.name))
}

/// Why a run gave no log to identify from.
#[derive(Clone, Debug, PartialEq)]
pub enum NoLog {
    /// The robot fell (in the simulation or by the log's tilt check) or the run failed.
    Fell(String),
    /// The log was rejected for another reason (e.g. too short).
    Rejected(String),
}

impl std::fmt::Display for NoLog {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NoLog::Fell(m) | NoLog::Rejected(m) => f.write_str(m),
        }
    }
}

/// Runs `r`'s experiment varied by `v`; the log and the largest true tilt, or why there is none.
pub fn try_log(r: &Robot, duration: f64, v: Variant) -> Result<(ExperimentLog, f64), NoLog> {
    let sc = Scenario::from_toml_str(&scenario_with(r, duration, v), r.name, &[]).unwrap();
    let run = run_scenario(&sc, true).map_err(|e| NoLog::Fell(format!("the run failed: {e}")))?;
    if run.summary.fell {
        let t = run.summary.fall_time.unwrap_or(f64::NAN);
        return Err(NoLog::Fell(format!("the robot fell at t = {t:.3} s")));
    }
    let tr = run.trajectory.as_ref().unwrap();
    let col = |n: &str| tr.column(n).unwrap_or_else(|| panic!("no column {n}"));
    let max_theta = col("theta").iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let log = ExperimentLog::from_columns(
        col("t"),
        col("x_meas"),
        col("theta_meas"),
        col("tau_cmd"),
        Some(col("theta_dot_meas")),
    )
    .map_err(|e| {
        let m = format!("the log was rejected (max |theta| {max_theta:.3} rad): {e}");
        if matches!(e, LogError::Fell { .. }) { NoLog::Fell(m) } else { NoLog::Rejected(m) }
    })?;
    Ok((log, max_theta))
}
