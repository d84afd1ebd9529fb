//! Scenario files: TOML in, a validated [`Scenario`] out.
//!
//! Loading happens in three steps, each with errors that name the file, line and key:
//! 1. the file text is deserialized into [`spec::ScenarioSpec`] (`deny_unknown_fields`: an unknown
//!    key or a wrong type is reported with its line);
//! 2. `--set section.key=value` overrides are applied to the parsed table and deserialized again;
//! 3. every value is range-checked and defaults (the paper's robot and task) fill the gaps.

pub mod edit;
mod effects;
mod error;
mod excitation;
mod for_kind;
mod locate;
pub mod overrides;
pub mod spatial;
pub mod spec;
pub(crate) mod validate;

pub use edit::Edit;
pub use error::ScenarioError;
pub use for_kind::{override_applies, overrides_for_kinds};

use crate::kinds::{ControllerConfig, Registry};
use crate::plant::{Actuation, Plant};
use crate::simulate::SimConfig;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use twip_core::{Model, Params, Reference, State};

/// Every closed-loop controller kind (all but `"open_loop"`), in registry order: what
/// `twip compare --controllers all` runs.
#[must_use]
pub fn closed_loop_kinds() -> Vec<&'static str> {
    Registry::builtin().closed_loop_kinds()
}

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
    /// The spatial robot's settings, with `[plant] model = "spatial"` (`None`: the planar model).
    pub spatial: Option<crate::spatial::SpatialScenario>,
    /// `[excitation]`: what an identification experiment adds to the torque and the setpoint.
    pub excitation: Option<crate::excitation::Excitation>,
    /// Seed of every random effect (wind gusts, sensor noise): top-level key `seed`.
    pub seed: u64,
    /// Which stream of the seed's generator this run draws from (a Monte Carlo sweep sets run
    /// `i` to stream `i`, so results do not depend on threads or sharding). 0 for a single run.
    pub noise_stream: u64,
    /// What validation had to say about settings that are valid but questionable (e.g. the
    /// paper's constants on a robot that is not the paper's): the CLI prints them as `note:`.
    pub notes: Vec<String>,
    /// What [`Scenario::edited`] starts from.
    source: Source,
}

/// The parsed file before any edit, the edits applied, where its paths resolve and the kinds it
/// may name.
#[derive(Clone, Debug)]
pub(crate) struct Source {
    doc: Arc<toml::Table>,
    edits: Vec<Edit>,
    dir: Option<PathBuf>,
    registry: Registry,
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

    /// [`Scenario::from_toml_str`] with the controller kinds of `registry` (the built-in ones
    /// and any added: `docs/CONTROLLERS.md`, "Adding a controller").
    pub fn from_toml_str_in(
        registry: &Registry,
        text: &str,
        origin: &str,
        overrides: &[String],
    ) -> Result<Self, ScenarioError> {
        let dir = Path::new(origin).parent().filter(|d| !d.as_os_str().is_empty());
        Self::load_in(registry, text, origin, dir, overrides)
    }

    fn load(
        text: &str,
        origin: &str,
        dir: Option<&Path>,
        overrides: &[String],
    ) -> Result<Self, ScenarioError> {
        Self::load_in(Registry::builtin(), text, origin, dir, overrides)
    }

    fn load_in(
        registry: &Registry,
        text: &str,
        origin: &str,
        dir: Option<&Path>,
        overrides: &[String],
    ) -> Result<Self, ScenarioError> {
        let edits = overrides::edits_of(origin, overrides)?;
        // `--set controller.kind=K` to another kind runs K with its defaults and the file's
        // belief (the file's keys are for its own kind), as a comparison would.
        let new_kind =
            edits.iter().rev().find(|e| e.key() == "controller.kind").and_then(|e| e.value.as_str());
        if let Some(kind) = new_kind {
            let table: toml::Table =
                toml::from_str(text).map_err(|e| overrides::toml_error(origin, text, &e))?;
            let own = table.get("controller").and_then(|c| c.get("kind")).and_then(toml::Value::as_str);
            if own.unwrap_or(crate::kinds::DEFAULT_CONTROLLER) != kind && registry.entry(kind).is_some() {
                let (_, rewritten) = Self::table_for_kind(table, origin, kind)?;
                let (doc, spec) = overrides::parse_with_edits(&rewritten, origin, &edits)?;
                let source = Source {
                    doc: Arc::new(doc),
                    edits,
                    dir: dir.map(PathBuf::from),
                    registry: registry.clone(),
                };
                return Self::validated(&rewritten, origin, spec, source);
            }
        }
        let (doc, spec) = overrides::parse_with_edits(text, origin, &edits)?;
        let source =
            Source { doc: Arc::new(doc), edits, dir: dir.map(PathBuf::from), registry: registry.clone() };
        Self::validated(text, origin, spec, source)
    }

