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
    /// Seed of every random effect (a non-negative integer).
    pub seed: Option<i64>,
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
    /// `[friction]`.
    pub friction: Option<FrictionSpec>,
    /// `[[disturbance]]` entries.
    pub disturbance: Vec<DisturbanceSpec>,
    /// `[actuator]`.
    pub actuator: Option<ActuatorSpec>,
    /// `[sensors]`.
    pub sensors: Option<SensorsSpec>,
    /// `[[event]]` entries.
    pub event: Vec<EventSpec>,
    /// `[heading]`: the heading reference of a spatial run without a path.
    pub heading: Option<HeadingSpec>,
    /// `[path]`: the plane path a spatial run follows.
    pub path: Option<PathSpec>,
    /// `[excitation]`: the identification experiment's excitation (planar model).
    pub excitation: Option<ExcitationSpec>,
}

/// `[plant]` (and `[controller.nominal]`): the seven physical parameters.
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ParamsSpec {
    /// `Mw` \[kg\].
    pub wheel_mass: Option<f64>,
    /// `Jw` [kg·m²].
    pub wheel_inertia: Option<f64>,
    /// `Mp` \[kg\].
    pub body_mass: Option<f64>,
    /// `Jp` [kg·m²].
    pub body_inertia: Option<f64>,
    /// `l` \[m\].
    pub com_distance: Option<f64>,
    /// `r` \[m\].
    pub wheel_radius: Option<f64>,
    /// `g` [m/s²].
    pub gravity: Option<f64>,
    /// `[plant]` only: `"underactuated"` (default) or `"fully_actuated"`.
    pub actuation: Option<String>,
    /// `[controller.nominal]` only: where the values not given come from, `"plant"` (default:
    /// the controller believes the robot of `[plant]`) or `"paper"` (the paper's robot).
    pub from: Option<String>,
    /// `[plant]` only: `"planar"` (default: one torque, no heading) or `"spatial"` (two wheels,
    /// two torques, heading and plane position: docs/TURNING.md).
    pub model: Option<String>,
    /// `d` \[m\] (spatial model).
    pub track_width: Option<f64>,
    /// The body's roll inertia [kg·m²] (spatial model).
    pub body_roll_inertia: Option<f64>,
    /// The body's yaw inertia [kg·m²] (spatial model).
    pub body_yaw_inertia: Option<f64>,
    /// Both wheels' inertia about a diameter [kg·m²] (spatial model).
    pub wheel_diametral_inertia: Option<f64>,
}

impl ParamsSpec {
    /// The four spatial values in the order of [`twip_core::spatial::SPATIAL_PARAM_NAMES`].
    #[must_use]
    pub fn spatial_values(&self) -> [Option<f64>; 4] {
        [self.track_width, self.body_roll_inertia, self.body_yaw_inertia, self.wheel_diametral_inertia]
    }

    /// The seven values in the order of [`twip_core::params::PARAM_NAMES`], for writing.
    pub fn values_mut(&mut self) -> [&mut Option<f64>; 7] {
        [
            &mut self.wheel_mass,
            &mut self.wheel_inertia,
            &mut self.body_mass,
            &mut self.body_inertia,
            &mut self.com_distance,
            &mut self.wheel_radius,
            &mut self.gravity,
        ]
    }

    /// The seven values in the order of [`twip_core::params::PARAM_NAMES`] (`None`: not given).
    #[must_use]
    pub fn values(&self) -> [Option<f64>; 7] {
        let mut copy = self.clone();
        copy.values_mut().map(|v| *v)
    }

    /// Fills every value not given from `defaults` (in the order of `PARAM_NAMES`).
    pub fn fill(&mut self, defaults: [f64; 7]) {
        for (slot, d) in self.values_mut().into_iter().zip(defaults) {
            slot.get_or_insert(d);
        }
    }
}

/// `[initial]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialSpec {
    /// \[m\]
    pub x: Option<f64>,
    /// \[rad\]
    pub theta: Option<f64>,
    /// [m/s]
    pub x_dot: Option<f64>,
    /// [rad/s]
    pub theta_dot: Option<f64>,
    /// The axle midpoint's world `X` \[m\] (spatial model).
    #[serde(rename = "X")]
    pub px: Option<f64>,
    /// The axle midpoint's world `Y` \[m\] (spatial model).
    #[serde(rename = "Y")]
    pub py: Option<f64>,
    /// Heading \[rad\], counter-clockwise from `X` (spatial model).
    pub psi: Option<f64>,
    /// Heading rate \[rad/s\] (spatial model).
    pub psi_dot: Option<f64>,
}

/// `[simulation]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationSpec {
    /// \[s\]
    pub duration: Option<f64>,
    /// \[s\]
    pub dt: Option<f64>,
    /// \[s\]
    pub control_period: Option<f64>,
    /// `"rk4"`, `"euler"` or `"dopri5"`.
    pub integrator: Option<String>,
    /// \[rad\], in (0, pi].
    pub fall_angle: Option<f64>,
}

