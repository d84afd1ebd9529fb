//! The sampled-data loop: a controller sampled every `control_period`, its command held
//! (zero-order hold) across integrator steps of size `dt`, like firmware on a real robot.

use crate::effects::sensors::SensorState;
use crate::effects::{Actuator, Event, NoiseSource, generator};
use crate::lyapunov::{self, LyapunovMonitor};
use crate::metrics::{Metrics, Summary};
use crate::plant::{Actuation, Command, Plant};
use crate::scenario::Scenario;
use crate::signal::TorqueSignal;
use crate::trajectory::Trajectory;
use twip_core::integrate::{Dopri5Config, StepError, dopri5_advance, euler_step, rk4_step};
use twip_core::{Controller, Integrator, Model, Reference, State};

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
#[derive(Clone, Debug)]
pub struct Setup<'a> {
    /// The plant at `t = 0` (with its disturbances' random parts already drawn).
    pub plant: Plant,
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
    /// Torque and rate limits.
    pub actuator: Actuator,
    /// What the controller sees (noise, IMU, encoder, delay), with its noise generator.
    pub sensors: SensorState,
    /// `true` when the sensors are not ideal (adds `x_meas, theta_meas` columns).
    pub log_measurement: bool,
    /// Parameter changes, sorted by time.
    pub events: &'a [Event],
}

/// The fixed leading columns of `trajectory.csv`.
pub const BASE_COLUMNS: [&str; 8] = ["t", "x", "theta", "x_dot", "theta_dot", "tau", "x_ref", "theta_ref"];

/// Runs `controller` on `setup`; `record` keeps one trajectory row per control sample.
///
/// At each sample: the sensors measure the true state, the controller computes a command, the
/// delay line and the actuator limits act on it, and the result is held while the integrator
/// advances the plant (applying any parameter event at the first step starting at or after its
/// time). The `tau` column is the command actually held (after delay and limits); `tau_cmd` is the
/// controller's own output when they differ.
pub fn simulate<C: Controller<f64>>(
    setup: Setup<'_>,
    controller: &mut C,
    record: bool,
) -> Result<Run, SimError> {
    let cfg = setup.config;
    let mut plant = setup.plant;
    let mut sensors = setup.sensors;
    let names = controller.signal_names();
    let lyap_cols: &[&str] = if setup.lyapunov.is_some() { &lyapunov::COLUMNS } else { &[] };
    let log_cmd = !setup.actuator.is_ideal() || sensors_delay(&sensors);
    let extra: Vec<&str> = log_cmd
        .then_some("tau_cmd")
        .into_iter()
        .chain(if setup.log_measurement { ["x_meas", "theta_meas"].as_slice() } else { &[] }.iter().copied())
        .collect();
    let mut traj = record.then(|| {
        Trajectory::new(
            BASE_COLUMNS
                .iter()
                .chain(extra.iter())
                .chain(names.iter())
                .chain(lyap_cols)
                .map(|s| s.to_string())
                .collect(),
        )
    });
    if let Some(tr) = traj.as_mut() {
        // One row per sample: samples() after the initial one, fewer if the robot falls.
        tr.reserve_rows(usize::try_from(cfg.samples()).unwrap_or(0).saturating_add(1));
    }
    let n_base = BASE_COLUMNS.len() + extra.len();
    let n_ctrl = n_base + names.len();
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
    let mut held = Command::Torque(0.0);
    let mut applied_prev = 0.0;
    let mut next_event = 0usize;
    let needs_accel = sensors.needs_accelerations();
    loop {
        let sp = setup.reference.at(t);
        let measured = if sensors.is_ideal() {
            s
        } else {
            let acc = if needs_accel {
                let d = plant.derivative(t, &s, held);
                [d.x_dot, d.theta_dot]
            } else {
                [0.0; 2]
            };
            let p = plant.model.params();
            sensors.measure(&s, acc, p.wheel_radius, p.gravity, cp)
        };
        let tau_cmd = controller.control(t, cp, &measured, &sp);
        if !tau_cmd.is_finite() {
            return Err(SimError::NonFiniteCommand { t });
        }
        let tau = setup.actuator.limit(sensors.delay(tau_cmd), applied_prev, cp);
        applied_prev = tau;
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
            let mut j = 8;
            if log_cmd {
                row[j] = tau_cmd;
                j += 1;
            }
            if setup.log_measurement {
                row[j] = measured.x;
                row[j + 1] = measured.theta;
            }
            controller.signals(&mut row[n_base..n_ctrl]);
            if let Some(mon) = &setup.lyapunov {
                let v = mon.v(&s, &sp);
                let v_dot = v_prev.map_or(0.0, |p| (v - p) / cp);
                v_prev = Some(v);
                row[n_ctrl..].copy_from_slice(&[
                    v,
                    if v_dot.is_finite() { v_dot } else { 0.0 },
                    mon.v_dot_bound(&s, &sp),
                    LyapunovMonitor::x_norm(&s, &sp),
                ]);
            }
            tr.push(&row);
        }
        if last {
            break;
        }
        held = match (plant.actuation, controller.generalized_force()) {
            (Actuation::FullyActuated, Some(f)) => Command::Generalized(f),
            _ => Command::Torque(tau),
        };
        let command_at = |tt: f64| match setup.open_loop {
            Some(sig) => Command::Torque(sig.at(tt)),
            None => held,
        };
        let t0 = t;
        match cfg.integrator {
            Integrator::Rk4 | Integrator::Euler => {
                for j in 0..m {
                    let tj = t0 + j as f64 * dt;
                    apply_events(&mut plant, setup.events, &mut next_event, tj);
                    let sys = |tt: f64, x: &State<f64>| plant.derivative(tt, x, command_at(tt));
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
                apply_events(&mut plant, setup.events, &mut next_event, t0);
                let sys = |tt: f64, x: &State<f64>| plant.derivative(tt, x, command_at(tt));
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

fn sensors_delay(s: &SensorState) -> bool {
    s.config().delay > 0
}

/// Applies every event due at time `t` (within a nanosecond) to the plant's model.
fn apply_events(plant: &mut Plant, events: &[Event], next: &mut usize, t: f64) {
    while let Some(e) = events.get(*next) {
        if e.time > t + 1e-9 {
            break;
        }
        // Event parameters were validated at load time.
        if let Ok(model) = Model::try_new(e.params) {
            plant.model = model;
        }
        *next += 1;
    }
}

/// Runs a validated scenario with the controller it names, drawing random effects from the
/// scenario's seed on stream `sc.noise_stream`.
pub fn run_scenario(sc: &Scenario, record: bool) -> Result<Run, SimError> {
    let mut plant = sc.plant();
    let samples = sc.sim.samples() as usize;
    for (i, d) in plant.disturbances.iter_mut().enumerate() {
        d.realize(
            &mut generator(sc.seed, sc.noise_stream, NoiseSource::Wind(i)),
            samples,
            sc.sim.control_period,
        );
    }
    let sensors =
        SensorState::new(sc.effects.sensors, generator(sc.seed, sc.noise_stream, NoiseSource::Sensors));
    let setup = Setup {
        plant,
        reference: &sc.reference,
        initial: sc.initial,
        config: sc.sim,
        open_loop: sc.controller.open_loop_signal(),
        name: &sc.name,
        controller_kind: sc.controller.kind(),
        lyapunov: sc.lyapunov_monitor(),
        actuator: sc.effects.actuator,
        log_measurement: !sc.effects.sensors.is_ideal(),
        sensors,
        events: &sc.effects.events,
    };
    let mut c = sc.controller.build().map_err(SimError::Config)?;
    simulate(setup, &mut c, record)
}
