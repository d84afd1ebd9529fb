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
        /// \[rad\]
        #[serde(default)]
        phase: f64,
    },
    /// `{ kind = "file", path }`: CSV `t,tau`, linearly interpolated; relative to the scenario file.
    File {
        /// Path of the CSV file.
        path: String,
    },
}

/// A gain given as one number or as the diagonal `[a, b]` of a 2×2 matrix.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(untagged)]
pub enum GainSpec {
    /// `lambda = 20` means `diag(20, 20)`.
    Scalar(f64),
    /// `lambda = [20, 20]`.
    Diagonal([f64; 2]),
}

impl GainSpec {
    /// The diagonal.
    #[must_use]
    pub fn diagonal(self) -> [f64; 2] {
        match self {
            Self::Scalar(v) => [v, v],
            Self::Diagonal(d) => d,
        }
    }
}

/// `[controller.fuzzy]`: the Table 1 controller's scale factors and defuzzifier.
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FuzzySpec {
    /// `E` \[rad\].
    pub e_scale: Option<f64>,
    /// `DE` [rad/s].
    pub de_scale: Option<f64>,
    /// `U` [N·m].
    pub u_scale: Option<f64>,
    /// `"centroid"`, `"bisector"` or `"mom"`.
    pub defuzz: Option<String>,
}

/// `[controller.adapt]`: the adaptive uncertainty bound.
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AdaptSpec {
    /// Turn the adaptation on or off.
    pub enabled: Option<bool>,
    /// `γ`.
    pub gamma: Option<f64>,
    /// Leakage [1/s].
    pub leak: Option<f64>,
    /// Initial and resting bound.
    pub rho0: Option<f64>,
    /// Cap on the bound.
    pub rho_max: Option<f64>,
}

/// `[controller]` with `kind = "adaptive_robust_fuzzy"` (the cascade) or `"slotine_li"`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CascadeSpec {
    /// `Λ` (only `Λ11` is used by the cascade).
    pub lambda: Option<GainSpec>,
    /// `K` (only `K11` is used by the cascade).
    pub k: Option<GainSpec>,
    /// Time-scale `N`.
    pub time_scale: Option<f64>,
    /// `"paper"` (the constants for the paper's robot) or `"auto"` (derived from the belief).
    pub scaling: Option<String>,
    /// Bound `ρ` \[kg\].
    pub rho: Option<f64>,
    /// Boundary layer `ε` [m²/s³].
    pub eps: Option<f64>,
    /// Largest tilt reference \[rad\].
    pub theta_max: Option<f64>,
    /// Slotine–Li adaptation gain for `π1` (kind `"slotine_li"` only).
    pub gamma: Option<f64>,
    /// Inner fuzzy loop.
    pub fuzzy: Option<FuzzySpec>,
    /// Adaptive bound.
    pub adapt: Option<AdaptSpec>,
    /// The controller's belief of the plant.
    pub nominal: Option<ParamsSpec>,
}

/// `[controller]` with `kind = "robust"`: the paper's law applied literally.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobustSpec {
    /// `Λ`.
    pub lambda: Option<GainSpec>,
    /// `K`.
    pub k: Option<GainSpec>,
    /// Bound `ρ`.
    pub rho: Option<f64>,
    /// Boundary layer `ε`.
    pub eps: Option<f64>,
    /// `"projection"` (default) or `"plus_fuzzy"`; on a fully actuated plant the vector is applied.
    pub combine: Option<String>,
    /// Slotine–Li gains `Γ = diag(..)` for the four parameters.
    pub slotine_li: Option<[f64; 4]>,
    /// Fuzzy controller of the `"plus_fuzzy"` combination.
    pub fuzzy: Option<FuzzySpec>,
    /// Adaptive bound (off unless given).
    pub adapt: Option<AdaptSpec>,
    /// The controller's belief of the plant.
    pub nominal: Option<ParamsSpec>,
}

/// `[controller]` with `kind = "fuzzy"`: Table 1 balance only.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FuzzyOnlySpec {
    /// Scale factors and defuzzifier.
    pub fuzzy: Option<FuzzySpec>,
    /// The controller's belief of the plant (unused by this kind; accepted for comparisons).
    pub nominal: Option<ParamsSpec>,
}
