//! The registry of controller kinds: every kind a scenario may name is described once, here.
//!
//! A kind is a [`KindEntry`] (its name, one line about it, its documented `[controller]` keys,
//! whether it closes the loop, and its validation, which turns the kind's table into a validated
//! [`ControllerConfig`]) plus, for the built-in kinds, a settings type implementing [`Kind`]
//! (how it is built, its plot subtitle, the numeric value of each key a sweep may vary, its
//! belief of the plant). Scenario validation, `twip compare --controllers all`, `twip roa`,
//! sweeps, figures and the CLI all read this one table ([`Registry::builtin`]).
//!
//! The built-in settings types are listed once in the `kinds!` invocation below, which generates
//! [`ControllerConfig`] and [`AnyController`] (one enum each: the loop stays generic, with no
//! dynamic dispatch on the hot path). A kind from outside this crate (a test fixture, an
//! experiment) needs no variant: it implements [`custom::CustomKind`] and is added to a
//! [`Registry`] with one entry (see `docs/CONTROLLERS.md`, "Adding a controller").
//!
//! ```
//! use twip_sim::kinds::Registry;
//! let reg = Registry::builtin();
//! assert!(reg.closed_loop_kinds().contains(&"lqr"));
//! assert!(!reg.closed_loop_kinds().contains(&"open_loop"));
//! assert!(reg.entry("pid").unwrap().keys().any(|k| k.key == "kp"));
//! ```

mod cascade;
pub(crate) mod common;
pub mod custom;
mod feedback_linearization;
mod fuzzy;
mod open_loop;
mod pd_fuzzy;
mod pid;
mod robust;
mod sim;
mod state_feedback;
mod takagi_sugeno;

pub use cascade::CascadeSettings;
pub use common::{FuzzySpec, GainSpec, display_number};
pub use feedback_linearization::FeedbackLinearizationSettings;
pub use fuzzy::FuzzySettings;
pub use open_loop::{OpenLoop, OpenLoopSettings, TorqueSpec};
pub use pd_fuzzy::PdFuzzySettings;
pub use pid::PidSettings;
pub use robust::RobustSettings;
pub use sim::SimController;
pub use state_feedback::{StateFeedbackDesign, StateFeedbackSettings};
pub use takagi_sugeno::TakagiSugenoSettings;

use crate::plant::Actuation;
use crate::scenario::ScenarioError;
use crate::scenario::validate::Context;
use serde::Deserialize;
use std::borrow::Cow;
use twip_core::{ParamError, Params, Setpoint, State, Telemetry};

/// The controller used when `[controller]` is absent or has no `kind`: the paper's cascade.
pub const DEFAULT_CONTROLLER: &str = "adaptive_robust_fuzzy";

/// One documented `[controller]` key of a kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KeyDoc {
    /// The key under `[controller]` (dotted for sub-tables: `fuzzy.e_scale`).
    pub key: &'static str,
    /// Its default, as written in a scenario file (or a word: `none`, `derived`).
    pub default: &'static str,
    /// What it means, with its unit.
    pub doc: &'static str,
    /// `true` when the key is one number a sweep may vary with `pct(p)` (its validated value is
    /// known: [`ControllerConfig::value`]).
    pub numeric: bool,
}

/// Everything a kind's validation needs besides its table.
pub struct KindCx<'a, 'c> {
    pub(crate) ctx: &'a Context<'c>,
    /// The kind being validated.
    pub kind: &'static str,
    /// How the plant is actuated.
    pub actuation: Actuation,
    /// The controller's sample period \[s\] (for discrete designs).
    pub control_period: f64,
    /// The simulated robot (`[plant]`, validated): what the belief defaults to.
    pub plant: Params<f64>,
}

impl KindCx<'_, '_> {
    /// Deserializes the kind's table (without `kind`) into its spec; an unknown key is named
    /// with its line.
    pub fn spec<T: for<'de> Deserialize<'de>>(&self, table: toml::Table) -> Result<T, ScenarioError> {
        common::kind_spec(self.ctx, self.kind, table)
    }

