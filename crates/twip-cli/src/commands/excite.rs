//! `twip excite`: the identification experiment to run on the robot, designed from a rough guess
//! (`twip_sim::excitation::design`), rehearsed in simulation, written for the firmware.

use super::{figures, load, run_checked, write_run};
use crate::BadInput;
use crate::cli::{ForceArgs, ScenarioArgs};
use crate::output::{OutDir, write_atomic, write_atomic_with};
use anyhow::{Context, Result};
use clap::Args;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use twip_sim::excitation::design::{Experiment, Request, SIGNAL_NAMES, Signals, TARGET_SHARE};
use twip_sim::excitation::{Excitation, Spacing, TAPS};
use twip_sim::trajectory::Trajectory;
use twip_sim::{Run, Scenario};

/// Shown after `twip excite --help`.
pub const AFTER_HELP: &str = "\
WHAT IT DOES: the scenario's [plant] is what the rehearsal simulates; the guess is the controller's
belief ([controller.nominal], which defaults to [plant]). twip designs an LQR on the guess at
--rate, sizes the excitation on the guess's linearized, sampled closed loop so that the predicted
peak tilt is 0.7 x --tilt-bound, then simulates the experiment with the scenario's effects
(sensors, friction, delay, ...) and, while the tilt passes the bound, scales the amplitudes down
and runs it again (saying so on standard error).

SIGNALS (--signals, comma-separated; default: those of the scenario's [excitation], else all):
  prbs       +-amplitude on the torque, a maximum-length LFSR sequence, each bit held `hold`
  multisine  a sum of cosines on the torque (Schroeder phases), its peak the amplitude
  moves      position setpoint steps +-amplitude every half period, minimum-jerk transitions
The scenario's own [excitation] keys (start, end, seed, hold, order, f_min, f_max, count, spacing,
period, transition) are kept; only the amplitudes are sized (docs/SCENARIOS.md, [excitation]).

OUTPUT (in --out DIR):
  scenario.toml    the experiment as a scenario: `twip simulate DIR/scenario.toml` runs it again
  trajectory.csv   the rehearsal's run (with tau_excitation), and summary.json
  log.csv          what the robot's firmware streams: t,x,theta,theta_dot,tau (the measured values
                   when the sensors are not ideal; tau = the command including the excitation,
                   before any delay)
  excitation.csv   k,t,tau_excitation,x_ref per control sample: the table to flash
  excitation.txt   the amplitudes, the predicted and simulated max |theta|, duration and rate

EXAMPLES:
  twip excite scenarios/excite-paper.toml --out out/excite
  twip excite scenarios/fig4.toml --out out/excite-fig4 --tilt-bound 0.05 --duration 30 \\
      --signals prbs,moves";

/// `twip excite`.
#[derive(Debug, Args)]
pub struct ExciteArgs {
    /// The scenario file (TOML): the robot as guessed, its sensors and effects.
    pub scenario: PathBuf,
    /// Output directory (created if missing; default `out/<scenario file stem>-excite`).
    #[arg(long, short, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// The largest |theta| the experiment may reach (rad).
    #[arg(long, value_name = "RAD", default_value_t = 0.1, allow_negative_numbers = true)]
    pub tilt_bound: f64,
    /// The experiment's length (s).
    #[arg(long, value_name = "S", default_value_t = 60.0, allow_negative_numbers = true)]
    pub duration: f64,
    /// The control rate in Hz (the control period is 1 / rate).
    #[arg(long, value_name = "HZ", default_value_t = 200.0, allow_negative_numbers = true)]
    pub rate: f64,
    /// The signals, comma-separated: prbs, multisine, moves.
    #[arg(long, value_name = "LIST")]
    pub signals: Option<String>,
    /// Scenario overrides (applied to the scenario before the experiment is designed).
    #[command(flatten)]
    pub scenario_args: ScenarioArgs,
    /// Output folder policy.
    #[command(flatten)]
    pub force: ForceArgs,
}

/// Rehearsals before giving up on the bound.
const MAX_REHEARSALS: u32 = 6;

