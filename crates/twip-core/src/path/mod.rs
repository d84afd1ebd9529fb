//! Paths in the world plane and a path follower for the spatial robot: the shapes ([`Path`]),
//! their geometry (arc length, position, heading, curvature: [`PathPoint`]), the projection of the
//! robot onto them ([`Projection`]), a speed profile that respects the turn's limits
//! ([`speed`]), and the follower that turns the robot's pose into the setpoints of both channels
//! ([`PathFollower`]: the sum channel's [`crate::Setpoint`] in twip's arc-length coordinate `x`,
//! the difference channel's [`crate::control::heading::HeadingSetpoint`]).
//!
//! # Geometry
//!
//! Every shape is a chain of *pieces* of constant curvature ([`Piece`]: a line or a circular arc),
//! joined with a continuous position and heading (G1):
//! - [`Path::Line`]: one line;
//! - [`Path::Circle`]: one arc of `turns` full turns (its heading keeps growing: unwrapped);
//! - [`Path::FigureEight`]: two full circles of radius `R` tangent at `center`, the first
//!   counter-clockwise, the second clockwise (length `4πR`, curvature `+1/R` then `−1/R`: the
//!   curvature jumps at the crossing, which the follower's heading filter smooths);
//! - [`Path::Polyline`]: waypoints joined by lines. Its own methods ([`Path::at`],
//!   [`Path::project`], [`Path::length`]) describe it as drawn, corners sharp; the follower follows
//!   it with every corner *blended* by a circular arc of radius `corner_radius`
//!   ([`FollowerConfig::corner_radius`], [`Path::blended`] → [`Blended`]), tangent to both
//!   segments, the radius reduced at a corner whose segments are too short for it (the arc's
//!   tangent length `ρ tan(|α|/2)` at most half of either segment). Blending keeps the heading
//!   continuous, so the speed profile slows for a corner as for any curve
//!   (`v ≤ sqrt(a_lat ρ)`, `v ≤ ω_max ρ`) instead of having to stop and pivot.
//!
//! Headings are unwrapped along the path (a circle of two turns ends at `start + 4π`), and the
//! heading error the follower reports is wrapped to `(−π, π]`.
//!
//! # Cost per step (Cortex-M4F)
//!
//! No loop of the follower runs over the whole path: it keeps a cursor on the piece under the
//! robot and walks from it. Per step: the projection visits at most [`MAX_SEARCH_PIECES`] pieces
//! (three candidate points each, a few `sin_cos` and one `atan2` per arc); the speed profile's
//! look-ahead at most [`MAX_LOOKAHEAD_PIECES`]; seeking the reference's piece walks the pieces
//! between the robot and the reference (0 or 1 in practice). Only [`PathFollower::try_new`] walks
//! the whole path once (a polyline's length). For lines, circles and figure-eights every piece is
//! found in O(1).
//!
//! The angles are unwrapped, so their sines and cosines are beyond [`crate::trig`]'s `|x| ≤ π/4`:
//! in `f32` the path code reduces them by multiples of π/2 itself and uses [`crate::trig`]'s `f32`
//! polynomials (within about 1 ulp of the exact values; `f64` calls `libm` as ever). Measured on a
//! Cortex-M4F (QEMU, the figure-eight of `firmware/qemu-m4/src/bin/turning.rs`,
//! `docs/EMBEDDED.md`): 1,775 instructions per `f32` [`PathFollower::follow`] (median), 2,853 at
//! the crossing, where both lobes are searched; with `libm`'s `sinf`/`cosf` it was 15,792.
//!
//! ```
//! use twip_core::path::Path;
//! use core::f64::consts::PI;
//!
//! let circle = Path::Circle { center: [0.0, 0.0], radius: 2.0, start_angle: 0.0, turns: 1.0, ccw: true };
//! assert!((circle.length() - 4.0 * PI).abs() < 1e-12);
//! let p = circle.at(PI); // a quarter turn: at the top, heading west
//! assert!(p.pos[0].abs() < 1e-12 && (p.pos[1] - 2.0).abs() < 1e-12);
//! assert!((p.heading - PI).abs() < 1e-12 && (p.curvature - 0.5).abs() < 1e-15);
//! let proj = circle.project([0.0, 2.5], PI, 0.5);
//! assert!((proj.s - PI).abs() < 1e-12 && (proj.cross_track + 0.5).abs() < 1e-12); // outside = right
//! ```

