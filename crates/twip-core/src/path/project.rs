//! The robot's projection onto a path: the nearest point within a window of arc length around
//! a hint (the previous projection), so that a figure-eight's crossing or a circle's later turns
//! are never mistaken for the piece the robot is on.

use super::angle;
use super::shapes::{Blended, Piece};
use super::{PathPoint, Projection};
use crate::Real;
use crate::real::{clamp, sign, wrap_angle};

/// The most pieces one projection visits (the hint's piece and its neighbours, half of them
/// behind it); a window holding more pieces — a dense polyline — is searched only over these.
pub const MAX_SEARCH_PIECES: usize = 16;

/// The nearest of `candidates` (local arc lengths on `piece`) to `p`: (squared distance, point).
fn nearest<T: Real>(piece: &Piece<T>, p: [T; 2], candidates: &[T]) -> Option<(T, PathPoint<T>)> {
    let mut best: Option<(T, PathPoint<T>)> = None;
    for &u in candidates {
        let q = piece.point(u);
        let d2 = (p[0] - q.pos[0]).powi(2) + (p[1] - q.pos[1]).powi(2);
        if best.as_ref().is_none_or(|(b, _)| d2 < *b) {
            best = Some((d2, q));
        }
    }
    best
}

/// The nearest point to `p` on `piece` with arc length in `[lo, hi]` (the piece's own part of
/// the window; a piece that misses the window is searched at the hint alone).
fn on_piece<T: Real>(piece: &Piece<T>, p: [T; 2], s_hint: T, lo: T, hi: T) -> Option<(T, PathPoint<T>)> {
    let z = T::zero();
    let mut ua = (lo - piece.s0).max(z);
    let mut ub = (hi - piece.s0).min(piece.length);
    let u_hint = clamp(s_hint - piece.s0, z, piece.length);
    if !(ua <= ub) {
        (ua, ub) = (u_hint, u_hint);
    }
    let u_hint = clamp(u_hint, ua, ub);
    let k = piece.curvature;
    if k == z {
        let (sn, cs) = angle::sin_cos(piece.heading);
        let along = (p[0] - piece.start[0]) * cs + (p[1] - piece.start[1]) * sn;
        return nearest(piece, p, &[clamp(along, ua, ub)]);
    }
    // The circle's centre; the point of tangent heading θ is `centre + (1/κ)(sin θ, −cos θ)`, so
    // the nearest point to `p` on the whole circle has θ = angle(p − centre) + sign(κ) π/2.
    let (sn, cs) = angle::sin_cos(piece.heading);
    let inv = k.recip();
    let (cx, cy) = (piece.start[0] - inv * sn, piece.start[1] + inv * cs);
    let (rx, ry) = (p[0] - cx, p[1] - cy);
    if rx == z && ry == z {
        return nearest(piece, p, &[u_hint]);
    }
    let theta = ry.atan2(rx) + sign(k) * T::FRAC_PI_2();
    // Of the circle's nearest points (one per turn) the one closest to the hint.
    let u = u_hint + wrap_angle(theta - (piece.heading + k * u_hint)) / k;
    nearest(piece, p, &[clamp(u, ua, ub), ua, ub])
}

impl<T: Real> Blended<'_, T> {
    /// The nearest point to `p` \[m\] with arc length in `[s_hint − window, s_hint + window]`
    /// (clamped to the path), walked to from the first piece (a polyline: O(pieces before
    /// `s_hint`)). The cross-track error is positive left of the path.
    ///
    /// ```
    /// use twip_core::path::Path;
    /// let line = Path::Line { start: [1.0f64, 1.0], heading: 0.0, length: 4.0 };
    /// let p = line.project([3.0, 0.8], 0.0, 5.0);
    /// assert!((p.s - 2.0).abs() < 1e-15 && (p.cross_track + 0.2).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn project(&self, p: [T; 2], s_hint: T, window: T) -> Projection<T> {
        match self.first() {
            Some(first) => self.project_from(first, p, s_hint, window).0,
            None => Projection::default(),
        }
    }

    /// [`project`](Self::project) walked from `cursor` (any piece of this path, e.g. the one the
    /// previous projection returned): visits at most [`MAX_SEARCH_PIECES`] pieces, plus the walk
    /// from `cursor` to the piece of `s_hint`. Returns the projection and its piece (the next
    /// cursor). On equal distances the hint's piece wins, then the pieces behind it.
    #[must_use]
    pub fn project_from(
        &self,
        cursor: Piece<T>,
        p: [T; 2],
        s_hint: T,
        window: T,
    ) -> (Projection<T>, Piece<T>) {
        let window = if window >= T::zero() { window } else { T::zero() };
        let (lo, hi) = (s_hint - window, s_hint + window);
        let home = self.seek(cursor, s_hint);
        let mut best = on_piece(&home, p, s_hint, lo, hi).map(|(d, q)| (d, q, home));
        let mut consider = |piece: &Piece<T>| {
            if let Some((d, q)) = on_piece(piece, p, s_hint, lo, hi)
                && best.as_ref().is_none_or(|(b, _, _)| d < *b)
            {
                best = Some((d, q, *piece));
            }
        };
        let mut visited = 1;
        let mut q = home;
        while visited < MAX_SEARCH_PIECES / 2 && q.s0 > lo {
            let Some(prev) = self.prev(&q) else { break };
            q = prev;
            visited += 1;
            consider(&q);
        }
        q = home;
        while visited < MAX_SEARCH_PIECES && q.end_s() < hi {
            let Some(next) = self.next(&q) else { break };
            q = next;
            visited += 1;
            consider(&q);
        }
        let Some((_, point, piece)) = best else { return (Projection::default(), home) };
        let (sn, cs) = angle::sin_cos(point.heading);
        let cross_track = (p[1] - point.pos[1]) * cs - (p[0] - point.pos[0]) * sn;
        (Projection { s: point.s, point, cross_track, heading: point.heading }, piece)
    }
}
