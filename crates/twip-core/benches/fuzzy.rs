//! One fuzzy evaluation: the Mamdani engine for `N = 5, 7, 9` sets (25, 49, 81 rules), `f64`
//! and `f32`, the exact-centroid fast path and every defuzzifier, and the paper's controller
//! (scaling plus Table 1) with and without the rule activation it reports for logging.
//!
//! Each iteration evaluates the next of 1024 pre-generated input pairs (uniform on
//! `[-1.2, 1.2]²`, so some are clamped), so the branch predictor cannot learn one path and the
//! compiler cannot hoist the work out of the loop. Run with `cargo bench -p twip-core --bench fuzzy`.

use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main, measurement::WallTime};
use std::hint::black_box;
use twip_core::Real;
use twip_core::fuzzy::{Defuzzifier, FuzzyBalance, Mamdani, diagonal_rules};

/// Number of pre-generated inputs (a power of two: the index wraps with a mask).
const INPUTS: usize = 1024;

/// `INPUTS` pseudo-random pairs in `[-amp, amp]²` (a fixed 64-bit LCG: the same inputs every run).
fn inputs<T: Real>(amp: f64) -> Vec<(T, T)> {
    let mut z: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = move || {
        z = z.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        ((z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * amp
    };
    (0..INPUTS).map(|_| (T::of(next()), T::of(next()))).collect()
}

fn engine<T: Real, const N: usize>(group: &mut BenchmarkGroup<'_, WallTime>, ty: &str) {
    let f = Mamdani::<T, N>::try_new(diagonal_rules::<N>()).expect("diagonal rules are valid");
    let xs = inputs::<T>(1.2);
    let rules = N * N;
    group.bench_function(format!("{ty}/{rules}_rules/centroid_fast_path"), |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) & (INPUTS - 1);
            let (e, de) = black_box(xs[k]);
            f.centroid(e, de)
        });
    });
    for (name, method) in [
        ("centroid", Defuzzifier::Centroid),
        ("bisector", Defuzzifier::Bisector),
        ("mean_of_maximum", Defuzzifier::MeanOfMaximum),
    ] {
        group.bench_function(format!("{ty}/{rules}_rules/{name}"), |b| {
            let mut k = 0;
            b.iter(|| {
                k = (k + 1) & (INPUTS - 1);
                let (e, de) = black_box(xs[k]);
                f.evaluate(e, de, black_box(method))
            });
        });
    }
}

fn controller<T: Real>(group: &mut BenchmarkGroup<'_, WallTime>, ty: &str) {
    let ctl = FuzzyBalance::<T>::paper();
    // Errors in physical units: +-0.6 rad and +-3 rad/s cover the scales E = 0.5, DE = 2.5.
    let xs: Vec<(T, T)> =
        inputs::<T>(1.0).into_iter().map(|(e, de)| (e * T::of(0.6), de * T::of(3.0))).collect();
    group.bench_function(format!("{ty}/FuzzyBalance::torque"), |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) & (INPUTS - 1);
            let (e, de) = black_box(xs[k]);
            ctl.torque(e, de)
        });
    });
    group.bench_function(format!("{ty}/FuzzyBalance::evaluate(with activation)"), |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) & (INPUTS - 1);
            let (e, de) = black_box(xs[k]);
            ctl.evaluate(e, de)
        });
    });
}

fn fuzzy(c: &mut Criterion) {
    let mut g = c.benchmark_group("fuzzy");
    engine::<f64, 5>(&mut g, "f64");
    engine::<f64, 7>(&mut g, "f64");
    engine::<f64, 9>(&mut g, "f64");
    engine::<f32, 5>(&mut g, "f32");
    engine::<f32, 7>(&mut g, "f32");
    engine::<f32, 9>(&mut g, "f32");
    controller::<f64>(&mut g, "f64");
    controller::<f32>(&mut g, "f32");
    g.finish();
}

criterion_group!(benches, fuzzy);
criterion_main!(benches);