    /// Validates `spec` (the document of `source` with its edits applied).
    fn validated(
        text: &str,
        origin: &str,
        spec: spec::ScenarioSpec,
        source: Source,
    ) -> Result<Self, ScenarioError> {
        let overrides: Vec<String> = source.edits.iter().map(|e| e.arg.clone()).collect();
        let ctx = validate::Context {
            origin,
            text,
            overrides: &overrides,
            dir: source.dir.clone(),
            registry: &source.registry,
            notes: Default::default(),
        };
        validate::validate(&ctx, spec, source.clone())
    }

    /// This scenario with `edits` applied after its own `--set` overrides, validated again: the
    /// typed way a sweep, a comparison or a grid changes a scenario (the file is not parsed
    /// again). The result's `overrides` list the edits after the scenario's own; its noise stream
    /// is this scenario's.
    ///
    /// ```
    /// use twip_sim::scenario::{Edit, Scenario};
    /// let sc = Scenario::default_with(&[]).unwrap();
    /// let heavy = sc.edited(&[Edit::number("plant.body_mass", 0.7).unwrap()]).unwrap();
    /// assert_eq!(heavy.params.body_mass, 0.7);
    /// assert_eq!(heavy.overrides, ["plant.body_mass=0.7"]);
    /// assert!(sc.edited(&[Edit::number("plant.body_mass", -1.0).unwrap()]).is_err());
    /// ```
    pub fn edited(&self, edits: &[Edit]) -> Result<Self, ScenarioError> {
        let mut source = self.source.clone();
        source.edits.extend_from_slice(edits);
        let (_, spec) = edit::spec_with_edits(&source.doc, &self.origin, &source.edits)?;
        let mut sc = Self::validated(&self.text, &self.origin, spec, source)?;
        sc.noise_stream = self.noise_stream;
        Ok(sc)
    }

    /// The value at the dotted `key` in the scenario file as read (before any edit).
    #[must_use]
    pub fn file_value(&self, key: &str) -> Option<&toml::Value> {
        let path: Vec<String> = key.split('.').map(str::to_string).collect();
        edit::get_path(&self.source.doc, &path)
    }

    /// The scenario's table as run: the file's document with the `--set` overrides and edits
    /// applied (what `twip excite` rewrites into its experiment).
    #[must_use]
    pub fn table(&self) -> toml::Table {
        let mut table = (*self.source.doc).clone();
        for e in &self.source.edits {
            // Each edit was applied to this document when the scenario was validated.
            let _ = edit::set_path(&mut table, &e.path, e.value.clone());
        }
        table
    }

    /// An error about `key` of this scenario, located on its line in the scenario's text.
    #[must_use]
    pub fn error_at(&self, key: &str, message: impl Into<String>) -> ScenarioError {
        ScenarioError {
            line: locate::line_of(&self.text, key),
            ..ScenarioError::at_key(&self.origin, key, message)
        }
    }

    /// The excitation table of one run of this scenario (`None` without `[excitation]`).
    #[must_use]
    pub fn excitation_table(&self) -> Option<crate::excitation::ExcitationTable> {
        self.excitation.map(|e| e.table(self.sim.control_period, self.sim.samples()))
    }

    /// For the fully actuated twin under the robust law: the Lyapunov monitor (true inertia).
    #[must_use]
    pub fn lyapunov_monitor(&self) -> Option<crate::lyapunov::LyapunovMonitor> {
        match (&self.controller, self.actuation) {
            (ControllerConfig::Robust(s), Actuation::FullyActuated) => {
                Some(crate::lyapunov::LyapunovMonitor::new(self.plant().model, s.config.gains))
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

/// The built-in default scenario has one home inside this crate (`src/scenario/fig4.toml`,
/// compiled in by `include_str!`, so the crate packages and builds on its own); the repository's
/// shipped `scenarios/fig4.toml` must stay a byte-identical copy of it.
#[cfg(test)]
mod default_scenario_tests {
    use super::*;

    #[test]
    fn the_shipped_fig4_is_the_built_in_default_byte_for_byte() {
        let shipped = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/fig4.toml");
        let text = std::fs::read(&shipped).unwrap_or_else(|e| panic!("{}: {e}", shipped.display()));
        assert!(
            text == DEFAULT_SCENARIO.as_bytes(),
            "scenarios/fig4.toml differs from the built-in default crates/twip-sim/src/scenario/fig4.toml; \
             edit both (`twip` with no arguments runs the built-in one)"
        );
    }

    #[test]
    fn the_built_in_default_is_the_papers_fig4_and_validates() {
        let sc = Scenario::default_with(&[]).unwrap();
        assert!(sc.name.starts_with("Fig. 4:"), "{}", sc.name);
        assert_eq!(sc.text, DEFAULT_SCENARIO);
    }
}
