//! The settings of the heading laws with their allowed ranges (names as in scenario files). The
//! adaptive bound of [`super::HeadingRobust`] is checked by
//! [`AdaptiveBound::validate`](crate::control::spong::AdaptiveBound::validate) with
//! [`crate::control::spong::fields`]; the belief by
//! [`SpatialParams::validate`](crate::spatial::SpatialParams::validate).

use crate::validate::{Field, Range};

/// [`super::HeadingPd`]: the natural frequency `ω_n` [rad/s], > 0.
pub const OMEGA_N: Field = Field::new("omega_n", Range::POSITIVE);
/// [`super::HeadingPd`]: the damping ratio `ζ`, > 0.
pub const ZETA: Field = Field::new("zeta", Range::POSITIVE);
/// [`super::HeadingLqr`]: the weight of the heading error `q_ψ` [1/rad²], > 0 (a zero weight
/// would leave the heading's double integrator undetectable).
pub const Q_PSI: Field = Field::new("q_psi", Range::POSITIVE);
/// [`super::HeadingLqr`]: the weight of the yaw-rate error `q_ψ̇` [s²/rad²], ≥ 0.
pub const Q_PSI_DOT: Field = Field::new("q_psi_dot", Range::NONNEGATIVE);
/// [`super::HeadingLqr`]: the weight `r` of `Δτ²` [1/(N·m)²], > 0.
pub const R: Field = Field::new("r", Range::POSITIVE);
/// [`super::HeadingRobust`]: the sliding-surface slope `λ` [1/s], > 0.
pub const LAMBDA: Field = Field::new("lambda", Range::POSITIVE);
/// [`super::HeadingRobust`]: the gain `k` on `σ` [N·m·s/rad], > 0.
pub const K: Field = Field::new("k", Range::POSITIVE);
/// [`super::HeadingRobust`]: the boundary-layer width `ε` (units of `|Y σ|`, rad²/s³), > 0.
pub const EPS: Field = Field::new("eps", Range::POSITIVE);