/// `[reference]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReferenceSpec {
    /// `"min_jerk"`, `"step"` or `"hold"`.
    pub kind: Option<String>,
    /// Final position \[m\].
    pub target: Option<f64>,
    /// Duration of the move \[s\].
    pub duration: Option<f64>,
}

/// `[friction]`: viscous and Coulomb friction at the wheel–ground contact and in the motor bearing.
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FrictionSpec {
    /// Viscous rolling friction on the wheel axle \[N·s/m\].
    pub wheel_viscous: Option<f64>,
    /// Coulomb rolling friction \[N\].
    pub wheel_coulomb: Option<f64>,
    /// Viscous friction of the motor bearing on the body–wheel relative rate \[N·m·s/rad\].
    pub bearing_viscous: Option<f64>,
    /// Coulomb friction of the motor bearing \[N·m\].
    pub bearing_coulomb: Option<f64>,
    /// Width of the smooth Coulomb regularization `tanh(v / width)` (m/s at the wheel, rad/s in the bearing).
    pub smoothing: Option<f64>,
}

/// One `[[disturbance]]` entry.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DisturbanceSpec {
    /// A horizontal force on the body at a height above the axle, for a while.
    Push {
        /// Force \[N\] (positive toward +x).
        force: f64,
        /// Height above the axle \[m\] (default: the plant's com_distance).
        height: Option<f64>,
        /// Start time \[s\].
        start: f64,
        /// Duration \[s\].
        duration: f64,
    },
    /// Wind: a mean force plus first-order-filtered Gaussian gusts, on the body at a height.
    Wind {
        /// Mean force \[N\].
        #[serde(default)]
        mean: f64,
        /// Standard deviation of the gust force \[N\].
        #[serde(default)]
        gust_std: f64,
        /// Correlation time of the gusts \[s\].
        gust_time_constant: Option<f64>,
        /// Height above the axle \[m\] (default: com_distance).
        height: Option<f64>,
    },
    /// A torque added to the motor torque: a step, a pulse or a sine.
    Torque {
        /// `"step"`, `"pulse"` or `"sine"`.
        shape: String,
        /// Step/pulse value \[N·m\].
        value: Option<f64>,
        /// Sine amplitude \[N·m\].
        amplitude: Option<f64>,
        /// Sine angular frequency \[rad/s\].
        omega: Option<f64>,
        /// Sine phase \[rad\].
        phase: Option<f64>,
        /// Start time \[s\].
        start: Option<f64>,
        /// Pulse duration \[s\].
        duration: Option<f64>,
    },
    /// Ground inclination (positive: uphill toward +x).
    Slope {
        /// Inclination \[rad\], |angle| < pi/4.
        angle: f64,
    },
}

/// `[actuator]`: what stands between the controller's torque and the wheel.
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ActuatorSpec {
    /// Largest |torque| \[N·m\].
    pub torque_limit: Option<f64>,
    /// Largest torque change per second \[N·m/s\].
    pub rate_limit: Option<f64>,
    /// Wheel encoder counts per revolution (quantizes the measured wheel position).
    pub encoder_counts: Option<f64>,
    /// A DC motor with a voltage-mode driver.
    pub motor: Option<MotorSpec>,
}

/// `[actuator.motor]`: quasi-static DC motor (no inductance).
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotorSpec {
    /// Winding resistance \[Ω\].
    pub resistance: Option<f64>,
    /// Torque constant = back-EMF constant \[N·m/A\] = \[V·s/rad\].
    pub torque_constant: Option<f64>,
    /// Gear ratio (motor turns per wheel turn).
    pub gear_ratio: Option<f64>,
    /// Supply voltage \[V\].
    pub supply_voltage: Option<f64>,
    /// `"current"` (default: back-EMF compensated torque control) or `"voltage"`.
    pub driver: Option<String>,
}

/// Per-channel values `{ x, theta, x_dot, theta_dot }`.
#[derive(Debug, Default, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ChannelSpec {
    /// \[m\]
    pub x: Option<f64>,
    /// \[rad\]
    pub theta: Option<f64>,
    /// \[m/s\]
    pub x_dot: Option<f64>,
    /// \[rad/s\]
    pub theta_dot: Option<f64>,
}

/// `[sensors]`.
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorsSpec {
    /// Standard deviation of additive Gaussian noise per channel.
    pub noise: Option<ChannelSpec>,
    /// Constant bias per channel.
    pub bias: Option<ChannelSpec>,
    /// Measurement-to-actuation delay in control samples.
    pub delay: Option<i64>,
    /// Tilt from a gyro and an accelerometer through a complementary filter.
    pub imu: Option<ImuSpec>,
}

/// `[sensors.imu]`.
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImuSpec {
    /// Gyro noise standard deviation \[rad/s\].
    pub gyro_noise: Option<f64>,
    /// Gyro bias \[rad/s\].
    pub gyro_bias: Option<f64>,
    /// Accelerometer noise standard deviation per axis \[m/s²\].
    pub accel_noise: Option<f64>,
    /// IMU distance from the axle along the body \[m\].
    pub height: Option<f64>,
    /// Complementary-filter time constant \[s\].
    pub filter_time_constant: Option<f64>,
}

