//! The spatial robot in time: two wheels, two motor torques, a heading controller and a path
//! follower beside the planar controller (docs/TURNING.md).
//!
//! A scenario with `[plant] model = "spatial"` runs here instead of [`crate::simulate`]'s planar
//! loop: the planar controller drives the sum channel `tau_left + tau_right` on the planar part
//! of the state (arc length `x`, tilt, their rates), the heading controller drives the difference
//! `tau_right - tau_left`, and, with a `[path]`, the path follower turns the robot's pose into both
//! channels' setpoints. The rows of `trajectory.csv` carry [`SPATIAL_COLUMNS`] after the planar
//! base columns (and [`PATH_COLUMNS`] with a path); `summary.json` gains a `turning` object
//! ([`TurningSummary`]).

mod summary;

pub use summary::{TurningMetrics, TurningSummary, WheelLift};

/// The columns a spatial run adds after [`crate::simulate::BASE_COLUMNS`] (whose `tau` is then the
/// sum `tau_left + tau_right` and whose `x` is the arc length): the axle midpoint in the world
/// plane \[m\], the heading \[rad\] and its rate \[rad/s\], the two wheel torques held \[N·m\], the
/// heading setpoint and its rate, and the two wheels' normal forces \[N\] (a negative one: that
/// wheel would lift).
pub const SPATIAL_COLUMNS: [&str; 10] =
    ["X", "Y", "psi", "psi_dot", "tau_left", "tau_right", "psi_ref", "psi_dot_ref", "N_left", "N_right"];

/// The columns a spatial run with a `[path]` adds after [`SPATIAL_COLUMNS`]: the path's reference
/// point \[m\], the signed cross-track error (positive: the robot is left of the path, seen along
/// its direction) \[m\] and the heading error `psi - psi_path` wrapped to `(-pi, pi]` \[rad\].
pub const PATH_COLUMNS: [&str; 4] = ["X_ref", "Y_ref", "cross_track", "heading_error"];