    /// An error about `key` (a dotted scenario key), located in the file or its `--set`.
    #[must_use]
    pub fn err(&self, key: &str, message: impl Into<String>) -> ScenarioError {
        self.ctx.err(key, message)
    }

    /// `v` (or `default`), which must be a finite number greater than 0.
    pub fn positive(&self, key: &str, v: Option<f64>, default: f64) -> Result<f64, ScenarioError> {
        self.ctx.positive(key, v, default)
    }

    /// `v` (or `default`), which must be a finite number, 0 or greater.
    pub fn nonnegative(&self, key: &str, v: Option<f64>, default: f64) -> Result<f64, ScenarioError> {
        self.ctx.nonnegative(key, v, default)
    }

    /// `[controller.nominal]`: the controller's belief of the plant (values not given come from
    /// `[plant]`, or from the paper's robot with `from = "paper"`).
    pub fn nominal(
        &self,
        spec: Option<&crate::scenario::spec::ParamsSpec>,
    ) -> Result<Params<f64>, ScenarioError> {
        common::nominal(self, spec)
    }

    /// Records a note about a valid but questionable setting (`Scenario::notes`).
    pub fn note(&self, message: impl Into<String>) {
        self.ctx.note(message);
    }
}

/// Validation of one kind: its `[controller]` table (without `kind`) into a configuration.
pub type Validate = fn(&KindCx<'_, '_>, toml::Table) -> Result<ControllerConfig, ScenarioError>;

/// One controller kind, described once.
#[derive(Debug)]
pub struct KindEntry {
    /// The scenario's `kind` string.
    pub name: &'static str,
    /// One line: what it is and where it comes from.
    pub summary: &'static str,
    /// Its `[controller]` keys (besides `kind`), with defaults, in groups (groups are shared
    /// between kinds; [`KindEntry::keys`] flattens them).
    pub key_groups: &'static [&'static [KeyDoc]],
    /// `false` for open loop (no feedback: not compared, no region of attraction).
    pub closed_loop: bool,
    /// `true` when it runs on the fully actuated twin (`plant.actuation = "fully_actuated"`).
    pub fully_actuated: bool,
    /// Validation and load-time design.
    pub validate: Validate,
}

impl KindEntry {
    /// Every documented key of the kind.
    pub fn keys(&self) -> impl Iterator<Item = &'static KeyDoc> {
        self.key_groups.iter().flat_map(|g| g.iter())
    }

    /// `true` when `key` (below `controller.`: `kp`, `fuzzy.e_scale`, `adapt`, `nominal.body_mass`)
    /// is one of the kind's documented keys or a table of them.
    #[must_use]
    pub fn accepts(&self, key: &str) -> bool {
        self.keys().any(|k| match k.key.strip_suffix('*') {
            Some(prefix) => key.starts_with(prefix) || prefix.strip_suffix('.') == Some(key),
            None => k.key == key || k.key.starts_with(&format!("{key}.")),
        })
    }
}

/// The built-in kinds, in the order `--controllers all` runs them.
static BUILTIN: [&KindEntry; 12] = [
    &cascade::ADAPTIVE_ROBUST_FUZZY,
    &cascade::SLOTINE_LI,
    &robust::ENTRY,
    &fuzzy::ENTRY,
    &state_feedback::LQR,
    &state_feedback::DLQR,
    &state_feedback::POLE_PLACEMENT,
    &pid::ENTRY,
    &pd_fuzzy::ENTRY,
    &feedback_linearization::ENTRY,
    &takagi_sugeno::ENTRY,
    &open_loop::ENTRY,
];

/// A table of controller kinds: the built-in ones, optionally with more.
#[derive(Clone, Debug)]
pub struct Registry {
    entries: Cow<'static, [&'static KindEntry]>,
}

