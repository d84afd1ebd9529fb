//! # twip-sim
//!
//! Time for twip: the sampled-data loop that runs a controller from `twip-core` against the
//! continuous plant, scenario files, torque signals and metrics.
//!
//! ```
//! use twip_sim::{scenario::Scenario, simulate::run_scenario};
//! let sc = Scenario::from_toml_str("[simulation]\nduration = 0.1\n", "inline.toml", &[]).unwrap();
//! let run = run_scenario(&sc, true).unwrap();
//! assert!(!run.summary.fell);
//! ```

pub mod batch;
pub mod effects;
pub mod excitation;
pub mod kinds;
pub mod lyapunov;
pub mod metrics;
pub mod plant;
pub mod scenario;
pub mod signal;
pub mod simulate;
pub mod spatial;
pub mod study;
pub mod trajectory;

pub use scenario::{Scenario, ScenarioError};
pub use simulate::{Run, SimError, run_scenario};
