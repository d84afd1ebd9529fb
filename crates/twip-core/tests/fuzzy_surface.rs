//! The normalized Table-1 surface at hand-derived points, the exact defuzzifiers against dense
//! numerical integration (N = 5, 7, 9), and f32 against f64.

use twip_core::Real;
use twip_core::fuzzy::{
    Aggregate, Defuzzifier, Mamdani, NB, NS, PB, PS, Partition, TABLE1, Z, diagonal_rules,
};

fn table1() -> Mamdani<f64, 5> {
    Mamdani::table1()
}

/// Hand derivations (docs/CONVENTIONS.md partition: centres -1, -0.5, 0, 0.5, 1, half-width 0.5;
/// `mu` of an input between centres c_k < x < c_k+1 is `(c_k+1 - x)/0.5` for set k and
/// `(x - c_k)/0.5` for set k+1).
#[test]
fn table1_centroid_at_hand_derived_points() {
    let f = table1();
    let cases: [(f64, f64, f64, &str); 7] = [
        // Only Z,Z -> Z fires (w = 1): the full Z triangle, centroid 0.
        (0.0, 0.0, 0.0, "F(0,0)"),
        // e: Z 0.5, PS 0.5; de: Z 1. Rules Z,Z -> Z and PS,Z -> PS, both 0.5. Aggregate is 0.5
        // on [-0.25, 0.75] with edges rising on [-0.5,-0.25] and falling on [0.75,1]: it is
        // symmetric about 0.25.
        (0.25, 0.0, 0.25, "F(0.25,0)"),
        // e: Z .5, PS .5; de: NS .5, Z .5. Z,NS->NS; Z,Z->Z; PS,NS->Z; PS,Z->PS, all 0.5:
        // NS, Z, PS each clipped at 0.5, symmetric about 0.
        (0.25, -0.25, 0.0, "F(0.25,-0.25)"),
        // Only PS,PS -> PS fires (w = 1): the full PS triangle, centroid 0.5.
        (0.5, 0.5, 0.5, "F(0.5,0.5)"),
        // Only PB,PB -> PB (w = 1): the half triangle on [0.5, 1] rising to 1 at y = 1;
        // centroid 0.5 + (2/3) 0.5 = 5/6.
        (1.0, 1.0, 5.0 / 6.0, "F(1,1)"),
        // e: PS .5, PB .5; de = 0.3: Z .4, PS .6. PS,Z->PS .4; PS,PS->PS .5; PB,Z->PS .4;
        // PB,PS->PB .5. PS and PB clipped at 0.5: mu = 2y on [0, 0.25], then 0.5 on [0.25, 1].
        // Area 1/16 + 3/8 = 7/16; moment (1/16)(1/6) + (3/8)(5/8) = 47/192; F = 47/84 = 0.5595.
        (0.75, 0.3, 47.0 / 84.0, "F(0.75,0.3)"),
        // e = -0.6: NB .2, NS .8; de = 0.2: Z .6, PS .4. NB,Z->NS .2; NB,PS->NS .2;
        // NS,Z->NS .6; NS,PS->Z .4. NS clipped at .6, Z at .4. Pieces: 2(y+1) on [-1,-0.7],
        // 0.6 on [-0.7,-0.3], -2y on [-0.3,-0.2], 0.4 on [-0.2,0.3], 1-2y on [0.3,0.5].
        // Area 0.09+0.24+0.05+0.2+0.04 = 0.62; moment -0.072-0.12-0.038/3+0.01+0.044/3 = -0.18;
        // F = -0.18/0.62 = -9/31 = -0.2903.
        (-0.6, 0.2, -9.0 / 31.0, "F(-0.6,0.2)"),
    ];
    for (e, de, want, name) in cases {
        let got = f.centroid(e, de);
        assert!((got - want).abs() < 1e-12, "{name}: got {got}, want {want}");
        // The generic path gives the same number as the fast path.
        let via = f.evaluate(e, de, Defuzzifier::Centroid);
        assert_eq!(via, got, "{name}");
    }
    // The rounded values quoted in the brief.
    assert_eq!(format!("{:.4}", f.centroid(0.75, 0.3)), "0.5595");
    assert_eq!(format!("{:.4}", f.centroid(-0.6, 0.2)), "-0.2903");
}

