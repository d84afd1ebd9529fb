//! The floating-point abstraction the core is generic over.

use num_traits::{Float, FloatConst};

/// A floating-point scalar the core computes in: `f32` on a microcontroller, `f64` in simulation.
///
/// All transcendental functions come from [`num_traits::Float`], which uses `libm` in `no_std`,
/// except [`Real::fast_sin_cos`], [`Real::fast_sin`] and [`Real::fast_cos`] (see [`crate::trig`]),
/// which the model and the controllers call.
pub trait Real: Float + FloatConst + Default + core::fmt::Debug + Send + Sync + 'static {
    /// Converts an `f64` constant into this type (rounding to nearest for `f32`).
    fn of(v: f64) -> Self;
    /// Converts this value to `f64` (exact for both implementations).
    fn to_f64(self) -> f64;
    /// `(sin self, cos self)` together: [`crate::trig`]'s polynomials near the upright,
    /// [`Float::sin_cos`] elsewhere.
    fn fast_sin_cos(self) -> (Self, Self);
    /// `sin self` alone, as [`Real::fast_sin_cos`] computes it.
    fn fast_sin(self) -> Self;
    /// `cos self` alone, as [`Real::fast_sin_cos`] computes it.
    fn fast_cos(self) -> Self;
}

impl Real for f32 {
    #[inline(always)]
    fn of(v: f64) -> Self {
        v as f32
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self as f64
    }
    #[inline(always)]
    fn fast_sin_cos(self) -> (Self, Self) {
        crate::trig::sin_cos_f32(self)
    }
    #[inline(always)]
    fn fast_sin(self) -> Self {
        crate::trig::sin_f32(self)
    }
    #[inline(always)]
    fn fast_cos(self) -> Self {
        crate::trig::cos_f32(self)
    }
}

impl Real for f64 {
    #[inline(always)]
    fn of(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline(always)]
    fn fast_sin_cos(self) -> (Self, Self) {
        crate::trig::sin_cos_f64(self)
    }
    #[inline(always)]
    fn fast_sin(self) -> Self {
        crate::trig::sin_f64(self)
    }
    #[inline(always)]
    fn fast_cos(self) -> Self {
        crate::trig::cos_f64(self)
    }
}

/// `v` clamped to `[lo, hi]`; a NaN `v` maps to `lo` so downstream code stays finite.
#[inline]
#[must_use]
pub fn clamp<T: Real>(v: T, lo: T, hi: T) -> T {
    if v.is_nan() || v < lo {
        lo
    } else if v > hi {
        hi
    } else {
        v
    }
}

/// Sign of `v` as `-1`, `0` or `+1` (unlike [`Float::signum`], zero maps to zero).
#[inline]
#[must_use]
pub fn sign<T: Real>(v: T) -> T {
    if v > T::zero() {
        T::one()
    } else if v < T::zero() {
        -T::one()
    } else {
        T::zero()
    }
}

/// `angle` wrapped to `(−π, π]` \[rad\] (NaN and infinities give NaN).
///
/// ```
/// use twip_core::real::wrap_angle;
/// use core::f64::consts::PI;
/// assert_eq!(wrap_angle(PI), PI);
/// assert_eq!(wrap_angle(-PI), PI);
/// assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
/// ```
#[inline]
#[must_use]
pub fn wrap_angle<T: Real>(angle: T) -> T {
    let two_pi = T::PI() + T::PI();
    angle - two_pi * ((angle - T::PI()) / two_pi).ceil()
}
