//! One run in progress: the sampled-data loop of [`simulate`](super::simulate), a control period
//! at a time.

use super::{BASE_COLUMNS, MEASUREMENT_COLUMNS, Run, Setup, SimError};
use crate::batch::BarePlant;
use crate::effects::Event;
use crate::effects::sensors::SensorState;
use crate::kinds::SimController;
use crate::lyapunov::{self, LyapunovMonitor};
use crate::metrics::Metrics;
use crate::plant::{Actuation, Command, Plant};
use crate::trajectory::Trajectory;
use twip_core::integrate::{Dopri5Config, System, dopri5_advance, euler_step, rk4_step};
use twip_core::{Integrator, Model, Setpoint, State};

/// How a run stands after a control sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Sample {
    /// The run goes on: [`Stepper::advance`] integrates to the next sample.
    Continue,
    /// That was the last sample of the run's duration.
    Finished,
    /// That was the sample after a fall: the tilt passed `fall_angle` at `t` \[s\] (the sample's
    /// time), and the run ends there.
    Fell {
        /// The fall time \[s\].
        t: f64,
    },
}

/// One run in progress, advanced a control period at a time by [`simulate`](super::simulate)
/// (and two at a time by [`crate::batch`]): [`sample`](Self::sample) measures, controls and
/// records at the current time, [`advance`](Self::advance) integrates the plant to the next
/// sample.
pub(crate) struct Stepper<'a, 'c, C> {
    setup: Setup<'a>,
    controller: &'c mut C,
    /// The recorded rows, when recording.
    trajectory: Option<Trajectory>,
    /// The row being filled (allocated once).
    row: Vec<f64>,
    /// `tau_cmd` is logged (the actuator or a delay changes the command).
    log_tau_cmd: bool,
    /// The row's first column of the controller's signals (after the base and optional columns).
    first_signal_column: usize,
    /// The row's first column of the Lyapunov monitor's values (after the controller's signals).
    first_lyapunov_column: usize,
    /// Spong's V at the previous sample (its rate is a finite difference).
    previous_v: Option<f64>,
    metrics: Metrics,
    /// Samples after the initial one: the run's length.
    samples_total: u64,
    /// Integrator steps per control period (RK4 and semi-implicit Euler).
    substeps: u64,
    /// Dormand–Prince's tolerances.
    dopri5_config: Dopri5Config<f64>,
    /// Dormand–Prince's first trial substep for the next period (its last suggestion).
    dopri5_h: f64,
    /// The plant's true state at `time`.
    state: State<f64>,
    /// Integrator steps taken (accepted substeps for Dormand–Prince).
    integrator_steps: u64,
    /// When the tilt passed `fall_angle`, once it has.
    fall_time: Option<f64>,
    /// The current sample: 0 at `t = 0`, `samples_total` at the end.
    sample_index: u64,
    /// The current sample's time \[s\] (the fall time after a fall).
    time: f64,
    /// What the zero-order hold applies until the next sample.
    held_command: Command,
    /// The torque applied at the previous sample (where the actuator's rate limit starts).
    previous_torque: f64,
    /// The first parameter event not applied yet.
    next_event: usize,
    /// The sensors need the plant's accelerations (an IMU).
    sensors_need_accelerations: bool,
    /// The sensors pass the true state through (checked once: sensors do not change in a run).
    ideal_sensors: bool,
}