#[test]
fn table1_bisector_and_mom_at_hand_derived_points() {
    let f = table1();
    let b = |e, de| f.evaluate(e, de, Defuzzifier::Bisector);
    let m = |e, de| f.evaluate(e, de, Defuzzifier::MeanOfMaximum);
    // F(0.75, 0.3): area 7/16, half 7/32; the ramp on [0, 0.25] holds 1/16, so the rest
    // 5/32 lies on the 0.5 plateau: y = 0.25 + (5/32)/0.5 = 0.5625.
    assert!((b(0.75, 0.3) - 0.5625).abs() < 1e-12);
    // Max 0.5 on [0.25, 1] (PS plateau [0.25, 0.75] and PB's [0.75, 1] merge): mean 0.625.
    assert!((m(0.75, 0.3) - 0.625).abs() < 1e-12);
    // Symmetric aggregates: bisector and mom at the symmetry centre.
    assert!((b(0.25, 0.0) - 0.25).abs() < 1e-12);
    assert!((m(0.25, 0.0) - 0.25).abs() < 1e-12);
    assert!(b(0.0, 0.0).abs() < 1e-12);
    // One full triangle at height 1: the maximum is the single point at its centre.
    assert_eq!(m(0.5, 0.5), 0.5);
    assert_eq!(m(1.0, 1.0), 1.0);
    // Half triangle PB on [0.5, 1]: area 1/4; (y-0.5)^2 = 1/8 at half -> y = 0.5 + sqrt(1/8).
    assert!((b(1.0, 1.0) - (0.5 + 0.125f64.sqrt())).abs() < 1e-12);
    // F(-0.6, 0.2): max 0.6 (NS only), plateau [-0.7, -0.3] -> -0.5.
    assert!((m(-0.6, 0.2) + 0.5).abs() < 1e-12);
    // Bisector: area 0.62, half 0.31 = 0.09 (ramp) + 0.6 (y + 0.7) -> y = -0.7 + 0.22/0.6.
    assert!((b(-0.6, 0.2) - (-0.7 + 0.22 / 0.6)).abs() < 1e-12);
}

#[test]
fn diagonal_rules_reproduce_table1() {
    assert_eq!(diagonal_rules::<5>(), TABLE1);
    assert_eq!(TABLE1[NB][PB], Z);
    assert_eq!(TABLE1[PS][NS], Z);
    assert_eq!(TABLE1[PB][NS], PS);
    assert_eq!(TABLE1[NS][NB], NB);
    // table1() is the validated table.
    assert_eq!(Mamdani::<f64, 5>::try_new(TABLE1), Ok(table1()));
}

#[test]
fn bad_rule_index_is_rejected() {
    let mut t = TABLE1;
    t[2][3] = 5;
    let err = Mamdani::<f64, 5>::try_new(t).unwrap_err();
    assert_eq!((err.e_set, err.de_set, err.out_set, err.sets), (2, 3, 5, 5));
    assert!(err.to_string().contains("output set 5"));
}

#[test]
fn activation_readout() {
    let f = table1();
    // e = -0.6: NB .2, NS .8; de = 0.2: Z .6, PS .4 (see the centroid test).
    let a = f.activation(-0.6, 0.2);
    let got: Vec<(usize, usize, usize)> = a.fired().map(|r| (r.e_set, r.de_set, r.out_set)).collect();
    assert_eq!(got, vec![(NB, Z, NS), (NB, PS, NS), (NS, Z, NS), (NS, PS, Z)]);
    let s = a.strongest();
    let strengths: Vec<f64> = s.iter().map(|r| r.strength).collect();
    let want = [0.6, 0.4, 0.2, 0.2];
    for (g, w) in strengths.iter().zip(want) {
        assert!((g - w).abs() < 1e-12, "{strengths:?}");
    }
    assert_eq!((s[0].e_set, s[0].de_set), (NS, Z));
    // Ties keep candidate order: (NB, Z) before (NB, PS).
    assert_eq!((s[2].de_set, s[3].de_set), (Z, PS));
    // The dense matrix has the same four entries and zeros elsewhere.
    let m = f.activation_matrix(-0.6, 0.2);
    let nonzero: f64 = m.iter().flatten().filter(|v| **v > 0.0).count() as f64;
    assert_eq!(nonzero, 4.0);
    for r in a.rules {
        assert_eq!(m[r.e_set][r.de_set], r.strength);
    }
    // On a centre only one rule fires.
    assert_eq!(f.activation(0.5, -1.0).fired().count(), 1);
}

/// Dense trapezoid integration of the aggregate `mu` on `n` points of [-1, 1].
struct Dense {
    ys: Vec<f64>,
    mus: Vec<f64>,
    dy: f64,
}

impl Dense {
    fn new<const N: usize>(agg: &Aggregate<'_, f64, N>, n: usize) -> Self {
        let dy = 2.0 / (n - 1) as f64;
        let ys: Vec<f64> = (0..n).map(|i| -1.0 + i as f64 * dy).collect();
        let mus = ys.iter().map(|&y| agg.membership(y)).collect();
        Self { ys, mus, dy }
    }

