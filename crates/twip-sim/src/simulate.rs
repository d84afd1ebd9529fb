//! The sampled-data loop: a controller sampled every `control_period`, its command held
//! (zero-order hold) across integrator steps of size `dt`, like firmware on a real robot.

use crate::lyapunov::{self, LyapunovMonitor};
use crate::metrics::{Metrics, Summary};
use crate::plant::{Actuation, Command, Plant};
use crate::scenario::Scenario;
use crate::signal::TorqueSignal;
use crate::trajectory::Trajectory;
use twip_core::integrate::{Dopri5Config, StepError, dopri5_advance, euler_step, rk4_step};
use twip_core::{Controller, Integrator, Reference, State};

/// Timing and termination settings of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig {
    /// Simulated time \[s\].
    pub duration: f64,
    /// Integrator step \[s\] (the first trial substep for the adaptive integrator).
    pub dt: f64,
    /// Controller sample period \[s\], an integer multiple of `dt`.
    pub control_period: f64,
    /// Integration method.
    pub integrator: Integrator,
    /// The run stops as a fall when `|theta|` exceeds this \[rad\].
    pub fall_angle: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            duration: 20.0,
            dt: 1e-3,
            control_period: 1e-3,
            integrator: Integrator::Rk4,
            fall_angle: core::f64::consts::FRAC_PI_2,
        }
    }
}

impl SimConfig {
    /// Number of control samples after the initial one.
    #[must_use]
    pub fn samples(&self) -> u64 {
        (self.duration / self.control_period).round() as u64
    }

    /// Integrator steps per control period.
    #[must_use]
    pub fn substeps(&self) -> u64 {
        ((self.control_period / self.dt).round() as u64).max(1)
    }
}

/// A run that could not be completed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The state became NaN or infinite.
    #[error("the state became non-finite at t = {t} s (state {state:?})")]
    NonFiniteState {
        /// Time \[s\].
        t: f64,
        /// The offending state.
        state: [f64; 4],
    },
    /// The controller returned a non-finite command.
    #[error("the controller returned a non-finite torque at t = {t} s")]
    NonFiniteCommand {
        /// Time \[s\].
        t: f64,
    },
    /// A controller setting was rejected by the core (normally caught at load time).
    #[error("invalid controller setting: {0}")]
    Config(twip_core::ParamError),
    /// The adaptive integrator failed.
    #[error("integration failed at t = {t} s: {source}")]
    Integrator {
        /// Time \[s\].
        t: f64,
        /// Cause.
        source: StepError,
    },
}

/// The outcome of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// Metrics.
    pub summary: Summary,
    /// One row per control sample, if recording was requested.
    pub trajectory: Option<Trajectory>,
}

/// Everything a run needs besides the controller.
#[derive(Clone, Copy, Debug)]
pub struct Setup<'a> {
    /// The plant.
    pub plant: &'a Plant,
    /// The position reference.
    pub reference: &'a Reference<f64>,
    /// The initial state.
    pub initial: State<f64>,
    /// Timing.
    pub config: SimConfig,
    /// For open-loop runs: the torque as a function of time, evaluated at every integrator stage.
    pub open_loop: Option<&'a TorqueSignal>,
    /// Scenario name (for the summary).
    pub name: &'a str,
    /// Controller kind (for the summary).
    pub controller_kind: &'a str,
    /// Logs Spong's Lyapunov function with the true inertia (the fully actuated twin).
    pub lyapunov: Option<LyapunovMonitor>,
}

/// The fixed leading columns of `trajectory.csv`.
pub const BASE_COLUMNS: [&str; 8] = ["t", "x", "theta", "x_dot", "theta_dot", "tau", "x_ref", "theta_ref"];