mod angle;
mod follow;
mod project;
mod shapes;
pub mod speed;

#[cfg(test)]
mod tests;

pub use follow::{FollowerConfig, FollowerOutput, FollowerState, PathFollower};
pub use project::MAX_SEARCH_PIECES;
pub use shapes::{Blended, Piece};
pub use speed::MAX_LOOKAHEAD_PIECES;

use crate::Real;

/// The settings of [`Path`] and [`FollowerConfig`] with their allowed ranges (names as in
/// scenario files).
pub mod fields {
    use crate::validate::{Field, Limit, Range};
    use core::f64::consts::PI;

    /// A point (`start`, `center`, each waypoint): finite coordinates \[m\].
    pub const START: Field = Field::new("start", Range::FINITE);
    /// The centre of a circle or a figure-eight \[m\], finite.
    pub const CENTER: Field = Field::new("center", Range::FINITE);
    /// A polyline's waypoints \[m\], finite.
    pub const POINTS: Field = Field::new("points", Range::FINITE);
    /// How many waypoints a polyline has: 2 or more.
    pub const POINT_COUNT: Field = Field::new("point_count", Range::at_least(2.0));
    /// The length of each polyline segment \[m\], > 0 (consecutive waypoints distinct).
    pub const SEGMENT_LENGTH: Field = Field::new("segment_length", Range::POSITIVE);
    /// The turn at a polyline corner \[rad\], in (−π, π) (a segment may not double back).
    pub const CORNER_TURN: Field = Field::new(
        "corner_turn",
        Range { lo: Some(Limit::exclusive(-PI).named("-pi")), hi: Some(Limit::exclusive(PI).named("pi")) },
    );
    /// A heading \[rad\], finite.
    pub const HEADING: Field = Field::new("heading", Range::FINITE);
    /// A circle's start angle \[rad\], finite.
    pub const START_ANGLE: Field = Field::new("start_angle", Range::FINITE);
    /// A line's length \[m\], > 0.
    pub const LENGTH: Field = Field::new("length", Range::POSITIVE);
    /// A radius \[m\], > 0.
    pub const RADIUS: Field = Field::new("radius", Range::POSITIVE);
    /// A circle's number of turns, > 0.
    pub const TURNS: Field = Field::new("turns", Range::POSITIVE);

    /// The follower's top speed [m/s], > 0.
    pub const SPEED: Field = Field::new("speed", Range::POSITIVE);
    /// The largest along-path acceleration and deceleration [m/s²], > 0.
    pub const MAX_ACCEL: Field = Field::new("max_accel", Range::POSITIVE);
    /// The largest lateral acceleration `v² |κ|` [m/s²], > 0.
    pub const MAX_LATERAL_ACCEL: Field = Field::new("max_lateral_accel", Range::POSITIVE);
    /// The largest path yaw rate `v |κ|` [rad/s], > 0.
    pub const MAX_YAW_RATE: Field = Field::new("max_yaw_rate", Range::POSITIVE);
    /// The line-of-sight look-ahead distance `Δ` \[m\], > 0.
    pub const LOOKAHEAD: Field = Field::new("lookahead", Range::POSITIVE);
    /// The heading reference filter's bandwidth `ω_f` [rad/s], > 0.
    pub const HEADING_BANDWIDTH: Field = Field::new("heading_bandwidth", Range::POSITIVE);
    /// The half-width of the projection's search window \[m\], > 0.
    pub const WINDOW: Field = Field::new("window", Range::POSITIVE);
    /// The radius that blends a polyline's corners \[m\], > 0.
    pub const CORNER_RADIUS: Field = Field::new("corner_radius", Range::POSITIVE);
}