    fn centroid(&self) -> f64 {
        let (mut a, mut m) = (0.0, 0.0);
        for i in 1..self.ys.len() {
            let (y0, y1, u0, u1) = (self.ys[i - 1], self.ys[i], self.mus[i - 1], self.mus[i]);
            a += 0.5 * (u0 + u1) * self.dy;
            m += 0.5 * (y0 * u0 + y1 * u1) * self.dy;
        }
        m / a
    }

    /// Midpoint of [first y with C(y) >= A/2, last y with C(y) <= A/2], C the cumulative area,
    /// linearly interpolated inside the sample interval.
    fn bisector(&self) -> f64 {
        let n = self.ys.len();
        let mut cum = vec![0.0; n];
        for i in 1..n {
            cum[i] = cum[i - 1] + 0.5 * (self.mus[i - 1] + self.mus[i]) * self.dy;
        }
        let half = cum[n - 1] / 2.0;
        // Summation rounding must not hide a flat stretch of C at exactly A/2 (a gap).
        let tol = 1e-9 * cum[n - 1];
        let i = (1..n).find(|&i| cum[i] >= half - tol).unwrap();
        let lo = self.ys[i - 1] + self.dy * (half - cum[i - 1]) / (cum[i] - cum[i - 1]);
        let j = (0..n - 1).rev().find(|&j| cum[j] <= half + tol).unwrap();
        let hi = if cum[j + 1] > cum[j] {
            self.ys[j] + self.dy * (half - cum[j]) / (cum[j + 1] - cum[j])
        } else {
            self.ys[j]
        };
        0.5 * (lo + hi)
    }

    /// Mean of the sample points at the maximum (Lebesgue mean as the step -> 0).
    fn mom(&self) -> f64 {
        let top = self.mus.iter().cloned().fold(0.0, f64::max);
        let pts: Vec<f64> =
            self.ys.iter().zip(&self.mus).filter(|(_, m)| **m == top).map(|(y, _)| *y).collect();
        pts.iter().sum::<f64>() / pts.len() as f64
    }
}

/// A deliberately non-monotone table (gaps and non-adjacent outputs in the aggregate).
fn scrambled<const N: usize>() -> [[usize; N]; N] {
    core::array::from_fn(|i| core::array::from_fn(|j| (3 * i + 5 * j + 1) % N))
}

/// Inputs on a fine irrational-ish grid plus centres, midpoints and the ends.
fn probe_inputs() -> Vec<f64> {
    let mut v: Vec<f64> = (0..=40).map(|k| -1.0 + k as f64 * 0.05).collect();
    v.extend([-0.987, -0.613, -0.3333, 0.1234, 0.271, 0.4999, 0.6667, 0.9001]);
    v
}

fn check_against_dense<const N: usize>(f: &Mamdani<f64, N>, name: &str) -> (f64, f64, f64) {
    // 200001 points: trapezoid error is O(dy^2) per kink (dy = 1e-5), far below 1e-6 for the
    // centroid; the bisector's interpolation and the sampled plateau ends are O(dy).
    let n = 200_001;
    let xs = probe_inputs();
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for (k, &e) in xs.iter().enumerate() {
        // One partner per input (a scrambled permutation) keeps the unoptimized test fast
        // while still visiting cells all over the table.
        {
            let de = xs[(k * 19 + 5) % xs.len()];
            let agg = f.aggregate(e, de);
            let d = Dense::new(&agg, n);
            let (c, b, m) = (agg.centroid(), agg.bisector(), agg.mean_of_maximum());
            let dc = (c - d.centroid()).abs();
            let db = (b - d.bisector()).abs();
            let dm = (m - d.mom()).abs();
            assert!(dc < 1e-6, "{name} centroid at ({e},{de}): {c} vs {}", d.centroid());
            assert!(db < 2e-5, "{name} bisector at ({e},{de}): {b} vs {}", d.bisector());
            assert!(dm < 2e-5, "{name} mom at ({e},{de}): {m} vs {}", d.mom());
            // Exact area against the trapezoid too.
            let area: f64 = d.mus.windows(2).map(|w| 0.5 * (w[0] + w[1]) * d.dy).sum();
            assert!((agg.area() - area).abs() < 1e-8, "{name} area at ({e},{de})");
            worst = (worst.0.max(dc), worst.1.max(db), worst.2.max(dm));
        }
    }
    worst
}

