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
use twip_core::arith::Arith;
use twip_core::integrate::{Dopri5Config, StepError, dopri5_advance, euler_step, rk4_step};
use twip_core::lanes::{F64x2, ModelX2, rk4_step_pair};
use twip_core::{Controller, Integrator, Model, Reference, Setpoint, State};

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
    let mut sim = Stepper::new(setup, controller, record);
    while !sim.sample()? {
        sim.advance()?;
    }
    Ok(sim.finish())
}

/// Two independent runs (recording off) advanced in lock step: sample A, sample B, advance A,
/// advance B. Each result is exactly what [`simulate`] returns for that run alone; the point is
/// speed. One run's sample is a chain of dependent floating-point work, so a core left with one
/// chain waits on latencies; two interleaved chains fill those waits (`docs/PERFORMANCE.md`).
pub fn simulate_pair<C: Controller<f64>>(
    (setup_a, controller_a): (Setup<'_>, &mut C),
    (setup_b, controller_b): (Setup<'_>, &mut C),
) -> (Result<Run, SimError>, Result<Run, SimError>) {
    let mut a = Stepper::new(setup_a, controller_a, false);
    let mut b = Stepper::new(setup_b, controller_b, false);
    // `None` while a run goes on; `Some(Ok)` once its last sample is taken, `Some(Err)` on failure.
    let mut done_a: Option<Result<(), SimError>> = None;
    let mut done_b: Option<Result<(), SimError>> = None;
    // Notes a sample's outcome: `Ok(true)` (its last sample) ends the run, an error fails it.
    let settle = |done: &mut Option<Result<(), SimError>>, outcome: Result<bool, SimError>| match outcome {
        Ok(false) => {}
        Ok(true) => *done = Some(Ok(())),
        Err(e) => *done = Some(Err(e)),
    };
    let sample = |sim: &mut Stepper<'_, '_, C>, done: &mut Option<Result<(), SimError>>| {
        if done.is_none() {
            settle(done, sim.sample());
        }
    };
    let advance = |sim: &mut Stepper<'_, '_, C>, done: &mut Option<Result<(), SimError>>| {
        if done.is_none()
            && let Err(e) = sim.advance()
        {
            *done = Some(Err(e));
        }
    };
    while done_a.is_none() || done_b.is_none() {
        if done_a.is_none() && done_b.is_none() {
            // Both controllers back to back, so that their work interleaves too.
            let ((spa, ma), (spb, mb)) = (a.measure(), b.measure());
            let tau_a = a.controller.control(a.t, a.setup.config.control_period, &ma, &spa);
            let tau_b = b.controller.control(b.t, b.setup.config.control_period, &mb, &spb);
            for (sim, (sp, m, tau), done) in
                [(&mut a, (spa, ma, tau_a), &mut done_a), (&mut b, (spb, mb, tau_b), &mut done_b)]
            {
                settle(done, sim.command(&sp, &m, tau));
            }
        } else {
            sample(&mut a, &mut done_a);
            sample(&mut b, &mut done_b);
        }
        let both = done_a.is_none() && done_b.is_none() && a.setup.config.dt == b.setup.config.dt;
        if both && a.single_rk4_step() && b.single_rk4_step() {
            // The common case: both periods are one RK4 step, interleaved stage by stage
            // (`rk4_step_pair`, bit for bit the two `rk4_step`s of `advance`).
            let dt = a.setup.config.dt;
            let (sa, sb) = if let (Some(tau_a), Some(tau_b)) = (a.bare_torque(), b.bare_torque()) {
                // Both bare plants under a torque: one RK4 step of two-lane vectors
                // (`twip_core::lanes`), each lane bit for bit its own `rk4_step`.
                let models = ModelX2::new(&a.setup.plant.model, &b.setup.plant.model);
                let tau = F64x2::new(tau_a, tau_b);
                let s = rk4_step(
                    &models.under(tau),
                    F64x2::new(a.t, b.t),
                    &ModelX2::join(&a.s, &b.s),
                    F64x2::splat(dt),
                );
                ModelX2::split(&s)
            } else {
                let fa = |t: f64, x: &State<f64>| a.derivative(t, x);
                let fb = |t: f64, x: &State<f64>| b.derivative(t, x);
                rk4_step_pair((&fa, a.t, &a.s), (&fb, b.t, &b.s), dt)
            };
            for (sim, s, done) in [(&mut a, sa, &mut done_a), (&mut b, sb, &mut done_b)] {
                let te = sim.t + dt;
                sim.steps += 1;
                match sim.check_state(&s, te) {
                    Ok(_) => sim.end_period(s),
                    Err(e) => *done = Some(Err(e)),
                }
            }
        } else {
            advance(&mut a, &mut done_a);
            advance(&mut b, &mut done_b);
        }
    }
    let finish = |sim: Stepper<'_, '_, C>, done: Option<Result<(), SimError>>| match done {
        Some(Err(e)) => Err(e),
        _ => Ok(sim.finish()),
    };
    (finish(a, done_a), finish(b, done_b))
}

/// One run in progress, advanced a control period at a time by [`simulate`] and
/// [`simulate_pair`]: [`sample`](Self::sample) measures, controls and records at the current
/// time, [`advance`](Self::advance) integrates the plant to the next sample.
struct Stepper<'a, 'c, C> {
    setup: Setup<'a>,
    controller: &'c mut C,
    traj: Option<Trajectory>,
    /// The row being recorded (allocated once).
    row: Vec<f64>,
    /// `tau_cmd` is logged (the actuator or a delay changes the command).
    log_cmd: bool,
    n_base: usize,
    n_ctrl: usize,
    v_prev: Option<f64>,
    metrics: Metrics,
    /// Samples after the initial one.
    n: u64,
    /// Integrator steps per sample.
    m: u64,
    dp_cfg: Dopri5Config<f64>,
    dp_h: f64,
    s: State<f64>,
    steps: u64,
    fall_time: Option<f64>,
    k: u64,
    t: f64,
    held: Command,
    applied_prev: f64,
    next_event: usize,
    needs_accel: bool,
    /// The sensors pass the true state through (checked once: sensors do not change in a run).
    ideal_sensors: bool,
}

impl<'a, 'c, C: Controller<f64>> Stepper<'a, 'c, C> {
    fn new(setup: Setup<'a>, controller: &'c mut C, record: bool) -> Self {
        let cfg = setup.config;
        let names = controller.signal_names();
        let lyap_cols: &[&str] = if setup.lyapunov.is_some() { &lyapunov::COLUMNS } else { &[] };
        let log_cmd = !setup.actuator.is_ideal() || sensors_delay(&setup.sensors);
        let extra: Vec<&str> = log_cmd
            .then_some("tau_cmd")
            .into_iter()
            .chain(
                if setup.log_measurement { ["x_meas", "theta_meas"].as_slice() } else { &[] }.iter().copied(),
            )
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
        let needs_accel = setup.sensors.needs_accelerations();
        let ideal_sensors = setup.sensors.is_ideal();
        Self {
            traj,
            row: vec![0.0; n_ctrl + lyap_cols.len()],
            log_cmd,
            n_base,
            n_ctrl,
            v_prev: None,
            metrics: Metrics::new(setup.reference.start, setup.reference.target),
            n: cfg.samples(),
            m: cfg.substeps(),
            dp_cfg: Dopri5Config::default(),
            dp_h: cfg.dt,
            s: setup.initial,
            steps: 0,
            fall_time: None,
            k: 0,
            t: 0.0,
            held: Command::Torque(0.0),
            applied_prev: 0.0,
            next_event: 0,
            needs_accel,
            ideal_sensors,
            setup,
            controller,
        }
    }

    /// The control sample at the current time: measure, control, limit, record. `Ok(true)` when
    /// it was the run's last sample (the end, or the sample after a fall).
    #[inline]
    fn sample(&mut self) -> Result<bool, SimError> {
        let (sp, measured) = self.measure();
        let tau_cmd = self.controller.control(self.t, self.setup.config.control_period, &measured, &sp);
        self.command(&sp, &measured, tau_cmd)
    }

    /// The setpoint and what the sensors report at the current sample.
    #[inline]
    fn measure(&mut self) -> (Setpoint<f64>, State<f64>) {
        let setup = &mut self.setup;
        let cp = setup.config.control_period;
        let (t, s) = (self.t, self.s);
        let sp = setup.reference.at(t);
        let measured = if self.ideal_sensors {
            s
        } else {
            let acc = if self.needs_accel {
                let d = setup.plant.derivative(t, &s, self.held);
                [d.x_dot, d.theta_dot]
            } else {
                [0.0; 2]
            };
            let p = setup.plant.model.params();
            setup.sensors.measure(&s, acc, p.wheel_radius, p.gravity, cp)
        };
        (sp, measured)
    }

    /// The rest of a sample once the controller answered `tau_cmd` to `measured` and `sp`:
    /// delay, limits, metrics, the trajectory row, the held command.
    #[inline]
    fn command(&mut self, sp: &Setpoint<f64>, measured: &State<f64>, tau_cmd: f64) -> Result<bool, SimError> {
        let setup = &mut self.setup;
        let cp = setup.config.control_period;
        let (t, s) = (self.t, self.s);
        let sp = *sp;
        if !tau_cmd.is_finite() {
            return Err(SimError::NonFiniteCommand { t });
        }
        let tau = setup.actuator.limit(setup.sensors.delay(tau_cmd), self.applied_prev, cp);
        self.applied_prev = tau;
        let last = self.k == self.n || self.fall_time.is_some();
        self.metrics.sample(t, &s, tau, if last { 0.0 } else { cp });
        if let Some(tr) = self.traj.as_mut() {
            let row = &mut self.row;
            row[..8].copy_from_slice(&[
                t,
                s.x,
                s.theta,
                s.x_dot,
                s.theta_dot,
                tau,
                sp.x,
                self.controller.theta_ref(),
            ]);
            let mut j = 8;
            if self.log_cmd {
                row[j] = tau_cmd;
                j += 1;
            }
            if setup.log_measurement {
                row[j] = measured.x;
                row[j + 1] = measured.theta;
            }
            self.controller.signals(&mut row[self.n_base..self.n_ctrl]);
            if let Some(mon) = &setup.lyapunov {
                let v = mon.v(&s, &sp);
                let v_dot = self.v_prev.map_or(0.0, |p| (v - p) / cp);
                self.v_prev = Some(v);
                row[self.n_ctrl..].copy_from_slice(&[
                    v,
                    if v_dot.is_finite() { v_dot } else { 0.0 },
                    mon.v_dot_bound(&s, &sp),
                    LyapunovMonitor::x_norm(&s, &sp),
                ]);
            }
            tr.push(row);
        }
        if !last {
            self.held = match (setup.plant.actuation, self.controller.generalized_force()) {
                (Actuation::FullyActuated, Some(f)) => Command::Generalized(f),
                _ => Command::Torque(tau),
            };
        }
        Ok(last)
    }

    /// Integrates the plant over one control period with the held command, stopping early at a
    /// fall; then moves the clock to the next sample.
    #[inline]
    fn advance(&mut self) -> Result<(), SimError> {
        let cfg = self.setup.config;
        let (cp, dt) = (cfg.control_period, cfg.dt);
        let held = self.held;
        let open_loop = self.setup.open_loop;
        let command_at = |tt: f64| match open_loop {
            Some(sig) => Command::Torque(sig.at(tt)),
            None => held,
        };
        let t0 = self.t;
        let mut s = self.s;
        match cfg.integrator {
            Integrator::Rk4 | Integrator::Euler => {
                for j in 0..self.m {
                    let tj = t0 + j as f64 * dt;
                    let setup = &mut self.setup;
                    apply_events(&mut setup.plant, setup.events, &mut self.next_event, tj);
                    let plant = &setup.plant;
                    s = match (plant.is_bare(), open_loop, held) {
                        // The common case on a copy of the model (the same operations as
                        // `Plant::derivative` without effects): a lone fig4 run is about 12 %
                        // faster this way (measured with `bench_scaling pair`).
                        (true, None, Command::Torque(tau)) => {
                            let model = plant.model;
                            let sys = |_: f64, x: &State<f64>| model.derivative(x, tau);
                            step(cfg.integrator, &sys, tj, &s, dt)
                        }
                        _ => {
                            let sys = |tt: f64, x: &State<f64>| plant.derivative(tt, x, command_at(tt));
                            step(cfg.integrator, &sys, tj, &s, dt)
                        }
                    };
                    self.steps += 1;
                    if self.check_state(&s, tj + dt)? {
                        break;
                    }
                }
            }
            Integrator::Dopri5 => {
                let setup = &mut self.setup;
                apply_events(&mut setup.plant, setup.events, &mut self.next_event, t0);
                let plant = &setup.plant;
                let sys = |tt: f64, x: &State<f64>| plant.derivative(tt, x, command_at(tt));
                let out = dopri5_advance(&sys, t0, &s, cp, self.dp_h, &self.dp_cfg)
                    .map_err(|source| SimError::Integrator { t: t0, source })?;
                s = out.state;
                self.dp_h = out.next_h;
                self.steps += u64::from(out.accepted);
                self.check_state(&s, t0 + cp)?;
            }
        }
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
        self.s = s;
        self.k += 1;
        self.t = self.fall_time.unwrap_or(self.k as f64 * self.setup.config.control_period);
    }

    /// For [`simulate_pair`]: `true` when this period is a single RK4 step, with the events due
    /// now applied.
    #[inline]
    fn single_rk4_step(&mut self) -> bool {
        let setup = &mut self.setup;
        apply_events(&mut setup.plant, setup.events, &mut self.next_event, self.t);
        setup.config.integrator == Integrator::Rk4 && self.m == 1
    }

    /// The held motor torque when the plant is bare and closed-loop: then the plant's
    /// derivative is exactly `Model::derivative` under it.
    #[inline]
    fn bare_torque(&self) -> Option<f64> {
        match (self.setup.open_loop, self.held) {
            (None, Command::Torque(tau)) if self.setup.plant.is_bare() => Some(tau),
            _ => None,
        }
    }

    /// The plant's derivative under the held command (or the open-loop signal), as [`advance`]
    /// integrates it.
    ///
    /// [`advance`]: Self::advance
    #[inline]
    fn derivative(&self, t: f64, x: &State<f64>) -> State<f64> {
        let command = match self.setup.open_loop {
            Some(sig) => Command::Torque(sig.at(t)),
            None => self.held,
        };
        self.setup.plant.derivative(t, x, command)
    }

    /// The run's metrics and trajectory.
    fn finish(self) -> Run {
        let summary = self.metrics.finish(
            self.setup.name,
            self.setup.controller_kind,
            &self.s,
            self.fall_time,
            self.steps,
        );
        Run { summary, trajectory: self.traj }
    }
}

/// One fixed step of `integrator` (RK4 or semi-implicit Euler).
#[inline(always)]
fn step<S: twip_core::integrate::System<f64>>(
    integrator: Integrator,
    sys: &S,
    t: f64,
    s: &State<f64>,
    h: f64,
) -> State<f64> {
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

/// Runs a validated scenario with the controller it names, drawing random effects from the
/// scenario's seed on stream `sc.noise_stream`.
pub fn run_scenario(sc: &Scenario, record: bool) -> Result<Run, SimError> {
    let mut c = sc.controller.build().map_err(SimError::Config)?;
    simulate(setup_of(sc), &mut c, record)
}

/// [`run_scenario`] of two scenarios (recording off), advanced in lock step by
/// [`simulate_pair`]: each result is the one `run_scenario(sc, false)` gives, the two together
/// about 9 % faster on one core than one after the other (what sweeps use).
pub fn run_scenario_pair(a: &Scenario, b: &Scenario) -> (Result<Run, SimError>, Result<Run, SimError>) {
    match (a.controller.build(), b.controller.build()) {
        (Ok(mut ca), Ok(mut cb)) => simulate_pair((setup_of(a), &mut ca), (setup_of(b), &mut cb)),
        (ca, cb) => (
            ca.map_err(SimError::Config).and_then(|mut c| simulate(setup_of(a), &mut c, false)),
            cb.map_err(SimError::Config).and_then(|mut c| simulate(setup_of(b), &mut c, false)),
        ),
    }
}

/// What [`simulate`] needs of a scenario besides the controller, with the random parts of the
/// disturbances and sensors drawn from the scenario's seed on stream `sc.noise_stream`.
fn setup_of(sc: &Scenario) -> Setup<'_> {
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
    Setup {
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
    }
}