/// One `[[event]]`: a change of plant parameters at a time (e.g. a rider steps on).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EventSpec {
    /// When \[s\].
    pub time: f64,
    /// New values of `[plant]` parameters.
    pub plant: ParamsSpec,
}

/// `[heading]`: what the heading does when no `[path]` steers it (spatial model).
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HeadingSpec {
    /// `"hold"` (default: keep the initial heading), `"turn"` (a minimum-jerk turn by `angle`
    /// over `duration` from `start`) or `"spin"` (turn at `rate`, reached over `ramp` from `start`).
    pub kind: Option<String>,
    /// The turn's angle \[rad\] (`turn`; positive counter-clockwise).
    pub angle: Option<f64>,
    /// The spin's rate \[rad/s\] (`spin`).
    pub rate: Option<f64>,
    /// When the turn or spin begins \[s\].
    pub start: Option<f64>,
    /// How long the turn takes \[s\] (`turn`).
    pub duration: Option<f64>,
    /// How long the spin takes to reach its rate \[s\] (`spin`).
    pub ramp: Option<f64>,
}

/// `[path]`: a plane path and how the robot follows it (spatial model).
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PathSpec {
    /// `"line"`, `"circle"`, `"figure_eight"`, `"waypoints"` or `"file"`.
    pub kind: Option<String>,
    /// Cruise speed along the path \[m/s\].
    pub speed: Option<f64>,
    /// Where the path starts (`line`, `circle`, `figure_eight`): `[X, Y]` \[m\].
    pub start: Option<[f64; 2]>,
    /// The path's initial direction \[rad\] (`line`, `circle`, `figure_eight`).
    pub heading: Option<f64>,
    /// Length \[m\] (`line`).
    pub length: Option<f64>,
    /// Radius \[m\] (`circle`, and each lobe of `figure_eight`).
    pub radius: Option<f64>,
    /// Number of turns (`circle`).
    pub turns: Option<f64>,
    /// `"ccw"` (default) or `"cw"` (`circle`).
    pub direction: Option<String>,
    /// The waypoints `[[X, Y], ...]` \[m\] (`waypoints`).
    pub points: Option<Vec<[f64; 2]>>,
    /// A CSV file with columns `X,Y` (`file`; relative to the scenario file).
    pub file: Option<String>,
    /// Radius of the arcs that round the corners of `waypoints` and `file` paths \[m\].
    pub corner_radius: Option<f64>,
    /// Largest acceleration along the path \[m/s²\].
    pub max_accel: Option<f64>,
    /// Largest lateral (centripetal) acceleration on curves \[m/s²\].
    pub max_lateral_accel: Option<f64>,
    /// Largest yaw rate \[rad/s\].
    pub max_yaw_rate: Option<f64>,
    /// The line-of-sight look-ahead distance \[m\].
    pub lookahead: Option<f64>,
    /// The heading reference filter's bandwidth \[rad/s\].
    pub heading_bandwidth: Option<f64>,
    /// Half-width of the projection's search window \[m\].
    pub window: Option<f64>,
}

/// `[excitation]`: signals added to the torque command and the position setpoint.
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExcitationSpec {
    /// When the excitation begins \[s\].
    pub start: Option<f64>,
    /// When it ends \[s\].
    pub end: Option<f64>,
    /// Seed of the PRBS (a non-negative integer).
    pub seed: Option<i64>,
    /// `[excitation.prbs]`.
    pub prbs: Option<PrbsSpec>,
    /// `[excitation.multisine]`.
    pub multisine: Option<MultisineSpec>,
    /// `[excitation.moves]`.
    pub moves: Option<MovesSpec>,
}

/// `[excitation.prbs]`: a maximum-length binary sequence on the torque.
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PrbsSpec {
    /// ±amplitude \[N·m\].
    pub amplitude: Option<f64>,
    /// How long each bit is held \[s\].
    pub hold: Option<f64>,
    /// The shift register's order (the period is `2^order − 1` bits).
    pub order: Option<i64>,
}

/// `[excitation.multisine]`: a sum of cosines on the torque.
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MultisineSpec {
    /// The peak of the sum \[N·m\].
    pub amplitude: Option<f64>,
    /// The lowest line \[Hz\].
    pub f_min: Option<f64>,
    /// The highest line \[Hz\].
    pub f_max: Option<f64>,
    /// The number of lines.
    pub count: Option<i64>,
    /// `"log"` (default) or `"linear"`.
    pub spacing: Option<String>,
}

/// `[excitation.moves]`: position setpoint steps.
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MovesSpec {
    /// How far either side of the reference \[m\].
    pub amplitude: Option<f64>,
    /// From one move to the same side again \[s\].
    pub period: Option<f64>,
    /// How long each move takes \[s\].
    pub transition: Option<f64>,
}
