//! Invariants of the Table-1 surface (proptest): odd symmetry, monotonicity, range, and
//! robustness to non-finite input.

use proptest::prelude::*;
use twip_core::fuzzy::{Defuzzifier, Mamdani, diagonal_rules};

const METHODS: [Defuzzifier; 3] = [Defuzzifier::Centroid, Defuzzifier::Bisector, Defuzzifier::MeanOfMaximum];

fn f() -> Mamdani<f64, 5> {
    Mamdani::table1()
}

/// Inputs a bit beyond [-1, 1] so the clamping is exercised too.
fn input() -> impl Strategy<Value = f64> {
    -1.3f64..1.3
}

/// Any f64 bit pattern: NaN, infinities, subnormals, huge values.
fn any_bits() -> impl Strategy<Value = f64> {
    any::<u64>().prop_map(f64::from_bits)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Table 1 is odd-symmetric (out(4-i, 4-j) = 4 - out(i, j)) and so is the partition, hence
    /// F(-a, -b) = -F(a, b) for every defuzzifier (STYLE.md names this oracle).
    #[test]
    fn odd_symmetry(a in input(), b in input()) {
        for m in METHODS {
            let (p, n) = (f().evaluate(a, b, m), f().evaluate(-a, -b, m));
            prop_assert!((p + n).abs() <= 1e-12, "{m:?} at ({a}, {b}): {p} vs {n}");
        }
    }

    /// The same for the generated 9-set table.
    #[test]
    fn odd_symmetry_n9(a in input(), b in input()) {
        let g = Mamdani::<f64, 9>::try_new(diagonal_rules()).unwrap();
        let (p, n) = (g.centroid(a, b), g.centroid(-a, -b));
        prop_assert!((p + n).abs() <= 1e-12, "({a}, {b}): {p} vs {n}");
    }

    /// "u_n rises with e and de" (docs/CONVENTIONS.md) holds only coarsely for max-min inference:
    /// the exact Table-1 surface is NOT monotone (see `table1_surface_is_not_monotone` for the
    /// worst dip, 0.04526 in centroid, confirmed by an independent numpy integration). This
    /// bounds the dip: a broken engine (wrong table, wrong edge, sign error) dips far more.
    /// The largest dips found (4001-point scans of e for 4001 values of de, then a local
    /// refinement): centroid 0.045262, bisector 0.059402, mean of maximum 0.125 (at a tie).
    #[test]
    fn dips_against_monotonicity_are_bounded(a1 in input(), a2 in input(), b in input()) {
        let (lo, hi) = if a1 <= a2 { (a1, a2) } else { (a2, a1) };
        for (m, dip) in [
            (Defuzzifier::Centroid, 0.046),
            (Defuzzifier::Bisector, 0.060),
            (Defuzzifier::MeanOfMaximum, 0.126),
        ] {
            let g = f();
            let tol = dip;
            prop_assert!(g.evaluate(lo, b, m) <= g.evaluate(hi, b, m) + tol,
                "{m:?} in e at b = {b}: F({lo}) > F({hi}) + {tol}");
            prop_assert!(g.evaluate(b, lo, m) <= g.evaluate(b, hi, m) + tol,
                "{m:?} in de at a = {b}: F({lo}) > F({hi}) + {tol}");
        }
    }

    /// Along the diagonal e_n = de_n (both errors growing together) the centroid is
    /// non-decreasing (no dip on an 801 x 801 scan).
    #[test]
    fn monotone_along_the_diagonal(a1 in input(), a2 in input()) {
        let (lo, hi) = if a1 <= a2 { (a1, a2) } else { (a2, a1) };
        let g = f();
        prop_assert!(g.centroid(lo, lo) <= g.centroid(hi, hi) + 1e-12, "{lo} {hi}");
    }

    /// Output in [-1, 1] and finite for any input bits; NaN counts as 0.
    #[test]
    fn finite_and_bounded_for_any_input(a in any_bits(), b in any_bits()) {
        for m in METHODS {
            let u = f().evaluate(a, b, m);
            prop_assert!(u.is_finite() && u.abs() <= 1.0, "{m:?} at ({a}, {b}): {u}");
            let a0 = if a.is_nan() { 0.0 } else { a };
            let b0 = if b.is_nan() { 0.0 } else { b };
            prop_assert_eq!(u, f().evaluate(a0, b0, m));
        }
        let u32 = Mamdani::<f32, 5>::table1().centroid(a as f32, b as f32);
        prop_assert!(u32.is_finite() && u32.abs() <= 1.0);
    }

    /// Every strength reported is a value of the dense activation matrix, and the strongest is
    /// at least 1/2 (each input has a set with membership >= 1/2).
    #[test]
    fn activation_is_consistent(a in input(), b in input()) {
        let g = f();
        let act = g.activation(a, b);
        let m = g.activation_matrix(a, b);
        for r in act.rules {
            prop_assert_eq!(m[r.e_set][r.de_set], r.strength);
        }
        let total: f64 = m.iter().flatten().sum();
        let listed: f64 = act.rules.iter().map(|r| r.strength).sum();
        prop_assert!((total - listed).abs() < 1e-15);
        prop_assert!(act.strongest()[0].strength >= 0.5 - 1e-15);
    }
}

