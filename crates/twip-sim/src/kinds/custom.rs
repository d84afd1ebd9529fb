//! Controller kinds from outside the built-in set: a settings type implementing [`CustomKind`],
//! registered with one [`KindEntry`](super::KindEntry) in a [`Registry`](super::Registry).
//!
//! The controller runs through a trait object (one virtual call per sample); a kind that needs
//! the last nanoseconds becomes built-in by adding its settings type to the `kinds!` list.
//!
//! ```
//! use std::sync::Arc;
//! use twip_sim::kinds::custom::{CustomKind, CustomSettings, DynController};
//! use twip_sim::kinds::{ControllerConfig, KindCx, KindEntry, Registry};
//! use twip_sim::kinds::SimController;
//! use twip_core::{ParamError, Params, Setpoint, State, Telemetry};
//!
//! /// `τ = −k θ − d θ̇`: balance only.
//! #[derive(Debug)]
//! struct Pd { k: f64, d: f64 }
//! impl Telemetry<f64> for Pd {}
//! impl SimController for Pd {
//!     fn control(&mut self, _t: f64, _dt: f64, s: &State<f64>, _sp: &Setpoint<f64>) -> f64 {
//!         -(self.k * s.theta + self.d * s.theta_dot)
//!     }
//!     fn reset(&mut self) {}
//! }
//! #[derive(Debug)]
//! struct PdKind { k: f64, d: f64 }
//! impl CustomKind for PdKind {
//!     fn kind(&self) -> &'static str { "pd_balance" }
//!     fn build(&self) -> Result<Box<dyn DynController>, ParamError> { Ok(Box::new(Pd { k: self.k, d: self.d })) }
//!     fn subtitle(&self) -> String { format!("pd_balance: k = {}, d = {}", self.k, self.d) }
//!     fn value(&self, key: &str) -> Option<f64> { (key == "k").then_some(self.k) }
//!     fn nominal(&self) -> Option<&Params<f64>> { None }
//! }
//! fn validate(cx: &KindCx<'_, '_>, table: toml::Table) -> Result<ControllerConfig, twip_sim::ScenarioError> {
//!     #[derive(serde::Deserialize)]
//!     #[serde(deny_unknown_fields)]
//!     struct Spec { k: Option<f64> }
//!     let spec: Spec = cx.spec(table)?;
//!     let k = cx.positive("controller.k", spec.k, 2.0)?;
//!     Ok(ControllerConfig::Custom(CustomSettings::new(PdKind { k, d: 0.1 })))
//! }
//! static PD: KindEntry = KindEntry {
//!     name: "pd_balance", summary: "PD balance", key_groups: &[], closed_loop: true,
//!     fully_actuated: false, validate,
//! };
//! let reg = Registry::builtin().with(&PD);
//! let sc = twip_sim::Scenario::from_toml_str_in(
//!     &reg, "[controller]\nkind = \"pd_balance\"\n[simulation]\nduration = 0.5\n", "t.toml", &[],
//! ).unwrap();
//! assert_eq!(sc.controller.kind(), "pd_balance");
//! assert!(!twip_sim::run_scenario(&sc, false).unwrap().summary.fell);
//! ```

use super::SimController;
use std::fmt::Debug;
use std::sync::Arc;
use twip_core::{ParamError, Params, Telemetry};

/// A controller behind a trait object.
pub trait DynController: SimController + Debug + Send {}

impl<C: SimController + Debug + Send> DynController for C {}

/// What a custom kind's validated settings provide (the same as [`super::Kind`], object-safe).
pub trait CustomKind: Debug + Send + Sync {
    /// The scenario's `kind` string.
    fn kind(&self) -> &'static str;
    /// Builds a fresh controller.
    fn build(&self) -> Result<Box<dyn DynController>, ParamError>;
    /// One line of the controller's settings, for plots.
    fn subtitle(&self) -> String;
    /// The validated value of `key` (below `controller.`), where it is one number.
    fn value(&self, key: &str) -> Option<f64>;
    /// The controller's belief of the plant.
    fn nominal(&self) -> Option<&Params<f64>>;
}

/// The validated settings of a custom kind (shared, immutable).
#[derive(Clone, Debug)]
pub struct CustomSettings(Arc<dyn CustomKind>);

impl CustomSettings {
    /// Wraps a custom kind's settings.
    pub fn new(settings: impl CustomKind + 'static) -> Self {
        Self(Arc::new(settings))
    }

    /// The settings.
    #[must_use]
    pub fn get(&self) -> &dyn CustomKind {
        &*self.0
    }

    pub(super) fn kind(&self) -> &'static str {
        self.0.kind()
    }
    pub(super) fn build(&self) -> Result<Box<dyn DynController>, ParamError> {
        self.0.build()
    }
    pub(super) fn subtitle(&self) -> String {
        self.0.subtitle()
    }
    pub(super) fn value(&self, key: &str) -> Option<f64> {
        self.0.value(key)
    }
    pub(super) fn nominal(&self) -> Option<&Params<f64>> {
        self.0.nominal()
    }
}

impl PartialEq for CustomSettings {
    /// The same settings object.
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

impl Telemetry<f64> for Box<dyn DynController> {
    fn theta_ref(&self) -> f64 {
        (**self).theta_ref()
    }
    fn signal_names(&self) -> &'static [&'static str] {
        (**self).signal_names()
    }
    fn signals(&self, out: &mut [f64]) {
        (**self).signals(out);
    }
}

impl SimController for Box<dyn DynController> {
    fn control(&mut self, t: f64, dt: f64, s: &twip_core::State<f64>, sp: &twip_core::Setpoint<f64>) -> f64 {
        (**self).control(t, dt, s, sp)
    }
    fn reset(&mut self) {
        (**self).reset();
    }
    fn generalized_force(&self) -> Option<[f64; 2]> {
        (**self).generalized_force()
    }
}
