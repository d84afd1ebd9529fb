//! The aggregated output fuzzy set and its exact defuzzifiers (the derivation is on
//! [`Aggregate`]).

use super::partition::{Partition, min_nn};
use crate::Real;

/// How the aggregated output set is turned into a crisp value.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Defuzzifier {
    /// Centre of area `∫ y mu dy / ∫ mu dy` (the paper's choice).
    #[default]
    Centroid,
    /// The point that splits the area under `mu` in two equal halves. If a whole interval does
    /// (the aggregate is zero there), the midpoint of that interval.
    Bisector,
    /// The mean of the set of points where `mu` attains its maximum: the measure-weighted mean
    /// of the plateau interval(s), or, if the maximum is attained at isolated points only (clip
    /// height 1), the arithmetic mean of those points.
    MeanOfMaximum,
}

/// `x > 0`, false for NaN.
#[inline(always)]
fn positive<T: Real>(x: T) -> bool {
    x > T::zero()
}

/// A linear piece `mu(t) = alpha + beta t` on `[t0, t1]` of the local coordinate `t in [0, 1]`.
#[derive(Clone, Copy)]
struct Piece<T> {
    t0: T,
    t1: T,
    alpha: T,
    beta: T,
}

impl<T: Real> Piece<T> {
    /// `∫_{t0}^{t1} mu dt`.
    #[inline(always)]
    fn area(&self) -> T {
        let half = T::of(0.5);
        self.alpha * (self.t1 - self.t0) + self.beta * half * (self.t1 * self.t1 - self.t0 * self.t0)
    }

    /// `∫_{t0}^{t1} t mu dt`.
    #[inline(always)]
    fn moment(&self) -> T {
        let (half, third) = (T::of(0.5), T::of(1.0 / 3.0));
        let (s2, s3) = (
            self.t1 * self.t1 - self.t0 * self.t0,
            self.t1 * self.t1 * self.t1 - self.t0 * self.t0 * self.t0,
        );
        self.alpha * half * s2 + self.beta * third * s3
    }

    /// The `d in [0, t1 - t0]` with `∫_{t0}^{t0+d} mu dt = r`, for `0 <= r <= area`.
    ///
    /// With `mu0 = mu(t0)` the integral is `mu0 d + beta d²/2`; the root is written as
    /// `2 r / (mu0 + sqrt(mu0² + 2 beta r))`, which has no cancellation for either sign of `beta`.
    fn solve(&self, r: T) -> T {
        let two = T::of(2.0);
        let mu0 = self.alpha + self.beta * self.t0;
        let den = mu0 + (mu0 * mu0 + two * self.beta * r).max(T::zero()).sqrt();
        let d = if den > T::zero() { two * r / den } else { T::zero() };
        d.max(T::zero()).min(self.t1 - self.t0)
    }
}

/// The four linear pieces of `max(min(a, 1 - t), min(b, t))` on `[0, 1]` (see the module docs).
#[inline(always)]
fn pieces<T: Real>(a: T, b: T) -> [Piece<T>; 4] {
    let (zero, one) = (T::zero(), T::one());
    let m = a.min(b).min(T::of(0.5));
    let ts = if a <= b { m } else { one - m };
    let p1 = (one - a).min(ts);
    let p2 = b.max(ts);
    [
        Piece { t0: zero, t1: p1, alpha: a, beta: zero },
        Piece { t0: p1, t1: ts, alpha: one, beta: -one },
        Piece { t0: ts, t1: p2, alpha: zero, beta: one },
        Piece { t0: p2, t1: one, alpha: b, beta: zero },
    ]
}

/// `(∫ mu dt, ∫ t mu dt)` over `[0, 1]` for the interval with heights `a`, `b`.
#[inline(always)]
fn interval_area_moment<T: Real>(a: T, b: T) -> (T, T) {
    pieces(a, b).iter().fold((T::zero(), T::zero()), |(s, m), p| (s + p.area(), m + p.moment()))
}

/// Local first moment `∫_0^1 t min(h, 1 - t) dt = h/2 - h²/2 + h³/6` of a falling half triangle
/// clipped at `h`.
#[inline(always)]
fn half_moment<T: Real>(h: T) -> T {
    h * (T::of(0.5) + h * (T::of(-0.5) + h * T::of(1.0 / 6.0)))
}

