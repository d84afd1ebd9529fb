//! The uniform triangular partition of `[-1, 1]` shared by both inputs and the output.

use crate::Real;
use num_traits::NumCast;

/// `x` made safe for the partition: NaN maps to `0`, everything else is clamped to `[-1, 1]`
/// (so `±inf` maps to `±1`).
///
/// NaN is sent to the middle of the universe rather than to an end so that a failed sensor read
/// asks for no torque instead of full torque in one direction.
#[inline]
#[must_use]
pub fn normalize<T: Real>(x: T) -> T {
    if x.is_nan() { T::zero() } else { x.max(-T::one()).min(T::one()) }
}

/// `min(a, b)` for operands that are never NaN (memberships, firing strengths, clip heights):
/// one comparison, where `Float::min` also pays for its NaN rule (an `fminf` call on a
/// Cortex-M4F). For non-NaN operands it returns the same value as `a.min(b)`; the engine never
/// produces `-0` (memberships are `frac` and `1 - frac` with `frac >= +0`), so no signed zeros
/// need telling apart either.
#[inline(always)]
pub(crate) fn min_nn<T: Real>(a: T, b: T) -> T {
    if b < a { b } else { a }
}

/// `max(a, b)` for operands that are never NaN; see [`min_nn`].
#[inline(always)]
pub(crate) fn max_nn<T: Real>(a: T, b: T) -> T {
    if b > a { b } else { a }
}

/// `N` triangular fuzzy sets evenly spaced on `[-1, 1]`: set `i` is centred at
/// `c_i = (2 i - (N - 1)) / (N - 1)` with half-width `h = 2 / (N - 1)` (the spacing), so every
/// point of `[-1, 1]` belongs to at most two neighbouring sets whose memberships add up to 1.
///
/// The end sets are half triangles: the universe stops at their centres `±1`.
/// `N < 2` is rejected at compile time:
///
/// ```compile_fail,E0080
/// let p = twip_core::fuzzy::Partition::<f64, 1>::new();
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Partition<T, const N: usize> {
    step: T,
    inv_step: T,
    centres: [T; N],
}

/// The two sets an input belongs to: sets `lower` and `lower + 1` with memberships `mu`.
///
/// One of the two memberships may be 0 (an input exactly on a centre belongs to one set only).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fuzzified<T> {
    /// Index of the lower of the two neighbouring sets, in `0..N-1`.
    pub lower: usize,
    /// Memberships of sets `lower` and `lower + 1`; they add up to 1.
    pub mu: [T; 2],
}

impl<T: Real> Fuzzified<T> {
    /// The memberships of all `N` sets (zero outside the two active ones).
    #[must_use]
    pub fn to_dense<const N: usize>(&self) -> [T; N] {
        let mut out = [T::zero(); N];
        if let Some(m) = out.get_mut(self.lower) {
            *m = self.mu[0];
        }
        if let Some(m) = out.get_mut(self.lower + 1) {
            *m = self.mu[1];
        }
        out
    }
}

impl<T: Real, const N: usize> Default for Partition<T, N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real, const N: usize> Partition<T, N> {
    /// The partition of `[-1, 1]` into `N` sets.
    #[must_use]
    pub fn new() -> Self {
        const { assert!(N >= 2, "a fuzzy partition needs at least two sets") };
        let m = N.saturating_sub(1) as f64;
        // Each centre is one correctly rounded quotient, so c_{N-1-i} = -c_i exactly: the odd
        // symmetry of the surface then holds to rounding of the arithmetic only.
        let centres = core::array::from_fn(|i| T::of((2.0 * i as f64 - m) / m));
        Self { step: T::of(2.0 / m), inv_step: T::of(m / 2.0), centres }
    }

    /// The spacing of the centres, which is also the half-width of every triangle, `2 / (N - 1)`.
    #[must_use]
    pub fn step(&self) -> T {
        self.step
    }

    /// The centres `c_0 = -1 < c_1 < … < c_{N-1} = 1`.
    #[must_use]
    pub fn centres(&self) -> &[T; N] {
        &self.centres
    }

    /// Membership of `x` (first [`normalize`]d) in set `set`, `max(0, 1 - |x - c_set| / h)`;
    /// 0 for a set index `>= N`.
    #[must_use]
    pub fn membership(&self, set: usize, x: T) -> T {
        let x = normalize(x);
        self.centres
            .get(set)
            .map_or(T::zero(), |&c| (T::one() - (x - c).abs() * self.inv_step).max(T::zero()))
    }

    /// The (at most two) sets `x` belongs to, after [`normalize`].
    #[inline]
    #[must_use]
    pub fn fuzzify(&self, x: T) -> Fuzzified<T> {
        let s = (normalize(x) + T::one()) * self.inv_step; // in [0, N-1]
        // s >= 0, so truncation is floor (and cheaper than libm's floor). `to_u32` converts in
        // `T` itself (no detour through `f64`, which a Cortex-M4F emulates) and is `None` only
        // for NaN or out of range, which `s` never is; min keeps lower + 1 < N. `lower` is a small
        // integer, so converting it back is exact in `f32` and `f64` alike.
        let lower = s.to_u32().map_or(0, |i| i as usize).min(N.saturating_sub(2));
        let base = <T as NumCast>::from(lower).unwrap_or_else(T::zero);
        let frac = (s - base).max(T::zero()).min(T::one());
        Fuzzified { lower, mu: [T::one() - frac, frac] }
    }
}