/// Runs `controller` on `setup`; `record` keeps one trajectory row per control sample.
pub fn simulate<C: Controller<f64>>(
    setup: &Setup<'_>,
    controller: &mut C,
    record: bool,
) -> Result<Run, SimError> {
    let cfg = setup.config;
    let plant = setup.plant;
    let names = controller.signal_names();
    let lyap_cols: &[&str] = if setup.lyapunov.is_some() { &lyapunov::COLUMNS } else { &[] };
    let mut traj = record.then(|| {
        Trajectory::new(
            BASE_COLUMNS.iter().chain(names.iter()).chain(lyap_cols).map(|s| s.to_string()).collect(),
        )
    });
    let n_ctrl = BASE_COLUMNS.len() + names.len();
    let mut row = vec![0.0; n_ctrl + lyap_cols.len()];
    let mut v_prev: Option<f64> = None;
    let mut metrics = Metrics::new(setup.reference.start, setup.reference.target);
    let n = cfg.samples();
    let m = cfg.substeps();
    let cp = cfg.control_period;
    let dt = cfg.dt;
    let dp_cfg = Dopri5Config::default();
    let mut dp_h = dt;
    let mut s = setup.initial;
    let mut steps: u64 = 0;
    let mut fall_time = None;
    let mut k: u64 = 0;
    let mut t = 0.0;
    loop {
        let sp = setup.reference.at(t);
        let tau = controller.control(t, cp, &s, &sp);
        if !tau.is_finite() {
            return Err(SimError::NonFiniteCommand { t });
        }
        let last = k == n || fall_time.is_some();
        metrics.sample(t, &s, tau, if last { 0.0 } else { cp });
        if let Some(tr) = traj.as_mut() {
            row[..8].copy_from_slice(&[
                t,
                s.x,
                s.theta,
                s.x_dot,
                s.theta_dot,
                tau,
                sp.x,
                controller.theta_ref(),
            ]);
            controller.signals(&mut row[8..n_ctrl]);
            if let Some(mon) = &setup.lyapunov {
                let v = mon.v(&s, &sp);
                let v_dot = v_prev.map_or(f64::NAN, |p| (v - p) / cp);
                v_prev = Some(v);
                let v_dot = if v_dot.is_finite() { v_dot } else { 0.0 };
                row[n_ctrl..].copy_from_slice(&[
                    v,
                    v_dot,
                    mon.v_dot_bound(&s, &sp),
                    LyapunovMonitor::x_norm(&s, &sp),
                ]);
            }
            tr.push(&row);
        }
        if last {
            break;
        }
        let held = match (plant.actuation, controller.generalized_force()) {
            (Actuation::FullyActuated, Some(f)) => Command::Generalized(f),
            _ => Command::Torque(tau),
        };
        let command_at = |tt: f64| match setup.open_loop {
            Some(sig) => Command::Torque(sig.at(tt)),
            None => held,
        };
        let sys = |tt: f64, x: &State<f64>| plant.derivative(tt, x, command_at(tt));
        let t0 = t;
        match cfg.integrator {
            Integrator::Rk4 | Integrator::Euler => {
                for j in 0..m {
                    let tj = t0 + j as f64 * dt;
                    s = if cfg.integrator == Integrator::Rk4 {
                        rk4_step(&sys, tj, &s, dt)
                    } else {
                        euler_step(&sys, tj, &s, dt)
                    };
                    steps += 1;
                    let te = tj + dt;
                    if !s.is_finite() {
                        return Err(SimError::NonFiniteState { t: te, state: s.to_array() });
                    }
                    if s.theta.abs() > cfg.fall_angle {
                        fall_time = Some(te);
                        break;
                    }
                }
            }
            Integrator::Dopri5 => {
                let out = dopri5_advance(&sys, t0, &s, cp, dp_h, &dp_cfg)
                    .map_err(|source| SimError::Integrator { t: t0, source })?;
                s = out.state;
                dp_h = out.next_h;
                steps += u64::from(out.accepted);
                if !s.is_finite() {
                    return Err(SimError::NonFiniteState { t: t0 + cp, state: s.to_array() });
                }
                if s.theta.abs() > cfg.fall_angle {
                    fall_time = Some(t0 + cp);
                }
            }
        }
        k += 1;
        t = fall_time.unwrap_or(k as f64 * cp);
    }
    let summary = metrics.finish(setup.name, setup.controller_kind, &s, fall_time, steps);
    Ok(Run { summary, trajectory: traj })
}

/// Runs a validated scenario with the controller it names.
pub fn run_scenario(sc: &Scenario, record: bool) -> Result<Run, SimError> {
    let plant = sc.plant();
    let setup = Setup {
        plant: &plant,
        reference: &sc.reference,
        initial: sc.initial,
        config: sc.sim,
        open_loop: sc.controller.open_loop_signal(),
        name: &sc.name,
        controller_kind: sc.controller.kind(),
        lyapunov: sc.lyapunov_monitor(),
    };
    let mut c = sc.controller.build().map_err(SimError::Config)?;
    simulate(&setup, &mut c, record)
}
