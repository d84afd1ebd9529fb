//! The scenario file as written: every key optional (`None` means "the paper's default").

use serde::Deserialize;

/// The whole scenario file.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScenarioSpec {
    /// Human-readable name.
    pub name: Option<String>,
    /// Free text describing the scenario.
    pub description: Option<String>,
    /// True physical parameters of the simulated robot.
    pub plant: ParamsSpec,
    /// Initial state.
    pub initial: InitialSpec,
    /// Timing and termination.
    pub simulation: SimulationSpec,
    /// Position reference.
    pub reference: ReferenceSpec,
    /// The controller (a table with `kind` and that kind's keys).
    pub controller: Option<toml::Table>,
}

/// `[plant]` (and `[controller.nominal]`): the seven physical parameters.
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ParamsSpec {
    /// `Mw` [kg].
    pub wheel_mass: Option<f64>,
    /// `Jw` [kg·m²].
    pub wheel_inertia: Option<f64>,
    /// `Mp` [kg].
    pub body_mass: Option<f64>,
    /// `Jp` [kg·m²].
    pub body_inertia: Option<f64>,
    /// `l` [m].
    pub com_distance: Option<f64>,
    /// `r` [m].
    pub wheel_radius: Option<f64>,
    /// `g` [m/s²].
    pub gravity: Option<f64>,
    /// `[plant]` only: `"underactuated"` (default) or `"fully_actuated"`.
    pub actuation: Option<String>,
}

/// `[initial]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialSpec {
    /// [m]
    pub x: Option<f64>,
    /// [rad]
    pub theta: Option<f64>,
    /// [m/s]
    pub x_dot: Option<f64>,
    /// [rad/s]
    pub theta_dot: Option<f64>,
}

/// `[simulation]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationSpec {
    /// [s]
    pub duration: Option<f64>,
    /// [s]
    pub dt: Option<f64>,
    /// [s]
    pub control_period: Option<f64>,
    /// `"rk4"`, `"euler"` or `"dopri5"`.
    pub integrator: Option<String>,
    /// [rad], in (0, pi].
    pub fall_angle: Option<f64>,
}

/// `[reference]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReferenceSpec {
    /// `"min_jerk"`, `"step"` or `"hold"`.
    pub kind: Option<String>,
    /// Final position [m].
    pub target: Option<f64>,
    /// Duration of the move [s].
    pub duration: Option<f64>,
}

/// `[controller]` with `kind = "open_loop"`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OpenLoopSpec {
    /// The torque signal.
    pub torque: Option<TorqueSpec>,
}

/// An open-loop torque signal.
#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TorqueSpec {
    /// `{ kind = "constant", value }` [N·m].
    Constant {
        /// [N·m]
        #[serde(default)]
        value: f64,
    },
    /// `{ kind = "sine", amplitude, omega, phase }`.
    Sine {
        /// [N·m]
        amplitude: f64,
        /// [rad/s]
        omega: f64,
        /// [rad]
        #[serde(default)]
        phase: f64,
    },
    /// `{ kind = "file", path }`: CSV `t,tau`, linearly interpolated; relative to the scenario file.
    File {
        /// Path of the CSV file.
        path: String,
    },
}
