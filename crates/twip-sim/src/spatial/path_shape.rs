//! `[path]` as a simulation holds it: the shape (owning a polyline's waypoints) and the
//! follower's settings; [`PathScenario::follower`] lends them to the core's
//! [`PathFollower`](twip_core::path::PathFollower).

use twip_core::path::{FollowerConfig, Path, PathFollower};

/// The names of `[path] kind`, one home.
pub const PATH_KINDS: [&str; 5] = ["line", "circle", "figure_eight", "waypoints", "file"];

/// A validated path shape.
#[derive(Clone, Debug, PartialEq)]
pub enum PathShape {
    /// [`Path::Line`].
    Line {
        /// First point \[m\].
        start: [f64; 2],
        /// Direction \[rad\].
        heading: f64,
        /// Length \[m\].
        length: f64,
    },
    /// [`Path::Circle`].
    Circle {
        /// Centre \[m\].
        center: [f64; 2],
        /// Radius \[m\].
        radius: f64,
        /// Polar angle of the first point about the centre \[rad\].
        start_angle: f64,
        /// Turns.
        turns: f64,
        /// Counter-clockwise.
        ccw: bool,
    },
    /// [`Path::FigureEight`].
    FigureEight {
        /// The crossing, where it starts \[m\].
        center: [f64; 2],
        /// Each lobe's radius \[m\].
        radius: f64,
        /// Direction at the crossing \[rad\].
        heading: f64,
    },
    /// [`Path::Polyline`] over waypoints (`waypoints` and `file`).
    Points(Vec<[f64; 2]>),
}

impl PathShape {
    /// The circle that starts at `start` heading along `heading`, turning `ccw` or not.
    #[must_use]
    pub fn circle_from_start(start: [f64; 2], heading: f64, radius: f64, turns: f64, ccw: bool) -> Self {
        let (s, c) = heading.sin_cos();
        // The centre is on the turning side, a radius away, perpendicular to the heading.
        let side = if ccw { 1.0 } else { -1.0 };
        let center = [start[0] - side * radius * s, start[1] + side * radius * c];
        let start_angle = (start[1] - center[1]).atan2(start[0] - center[0]);
        Self::Circle { center, radius, start_angle, turns, ccw }
    }

    /// The core's view of the shape (borrowing the waypoints).
    #[must_use]
    pub fn path(&self) -> Path<'_, f64> {
        match *self {
            Self::Line { start, heading, length } => Path::Line { start, heading, length },
            Self::Circle { center, radius, start_angle, turns, ccw } => {
                Path::Circle { center, radius, start_angle, turns, ccw }
            }
            Self::FigureEight { center, radius, heading } => Path::FigureEight { center, radius, heading },
            Self::Points(ref p) => Path::Polyline(p),
        }
    }
}

/// `[path]`: the shape and how it is followed.
#[derive(Clone, Debug, PartialEq)]
pub struct PathScenario {
    /// The kind as written (one of [`PATH_KINDS`]).
    pub kind: &'static str,
    /// The shape.
    pub shape: PathShape,
    /// The follower's settings.
    pub follower: FollowerConfig<f64>,
}

impl PathScenario {
    /// A fresh follower of the path (validated at load time, so it builds).
    #[must_use]
    pub fn follower(&self) -> PathFollower<'_, f64> {
        PathFollower::try_new(self.follower, self.shape.path()).unwrap_or_else(|_| unreachable!("validated"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A circle built from its start point and heading starts there, along that heading (the
    /// core's `Path::at(0)`), and turns the side asked.
    #[test]
    fn circle_from_start_starts_where_asked() {
        for ccw in [true, false] {
            for h in [0.0, 0.7, -2.5] {
                let shape = PathShape::circle_from_start([1.0, -2.0], h, 3.0, 1.0, ccw);
                let p = shape.path().at(0.0);
                assert!((p.pos[0] - 1.0).abs() < 1e-12 && (p.pos[1] + 2.0).abs() < 1e-12, "{p:?}");
                assert!(twip_core::real::wrap_angle(p.heading - h).abs() < 1e-12, "{ccw} {h}: {p:?}");
                assert_eq!(p.curvature > 0.0, ccw);
            }
        }
    }
}
