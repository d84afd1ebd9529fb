//! Sine and cosine together, fast where the robot lives (`|theta| <= pi/4`).
//!
//! The plant and the controllers need `sin(theta)` and `cos(theta)` of the same angle several
//! times per sample. On `|x| <= pi/4` this module evaluates two short polynomials in `z = x^2`
//! side by side (no range reduction, no call, no floating-point environment save/restore):
//!
//! ```text
//! sin x = x + x^3 S(z)          cos x = 1 - z/2 + z^2 C(z)       (S, C of degree 6)
//! ```
//!
//! The coefficients are fitted and checked by `tools/reference/sincos_mpmath.py` (approximation
//! error below 6.4e-18 relative, a twentieth of an ulp); the `f64` results are within 1 ulp of the
//! exact values (`tests/trig.rs`, against 2,000 mpmath references and 10^6 points against the
//! platform's libm). `f32` (the microcontroller) has its own degree-3 polynomials in `z`
//! (approximation error below 3.7e-9 relative) evaluated by Horner's rule in `f32`: on a
//! Cortex-M4F they are about twenty single-precision FPU instructions, where `libm`'s `sinf` and
//! `cosf` compute in software `f64`. Outside `pi/4`, at zero, and for non-finite input,
//! [`num_traits::Float::sin_cos`] is used (the platform libm with `std`, the `libm` crate without).
//!
//! ```
//! let (s, c) = twip_core::trig::sin_cos(0.5_f64);
//! assert!((s - 0.5_f64.sin()).abs() <= f64::EPSILON * s && (c - 0.5_f64.cos()).abs() <= f64::EPSILON);
//! ```

use crate::Real;
use crate::arith::Arith;

#[rustfmt::skip]
mod coeffs {
    include!("trig_coeffs.rs");
}

/// `(sin x, cos x)`: see the [module documentation](self) for the method and its accuracy.
#[inline(always)]
#[must_use]
pub fn sin_cos<T: Real>(x: T) -> (T, T) {
    x.fast_sin_cos()
}

/// `sin x` alone, exactly the first of [`sin_cos`].
#[inline(always)]
#[must_use]
pub fn sin<T: Real>(x: T) -> T {
    x.fast_sin()
}

/// `cos x` alone, exactly the second of [`sin_cos`].
#[inline(always)]
#[must_use]
pub fn cos<T: Real>(x: T) -> T {
    x.fast_cos()
}

/// The first of [`sin_cos_f64`] (the unused polynomial is optimized away).
#[inline(always)]
#[must_use]
pub fn sin_f64(x: f64) -> f64 {
    if in_range(x) { polynomials(x).0 } else { num_traits::Float::sin(x) }
}

/// The second of [`sin_cos_f64`].
#[inline(always)]
#[must_use]
pub fn cos_f64(x: f64) -> f64 {
    if in_range(x) { polynomials(x).1 } else { num_traits::Float::cos(x) }
}

/// `(sin x, cos x)` for `f64`: the polynomials on `|x| <= pi/4`, the platform's otherwise.
#[inline(always)]
#[must_use]
pub fn sin_cos_f64(x: f64) -> (f64, f64) {
    if in_range(x) { polynomials(x) } else { num_traits::Float::sin_cos(x) }
}

/// `(sin x, cos x)` for `f32`: its polynomials on `|x| <= pi/4`, libm's otherwise.
#[inline(always)]
#[must_use]
pub fn sin_cos_f32(x: f32) -> (f32, f32) {
    if in_range_f32(x) { polynomials_f32(x) } else { num_traits::Float::sin_cos(x) }
}

/// The first of [`sin_cos_f32`].
#[inline(always)]
#[must_use]
pub fn sin_f32(x: f32) -> f32 {
    if in_range_f32(x) { polynomials_f32(x).0 } else { num_traits::Float::sin(x) }
}

/// The second of [`sin_cos_f32`].
#[inline(always)]
#[must_use]
pub fn cos_f32(x: f32) -> f32 {
    if in_range_f32(x) { polynomials_f32(x).1 } else { num_traits::Float::cos(x) }
}

#[inline(always)]
fn in_range_f32(x: f32) -> bool {
    x.abs() <= core::f32::consts::FRAC_PI_4 && x != 0.0
}

