//! The fast sine/cosine of `twip_core::trig` (`f64` and `f32`) against exact values.
//!
//! References: `tests/data/sincos_mpmath.csv` and `sincos_f32_mpmath.csv`, written by
//! `tools/reference/sincos_mpmath.py` (mpmath, 60 digits): for each `x` the correctly rounded
//! value of `sin x` / `cos x` in that type and the residual `exact - rounded` (as `f64`), so the
//! error of twip's value is known in ulps without rounding. Second check, over a million points:
//! the platform's libm (glibc's `sin`/`cos` claim < 1 ulp), which together with a result within
//! 1 ulp of the exact value may differ from ours by at most 1 ulp.

use twip_core::trig::{sin_cos_f32, sin_cos_f64};

/// One unit in the last place at `v` (the spacing of f64 values just above |v|).
fn ulp(v: f64) -> f64 {
    let a = v.abs().max(f64::MIN_POSITIVE);
    f64::from_bits(a.to_bits() + 1) - a
}

/// The reference rows of a CSV: `x`, rounded `sin x`, its residual, rounded `cos x`, its residual.
fn references(text: &str) -> Vec<[f64; 5]> {
    text.lines()
        .skip(1)
        .map(|line| {
            let v: Vec<f64> = line.split(',').map(|f| f.parse().expect("number")).collect();
            [v[0], v[1], v[2], v[3], v[4]]
        })
        .collect()
}

/// The worst errors in ulps, `(sin, cos)`, of `f` over `rows`: `(computed - rounded) - residual`
/// is `computed - exact` without rounding (the rounded values and `f`'s results are values of the
/// tested type, whose differences are exact in `f64`); `ulp` is that type's spacing.
fn worst_errors(rows: &[[f64; 5]], f: impl Fn(f64) -> (f64, f64), ulp: impl Fn(f64) -> f64) -> (f64, f64) {
    rows.iter().fold((0.0_f64, 0.0_f64), |(ws, wc), &[x, s_ref, s_res, c_ref, c_res]| {
        let (s, c) = f(x);
        let es = ((s - s_ref) - s_res).abs() / ulp(s_ref);
        let ec = ((c - c_ref) - c_res).abs() / ulp(c_ref);
        (ws.max(es), wc.max(ec))
    })
}

#[test]
fn within_one_ulp_of_mpmath() {
    let rows = references(include_str!("data/sincos_mpmath.csv"));
    let (worst_s, worst_c) = worst_errors(&rows, sin_cos_f64, ulp);
    let n = rows.len();
    println!("{n} points: worst sin error {worst_s:.3} ulp, cos {worst_c:.3} ulp");
    assert_eq!(n, 2000);
    assert!(worst_s <= 1.0 && worst_c <= 1.0, "sin {worst_s} cos {worst_c} ulp");
}

#[test]
fn agrees_with_libm_over_a_million_points() {
    // A fixed linear congruential sequence over [-pi/4, pi/4], plus the small angles of a
    // balancing robot densely.
    let mut state: u64 = 0x2026_1215;
    let (mut worst, mut differ) = (0.0_f64, 0_u32);
    for i in 0..1_000_000 {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let u = (state >> 11) as f64 / (1u64 << 53) as f64;
        let span = if i % 2 == 0 { core::f64::consts::FRAC_PI_4 } else { 0.2 };
        let x = (2.0 * u - 1.0) * span;
        let (s, c) = sin_cos_f64(x);
        let (s0, c0) = (x.sin(), x.cos());
        let e = ((s - s0).abs() / ulp(s0)).max((c - c0).abs() / ulp(c0));
        if e > 0.0 {
            differ += 1;
        }
        worst = worst.max(e);
    }
    println!("10^6 points: {differ} differ from libm in the last bit, worst {worst} ulp");
    assert!(worst <= 1.0, "worst difference to libm {worst} ulp");
}

/// One unit in the last place of an `f32` at `v`, as `f64`.
fn ulp32(v: f32) -> f64 {
    let a = v.abs().max(f32::MIN_POSITIVE);
    f64::from(f32::from_bits(a.to_bits() + 1)) - f64::from(a)
}

#[test]
fn f32_within_one_ulp_of_mpmath() {
    let rows = references(include_str!("data/sincos_f32_mpmath.csv"));
    assert!(rows.iter().all(|r| f64::from(r[0] as f32) == r[0]), "the references are f32 values");
    let f = |x: f64| {
        let (s, c) = sin_cos_f32(x as f32);
        (f64::from(s), f64::from(c))
    };
    let (worst_s, worst_c) = worst_errors(&rows, f, |v| ulp32(v as f32));
    let n = rows.len();
    println!("{n} f32 points: worst sin error {worst_s:.3} ulp, cos {worst_c:.3} ulp");
    assert_eq!(n, 2000);
    assert!(worst_s <= 1.0 && worst_c <= 1.0, "sin {worst_s} cos {worst_c} ulp");
}

#[test]
fn f32_against_f64_over_a_million_points() {
    // The f64 functions, rounded to f32, are the correctly rounded f32 results except within
    // about 1e-9 relative of a rounding boundary: ours may differ from them by at most 1 ulp.
    let mut state: u64 = 0x2026_1215;
    let (mut worst, mut differ) = (0.0_f64, 0_u32);
    for _ in 0..1_000_000 {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let u = (state >> 40) as f32 / (1u32 << 24) as f32;
        let x = (2.0 * u - 1.0) * core::f32::consts::FRAC_PI_4;
        let (s, c) = sin_cos_f32(x);
        let (s0, c0) = (f64::from(x).sin() as f32, f64::from(x).cos() as f32);
        let e = ((f64::from(s) - f64::from(s0)).abs() / ulp32(s0))
            .max((f64::from(c) - f64::from(c0)).abs() / ulp32(c0));
        if e > 0.0 {
            differ += 1;
        }
        worst = worst.max(e);
    }
    println!("10^6 f32 points: {differ} differ from the rounded f64 value, worst {worst} ulp");
    assert!(worst <= 1.0, "worst difference {worst} ulp");
}
