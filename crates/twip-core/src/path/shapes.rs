//! The pieces of constant curvature every path is made of, walked one neighbour at a time.

use super::{Path, PathPoint, angle, fields};
use crate::real::wrap_angle;
use crate::{ParamError, Real};

/// One piece of a path: a line (`curvature == 0`) or a circular arc, with the arc length at
/// which it starts and its index in the path's chain of pieces.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Piece<T> {
    /// Where the piece starts \[m\].
    pub start: [T; 2],
    /// The heading at its start \[rad\], unwrapped along the path.
    pub heading: T,
    /// Signed curvature \[1/m\] (0 for a line).
    pub curvature: T,
    /// Its length \[m\] (≥ 0; a blended corner of a straight-through waypoint has length 0).
    pub length: T,
    /// The path's arc length at its start \[m\].
    pub s0: T,
    /// Its index in the chain (a polyline's segment `j` is piece `2j`, its corner `c` piece `2c − 1`).
    pub index: usize,
}

/// `sin(x) / x`, exact to rounding near 0.
fn sinc<T: Real>(x: T) -> T {
    if x.abs() < T::of(1e-4) { T::one() - x * x / T::of(6.0) } else { angle::sin(x) / x }
}

impl<T: Real> Piece<T> {
    /// The arc length at its end \[m\].
    #[must_use]
    pub fn end_s(&self) -> T {
        self.s0 + self.length
    }

    /// The point `u` \[m\] along the piece (`u` clamped to `[0, length]`). The chord is computed as
    /// `u sinc(κu/2)` along the mean heading, which stays exact as the curvature goes to 0.
    #[must_use]
    pub fn point(&self, u: T) -> PathPoint<T> {
        let u = crate::real::clamp(u, T::zero(), self.length);
        let half = self.curvature * u * T::of(0.5);
        let chord = u * sinc(half);
        let (sn, cs) = angle::sin_cos(self.heading + half);
        PathPoint {
            pos: [self.start[0] + chord * cs, self.start[1] + chord * sn],
            heading: self.heading + self.curvature * u,
            curvature: self.curvature,
            s: self.s0 + u,
        }
    }
}

/// A path whose polyline corners are blended by arcs of `corner_radius` (other shapes are
/// unchanged; a radius of 0 leaves the corners sharp). Built by [`Path::blended`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Blended<'a, T> {
    /// The path.
    pub path: Path<'a, T>,
    /// The radius of the corner arcs \[m\] (reduced where the segments are too short).
    pub corner_radius: T,
}

/// One polyline segment: unit direction, length and (wrapped) direction angle.
struct Segment<T> {
    dir: [T; 2],
    len: T,
    angle: T,
}

/// One blended corner: the turn, the arc's radius and its tangent length.
struct Corner<T> {
    turn: T,
    radius: T,
    tangent: T,
}

impl<'a, T: Real> Blended<'a, T> {
    fn segment(points: &[[T; 2]], j: usize) -> Option<Segment<T>> {
        let (a, b) = (points.get(j)?, points.get(j + 1)?);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len = dx.hypot(dy);
        let dir = if len > T::zero() { [dx / len, dy / len] } else { [T::one(), T::zero()] };
        Some(Segment { dir, len, angle: dy.atan2(dx) })
    }

    /// Corner `c` (at waypoint `c`, between segments `c − 1` and `c`); `None` at the ends.
    fn corner(&self, points: &[[T; 2]], c: usize) -> Option<Corner<T>> {
        let before = Self::segment(points, c.checked_sub(1)?)?;
        let after = Self::segment(points, c)?;
        let turn = wrap_angle(after.angle - before.angle);
        let half_tan = (turn.abs() * T::of(0.5)).tan();
        let room = before.len.min(after.len) * T::of(0.5);
        let radius = if half_tan > T::zero() && self.corner_radius > T::zero() {
            self.corner_radius.min(room / half_tan)
        } else {
            T::zero()
        };
        let radius = if radius.is_finite() { radius } else { T::zero() };
        Some(Corner { turn, radius, tangent: radius * half_tan })
    }