/// The `f32` polynomials at `x` (`|x| <= pi/4`): Horner's rule, fewest operations.
#[inline(always)]
fn polynomials_f32(x: f32) -> (f32, f32) {
    let (s, c) = (&coeffs::SIN_F32, &coeffs::COS_F32);
    let z = x * x;
    let ps = s[0] + z * (s[1] + z * (s[2] + z * s[3]));
    let pc = c[0] + z * (c[1] + z * (c[2] + z * c[3]));
    let sin = x + (x * z) * ps;
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let cos = w + (((1.0 - w) - hz) + (z * z) * pc);
    (sin, cos)
}

/// Within the polynomials' range. Zero goes to libm: the polynomial would turn `sin(-0)` into `+0`.
#[inline(always)]
pub(crate) fn in_range(x: f64) -> bool {
    x.abs() <= core::f64::consts::FRAC_PI_4 && x != 0.0
}

/// The two polynomials at `x` (`|x| <= pi/4` in every lane), written once for scalars and lanes.
#[inline(always)]
pub(crate) fn polynomials<L: Arith>(x: L) -> (L, L) {
    let k = L::splat;
    let (s, c) = (&coeffs::SIN, &coeffs::COS);
    let z = x * x;
    // Estrin's scheme: short dependency chains, and the two polynomials interleave.
    let z2 = z * z;
    let z4 = z2 * z2;
    let ps = (k(s[0]) + k(s[1]) * z)
        + z2 * (k(s[2]) + k(s[3]) * z)
        + z4 * ((k(s[4]) + k(s[5]) * z) + z2 * k(s[6]));
    let pc = (k(c[0]) + k(c[1]) * z)
        + z2 * (k(c[2]) + k(c[3]) * z)
        + z4 * ((k(c[4]) + k(c[5]) * z) + z2 * k(c[6]));
    let sin = x + (x * z) * ps;
    // 1 - z/2 rounds; `(1 - w) - hz` is that rounding error exactly, added back with the tail.
    let hz = k(0.5) * z;
    let w = k(1.0) - hz;
    let cos = w + (((k(1.0) - w) - hz) + z2 * pc);
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn falls_back_outside_the_polynomial_range() {
        for x in [0.8, -1.0, 3.0, 1e6, f64::INFINITY, f64::NAN] {
            let (s, c) = sin_cos_f64(x);
            let (s0, c0) = num_traits::Float::sin_cos(x);
            assert!(s.to_bits() == s0.to_bits() || (s.is_nan() && s0.is_nan()), "{x}");
            assert!(c.to_bits() == c0.to_bits() || (c.is_nan() && c0.is_nan()), "{x}");
        }
    }

    #[test]
    fn f32_falls_back_outside_the_range_and_keeps_signs() {
        for x in [0.8_f32, -1.0, 3.0, 1e6, f32::INFINITY, f32::NAN, 0.0, -0.0] {
            let (s, c) = sin_cos_f32(x);
            let (s0, c0) = num_traits::Float::sin_cos(x);
            assert!(s.to_bits() == s0.to_bits() || (s.is_nan() && s0.is_nan()), "{x}");
            assert!(c.to_bits() == c0.to_bits() || (c.is_nan() && c0.is_nan()), "{x}");
        }
        for x in [1e-30_f32, 0.1, 0.5, core::f32::consts::FRAC_PI_4] {
            assert_eq!(sin_cos_f32(x).0, -sin_cos_f32(-x).0);
            assert_eq!(sin_cos_f32(x).1, sin_cos_f32(-x).1);
            assert_eq!((sin_f32(x), cos_f32(x)), sin_cos_f32(x));
        }
    }

    #[test]
    fn sin_and_cos_alone_are_the_pair() {
        for x in [0.0, -0.0, 0.3, -0.7, 0.785, 0.8, -2.0, 1e6, f64::NAN] {
            let (s, c) = sin_cos_f64(x);
            assert!(sin_f64(x).to_bits() == s.to_bits() || s.is_nan(), "{x}");
            assert!(cos_f64(x).to_bits() == c.to_bits() || c.is_nan(), "{x}");
        }
    }

    #[test]
    fn signs_and_symmetry() {
        for x in [1e-300, 1e-9, 0.1, 0.5, core::f64::consts::FRAC_PI_4] {
            let (s, c) = sin_cos_f64(x);
            let (sn, cn) = sin_cos_f64(-x);
            assert_eq!(s, -sn);
            assert_eq!(c, cn);
        }
        assert_eq!(sin_cos_f64(0.0), (0.0, 1.0));
        assert!(sin_cos_f64(-0.0).0.is_sign_negative());
    }
}
