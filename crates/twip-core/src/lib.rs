//! # twip-core
//!
//! The `no_std`, allocation-free heart of twip: the two-wheeled inverted pendulum (Segway) plant of
//! the paper "Balance control of Segway robots using adaptive-robust controller" (eqs 4.3/4.4), its
//! Slotine–Li regressor, its linearization at the upright, fixed-size integrators, reference
//! trajectories, the controller interface and its controllers (each a validated `Copy` configuration
//! and a separate state whose initial value is the reset). For the robot in the plane:
//! [`spatial`] (two wheels, two torques, heading), [`control::heading`] (the torque difference
//! that turns it) and [`path`] (shapes, projection, speed profile and a path follower that gives
//! both channels their setpoints).
//!
//! Every numeric item is generic over [`Real`], implemented for `f32` (a Cortex-M4F has only a
//! single-precision FPU) and `f64` (the simulator).
//!
//! Conventions (state order `[x, theta, x_dot, theta_dot]`, signs, SI units) are those of
//! `docs/CONVENTIONS.md`; `theta > 0` leans toward `+x`, `tau > 0` drives the robot toward `+x`.
//!
//! ```
//! use twip_core::{Model, Params, State};
//! let model = Model::try_new(Params::<f64>::paper()).unwrap();
//! // A positive motor torque pushes the wheel forward and the body backward.
//! let d = model.derivative(&State::upright(), 0.01);
//! assert!(d.x_dot > 0.0 && d.theta_dot < 0.0);
//! ```
#![no_std]
// The control path must not panic on a robot: no unwrap, no panicking indexing, no panic!.
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::indexing_slicing,
        clippy::unreachable,
        clippy::todo,
        clippy::unimplemented
    )
)]
#![cfg_attr(docsrs, feature(doc_cfg))]

#[cfg(feature = "std")]
extern crate std;

pub mod arith;
pub mod control;
pub mod design;
pub mod error;
pub mod fuzzy;
pub mod integrate;
pub mod lanes;
pub mod linearize;
pub mod model;
pub mod params;
pub mod path;
pub mod real;
pub mod reference;
pub mod spatial;
pub mod state;
pub mod trig;
pub mod validate;

pub use control::{Controller, Setpoint, Telemetry};
pub use error::ParamError;
pub use integrate::{Integrator, System};
pub use linearize::{Linearization, linearize};
pub use model::Model;
pub use params::{Params, Pi};
pub use real::Real;
pub use reference::{Reference, ReferenceKind};
pub use state::State;
pub use validate::{Field, Range};
