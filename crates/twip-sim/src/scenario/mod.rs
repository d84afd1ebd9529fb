//! Scenario files: TOML in, a validated [`Scenario`] out.
//!
//! Loading happens in three steps, each with errors that name the file, line and key:
//! 1. the file text is deserialized into [`spec::ScenarioSpec`] (`deny_unknown_fields`: an unknown
//!    key or a wrong type is reported with its line);
//! 2. `--set section.key=value` overrides are applied to the parsed table and deserialized again;
//! 3. every value is range-checked and defaults (the paper's robot and task) fill the gaps.

mod baselines;
mod effects;
mod error;
mod locate;
pub mod overrides;
pub mod spec;
mod validate;

pub use baselines::closed_loop_kinds;
pub use error::ScenarioError;

use crate::controllers::ControllerConfig;
use crate::plant::{Actuation, Plant};
use crate::simulate::SimConfig;
use std::path::{Path, PathBuf};
use twip_core::{Model, Params, Reference, State};

/// The built-in default scenario: the paper's Fig. 4 (`scenarios/fig4.toml`, compiled in).
pub const DEFAULT_SCENARIO: &str = include_str!("fig4.toml");

/// Reads a scenario file: its text and its origin (the path as displayed in errors).
pub(crate) fn read_text(path: &Path) -> Result<(String, String), ScenarioError> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
        message: format!("cannot read the scenario file: {e}"),
        io: Some(e),
        ..ScenarioError::at_key(&origin, "", "")
    })?;
    Ok((text, origin))
}

/// A validated scenario, ready to run.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Human-readable name.
    pub name: String,
    /// Where it was read from (a path, or `<built-in default>`).
    pub origin: String,
    /// The scenario file's text as read (before overrides).
    pub text: String,
    /// The `--set` overrides applied, as given.
    pub overrides: Vec<String>,
    /// True parameters of the simulated robot.
    pub params: Params<f64>,
    /// How the controller's command enters the plant.
    pub actuation: Actuation,
    /// Initial state.
    pub initial: State<f64>,
    /// Timing.
    pub sim: SimConfig,
    /// Position reference.
    pub reference: Reference<f64>,
    /// The controller.
    pub controller: ControllerConfig,
    /// Friction, disturbances, actuator, sensors, events.
    pub effects: crate::effects::Effects,
    /// Seed of every random effect (wind gusts, sensor noise): top-level key `seed`.
    pub seed: u64,
    /// Which stream of the seed's generator this run draws from (a Monte Carlo sweep sets run
    /// `i` to stream `i`, so results do not depend on threads or sharding). 0 for a single run.
    pub noise_stream: u64,
}

impl Scenario {
    /// Reads and validates the scenario at `path`, applying `--set` overrides (`section.key=value`).
    pub fn from_file(path: &Path, overrides: &[String]) -> Result<Self, ScenarioError> {
        let (text, origin) = read_text(path)?;
        Self::load(&text, &origin, path.parent(), overrides)
    }

    /// Validates a scenario given as TOML text; `origin` names it in errors and, when it is a
    /// path, relative paths inside the scenario (torque files) resolve against its directory, as
    /// with [`Scenario::from_file`] (otherwise against the current directory).
    pub fn from_toml_str(text: &str, origin: &str, overrides: &[String]) -> Result<Self, ScenarioError> {
        let dir = Path::new(origin).parent().filter(|d| !d.as_os_str().is_empty());
        Self::load(text, origin, dir, overrides)
    }

    /// The built-in default scenario (the paper's Fig. 4), with overrides.
    pub fn default_with(overrides: &[String]) -> Result<Self, ScenarioError> {
        Self::load(DEFAULT_SCENARIO, "<built-in default scenario>", None, overrides)
    }

    fn load(
        text: &str,
        origin: &str,
        dir: Option<&Path>,
        overrides: &[String],
    ) -> Result<Self, ScenarioError> {
        let spec = overrides::parse_with_overrides(text, origin, overrides)?;
        let ctx = validate::Context { origin, text, overrides, dir: dir.map(PathBuf::from) };
        validate::validate(&ctx, spec)
    }

    /// For the fully actuated twin under the robust law: the Lyapunov monitor (true inertia).
    #[must_use]
    pub fn lyapunov_monitor(&self) -> Option<crate::lyapunov::LyapunovMonitor> {
        match (&self.controller, self.actuation) {
            (ControllerConfig::Robust { config, .. }, Actuation::FullyActuated) => {
                Some(crate::lyapunov::LyapunovMonitor::new(self.plant().model, config.gains))
            }
            _ => None,
        }
    }

    /// The plant to simulate.
    #[must_use]
    pub fn plant(&self) -> Plant {
        // Params were validated at load time.
        let model = Model::try_new(self.params).unwrap_or_else(|_| unreachable!("validated"));
        let e = &self.effects;
        Plant {
            model,
            actuation: self.actuation,
            friction: e.friction,
            disturbances: e.disturbances.clone(),
            slope: e.slope,
            motor: e.actuator.motor,
        }
    }
}