impl<'a, 'c, C: SimController> Stepper<'a, 'c, C> {
    pub(crate) fn new(setup: Setup<'a>, controller: &'c mut C, record: bool) -> Self {
        let cfg = setup.config;
        let names = controller.signal_names();
        let lyap_cols: &[&str] = if setup.lyapunov.is_some() { &lyapunov::COLUMNS } else { &[] };
        let log_tau_cmd = !setup.actuator.is_ideal() || sensors_delay(&setup.sensors);
        let measured: &[&str] = if setup.log_measurement { &MEASUREMENT_COLUMNS } else { &[] };
        let extra: Vec<&str> = log_tau_cmd
            .then_some("tau_cmd")
            .into_iter()
            .chain(setup.excitation.is_some().then_some("tau_excitation"))
            .chain(measured.iter().copied())
            .collect();
        let mut trajectory = record.then(|| {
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
        if let Some(tr) = trajectory.as_mut() {
            // One row per sample: samples() after the initial one, fewer if the robot falls.
            tr.reserve_rows(usize::try_from(cfg.samples()).unwrap_or(0).saturating_add(1));
        }
        let first_signal_column = BASE_COLUMNS.len() + extra.len();
        let first_lyapunov_column = first_signal_column + names.len();
        let sensors_need_accelerations = setup.sensors.needs_accelerations();
        let ideal_sensors = setup.sensors.is_ideal();
        Self {
            trajectory,
            row: vec![0.0; first_lyapunov_column + lyap_cols.len()],
            log_tau_cmd,
            first_signal_column,
            first_lyapunov_column,
            previous_v: None,
            metrics: Metrics::new(setup.reference.start, setup.reference.target),
            samples_total: cfg.samples(),
            substeps: cfg.substeps(),
            dopri5_config: Dopri5Config::default(),
            dopri5_h: cfg.dt,
            state: setup.initial,
            integrator_steps: 0,
            fall_time: None,
            sample_index: 0,
            time: 0.0,
            held_command: Command::Torque(0.0),
            previous_torque: 0.0,
            next_event: 0,
            sensors_need_accelerations,
            ideal_sensors,
            setup,
            controller,
        }
    }

    /// The control sample at the current time: measure, control, limit, record.
    #[inline]
    pub(crate) fn sample(&mut self) -> Result<Sample, SimError> {
        let (sp, measured) = self.measure();
        let tau_cmd = self.control(&sp, &measured);
        self.command(&sp, &measured, tau_cmd)
    }

    /// The setpoint and what the sensors report at the current sample.
    #[inline]
    pub(crate) fn measure(&mut self) -> (Setpoint<f64>, State<f64>) {
        let setup = &mut self.setup;
        let cp = setup.config.control_period;
        let (t, s) = (self.time, self.state);
        let sp = match &setup.excitation {
            None => setup.reference.at(t),
            Some(e) => e.setpoint(t, setup.reference.at(t)),
        };
        let measured = if self.ideal_sensors {
            s
        } else {
            let acc = if self.sensors_need_accelerations {
                let d = setup.plant.derivative(t, &s, self.held_command);
                [d.x_dot, d.theta_dot]
            } else {
                [0.0; 2]
            };
            let p = setup.plant.model.params();
            setup.sensors.measure(&s, acc, p.wheel_radius, p.gravity, cp)
        };
        (sp, measured)
    }

    /// The controller's torque command for what it measured and the setpoint.
    #[inline]
    pub(crate) fn control(&mut self, sp: &Setpoint<f64>, measured: &State<f64>) -> f64 {
        self.controller.control(self.time, self.setup.config.control_period, measured, sp)
    }

    /// The rest of a sample once the controller answered `tau_control` to `measured` and `sp`:
    /// the excitation's torque, delay, limits, metrics, the trajectory row, the held command.
    #[inline]
    pub(crate) fn command(
        &mut self,
        sp: &Setpoint<f64>,
        measured: &State<f64>,
        tau_control: f64,
    ) -> Result<Sample, SimError> {
        let setup = &mut self.setup;
        let cp = setup.config.control_period;
        let (t, s) = (self.time, self.state);
        let sp = *sp;
        if !tau_control.is_finite() {
            return Err(SimError::NonFiniteCommand { t });
        }
        // The command issued: the controller's, plus the excitation's torque (added only when
        // there is one, so that runs without keep their exact arithmetic).
        let (tau_cmd, tau_excitation) = match &setup.excitation {
            None => (tau_control, 0.0),
            Some(e) => {
                let x = e.torque(self.sample_index);
                (tau_control + x, x)
            }
        };
        let tau = setup.actuator.limit(setup.sensors.delay(tau_cmd), self.previous_torque, cp);
        self.previous_torque = tau;
        let outcome = match self.fall_time {
            Some(t) => Sample::Fell { t },
            None if self.sample_index == self.samples_total => Sample::Finished,
            None => Sample::Continue,
        };
        let last = outcome != Sample::Continue;
        self.metrics.sample(t, &s, tau, if last { 0.0 } else { cp });
        if let Some(tr) = self.trajectory.as_mut() {
            let row = &mut self.row;
            let base = BASE_COLUMNS.len();
            row[..base].copy_from_slice(&[
                t,
                s.x,
                s.theta,
                s.x_dot,
                s.theta_dot,
                tau,
                sp.x,
                self.controller.theta_ref(),
            ]);
            let mut j = base;
            if self.log_tau_cmd {
                row[j] = tau_cmd;
                j += 1;
            }
            if setup.excitation.is_some() {
                row[j] = tau_excitation;
                j += 1;
            }
            if setup.log_measurement {
                row[j..j + 3].copy_from_slice(&[measured.x, measured.theta, measured.theta_dot]);
            }
            self.controller.signals(&mut row[self.first_signal_column..self.first_lyapunov_column]);
            if let Some(mon) = &setup.lyapunov {
                let v = mon.v(&s, &sp);
                let v_dot = self.previous_v.map_or(0.0, |p| (v - p) / cp);
                self.previous_v = Some(v);
                row[self.first_lyapunov_column..].copy_from_slice(&[
                    v,
                    if v_dot.is_finite() { v_dot } else { 0.0 },
                    mon.v_dot_bound(&s, &sp),
                    LyapunovMonitor::x_norm(&s, &sp),
                ]);
            }
            tr.push(row);
        }
        if !last {
            self.held_command = match (setup.plant.actuation, self.controller.generalized_force()) {
                (Actuation::FullyActuated, Some(f)) => Command::Generalized(f),
                _ => Command::Torque(tau),
            };
        }
        Ok(outcome)
    }

    /// Integrates the plant over one control period with the held command, stopping early at a
    /// fall; then moves the clock to the next sample.
    #[inline]
    pub(crate) fn advance(&mut self) -> Result<(), SimError> {
        let cfg = self.setup.config;
        let (cp, dt) = (cfg.control_period, cfg.dt);
        let held = self.held_command;
        let open_loop = self.setup.open_loop;
        let command_at = |tt: f64| match open_loop {
            Some(sig) => Command::Torque(sig.at(tt)),
            None => held,
        };
        let t0 = self.time;
        let mut s = self.state;
        match cfg.integrator {
            Integrator::Rk4 | Integrator::Euler => {
                for j in 0..self.substeps {
                    let tj = t0 + j as f64 * dt;
                    self.apply_events_due(tj);
                    let plant = &self.setup.plant;
                    s = match BarePlant::of(plant, open_loop, held) {
                        // The fast path of `crate::batch` (the same operations on a copy of the model).
                        Some(bare) => step(cfg.integrator, &bare, tj, &s, dt),
                        None => {
                            let sys = |tt: f64, x: &State<f64>| plant.derivative(tt, x, command_at(tt));
                            step(cfg.integrator, &sys, tj, &s, dt)
                        }
                    };
                    self.integrator_steps += 1;
                    if self.check_state(&s, tj + dt)? {
                        break;
                    }
                }
            }
            Integrator::Dopri5 => {
                self.apply_events_due(t0);
                let plant = &self.setup.plant;
                let sys = |tt: f64, x: &State<f64>| plant.derivative(tt, x, command_at(tt));
                let out = dopri5_advance(&sys, t0, &s, cp, self.dopri5_h, &self.dopri5_config)
                    .map_err(|source| SimError::Integrator { t: t0, source })?;
                s = out.state;
                self.dopri5_h = out.next_h;
                self.integrator_steps += u64::from(out.accepted);
                self.check_state(&s, t0 + cp)?;
            }
        }
        self.end_period(s);
        Ok(())
    }

    /// Ends a control period that one integrator step of `dt` from the current sample, taken
    /// elsewhere ([`crate::batch`]), covered with the result `s`: as [`advance`](Self::advance)
    /// ends such a period.
    #[inline]
    pub(crate) fn end_single_step(&mut self, s: State<f64>) -> Result<(), SimError> {
        let te = self.time + self.setup.config.dt;
        self.integrator_steps += 1;
        self.check_state(&s, te)?;
        self.end_period(s);
        Ok(())
    }

    /// Checks the state `s` an integration ended in at `te`: an error if it is not finite, `true`
    /// (and the fall time noted) if the robot fell.
    #[inline]
    fn check_state(&mut self, s: &State<f64>, te: f64) -> Result<bool, SimError> {
        if !s.is_finite() {
            return Err(SimError::NonFiniteState { t: te, state: s.to_array() });
        }
        let fell = s.theta.abs() > self.setup.config.fall_angle;
        if fell {
            self.fall_time = Some(te);
        }
        Ok(fell)
    }

    /// Moves to the next sample with the plant in state `s`.
    #[inline]
    fn end_period(&mut self, s: State<f64>) {
        self.state = s;
        self.sample_index += 1;
        self.time = self.fall_time.unwrap_or(self.sample_index as f64 * self.setup.config.control_period);
    }

    /// Applies the parameter events due at `t`.
    #[inline]
    pub(crate) fn apply_events_due(&mut self, t: f64) {
        let setup = &mut self.setup;
        apply_events(&mut setup.plant, setup.events, &mut self.next_event, t);
    }

    /// `true` when a control period is a single RK4 step of `dt`.
    #[inline]
    pub(crate) fn is_single_rk4_step(&self) -> bool {
        self.setup.config.integrator == Integrator::Rk4 && self.substeps == 1
    }

    /// The current sample's time \[s\].
    #[inline]
    pub(crate) fn time(&self) -> f64 {
        self.time
    }

    /// The plant's true state now.
    #[inline]
    pub(crate) fn state(&self) -> &State<f64> {
        &self.state
    }

    /// The integrator step \[s\].
    #[inline]
    pub(crate) fn dt(&self) -> f64 {
        self.setup.config.dt
    }

    /// The held torque, when the plant under it takes the bare plant's fast path.
    #[inline]
    pub(crate) fn bare_torque(&self) -> Option<f64> {
        BarePlant::torque(&self.setup.plant, self.setup.open_loop, self.held_command)
    }

    /// The plant's true model now.
    #[inline]
    pub(crate) fn model(&self) -> &Model<f64> {
        &self.setup.plant.model
    }

    /// The plant's derivative under the held command (or the open-loop signal), as
    /// [`advance`](Self::advance) integrates it.
    #[inline]
    pub(crate) fn derivative(&self, t: f64, x: &State<f64>) -> State<f64> {
        let command = match self.setup.open_loop {
            Some(sig) => Command::Torque(sig.at(t)),
            None => self.held_command,
        };
        self.setup.plant.derivative(t, x, command)
    }

    /// The run's metrics and trajectory.
    pub(crate) fn finish(self) -> Run {
        let summary = self.metrics.finish(
            self.setup.name,
            self.setup.controller_kind,
            &self.state,
            self.fall_time,
            self.integrator_steps,
        );
        Run { summary, trajectory: self.trajectory }
    }
}

/// One fixed step of `integrator` (RK4 or semi-implicit Euler).
#[inline(always)]
fn step<S: System<f64>>(integrator: Integrator, sys: &S, t: f64, s: &State<f64>, h: f64) -> State<f64> {
    if integrator == Integrator::Rk4 { rk4_step(sys, t, s, h) } else { euler_step(sys, t, s, h) }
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