/// A path in the world plane (`X`, `Y` \[m\]; headings counter-clockwise from `X` \[rad\]).
/// `Copy`: a polyline borrows its waypoints.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Path<'a, T> {
    /// A straight line from `start` along `heading`, `length` long.
    Line {
        /// The first point \[m\].
        start: [T; 2],
        /// The direction \[rad\].
        heading: T,
        /// The length \[m\], > 0.
        length: T,
    },
    /// A circle of `radius` about `center`, started at `center + radius (cos, sin)(start_angle)`
    /// moving tangentially (counter-clockwise if `ccw`), run for `turns` turns.
    Circle {
        /// The centre \[m\].
        center: [T; 2],
        /// The radius \[m\], > 0.
        radius: T,
        /// The polar angle of the first point about the centre \[rad\].
        start_angle: T,
        /// How many turns, > 0 (need not be whole).
        turns: T,
        /// Counter-clockwise (`true`, curvature `+1/R`) or clockwise (`−1/R`).
        ccw: bool,
    },
    /// Two circles of `radius` tangent at `center`: starting at `center` along `heading`, first
    /// the counter-clockwise one (on the left), then the clockwise one (on the right). Length
    /// `4π R`.
    FigureEight {
        /// The crossing point, where the path starts and ends \[m\].
        center: [T; 2],
        /// The radius of both circles \[m\], > 0.
        radius: T,
        /// The direction at the crossing \[rad\].
        heading: T,
    },
    /// Waypoints joined by lines (at least 2, consecutive ones distinct, no segment doubling
    /// back on the previous one).
    Polyline(&'a [[T; 2]]),
}

/// A point of a path: where, which way, how curved, and how far along.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PathPoint<T> {
    /// Position `[X, Y]` \[m\].
    pub pos: [T; 2],
    /// The path's direction \[rad\], unwrapped along the path.
    pub heading: T,
    /// Signed curvature \[1/m\] (positive turning counter-clockwise).
    pub curvature: T,
    /// Arc length from the path's start \[m\].
    pub s: T,
}

/// The robot's position referred to a path: the nearest path point in a search window.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Projection<T> {
    /// Arc length of the nearest point \[m\].
    pub s: T,
    /// The nearest point.
    pub point: PathPoint<T>,
    /// Signed distance from the path \[m\]: positive left of the path, seen along its direction.
    pub cross_track: T,
    /// The path's heading at `s` \[rad\] (`point.heading`).
    pub heading: T,
}

impl<'a, T: Real> Path<'a, T> {
    /// The path with a polyline's corners blended by arcs of `corner_radius` \[m\] (other shapes
    /// are unchanged); what [`PathFollower`] follows.
    #[must_use]
    pub const fn blended(self, corner_radius: T) -> Blended<'a, T> {
        Blended { path: self, corner_radius }
    }

    /// The path as drawn (a polyline's corners sharp).
    #[must_use]
    fn sharp(self) -> Blended<'a, T> {
        self.blended(T::zero())
    }

    /// The length \[m\] (O(waypoints) for a polyline, O(1) otherwise).
    #[must_use]
    pub fn length(&self) -> T {
        self.sharp().length()
    }

    /// The point at arc length `s` \[m\], clamped to `[0, length]` (a polyline is walked from its
    /// first segment).
    #[must_use]
    pub fn at(&self, s: T) -> PathPoint<T> {
        self.sharp().at(s)
    }

    /// The nearest point to `p` with arc length in `[s_hint − window, s_hint + window]`
    /// ([`Blended::project`]).
    #[must_use]
    pub fn project(&self, p: [T; 2], s_hint: T, window: T) -> Projection<T> {
        self.sharp().project(p, s_hint, window)
    }

    /// Checks the shape against [`fields`]; the error names the first bad setting.
    pub fn validate(&self) -> Result<(), crate::ParamError> {
        shapes::validate(self)
    }
}
