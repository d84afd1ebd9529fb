//! The sampled-data loop: a controller sampled every `control_period`, its command held
//! (zero-order hold) across integrator steps of size `dt`, like firmware on a real robot.
//!
//! [`simulate`] is the plain loop: one run's stepper (`stepper.rs`) takes a control sample
//! (measure, control, limit, record), which tells whether the run goes on, has finished or has
//! fallen, and then advances the plant to the next sample. The fast paths (two runs in lock step
//! for sweeps, [`simulate_pair`] and [`run_scenario_pair`], re-exported here from
//! [`crate::batch`], and the bare plant's copy of the model that `advance` hooks in) live in
//! [`crate::batch`]; they give bit for bit what the plain loop gives (`tests/lock_step.rs`).

mod stepper;

pub use crate::batch::{run_scenario_pair, simulate_pair};
pub(crate) use stepper::{Sample, Stepper};

use crate::effects::sensors::SensorState;
use crate::effects::{Actuator, Event, NoiseSource, generator};
use crate::excitation::ExcitationTable;
use crate::kinds::{Built, SimController};
use crate::lyapunov::LyapunovMonitor;
use crate::metrics::Summary;
use crate::plant::Plant;
use crate::scenario::Scenario;
use crate::signal::TorqueSignal;
use crate::trajectory::Trajectory;
use twip_core::integrate::StepError;
use twip_core::{Integrator, Reference, State};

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
    /// `true` when the sensors are not ideal (adds the [`MEASUREMENT_COLUMNS`]).
    pub log_measurement: bool,
    /// Parameter changes, sorted by time.
    pub events: &'a [Event],
    /// What an identification experiment adds to the torque command and the setpoint (adds the
    /// column `tau_excitation`).
    pub excitation: Option<ExcitationTable>,
}

/// The fixed leading columns of `trajectory.csv`.
pub const BASE_COLUMNS: [&str; 8] = ["t", "x", "theta", "x_dot", "theta_dot", "tau", "x_ref", "theta_ref"];

/// What the controller measured, logged when the sensors are not ideal: the position, the tilt
/// and the gyro's tilt rate it saw.
pub const MEASUREMENT_COLUMNS: [&str; 3] = ["x_meas", "theta_meas", "theta_dot_meas"];

/// Runs `controller` on `setup`; `record` keeps one trajectory row per control sample.
///
/// At each sample: the sensors measure the true state, the controller computes a command, the
/// delay line and the actuator limits act on it, and the result is held while the integrator
/// advances the plant (applying any parameter event at the first step starting at or after its
/// time). An excitation's torque is added to the controller's output before the delay and the
/// limits, its moves to the setpoint the controller sees (`x_ref`). The `tau` column is the
/// command actually held (after delay and limits); `tau_cmd` is the command issued (the
/// controller's output plus the excitation's torque, `tau_excitation`) when they differ.
pub fn simulate<C: SimController>(
    setup: Setup<'_>,
    controller: &mut C,
    record: bool,
) -> Result<Run, SimError> {
    let mut sim = Stepper::new(setup, controller, record);
    while sim.sample()? == Sample::Continue {
        sim.advance()?;
    }
    Ok(sim.finish())
}

/// Runs a validated scenario with the controller it names, drawing random effects from the
/// scenario's seed on stream `sc.noise_stream`.
pub fn run_scenario(sc: &Scenario, record: bool) -> Result<Run, SimError> {
    if let Some(spatial) = &sc.spatial {
        return crate::spatial::run_spatial(sc, spatial, record);
    }
    match sc.controller.build().map_err(SimError::Config)? {
        Built::Builtin(mut c) => simulate(setup_of(sc), &mut c, record),
        Built::Custom(mut c) => simulate(setup_of(sc), &mut c, record),
    }
}

/// What [`simulate`] needs of a scenario besides the controller, with the random parts of the
/// disturbances and sensors drawn from the scenario's seed on stream `sc.noise_stream`.
pub(crate) fn setup_of(sc: &Scenario) -> Setup<'_> {
    let plant = realized_plant(sc);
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
        excitation: sc.excitation_table(),
    }
}

/// The scenario's plant with its disturbances' random parts drawn from the scenario's seed on
/// stream `sc.noise_stream` (what every run, planar or spatial, starts from).
pub(crate) fn realized_plant(sc: &Scenario) -> Plant {
    let mut plant = sc.plant();
    let samples = sc.sim.samples() as usize;
    for (i, d) in plant.disturbances.iter_mut().enumerate() {
        d.realize(
            &mut generator(sc.seed, sc.noise_stream, NoiseSource::Wind(i)),
            samples,
            sc.sim.control_period,
        );
    }
    plant
}
