//! The spatial robot in time: two wheels, two motor torques, a heading controller and a path
//! follower beside the planar controller (docs/TURNING.md).
//!
//! A scenario with `[plant] model = "spatial"` runs here instead of [`crate::simulate`]'s planar
//! loop: the planar controller drives the sum channel `tau_left + tau_right` on the planar part
//! of the state (arc length `x`, tilt, their rates), the heading controller drives the difference
//! `tau_right - tau_left`, and, with a `[path]`, the path follower turns the robot's pose into both
//! channels' setpoints. The rows of `trajectory.csv` carry [`SPATIAL_COLUMNS`] after the planar
//! base columns (and [`PATH_COLUMNS`] with a path); `summary.json` gains a `turning` object
//! ([`TurningSummary`]).

mod heading_reference;
mod path_shape;
mod plant;
mod stepper;
mod summary;

pub use heading_reference::{HEADING_REFERENCE_KINDS, HeadingReference};
pub use path_shape::{PATH_KINDS, PathScenario, PathShape};
pub use plant::SpatialPlant;
pub use summary::{TurningMetrics, TurningSummary, WheelLift};

use crate::effects::sensors::SensorState;
use crate::effects::{NoiseSource, generator};
use crate::kinds::Built;
use crate::scenario::Scenario;
use crate::simulate::{Run, SimError};
use stepper::{SpatialSetup, Steering, simulate_spatial};
use twip_core::control::heading::HeadingLaw;
use twip_core::spatial::{SpatialModel, SpatialParams, SpatialState};

/// A change of the spatial plant's parameters at a time (`[[event]]` of a spatial scenario).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialEvent {
    /// When it takes effect \[s\] (as [`crate::effects::Event`]).
    pub time: f64,
    /// The plant's parameters from then on.
    pub params: SpatialParams<f64>,
}

/// The heading controller of `[controller.heading]`: its kind's name and the validated law
/// (`None` for an open-loop run, whose wheels get equal torques).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingChoice {
    /// The kind, as in the scenario (`"pd"`, `"lqr"`, `"adaptive_robust"`).
    pub kind: &'static str,
    /// The law, in its reset state.
    pub law: Option<HeadingLaw<f64>>,
}

/// What a scenario with `[plant] model = "spatial"` adds to the planar one.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialScenario {
    /// The true robot.
    pub params: SpatialParams<f64>,
    /// The controllers' belief (the planar controller's `[controller.nominal]` with the spatial
    /// keys of the same table).
    pub belief: SpatialParams<f64>,
    /// The initial state (the planar `[initial]` with the pose).
    pub initial: SpatialState<f64>,
    /// The heading controller.
    pub heading: HeadingChoice,
    /// The heading setpoint when no path steers.
    pub heading_reference: HeadingReference,
    /// The path to follow, if any.
    pub path: Option<PathScenario>,
    /// Parameter changes, sorted by time.
    pub events: Vec<SpatialEvent>,
}

/// Runs a validated spatial scenario (as [`crate::simulate::run_scenario`] runs a planar one;
/// it calls this for a spatial scenario).
pub fn run_spatial(sc: &Scenario, spatial: &SpatialScenario, record: bool) -> Result<Run, SimError> {
    let mut heading = spatial.heading.law;
    match sc.controller.build().map_err(SimError::Config)? {
        Built::Builtin(mut c) => simulate_spatial(setup_of(sc, spatial), &mut c, &mut heading, record),
        Built::Custom(mut c) => simulate_spatial(setup_of(sc, spatial), &mut c, &mut heading, record),
    }
}

/// What a spatial run needs besides its controllers, with the random parts drawn from the
/// scenario's seed on its noise stream (the same generators as a planar run).
fn setup_of<'a>(sc: &'a Scenario, spatial: &'a SpatialScenario) -> SpatialSetup<'a> {
    let planar = crate::simulate::realized_plant(sc);
    let model = SpatialModel::try_new(spatial.params).unwrap_or_else(|_| unreachable!("validated"));
    let plant = SpatialPlant {
        model,
        friction: planar.friction,
        disturbances: planar.disturbances,
        slope: planar.slope,
        motor: planar.motor,
    };
    let steering = match &spatial.path {
        Some(p) => Steering::Path(Box::new(p.follower())),
        None => Steering::Reference { position: &sc.reference, heading: spatial.heading_reference },
    };
    SpatialSetup {
        plant,
        initial: spatial.initial,
        config: sc.sim,
        steering,
        open_loop: sc.controller.open_loop_signal(),
        open_loop_wheels: sc.controller.open_loop_wheels(),
        actuator: sc.effects.actuator,
        sensors: SensorState::new(
            sc.effects.sensors,
            generator(sc.seed, sc.noise_stream, NoiseSource::Sensors),
        ),
        log_measurement: !sc.effects.sensors.is_ideal(),
        events: &spatial.events,
        name: &sc.name,
        controller_kind: sc.controller.kind(),
    }
}

/// The columns a spatial run adds after [`crate::simulate::BASE_COLUMNS`] (whose `tau` is then the
/// sum `tau_left + tau_right` and whose `x` is the arc length): the axle midpoint in the world
/// plane \[m\], the heading \[rad\] and its rate \[rad/s\], the two wheel torques held \[N·m\], the
/// heading setpoint and its rate, and the two wheels' normal forces \[N\] (a negative one: that
/// wheel would lift).
pub const SPATIAL_COLUMNS: [&str; 10] =
    ["X", "Y", "psi", "psi_dot", "tau_left", "tau_right", "psi_ref", "psi_dot_ref", "N_left", "N_right"];

/// The columns a spatial run with a `[path]` adds after [`SPATIAL_COLUMNS`]: the path's reference
/// point \[m\], the signed cross-track error (positive: the robot is left of the path, seen along
/// its direction) \[m\] and the heading error `psi - psi_path` wrapped to `(-pi, pi]` \[rad\].
pub const PATH_COLUMNS: [&str; 4] = ["X_ref", "Y_ref", "cross_track", "heading_error"];
