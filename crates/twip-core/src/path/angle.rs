//! Sine and cosine of the path's angles: headings along a path are unwrapped (a figure-eight's
//! second lobe runs from 2π to 4π), so they are far outside the `|x| ≤ π/4` of
//! [`crate::trig`]'s polynomials.
//!
//! - `f64`: exactly [`num_traits::Float::sin_cos`] and [`num_traits::Float::sin`] (what the path
//!   code called before this module; the simulator's results are unchanged bit for bit).
//! - `f32`: reduced by `n π/2` in `f32` (Cody–Waite: `π/2 = P1 + P2 + P3`, `P1` and `P2` short
//!   enough that `n P1` and `n P2` are exact for `|n| < 2^13`, i.e. `|x| ≤ 8192`), the remainder's
//!   sine and cosine from [`crate::trig::sin_cos`]'s `f32` polynomials, and the quadrant by
//!   swapping and negating. About fifty single-precision FPU instructions on a Cortex-M4F, where
//!   `libm`'s `sinf`/`cosf` emulate `f64` in software (about 2,200 instructions for both: the
//!   projection onto a path took six `sin_cos` and three `sin` per sample). The results differ
//!   from `libm`'s by rounding only: within 1.04 units of `2^-24` of the exact values over
//!   `|x| ≤ 100` (`libm`'s: 0.54; `tests::f32_angles_match_f64` allows 2). Beyond 8192 rad, and for a non-finite `x`, `libm` is used.

use crate::Real;
use core::any::TypeId;

/// `π/2 = P1 + P2 + P3`: `P1` has 8 significant bits, `P2` 11, so `n P1` and `n P2` are exact
/// in `f32` for `|n| < 2^13` (the split of Cephes' `sinf`, doubled).
const P1: f32 = 1.570_312_5;
const P2: f32 = f32::from_bits(0x39fd_a000); // 4.837512969970703125e-4, exactly
const P3: f32 = f32::from_bits(0x33a2_2169); // 7.549789954891882e-8 rounded to f32
/// Up to this `|x|` the reduction is exact to rounding: `|n| ≤ 8192 · 2/π < 2^13`.
const REDUCE_MAX: f32 = 8192.0;
/// `1.5 · 2^23`: adding and subtracting it rounds an `f32` below `2^22` to the nearest integer.
const ROUND: f32 = 12_582_912.0;

/// Whether `T` is `f32` (decided at compile time for each instantiation).
#[inline(always)]
fn is_f32<T: 'static>() -> bool {
    TypeId::of::<T>() == TypeId::of::<f32>()
}

/// `(sin x, cos x)` of a path angle (module docs).
#[inline(always)]
pub(super) fn sin_cos<T: Real>(x: T) -> (T, T) {
    if is_f32::<T>() {
        // For `T = f32` both conversions are the identity (f32 → f64 → f32 is exact).
        let (s, c) = sin_cos_f32(x.to_f64() as f32);
        (T::of(f64::from(s)), T::of(f64::from(c)))
    } else {
        x.sin_cos()
    }
}

/// `sin x` of a path angle (module docs).
#[inline(always)]
pub(super) fn sin<T: Real>(x: T) -> T {
    if is_f32::<T>() { sin_cos(x).0 } else { x.sin() }
}

/// The `f32` sine and cosine (module docs).
#[inline]
fn sin_cos_f32(x: f32) -> (f32, f32) {
    if !(x.abs() <= REDUCE_MAX) {
        return num_traits::Float::sin_cos(x);
    }
    let n = (x * core::f32::consts::FRAC_2_PI + ROUND) - ROUND;
    // x − n P1 is exact (Sterbenz), n P2 is exact; two roundings remain.
    let r = ((x - n * P1) - n * P2) - n * P3;
    let (s, c) = crate::trig::sin_cos(r);
    // `n` is a whole number of magnitude below 2^13: the cast is exact.
    match (n as i32) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_traits::Float;

    /// The `f32` reduction against `f64`'s `sin_cos` of the same `f32` value: within 2 units of
    /// `2^-24` (absolute) over ±100 rad, and the `f64` path is the library's own.
    #[test]
    fn f32_angles_match_f64() {
        let mut worst = 0.0f64;
        let n = 400_001;
        for i in 0..n {
            let x = -100.0 + 200.0 * (i as f64) / ((n - 1) as f64);
            let xf = x as f32;
            let (s, c) = sin_cos(xf);
            let (se, ce) = Float::sin_cos(f64::from(xf));
            worst = worst.max((f64::from(s) - se).abs()).max((f64::from(c) - ce).abs());
            assert_eq!(sin(xf), s);
        }
        // Measured: 1.04 units of 2^-24 (libm's `sinf`/`cosf`: 0.54).
        assert!(worst <= 2.0 * f64::from(f32::EPSILON) / 2.0, "worst {worst:e}");
        // The quadrants' edges and the special values.
        for x in
            [0.0f32, -0.0, 1.0e-30, core::f32::consts::FRAC_PI_4, core::f32::consts::PI, 8192.0, 8193.0, 1e6]
        {
            let (s, c) = sin_cos(x);
            let (se, ce) = Float::sin_cos(f64::from(x));
            assert!((f64::from(s) - se).abs() < 2e-7 && (f64::from(c) - ce).abs() < 2e-7, "{x}: {s} {c}");
        }
        assert!(sin_cos(f32::NAN).0.is_nan() && sin_cos(f32::INFINITY).1.is_nan());
        for x in [0.3f64, -7.0, 1234.5, 1e7] {
            assert_eq!(sin_cos(x), Float::sin_cos(x));
            assert_eq!(sin(x), Float::sin(x));
        }
    }
}