/// `twip excite`.
pub fn run(a: ExciteArgs) -> Result<()> {
    let sc = load(Some(&a.scenario), &a.scenario_args.set)?;
    let signals = match &a.signals {
        Some(list) => Signals::parse(list).map_err(|e| BadInput(format!("--signals {list}: {e}")))?,
        None => Signals::of(&sc),
    };
    for (flag, v) in [("--tilt-bound", a.tilt_bound), ("--duration", a.duration), ("--rate", a.rate)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(BadInput(format!("{flag} must be a positive number (got {v})")).into());
        }
    }
    let request = Request { tilt_bound: a.tilt_bound, duration: a.duration, rate: a.rate, signals };
    let dir = a.out.clone().unwrap_or_else(|| default_dir(&a.scenario));
    let out = OutDir::prepare(&dir, a.force.force)?;
    eprintln!(
        "designing: an LQR on the guess at {} Hz, the excitation sized for a predicted max |theta| of {} x {} rad",
        a.rate, TARGET_SHARE, a.tilt_bound
    );
    let mut exp = Experiment::design(&sc, &request)?;
    let (run, rehearsals) = rehearse(&sc, &mut exp)?;
    let stage = out.path();
    write_run(stage, &exp.scenario, &run, 1).context("writing the results")?;
    figures::write_scenario(stage, &exp.scenario).context("writing the results")?;
    let tr = run.trajectory.as_ref().context("the rehearsal recorded no trajectory")?;
    write_atomic_with(&stage.join("log.csv"), |w| firmware_log(tr).write_csv(w))
        .context("writing the results")?;
    write_atomic_with(&stage.join("excitation.csv"), |w| w.write_all(excitation_csv(&exp).as_bytes()))
        .context("writing the results")?;
    let text = summary_text(&exp, &run, rehearsals, &dir);
    write_atomic(&stage.join("excitation.txt"), text.as_bytes()).context("writing the results")?;
    out.commit().context("writing the results")?;
    print!("{text}");
    Ok(())
}

/// `out/<scenario file stem>-excite`.
fn default_dir(scenario: &Path) -> PathBuf {
    let stem = scenario.file_stem().and_then(|s| s.to_str()).unwrap_or("run");
    PathBuf::from("out").join(format!("{stem}-excite"))
}

/// Simulates the experiment; while its tilt passes the bound (or it falls), scales the amplitudes
/// down and runs it again. Returns the run that kept the bound and how many runs it took.
fn rehearse(sc: &Scenario, exp: &mut Experiment) -> Result<(Run, u32)> {
    let bound = exp.request.tilt_bound;
    let mut previous: Option<(f64, String)> = None;
    for k in 1..=MAX_REHEARSALS {
        eprintln!(
            "rehearsal {k}: {} s at {} Hz, amplitudes {} (predicted max |theta| {:.4} rad)",
            exp.request.duration,
            exp.request.rate,
            amplitudes_line(exp),
            exp.predicted_peak
        );
        let run = run_checked(&exp.scenario)?;
        let s = &run.summary;
        if !s.fell && s.max_abs_theta <= bound {
            eprintln!("rehearsal {k}: max |theta| {:.4} rad, within the bound {bound} rad", s.max_abs_theta);
            return Ok((run, k));
        }
        let (what, factor) = if s.fell {
            (format!("the robot fell at t = {:.3} s", s.fall_time.unwrap_or(0.0)), 0.5)
        } else {
            (
                format!("max |theta| {:.4} rad passes the bound {bound} rad", s.max_abs_theta),
                (0.9 * bound / s.max_abs_theta).min(0.9),
            )
        };
        // Smaller amplitudes that do not lower the tilt: the rest of the scenario makes it.
        let stuck = previous.as_ref().filter(|(max, _)| !s.fell && s.max_abs_theta >= 0.98 * max);
        if let Some((max, before)) = stuck {
            return Err(BadInput(format!(
                "{}: the tilt does not fall with the amplitudes (max |theta| {max:.4} rad at {before}, {:.4} rad at {}): the scenario's noise, bias or disturbances alone tilt the robot past the bound {bound} rad; raise --tilt-bound or quieten the scenario",
                sc.origin,
                s.max_abs_theta,
                amplitudes_line(exp)
            ))
            .into());
        }
        if k == MAX_REHEARSALS {
            return Err(BadInput(format!(
                "{}: {what} after {k} rehearsals with ever smaller amplitudes ({}); raise --tilt-bound or quieten the scenario",
                sc.origin,
                amplitudes_line(exp)
            ))
            .into());
        }
        previous = (!s.fell).then(|| (s.max_abs_theta, amplitudes_line(exp)));
        eprintln!("rehearsal {k}: {what}: the amplitudes scaled by {factor:.3}, and again");
        *exp = exp.rescaled(sc, factor)?;
    }
    unreachable!("the last rehearsal returns")
}

