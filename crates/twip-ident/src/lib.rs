//! Identification of a two-wheeled inverted pendulum from an experiment log.
//!
//! A person with a real robot does not know its `pi1..pi4`, friction, actuation delay or tilt
//! bias; this crate estimates them from a log of a balancing run (closed loop, the normal case):
//! [`ExperimentLog`] reads and checks the CSV, [`identify`] estimates, [`Identified`] holds the
//! result with 95 % intervals, physical parameters where the weighed masses allow, and the fit
//! quality; [`Identified::predict`] re-simulates a log. The method (docs/IDENTIFY.md): least
//! squares on the regressor with zero-phase filtered derivatives (`regression`), then multi-step
//! output-error minimization by Levenberg–Marquardt (`refine`), which is consistent in closed loop.
//!
//! ```no_run
//! use twip_ident::{ExperimentLog, Options, identify};
//! let log = ExperimentLog::parse(&std::fs::read_to_string("log.csv").unwrap()).unwrap();
//! let robot = identify(&log, &Options::new(0.03)).unwrap();
//! println!("pi = {:?} ± {:?}, delay {} samples", robot.pi, robot.pi_ci95, robot.delay_samples);
//! ```

pub mod error;
pub mod filter;
pub mod fit;
mod identify;
pub mod log;
pub mod physical;
mod prepared;
mod refine;
mod regression;
pub mod richness;
pub mod unknowns;

pub use error::{IdentError, LogError};
pub use fit::{FitQuality, Nrmse};
pub use identify::{
    Estimate, Fits, FrictionEstimate, Identified, LogInfo, Method, Options, Prediction, identify,
};
pub use log::ExperimentLog;
pub use prepared::cutoff;