/// Exact centroid of the aggregate with clip heights `heights`; 0 if the aggregate is empty.
///
/// The hot path. Instead of integrating the pieces, it uses that at most two neighbouring sets
/// overlap anywhere, so `max(f, g) = f + g - min(f, g)` interval by interval (units of `h`):
///
/// * a full triangle clipped at `h_k` has area `h_k (2 - h_k)` and is symmetric about `c_k`;
/// * the overlap `min(a, b, t, 1 - t)` of neighbours has area `m (1 - m)`, `m = min(a, b, 1/2)`,
///   and is symmetric about the interval's midpoint;
/// * the end sets are half triangles: their outer halves (mirror images of the inner ones,
///   area `h (2 - h) / 2`, local moment [`half_moment`]) are subtracted.
///
/// This is the same exact integral as the piecewise one ([`Aggregate::area`] and the bisector
/// use the pieces; the tests check both against dense integration) in a few flops per set.
#[inline]
pub(crate) fn centroid_of<T: Real, const N: usize>(heights: &[T; N], partition: &Partition<T, N>) -> T {
    let (one, two, half) = (T::one(), T::of(2.0), T::of(0.5));
    let step = partition.step();
    let centres = partition.centres();
    // Each set's net area and moment (its clipped triangle minus its overlap with the next set)
    // are independent of the others; summing them pairwise keeps the chain of dependent
    // additions short (the controller's sample is latency-bound).
    let mut area = [T::zero(); N];
    let mut moment = [T::zero(); N];
    for (k, ((ak, mk), (&h, &c))) in
        area.iter_mut().zip(moment.iter_mut()).zip(heights.iter().zip(centres.iter())).enumerate()
    {
        let a = h * (two - h);
        let o = heights.get(k + 1).map_or(T::zero(), |&b| {
            let m = min_nn(min_nn(h, b), half);
            m * (one - m)
        });
        *ak = a - o;
        *mk = c * a - (c + half * step) * o;
    }
    let first = heights.first().copied().unwrap_or_else(T::zero);
    let last = heights.last().copied().unwrap_or_else(T::zero);
    let (af, al) = (half * first * (two - first), half * last * (two - last));
    // The outer half of set 0 has moment c_0 af - h m(first) with c_0 = -1; the outer half of
    // set N-1 has c_{N-1} al + h m(last) with c_{N-1} = 1.
    let area = pairwise_sum(area) - (af + al);
    let moment = pairwise_sum(moment) + ((af - al) + step * (half_moment(first) - half_moment(last)));
    if area > T::zero() { (moment / area).max(-one).min(one) } else { T::zero() }
}

/// `x_0 + ... + x_{N-1}` added pairwise (a tree of depth `ceil(log2 N)`); the loops have
/// constant trip counts and unroll.
#[inline(always)]
fn pairwise_sum<T: Real, const N: usize>(mut xs: [T; N]) -> T {
    let mut stride = 1;
    while stride < N {
        let mut i = 0;
        while i + stride < N {
            let b = xs.get(i + stride).copied().unwrap_or_else(T::zero);
            if let Some(a) = xs.get_mut(i) {
                *a = *a + b;
            }
            i += 2 * stride;
        }
        stride *= 2;
    }
    xs.first().copied().unwrap_or_else(T::zero)
}

/// The smallest `y` where the area under the aggregate left of `y` reaches half the total, for
/// the aggregate whose interval heights are given left to right by `heights`; `None` if empty.
fn lower_bisector<T: Real, I>(heights: I, centres: &[T], step: T) -> Option<T>
where
    I: Iterator<Item = T> + Clone,
{
    let intervals = || heights.clone().zip(heights.clone().skip(1)).zip(centres.iter());
    let total =
        intervals().fold(T::zero(), |s, ((a, b), _)| pieces(a, b).iter().fold(s, |s, p| s + p.area()));
    if !positive(total) {
        return None;
    }
    let target = total * T::of(0.5);
    let mut acc = T::zero();
    for ((a, b), &c) in intervals() {
        for p in pieces(a, b) {
            let ar = p.area();
            if acc + ar >= target {
                return Some(c + step * (p.t0 + p.solve(target - acc)));
            }
            acc = acc + ar;
        }
    }
    // Only reachable through rounding: the half-area point is then the right end.
    Some(T::one())
}

/// The aggregated output set of one inference: the clip height of every output set, over the
/// [`Partition`] of the engine that produced it (borrowed).
///
/// The aggregate is `mu(y) = max_k min(h_k, T_k(y))` over the output sets `k` of a
/// [`Partition`], where `h_k` is the clip height of set `k` (the strongest rule concluding `k`).
/// On the interval `[c_k, c_{k+1}]` between two centres only sets `k` and `k+1` are non-zero, so
/// with the local coordinate `t = (y - c_k) / h in [0, 1]`, `a = h_k`, `b = h_{k+1}`:
///
/// ```text
/// mu(t) = max( min(a, 1 - t), min(b, t) )
/// ```
///
/// The first term is non-increasing, the second non-decreasing, so they cross once, at the level
/// `m = min(a, b, 1/2)`, at `t* = m` if `a <= b` and `t* = 1 - m` otherwise (a tie of two flat
/// parts at the same level may cross anywhere; either choice is the same function). Left of `t*`
/// the falling clipped edge rules, right of it the rising one, which gives at most four linear
/// pieces per interval with every breakpoint (triangle vertex, clip corner, edge intersection)
/// known in closed form:
///
/// ```text
/// [0,  p1]  mu = a        p1 = min(1 - a, t*)
/// [p1, t*]  mu = 1 - t
/// [t*, p2]  mu = t        p2 = max(b, t*)
/// [p2, 1 ]  mu = b
/// ```
///
/// Areas and first moments of linear pieces integrate exactly, so the centroid, the bisector and
/// the mean of maximum below are exact up to floating-point rounding, with no sampling of the
/// universe. [`Aggregate::area`] and [`Aggregate::bisector`] walk these pieces; the centroid uses
/// an equivalent shorter closed form (inclusion–exclusion of clipped triangles and their
/// pairwise overlaps; see the [module docs](super)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aggregate<'a, T, const N: usize> {
    heights: [T; N],
    partition: &'a Partition<T, N>,
}