    fn tangent(&self, points: &[[T; 2]], c: usize) -> T {
        self.corner(points, c).map_or(T::zero(), |k| k.tangent)
    }

    /// Polyline segment `j` as a piece, given its unwrapped heading and start arc length.
    fn poly_line(&self, points: &[[T; 2]], j: usize, heading: T, s0: T) -> Option<Piece<T>> {
        let seg = Self::segment(points, j)?;
        let p = points.get(j)?;
        let (t0, t1) = (self.tangent(points, j), self.tangent(points, j + 1));
        let start = [p[0] + t0 * seg.dir[0], p[1] + t0 * seg.dir[1]];
        let length = (seg.len - t0 - t1).max(T::zero());
        Some(Piece { start, heading, curvature: T::zero(), length, s0, index: 2 * j })
    }

    /// Polyline corner `c` as a piece, given the unwrapped heading of the segment before it.
    fn poly_arc(&self, points: &[[T; 2]], c: usize, heading: T, s0: T) -> Option<Piece<T>> {
        let k = self.corner(points, c)?;
        let before = Self::segment(points, c.checked_sub(1)?)?;
        let p = points.get(c)?;
        let start = [p[0] - k.tangent * before.dir[0], p[1] - k.tangent * before.dir[1]];
        let (curvature, length) = if k.radius > T::zero() {
            (crate::real::sign(k.turn) / k.radius, k.radius * k.turn.abs())
        } else {
            (T::zero(), T::zero())
        };
        Some(Piece { start, heading, curvature, length, s0, index: 2 * c - 1 })
    }

    /// The first piece (`None` for a polyline of fewer than two waypoints).
    #[must_use]
    pub fn first(&self) -> Option<Piece<T>> {
        let z = T::zero();
        match self.path {
            Path::Line { start, heading, length } => {
                Some(Piece { start, heading, curvature: z, length, s0: z, index: 0 })
            }
            Path::Circle { center, radius, start_angle, turns, ccw } => {
                let (sn, cs) = angle::sin_cos(start_angle);
                let quarter = T::FRAC_PI_2();
                let (heading, curvature) = if ccw {
                    (start_angle + quarter, radius.recip())
                } else {
                    (start_angle - quarter, -radius.recip())
                };
                let start = [center[0] + radius * cs, center[1] + radius * sn];
                let length = T::TAU() * radius * turns;
                Some(Piece { start, heading, curvature, length, s0: z, index: 0 })
            }
            Path::FigureEight { center, radius, heading } => Some(Piece {
                start: center,
                heading,
                curvature: radius.recip(),
                length: T::TAU() * radius,
                s0: z,
                index: 0,
            }),
            Path::Polyline(points) => {
                let seg = Self::segment(points, 0)?;
                self.poly_line(points, 0, seg.angle, z)
            }
        }
    }

    /// The piece after `p` (`None` after the last).
    #[must_use]
    pub fn next(&self, p: &Piece<T>) -> Option<Piece<T>> {
        let s0 = p.end_s();
        match self.path {
            Path::Line { .. } | Path::Circle { .. } => None,
            Path::FigureEight { center, radius, heading } => (p.index == 0).then(|| Piece {
                start: center,
                heading: heading + T::TAU(),
                curvature: -radius.recip(),
                length: T::TAU() * radius,
                s0,
                index: 1,
            }),
            Path::Polyline(points) => {
                if p.index.is_multiple_of(2) {
                    // Segment j → corner j + 1 (none after the last segment).
                    self.poly_arc(points, p.index / 2 + 1, p.heading, s0)
                } else {
                    // Corner c → segment c.
                    let c = p.index.div_ceil(2);
                    let k = self.corner(points, c)?;
                    self.poly_line(points, c, p.heading + k.turn, s0)
                }
            }
        }
    }

