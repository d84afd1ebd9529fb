//! Matrix exponential by scaling and squaring with Padé approximants (Higham, "The scaling and
//! squaring method for the matrix exponential revisited", SIAM J. Matrix Anal. Appl. 26(4),
//! 2005, Algorithm 2.3 — the algorithm of MATLAB's `expm` and of SciPy's `expm` before 1.9).
//!
//! nalgebra's `exp` implements the same method but unwraps internally (it panics on a singular
//! Padé denominator or a non-finite input), so the core carries its own panic-free copy.

use nalgebra::{Const, DimMin, SMatrix};

use super::la::{ceil, log2, one_norm, solve};

/// Padé coefficients `b_0..b_m` of degrees 3, 5, 7, 9 (Higham 2005, eq. 2.5 scaled to `b_m = 1`).
const B3: [f64; 4] = [120.0, 60.0, 12.0, 1.0];
const B5: [f64; 6] = [30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0];
const B7: [f64; 8] = [17_297_280.0, 8_648_640.0, 1_995_840.0, 277_200.0, 25_200.0, 1_512.0, 56.0, 1.0];
const B9: [f64; 10] = [
    17_643_225_600.0,
    8_821_612_800.0,
    2_075_673_600.0,
    302_702_400.0,
    30_270_240.0,
    2_162_160.0,
    110_880.0,
    3_960.0,
    90.0,
    1.0,
];
const B13: [f64; 14] = [
    64_764_752_532_480_000.0,
    32_382_376_266_240_000.0,
    7_771_770_303_897_600.0,
    1_187_353_796_428_800.0,
    129_060_195_264_000.0,
    10_559_470_521_600.0,
    670_442_572_800.0,
    33_522_128_640.0,
    1_323_241_920.0,
    40_840_800.0,
    960_960.0,
    16_380.0,
    182.0,
    1.0,
];

/// Largest 1-norms for which the degree 3, 5, 7, 9, 13 approximants reach unit roundoff in
/// double precision (Higham 2005, Table 2.3).
const THETA: [f64; 4] =
    [1.495_585_217_958_292e-2, 2.539_398_330_063_23e-1, 9.504_178_996_162_932e-1, 2.097_847_961_257_068e0];
const THETA13: f64 = 5.371_920_351_148_152e0;

/// `exp(a)`; `None` if `a` is not finite, the Padé denominator is singular (impossible within the
/// θ bounds above) or the result overflows.
pub(crate) fn expm<const N: usize>(a: &SMatrix<f64, N, N>) -> Option<SMatrix<f64, N, N>>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let norm = one_norm(a);
    if !norm.is_finite() {
        return None;
    }
    let low: [&[f64]; 4] = [&B3, &B5, &B7, &B9];
    for (theta, b) in THETA.iter().zip(low) {
        if norm <= *theta {
            let (u, v) = pade_low(a, b);
            return solve(&(v - u), &(v + u));
        }
    }
    // Degree 13 on a / 2^s with the smallest s that brings the norm under θ13.
    let s = ceil(log2(norm / THETA13)).max(0.0);
    // A finite f64 norm is below 2^1024, so s <= 1024 and the loop below is bounded.
    let s = s.min(1100.0) as u32;
    let scaled = a * exp2_neg(s);
    let (u, v) = pade13(&scaled);
    let mut x = solve(&(v - u), &(v + u))?;
    for _ in 0..s {
        x = x * x;
    }
    super::la::finite(&x).then_some(x)
}

/// `2^-s` exactly (as a power of two; underflows gracefully to 0 for huge `s`).
fn exp2_neg(s: u32) -> f64 {
    let mut f = 1.0;
    for _ in 0..s {
        f *= 0.5;
    }
    f
}

/// `U = a Σ_odd b_k a^(k-1)`, `V = Σ_even b_k a^k` for a low-degree approximant.
fn pade_low<const N: usize>(a: &SMatrix<f64, N, N>, b: &[f64]) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
    let a2 = a * a;
    let mut power = SMatrix::<f64, N, N>::identity();
    let mut u = SMatrix::<f64, N, N>::zeros();
    let mut v = SMatrix::<f64, N, N>::zeros();
    for pair in b.chunks_exact(2) {
        if let [even, odd] = pair {
            v += power * *even;
            u += power * *odd;
        }
        power *= a2;
    }
    (a * u, v)
}

/// Degree-13 `U`, `V` evaluated with 6 matrix products (Higham 2005, eq. 2.12).
fn pade13<const N: usize>(a: &SMatrix<f64, N, N>) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
    let [b0, b1, b2, b3, b4, b5, b6, b7, b8, b9, b10, b11, b12, b13] = B13;
    let id = SMatrix::<f64, N, N>::identity();
    let a2 = a * a;
    let a4 = a2 * a2;
    let a6 = a4 * a2;
    let u_inner = a6 * (a6 * b13 + a4 * b11 + a2 * b9) + a6 * b7 + a4 * b5 + a2 * b3 + id * b1;
    let u = a * u_inner;
    let v = a6 * (a6 * b12 + a4 * b10 + a2 * b8) + a6 * b6 + a4 * b4 + a2 * b2 + id * b0;
    (u, v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Matrix3};

    #[test]
    fn rotation_generator_every_degree() {
        // exp([[0, w], [-w, 0]]) = [[cos w, sin w], [-sin w, cos w]]; the norms pick each branch.
        for w in [1e-3, 0.1, 0.5, 1.5, 4.0, 30.0, 300.0] {
            let e = expm(&Matrix2::new(0.0, w, -w, 0.0)).unwrap();
            let want = Matrix2::new(w.cos(), w.sin(), -w.sin(), w.cos());
            let err = (e - want).abs().max();
            // Squaring loses about log2(w) bits relative to 1: allow for it.
            assert!(err < 1e-15 * (1.0 + w), "w = {w}: {err:e}");
        }
    }

    #[test]
    fn nilpotent_is_finite_series() {
        // exp(N) = I + N + N^2/2 for the 3x3 shift scaled by c; c = 1000 takes 8 squarings,
        // each of which may double the relative error of the largest entry (c^2 / 2).
        for (c, tol) in [(0.01, 1e-16), (1.0, 1e-16), (10.0, 2e-15), (1e3, 4e-14)] {
            let n = Matrix3::new(0.0, c, 0.0, 0.0, 0.0, c, 0.0, 0.0, 0.0);
            let e = expm(&n).unwrap();
            let want = Matrix3::identity() + n + n * n * 0.5;
            let err = (e - want).abs().max() / want.abs().max();
            assert!(err <= tol, "c = {c}: {err:e}");
        }
    }

    #[test]
    fn diagonal_and_zero() {
        let d = Matrix2::new(-3.0, 0.0, 0.0, 2.0);
        let e = expm(&d).unwrap();
        // Normwise accuracy (Higham's bound is relative to ‖exp(A)‖ ≈ e²; the small entry e⁻³ is
        // only accurate to ~10 ulp of itself because the Padé numerator cancels for x < 0).
        assert!((e[(0, 0)] - (-3.0f64).exp()).abs() < 4e-16 * 2.0f64.exp());
        assert!((e[(1, 1)] / 2.0f64.exp() - 1.0).abs() < 4e-16);
        assert_eq!(e[(0, 1)], 0.0);
        assert_eq!(expm(&Matrix2::zeros()).unwrap(), Matrix2::identity());
        assert!(expm(&Matrix2::new(f64::NAN, 0.0, 0.0, 0.0)).is_none());
        assert!(expm(&Matrix2::new(1e300, 0.0, 0.0, 0.0)).is_none());
    }
}