/// Mean of maximum is not monotone, by construction of the definition, not by a bug: at
/// de_n = 0.88, e_n: 0.27 -> 0.74 lowers the top clip height of PB (0.54 -> 0.52), which
/// widens PB's plateau [1 - 0.5 (1 - H), 1] to the left and moves its mean down.
#[test]
fn mean_of_maximum_is_not_monotone() {
    let g = f();
    let m = |e| g.evaluate(e, 0.88, Defuzzifier::MeanOfMaximum);
    // e_n = 0.27: Z .46, PS .54; de_n = 0.88: PS .24, PB .76 -> PB at H = .54, plateau
    // [0.77, 1], mean 0.885. e_n = 0.74: PS .52, PB .48 -> PB at .52, plateau [0.76, 1], 0.88.
    assert!((m(0.27) - 0.885).abs() < 1e-12, "{}", m(0.27));
    assert!((m(0.74) - 0.88).abs() < 1e-12, "{}", m(0.74));
    assert!(m(0.74) < m(0.27));
}

/// At the rule centres only one rule fires (strength 1), so F(c_i, c_j) is the centroid of the
/// output set TABLE1[i][j]: its centre, or +-5/6 for the half triangles at the ends. Table 1 is
/// monotone, so this grid is non-decreasing along rows and columns.
#[test]
fn monotone_on_the_rule_centres() {
    let g = f();
    let c = [-1.0, -0.5, 0.0, 0.5, 1.0];
    let out = |k: usize| match k {
        0 => -5.0 / 6.0,
        4 => 5.0 / 6.0,
        k => c[k],
    };
    for i in 0..5 {
        for j in 0..5 {
            let v = g.centroid(c[i], c[j]);
            assert!((v - out(twip_core::fuzzy::TABLE1[i][j])).abs() < 1e-12);
            if i > 0 {
                assert!(g.centroid(c[i - 1], c[j]) <= v);
            }
            if j > 0 {
                assert!(g.centroid(c[i], c[j - 1]) <= v);
            }
        }
    }
}

/// The worst dip of the centroid surface found by scanning [-1, 1]^2: raising e_n
/// from 0.4325 to 0.75 at de_n = 0.9325 lowers u_n by 0.04526. At e_n = 0.4325 the rule
/// "PS and PB -> PB" fires at 0.865; at 0.75 (half PS, half PB) both rules concluding PB for
/// de = PB fire at only 0.5, so PB is clipped lower and the centroid moves left. Expected values
/// from an independent numpy trapezoid integration on 400001 points (0.7126926930540632,
/// 0.6674305555637255), checked to 1e-6.
#[test]
fn table1_surface_is_not_monotone() {
    let g = f();
    let (before, after) = (g.centroid(0.4325, 0.9325), g.centroid(0.75, 0.9325));
    assert!((before - 0.712_692_693_054).abs() < 1e-6, "{before}");
    assert!((after - 0.667_430_555_564).abs() < 1e-6, "{after}");
    assert!((before - after - 0.045_262).abs() < 1e-6);
    // The surface is symmetric in its two inputs (Table 1 is), so the same dip appears in de.
    assert_eq!(g.centroid(0.9325, 0.4325), before);
}