static BUILTIN_REGISTRY: Registry = Registry { entries: Cow::Borrowed(&BUILTIN) };

impl Registry {
    /// The kinds twip ships.
    #[must_use]
    pub fn builtin() -> &'static Registry {
        &BUILTIN_REGISTRY
    }

    /// This registry with `entry` added (or replacing the entry of the same name).
    #[must_use]
    pub fn with(&self, entry: &'static KindEntry) -> Registry {
        let mut entries: Vec<&'static KindEntry> =
            self.entries.iter().copied().filter(|e| e.name != entry.name).collect();
        entries.push(entry);
        Registry { entries: Cow::Owned(entries) }
    }

    /// Every entry, in order.
    #[must_use]
    pub fn entries(&self) -> &[&'static KindEntry] {
        &self.entries
    }

    /// The entry named `name`.
    #[must_use]
    pub fn entry(&self, name: &str) -> Option<&'static KindEntry> {
        self.entries.iter().copied().find(|e| e.name == name)
    }

    /// Every kind's name, in order.
    #[must_use]
    pub fn names(&self) -> Vec<&'static str> {
        self.entries.iter().map(|e| e.name).collect()
    }

    /// Every closed-loop kind (all but `"open_loop"`): what `twip compare --controllers all` runs.
    #[must_use]
    pub fn closed_loop_kinds(&self) -> Vec<&'static str> {
        self.entries.iter().filter(|e| e.closed_loop).map(|e| e.name).collect()
    }
}

/// What a built-in kind's validated settings provide.
pub trait Kind {
    /// The controller the settings build.
    type Controller: SimController;
    /// The scenario's `kind` string.
    fn kind(&self) -> &'static str;
    /// Builds a fresh controller (the settings were validated at load time).
    fn build(&self) -> Result<Self::Controller, ParamError>;
    /// One line of the controller's settings, for plots.
    fn subtitle(&self) -> String;
    /// The validated value of `key` (below `controller.`), where it is one number.
    fn value(&self, key: &str) -> Option<f64>;
    /// The controller's belief of the plant (`None` for open loop).
    fn nominal(&self) -> Option<&Params<f64>>;
}

/// Generates [`ControllerConfig`] and [`AnyController`] from the list of built-in settings types.
macro_rules! kinds {
    ($($variant:ident($settings:ty)),* $(,)?) => {
        /// A validated controller configuration (the `[controller]` table of a scenario), one
        /// variant per built-in settings type and [`custom::CustomSettings`] for the rest.
        #[derive(Clone, Debug, PartialEq)]
        pub enum ControllerConfig {
            $(
                #[doc = concat!("See [`", stringify!($settings), "`].")]
                $variant($settings),
            )*
            /// A kind from outside the built-in set (dynamic dispatch).
            Custom(custom::CustomSettings),
        }

        /// Any built-in controller, built from a [`ControllerConfig`] (static dispatch: the
        /// loop is generic over it; custom kinds run as [`Built::Custom`] beside it, so that
        /// their trait object costs the built-in ones nothing).
        #[derive(Debug)]
        pub enum AnyController {
            $(
                #[doc = concat!("Built from [`", stringify!($settings), "`].")]
                $variant(<$settings as Kind>::Controller),
            )*
        }

        impl ControllerConfig {
            /// The scenario's `kind` string of this controller.
            #[must_use]
            pub fn kind(&self) -> &'static str {
                match self {
                    $(Self::$variant(s) => s.kind(),)*
                    Self::Custom(c) => c.kind(),
                }
            }

            /// Builds a fresh controller (configurations were validated at load time).
            pub fn build(&self) -> Result<Built, ParamError> {
                Ok(match self {
                    $(Self::$variant(s) => Built::Builtin(AnyController::$variant(s.build()?)),)*
                    Self::Custom(c) => Built::Custom(c.build()?),
                })
            }

            /// One line of the controller's settings, for plots.
            #[must_use]
            pub fn subtitle(&self) -> String {
                match self {
                    $(Self::$variant(s) => s.subtitle(),)*
                    Self::Custom(c) => c.subtitle(),
                }
            }

            /// The validated value of the dotted key `key` below `controller.` (`"k"`,
            /// `"fuzzy.e_scale"`, `"nominal.body_mass"`), where it is one number.
            #[must_use]
            pub fn value(&self, key: &str) -> Option<f64> {
                if let Some(name) = key.strip_prefix("nominal.") {
                    return self.nominal().and_then(|p| p.get(name));
                }
                match self {
                    $(Self::$variant(s) => s.value(key),)*
                    Self::Custom(c) => c.value(key),
                }
            }

            /// The controller's belief of the plant (`None` for open loop).
            #[must_use]
            pub fn nominal(&self) -> Option<&Params<f64>> {
                match self {
                    $(Self::$variant(s) => s.nominal(),)*
                    Self::Custom(c) => c.nominal(),
                }
            }
        }

        macro_rules! forward {
            ($self_:ident, $c:ident => $e:expr) => {
                match $self_ {
                    $(AnyController::$variant($c) => $e,)*
                }
            };
        }
    };
}