    /// The piece before `p` (`None` before the first).
    #[must_use]
    pub fn prev(&self, p: &Piece<T>) -> Option<Piece<T>> {
        match self.path {
            Path::Line { .. } | Path::Circle { .. } => None,
            Path::FigureEight { .. } => {
                if p.index == 1 {
                    self.first()
                } else {
                    None
                }
            }
            Path::Polyline(points) => {
                if p.index.is_multiple_of(2) {
                    // Segment j → corner j (none before the first segment).
                    let c = p.index / 2;
                    if c == 0 {
                        return None;
                    }
                    let k = self.corner(points, c)?;
                    let heading = p.heading - k.turn;
                    let arc = self.poly_arc(points, c, heading, p.s0)?;
                    Some(Piece { s0: p.s0 - arc.length, ..arc })
                } else {
                    // Corner c → segment c − 1.
                    let j = p.index / 2;
                    let line = self.poly_line(points, j, p.heading, p.s0)?;
                    Some(Piece { s0: p.s0 - line.length, ..line })
                }
            }
        }
    }

    /// The piece holding arc length `s`, walked to from `from` (one neighbour at a time: as many
    /// steps as pieces between them). `s` before the start gives the first piece, past the end
    /// the last; zero-length pieces are stepped over except at the path's end.
    #[must_use]
    pub fn seek(&self, from: Piece<T>, s: T) -> Piece<T> {
        let mut p = from;
        loop {
            if !(s < p.end_s())
                && let Some(n) = self.next(&p)
            {
                p = n;
            } else if s < p.s0
                && let Some(q) = self.prev(&p)
            {
                p = q;
            } else {
                return p;
            }
        }
    }

    /// The total length \[m\]: O(1) except for a polyline (one walk over its pieces).
    #[must_use]
    pub fn length(&self) -> T {
        match self.path {
            Path::Line { length, .. } => length,
            Path::Circle { radius, turns, .. } => T::TAU() * radius * turns,
            Path::FigureEight { radius, .. } => T::TAU() * T::of(2.0) * radius,
            Path::Polyline(_) => {
                let Some(mut p) = self.first() else { return T::zero() };
                while let Some(n) = self.next(&p) {
                    p = n;
                }
                p.end_s()
            }
        }
    }

    /// The point at arc length `s` \[m\], clamped to `[0, length]` (walked from the first piece).
    #[must_use]
    pub fn at(&self, s: T) -> PathPoint<T> {
        match self.first() {
            Some(first) => {
                let p = self.seek(first, s);
                p.point(s - p.s0)
            }
            None => PathPoint::default(),
        }
    }
}

/// [`Path::validate`]: every setting in its [`fields`] range.
pub(super) fn validate<T: Real>(path: &Path<'_, T>) -> Result<(), ParamError> {
    match *path {
        Path::Line { start, heading, length } => {
            fields::START.check_all(&start)?;
            fields::HEADING.check(heading)?;
            fields::LENGTH.check(length)?;
        }
        Path::Circle { center, radius, start_angle, turns, .. } => {
            fields::CENTER.check_all(&center)?;
            fields::RADIUS.check(radius)?;
            fields::START_ANGLE.check(start_angle)?;
            fields::TURNS.check(turns)?;
        }
        Path::FigureEight { center, radius, heading } => {
            fields::CENTER.check_all(&center)?;
            fields::RADIUS.check(radius)?;
            fields::HEADING.check(heading)?;
        }
        Path::Polyline(points) => {
            // A count beyond f64's exact integers is still ≥ 2.
            fields::POINT_COUNT.check(T::of(points.len() as f64))?;
            for p in points {
                fields::POINTS.check_all(p)?;
            }
            let mut before: Option<T> = None;
            for j in 0..points.len().saturating_sub(1) {
                let Some(seg) = Blended::segment(points, j) else { break };
                fields::SEGMENT_LENGTH.check(seg.len)?;
                if let Some(prev) = before {
                    fields::CORNER_TURN.check(corner_turn(prev, seg.angle))?;
                }
                before = Some(seg.angle);
            }
        }
    }
    Ok(())
}

/// The turn from direction `a` to direction `b`, in `(−π, π]` (`π` for a segment doubling back).
fn corner_turn<T: Real>(a: T, b: T) -> T {
    wrap_angle(b - a)
}