impl<'a, T: Real, const N: usize> Aggregate<'a, T, N> {
    /// The aggregate `max_k min(heights[k], T_k(y))`; each height is clamped to `[0, 1]`
    /// (NaN to 0).
    #[must_use]
    pub fn new(heights: [T; N], partition: &'a Partition<T, N>) -> Self {
        let heights = heights.map(|h| if h > T::zero() { h.min(T::one()) } else { T::zero() });
        Self { heights, partition }
    }

    /// Clip height of each output set (the strength of the strongest rule concluding it).
    #[must_use]
    pub fn heights(&self) -> &[T; N] {
        &self.heights
    }

    /// The maximum of the aggregate, `max_k heights[k]`.
    #[must_use]
    pub fn height(&self) -> T {
        self.heights.iter().fold(T::zero(), |m, &h| m.max(h))
    }

    /// `true` when no rule fired (the aggregate is identically zero).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        !positive(self.height())
    }

    /// The aggregate membership `mu(y)`; 0 outside `[-1, 1]` and for NaN.
    #[must_use]
    pub fn membership(&self, y: T) -> T {
        if y.is_nan() || y.abs() > T::one() {
            return T::zero();
        }
        self.heights
            .iter()
            .enumerate()
            .fold(T::zero(), |m, (k, &h)| m.max(h.min(self.partition.membership(k, y))))
    }

    /// The area `∫ mu dy` over `[-1, 1]`, exact.
    #[must_use]
    pub fn area(&self) -> T {
        let s = self
            .heights
            .iter()
            .zip(self.heights.iter().skip(1))
            .fold(T::zero(), |s, (&a, &b)| s + interval_area_moment(a, b).0);
        s * self.partition.step()
    }

    /// The exact centroid `∫ y mu dy / ∫ mu dy`; 0 if no rule fired.
    #[must_use]
    pub fn centroid(&self) -> T {
        centroid_of(&self.heights, self.partition)
    }

    /// The exact bisector: the point splitting the area in half, solved in closed form inside
    /// its linear piece (midpoint of the splitting interval if not unique); 0 if no rule fired.
    #[must_use]
    pub fn bisector(&self) -> T {
        let c = self.partition.centres();
        let step = self.partition.step();
        let left = lower_bisector(self.heights.iter().copied(), c, step);
        // The partition is symmetric, so reversing the heights mirrors the aggregate about 0:
        // the largest splitting point is minus the smallest one of the mirror image.
        let right = lower_bisector(self.heights.iter().rev().copied(), c, step);
        match (left, right) {
            (Some(l), Some(r)) => ((l - r) * T::of(0.5)).max(-T::one()).min(T::one()),
            _ => T::zero(),
        }
    }

    /// The exact mean of maximum (see [`Defuzzifier::MeanOfMaximum`]); 0 if no rule fired.
    ///
    /// Set `k` reaches the maximum `H` on its plateau `[c_k - w, c_k + w] ∩ [-1, 1]` with
    /// `w = h (1 - H)`; plateaus of neighbours overlap when `H < 1/2` and are merged.
    #[must_use]
    pub fn mean_of_maximum(&self) -> T {
        let top = self.height();
        if !positive(top) {
            return T::zero();
        }
        let (one, half) = (T::one(), T::of(0.5));
        let w = self.partition.step() * (one - top);
        // (measure, ∫ y dy) of the union, the current merged interval, and the point fallback.
        let (mut len, mut mom) = (T::zero(), T::zero());
        let mut current: Option<(T, T)> = None;
        let (mut count, mut sum) = (T::zero(), T::zero());
        for (&h, &c) in self.heights.iter().zip(self.partition.centres().iter()) {
            if h != top {
                continue;
            }
            count = count + one;
            sum = sum + c;
            let (lo, hi) = ((c - w).max(-one), (c + w).min(one));
            current = match current {
                Some((l, r)) if lo <= r => Some((l, r.max(hi))),
                Some((l, r)) => {
                    len = len + (r - l);
                    mom = mom + (r - l) * (r + l) * half;
                    Some((lo, hi))
                }
                None => Some((lo, hi)),
            };
        }
        if let Some((l, r)) = current {
            len = len + (r - l);
            mom = mom + (r - l) * (r + l) * half;
        }
        let mean = if len > T::zero() {
            mom / len
        } else if count > T::zero() {
            sum / count
        } else {
            T::zero()
        };
        mean.max(-one).min(one)
    }

    /// The crisp output with the chosen defuzzifier.
    #[must_use]
    pub fn defuzzify(&self, method: Defuzzifier) -> T {
        match method {
            Defuzzifier::Centroid => self.centroid(),
            Defuzzifier::Bisector => self.bisector(),
            Defuzzifier::MeanOfMaximum => self.mean_of_maximum(),
        }
    }
}