kinds! {
    OpenLoop(OpenLoopSettings),
    Cascade(CascadeSettings),
    Robust(RobustSettings),
    Fuzzy(FuzzySettings),
    StateFeedback(StateFeedbackSettings),
    Pid(PidSettings),
    PdFuzzy(PdFuzzySettings),
    FeedbackLinearization(FeedbackLinearizationSettings),
    TakagiSugeno(TakagiSugenoSettings),
}

/// A freshly built controller.
// Built once per run and unwrapped at once; boxing the large variant would put the hot
// controller behind a pointer for the whole run.
#[allow(clippy::large_enum_variant)]
#[derive(Debug)]
pub enum Built {
    /// A built-in kind (static dispatch).
    Builtin(AnyController),
    /// A kind from outside the built-in set (a trait object).
    Custom(Box<dyn custom::DynController>),
}

impl ControllerConfig {
    /// The open-loop torque signal, evaluated at every integrator stage, if this is open loop.
    #[must_use]
    pub fn open_loop_signal(&self) -> Option<&crate::signal::TorqueSignal> {
        match self {
            Self::OpenLoop(s) => Some(&s.signal),
            _ => None,
        }
    }

    /// The open-loop wheel torques `[left, right]`, if this is open loop and they were given.
    #[must_use]
    pub fn open_loop_wheels(&self) -> Option<&[crate::signal::TorqueSignal; 2]> {
        match self {
            Self::OpenLoop(s) => s.wheels.as_ref(),
            _ => None,
        }
    }
}

impl Telemetry<f64> for AnyController {
    fn theta_ref(&self) -> f64 {
        forward!(self, c => c.theta_ref())
    }
    fn signal_names(&self) -> &'static [&'static str] {
        forward!(self, c => c.signal_names())
    }
    fn signals(&self, out: &mut [f64]) {
        forward!(self, c => c.signals(out))
    }
}

impl SimController for AnyController {
    #[inline]
    fn control(&mut self, t: f64, dt: f64, s: &State<f64>, sp: &Setpoint<f64>) -> f64 {
        forward!(self, c => SimController::control(c, t, dt, s, sp))
    }
    fn reset(&mut self) {
        forward!(self, c => SimController::reset(c))
    }
    fn generalized_force(&self) -> Option<[f64; 2]> {
        forward!(self, c => SimController::generalized_force(c))
    }
}