#[test]
fn exact_defuzzifiers_match_dense_integration_n5() {
    let w = check_against_dense(&table1(), "table1");
    println!("N=5 table1 max diffs (centroid, bisector, mom): {w:?}");
    let w = check_against_dense(&Mamdani::<f64, 5>::try_new(scrambled()).unwrap(), "scr5");
    println!("N=5 scrambled max diffs: {w:?}");
}

#[test]
fn exact_defuzzifiers_match_dense_integration_n7() {
    let w = check_against_dense(&Mamdani::<f64, 7>::try_new(diagonal_rules()).unwrap(), "d7");
    println!("N=7 diagonal max diffs: {w:?}");
    let w = check_against_dense(&Mamdani::<f64, 7>::try_new(scrambled()).unwrap(), "scr7");
    println!("N=7 scrambled max diffs: {w:?}");
}

#[test]
fn exact_defuzzifiers_match_dense_integration_n9() {
    let w = check_against_dense(&Mamdani::<f64, 9>::try_new(diagonal_rules()).unwrap(), "d9");
    println!("N=9 diagonal max diffs: {w:?}");
    let w = check_against_dense(&Mamdani::<f64, 9>::try_new(scrambled()).unwrap(), "scr9");
    println!("N=9 scrambled max diffs: {w:?}");
}

#[test]
fn arbitrary_heights_match_dense_integration() {
    // Aggregates no rule table of this partition produces (e.g. isolated sets with gaps between
    // them, all heights different) still integrate exactly.
    let p = Partition::<f64, 7>::new();
    let cases: [[f64; 7]; 5] = [
        [0.3, 0.0, 0.0, 0.9, 0.0, 0.0, 0.2],
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        [0.1, 0.7, 0.45, 0.45, 0.8, 0.05, 0.6],
        [0.0, 0.0, 0.5, 0.5, 0.5, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    ];
    for h in cases {
        let agg = Aggregate::new(h, &p);
        if agg.is_empty() {
            assert_eq!(agg.centroid(), 0.0);
            assert_eq!(agg.bisector(), 0.0);
            assert_eq!(agg.mean_of_maximum(), 0.0);
            continue;
        }
        let d = Dense::new(&agg, 200_001);
        assert!((agg.centroid() - d.centroid()).abs() < 1e-6, "{h:?}");
        assert!((agg.bisector() - d.bisector()).abs() < 2e-5, "{h:?}");
        // A maximum of 1 is attained at isolated points only (measure zero): the sampled
        // oracle cannot see that definition; it is checked by hand below.
        if agg.height() < 1.0 {
            assert!((agg.mean_of_maximum() - d.mom()).abs() < 2e-5, "{h:?}");
        }
    }
    // Two symmetric isolated end sets: the half-area point is the whole gap between them, the
    // bisector is its midpoint, and the maximum is the two end points (height 1): mean 0.
    let agg = Aggregate::new([1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0], &p);
    assert!(agg.bisector().abs() < 1e-12);
    assert_eq!(agg.mean_of_maximum(), 0.0);
}

fn max_f32_f64_diff<const N: usize>(rules: [[usize; N]; N]) -> f64 {
    let f64e = Mamdani::<f64, N>::try_new(rules).unwrap();
    let f32e = Mamdani::<f32, N>::try_new(rules).unwrap();
    let mut worst = 0.0f64;
    for i in 0..=60 {
        for j in 0..=60 {
            let (e, de) = (-1.05 + i as f64 * 0.035, -1.05 + j as f64 * 0.035);
            for d in [Defuzzifier::Centroid, Defuzzifier::Bisector, Defuzzifier::MeanOfMaximum] {
                let a = f64e.evaluate(e, de, d);
                let b = f32e.evaluate(e as f32, de as f32, d).to_f64();
                // MoM jumps where two clip heights tie; f32 rounding can move the tie.
                if d == Defuzzifier::MeanOfMaximum {
                    let agg = f64e.aggregate(e, de);
                    let mut h = *agg.heights();
                    h.sort_by(|x, y| y.partial_cmp(x).unwrap());
                    if h[0] - h[1] < 1e-5 {
                        continue;
                    }
                }
                worst = worst.max((a - b).abs());
            }
        }
    }
    worst
}

#[test]
fn f32_agrees_with_f64() {
    // f32 carries ~6e-8 relative rounding per operation over a few dozen operations.
    let w5 = max_f32_f64_diff(TABLE1);
    let w9 = max_f32_f64_diff(diagonal_rules::<9>());
    println!("f32 vs f64 max diff: N=5 {w5:e}, N=9 {w9:e}");
    assert!(w5 < 1e-5, "{w5}");
    assert!(w9 < 1e-5, "{w9}");
}