/// `prbs 0.0123 N·m, moves 0.05 m`: the amplitudes of the signals used.
fn amplitudes_line(exp: &Experiment) -> String {
    let ex = excitation(exp);
    let used = [ex.prbs.is_some(), ex.multisine.is_some(), ex.moves.is_some()];
    let units = ["N·m", "N·m", "m"];
    SIGNAL_NAMES
        .iter()
        .zip(exp.amplitudes())
        .zip(units)
        .zip(used)
        .filter(|(_, on)| *on)
        .map(|(((n, a), u), _)| format!("{n} {a} {u}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn excitation(exp: &Experiment) -> Excitation {
    exp.scenario.excitation.unwrap_or_else(|| unreachable!("the experiment has [excitation]"))
}

/// `log.csv`: `t,x,theta,theta_dot,tau` as the firmware would log them (the measured values when
/// the run has them; `tau` the command issued, including the excitation, before any delay).
fn firmware_log(tr: &Trajectory) -> Trajectory {
    let pick = |names: [&str; 2]| {
        let name = names.into_iter().find(|n| tr.columns().iter().any(|c| c == n)).unwrap_or(names[1]);
        tr.columns().iter().position(|c| c == name).unwrap_or(0)
    };
    let cols = [
        pick(["t", "t"]),
        pick(["x_meas", "x"]),
        pick(["theta_meas", "theta"]),
        pick(["theta_dot_meas", "theta_dot"]),
        pick(["tau_cmd", "tau"]),
    ];
    let mut log = Trajectory::new(["t", "x", "theta", "theta_dot", "tau"].map(String::from).to_vec());
    log.reserve_rows(tr.len());
    for row in tr.rows() {
        log.push(&cols.map(|j| row[j]));
    }
    log
}

/// `excitation.csv`: `k,t,tau_excitation,x_ref` for every control sample of the experiment.
fn excitation_csv(exp: &Experiment) -> String {
    let sc = &exp.scenario;
    let table = exp.table();
    let cp = sc.sim.control_period;
    let mut s = String::from("k,t,tau_excitation,x_ref\n");
    for k in 0..=sc.sim.samples() {
        // The sample's time as the simulation's loop computes it.
        let t = k as f64 * cp;
        let x_ref = table.setpoint(t, sc.reference.at(t)).x;
        let _ = writeln!(s, "{k},{t:?},{:?},{x_ref:?}", table.torque(k));
    }
    s
}

/// `excitation.txt` (also printed): what was designed, predicted and simulated.
fn summary_text(exp: &Experiment, run: &Run, rehearsals: u32, dir: &Path) -> String {
    let sc = &exp.scenario;
    let ex = excitation(exp);
    let r = &exp.request;
    let cp = sc.sim.control_period;
    let mut s = String::new();
    let _ = writeln!(s, "experiment:   {}", sc.name);
    let g = exp.guess;
    let _ = writeln!(
        s,
        "guess:        Mw = {} kg, Jw = {} kg·m², Mp = {} kg, Jp = {} kg·m², l = {} m, r = {} m",
        g.wheel_mass, g.wheel_inertia, g.body_mass, g.body_inertia, g.com_distance, g.wheel_radius
    );
    let _ = writeln!(s, "controller:   {}", sc.controller.subtitle());
    let _ = writeln!(
        s,
        "timing:       {} s at {} Hz (control period {cp} s), excitation from {} s to {} s, seed {}",
        r.duration,
        r.rate,
        ex.start,
        ex.end.min(sc.sim.duration),
        ex.seed
    );
    if let Some(p) = ex.prbs {
        let taps = TAPS[(p.order - twip_sim::excitation::MIN_ORDER) as usize];
        let poly: Vec<String> = taps.iter().map(|e| format!("x^{e}")).chain(["1".to_string()]).collect();
        let _ = writeln!(
            s,
            "prbs:         ±{} N·m, each bit held {} s ({} samples), order {} ({}, period {} bits = {} s)",
            p.amplitude,
            p.hold,
            (p.hold / cp).round(),
            p.order,
            poly.join(" + "),
            p.period_bits(),
            p.period_bits() as f64 * p.hold
        );
    }
    if let Some(m) = ex.multisine {
        let spacing = if m.spacing == Spacing::Log { "log" } else { "linear" };
        let _ = writeln!(
            s,
            "multisine:    peak {} N·m, {} lines {}–{} Hz ({spacing}-spaced, Schroeder phases)",
            m.amplitude, m.count, m.f_min, m.f_max
        );
    }
    if let Some(m) = ex.moves {
        let _ = writeln!(
            s,
            "moves:        ±{} m about the reference, every {} s (period {} s), minimum-jerk over {} s",
            m.amplitude,
            0.5 * m.period,
            m.period,
            m.transition
        );
    }
    let _ = writeln!(s, "tilt bound:   {} rad", r.tilt_bound);
    let _ = writeln!(
        s,
        "max |theta|:  predicted {:.4} rad (the guess's linearized closed loop, sampled, {} samples of delay); simulated {:.4} rad ({} rehearsal{} with the scenario's effects)",
        exp.predicted_peak,
        sc.effects.sensors.delay,
        run.summary.max_abs_theta,
        rehearsals,
        if rehearsals == 1 { "" } else { "s" }
    );
    let _ = writeln!(
        s,
        "peak |tau|:   {:.4} N·m (held), rms {:.4} N·m",
        run.summary.peak_abs_tau, run.summary.rms_tau
    );
    let _ = writeln!(
        s,
        "results in:   {} (scenario.toml, trajectory.csv, summary.json, log.csv, excitation.csv, excitation.txt)",
        dir.display()
    );
    s
}