/// Validates a `[controller]` table against `registry`: picks the kind (default: the paper's
/// cascade), checks it suits the plant's actuation, and hands the rest of the table to the kind.
pub(crate) fn validate(
    ctx: &Context<'_>,
    registry: &Registry,
    mut table: toml::Table,
    actuation: Actuation,
    control_period: f64,
    plant: Params<f64>,
) -> Result<ControllerConfig, ScenarioError> {
    let names = registry.names();
    let kind = match table.remove("kind") {
        None => DEFAULT_CONTROLLER.to_string(),
        Some(toml::Value::String(s)) => s,
        Some(other) => {
            return Err(ctx.err(
                "controller.kind",
                format!("must be a string (got {other}); allowed: {}", common::quoted(&names)),
            ));
        }
    };
    let name = ctx.choice("controller.kind", Some(&kind), DEFAULT_CONTROLLER, &names)?;
    let Some(entry) = registry.entry(name) else {
        return Err(ctx.err("controller.kind", format!("`{name}` is not registered")));
    };
    if actuation == Actuation::FullyActuated && !entry.fully_actuated {
        let ok: Vec<&str> = registry.entries().iter().filter(|e| e.fully_actuated).map(|e| e.name).collect();
        return Err(ctx.err(
            "plant.actuation",
            format!(
                "\"fully_actuated\" works with controller kinds {} only (got \"{name}\")",
                ok.iter().map(|k| format!("\"{k}\"")).collect::<Vec<_>>().join(" and ")
            ),
        ));
    }
    let cx = KindCx { ctx, kind: entry.name, actuation, control_period, plant };
    (entry.validate)(&cx, table)
}

/// The registry keeps `docs/CONTROLLERS.md` ("Adding a controller") honest: every kind runs the
/// paper's task, is listed where it should be, describes itself, and documents every key its
/// table accepts with the default it really has.
#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    /// The fig4 task for `kind` (its own defaults), shortened, with `extra` overrides.
    fn fig4(kind: &str, extra: &[String]) -> Result<Scenario, ScenarioError> {
        let mut set = vec!["simulation.duration=3".to_string()];
        set.extend_from_slice(extra);
        Scenario::default_for_kind(&set, kind)
    }

    #[test]
    fn every_registered_kind_runs_the_papers_task_and_describes_itself() {
        let reg = Registry::builtin();
        for e in reg.entries() {
            let sc = fig4(e.name, &[]).unwrap_or_else(|err| panic!("{}: {err}", e.name));
            assert_eq!(sc.controller.kind(), e.name);
            let run = crate::run_scenario(&sc, false).unwrap_or_else(|err| panic!("{}: {err}", e.name));
            if e.closed_loop && e.name != "robust" {
                assert!(!run.summary.fell, "{} fell on the paper's task", e.name);
            }
            assert_eq!(reg.closed_loop_kinds().contains(&e.name), e.closed_loop, "{}", e.name);
            assert!(!e.summary.is_empty() && e.keys().next().is_some(), "{}: summary and keys", e.name);
            let subtitle = sc.controller.subtitle();
            assert!(subtitle.contains(e.name), "{}: subtitle `{subtitle}` does not name the kind", e.name);
        }
    }

    #[test]
    fn every_documented_default_is_the_real_one() {
        for e in Registry::builtin().entries() {
            let plain = fig4(e.name, &[]).unwrap().controller;
            for k in e.keys().filter(|k| !k.key.contains('*')) {
                // A default written as a TOML value sets the key to what leaving it out gives.
                let Ok(value) = format!("v = {}", k.default).parse::<toml::Table>() else { continue };
                let set = format!("controller.{}={}", k.key, value["v"]);
                let sc = fig4(e.name, std::slice::from_ref(&set))
                    .unwrap_or_else(|err| panic!("{}: {set}: {err}", e.name));
                assert_eq!(sc.controller, plain, "{}: {set} is not the default", e.name);
                if k.numeric {
                    let v = value["v"].as_float().or_else(|| value["v"].as_integer().map(|i| i as f64));
                    assert_eq!(plain.value(k.key), v, "{}: value of `{}`", e.name, k.key);
                }
            }
            if e.keys().any(|k| k.key == "nominal.*") {
                assert_eq!(plain.value("nominal.body_mass"), Some(0.6), "{}: belief", e.name);
            }
        }
    }

    #[test]
    fn every_key_a_kind_accepts_is_documented() {
        for e in Registry::builtin().entries() {
            let err = fig4(e.name, &["controller.no_such_key=1".into()]).unwrap_err().to_string();
            let expected = err.split("expected ").nth(1).unwrap_or_else(|| panic!("{}: {err}", e.name));
            // serde lists the accepted fields in backticks: `a`, `b` or `c`.
            let fields: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
            assert!(!fields.is_empty(), "{}: {err}", e.name);
            for f in fields {
                let documented = e.keys().any(|k| k.key == f || k.key.starts_with(&format!("{f}.")));
                if !documented {
                    // A key the spec shares with a sibling kind must be refused, with a reason.
                    let refused =
                        |v: &str| fig4(e.name, &[format!("controller.{f}={v}")]).unwrap_err().to_string();
                    let err = Some(refused("1"))
                        .filter(|m| !m.contains("invalid type"))
                        .unwrap_or_else(|| refused("{}"));
                    assert!(err.contains(&format!("`controller.{f}`")), "{}: `{f}`: {err}", e.name);
                }
            }
        }
    }

    #[test]
    fn the_controllers_page_lists_every_kind() {
        let page = include_str!("../../../../docs/CONTROLLERS.md");
        for e in Registry::builtin().entries() {
            assert!(
                page.contains(&format!("| `{}` |", e.name)),
                "docs/CONTROLLERS.md has no row for `{}`",
                e.name
            );
        }
    }

    #[test]
    fn a_kind_from_outside_is_one_registry_entry() {
        #[derive(Debug)]
        struct Hold;
        impl Telemetry<f64> for Hold {}
        impl SimController for Hold {
            fn control(&mut self, _t: f64, _dt: f64, s: &State<f64>, _sp: &Setpoint<f64>) -> f64 {
                -(2.0 * s.theta + 0.2 * s.theta_dot)
            }
            fn reset(&mut self) {}
        }
        #[derive(Debug)]
        struct HoldKind;
        impl custom::CustomKind for HoldKind {
            fn kind(&self) -> &'static str {
                "hold_upright"
            }
            fn build(&self) -> Result<Box<dyn custom::DynController>, ParamError> {
                Ok(Box::new(Hold))
            }
            fn subtitle(&self) -> String {
                "hold_upright: τ = -2 θ - 0.2 θ'".into()
            }
            fn value(&self, _key: &str) -> Option<f64> {
                None
            }
            fn nominal(&self) -> Option<&Params<f64>> {
                None
            }
        }
        fn validate(cx: &KindCx<'_, '_>, table: toml::Table) -> Result<ControllerConfig, ScenarioError> {
            #[derive(Deserialize)]
            #[serde(deny_unknown_fields)]
            struct Spec {}
            let _: Spec = cx.spec(table)?;
            Ok(ControllerConfig::Custom(custom::CustomSettings::new(HoldKind)))
        }
        static HOLD: KindEntry = KindEntry {
            name: "hold_upright",
            summary: "a PD on the tilt (test fixture)",
            key_groups: &[],
            closed_loop: true,
            fully_actuated: false,
            validate,
        };
        let reg = Registry::builtin().with(&HOLD);
        assert!(reg.closed_loop_kinds().contains(&"hold_upright"));
        let text = format!("{}\n[controller]\nkind = \"hold_upright\"\n", "[simulation]\nduration = 2");
        let sc = Scenario::from_toml_str_in(&reg, &text, "fixture.toml", &[]).unwrap();
        assert_eq!(sc.controller.subtitle(), "hold_upright: τ = -2 θ - 0.2 θ'");
        let run = crate::run_scenario(&sc, true).unwrap();
        assert!(!run.summary.fell);
        // The built-in registry does not know it.
        assert!(Scenario::from_toml_str(&text, "fixture.toml", &[]).is_err());
    }
}
