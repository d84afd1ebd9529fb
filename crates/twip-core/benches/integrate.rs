//! One step of the plant: the derivative alone, one RK4 step and one semi-implicit Euler step of
//! `h = 1 ms`, and one `dopri5_advance` over a 1 ms control period (the unit the simulator asks of
//! the adaptive integrator; with the default tolerances it takes one to a few substeps), in
//! `f64` and `f32`; and RK4 steps chained one after the other (`rk4_step_chained`: the latency of
//! a step, which is what a simulation pays, against the throughput of independent steps).
//! Also: two runs' RK4 steps as one step of two-lane vectors (`f64x2/rk4_step_two_runs`, what
//! Monte Carlo sweeps use) and `sin_cos` of `twip_core::trig` against the platform libm's.
//!
//! The torque is held during a step, as in the sampled-data loop. Each iteration starts from the
//! next of 1024 pre-generated states (tilts within ±0.3 rad) and torques (±0.05 N·m). Run with
//! `cargo bench -p twip-core --bench integrate`.

use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main, measurement::WallTime};
use std::hint::black_box;
use twip_core::arith::Arith;
use twip_core::integrate::{Dopri5Config, dopri5_advance, euler_step, rk4_step};
use twip_core::lanes::{F64x2, ModelX2};
use twip_core::{Model, Params, Real, State};

/// Number of pre-generated inputs (a power of two: the index wraps with a mask).
const INPUTS: usize = 1024;

/// `INPUTS` (state, torque) pairs from a fixed 64-bit LCG: the same inputs every run.
fn inputs<T: Real>() -> Vec<(State<T>, T)> {
    let mut z: u64 = 0xd1b5_4a32_d192_ed03;
    let mut u = move || {
        z = z.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0 // in [-1, 1)
    };
    (0..INPUTS)
        .map(|_| {
            let s = State::new(5.0 * u(), 0.3 * u(), u(), 2.0 * u());
            (s.cast(), T::of(0.05 * u()))
        })
        .collect()
}

fn steps<T: Real>(group: &mut BenchmarkGroup<'_, WallTime>, ty: &str) {
    let model = Model::try_new(Params::<T>::paper()).expect("paper parameters are valid");
    let xs = inputs::<T>();
    let h = T::of(1e-3);
    group.bench_function(format!("{ty}/derivative"), |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) & (INPUTS - 1);
            let (s, tau) = black_box(xs[k]);
            model.derivative(&s, tau)
        });
    });
    group.bench_function(format!("{ty}/rk4_step"), |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) & (INPUTS - 1);
            let (s, tau) = black_box(xs[k]);
            let sys = |_t: T, x: &State<T>| model.derivative(x, tau);
            rk4_step(&sys, T::zero(), &s, h)
        });
    });
    group.bench_function(format!("{ty}/euler_step"), |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) & (INPUTS - 1);
            let (s, tau) = black_box(xs[k]);
            let sys = |_t: T, x: &State<T>| model.derivative(x, tau);
            euler_step(&sys, T::zero(), &s, h)
        });
    });
    // Latency rather than throughput: each step starts from the previous one's result, as in a
    // simulation (the unforced plant from a 0.1 rad tilt: a frictionless pendulum, bounded).
    group.bench_function(format!("{ty}/rk4_step_chained"), |b| {
        let sys = |_t: T, x: &State<T>| model.derivative(x, T::zero());
        let mut s = State::new(T::zero(), T::of(0.1), T::zero(), T::zero());
        b.iter(|| {
            s = rk4_step(&sys, T::zero(), black_box(&s), h);
            s
        });
    });
    // f32 cannot meet the default 1e-9 relative tolerance; give it one it can.
    let cfg = if ty == "f32" {
        Dopri5Config { rtol: T::of(1e-5), atol: T::of(1e-7), ..Dopri5Config::default() }
    } else {
        Dopri5Config::default()
    };
    group.bench_function(format!("{ty}/dopri5_advance_1ms"), |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) & (INPUTS - 1);
            let (s, tau) = black_box(xs[k]);
            let sys = |_t: T, x: &State<T>| model.derivative(x, tau);
            dopri5_advance(&sys, T::zero(), &s, h, h, &cfg)
        });
    });
}

/// Two runs (the paper's robot and a 20 % heavier one) stepped together in lanes, and the
/// sine/cosine behind every derivative.
fn two_runs(group: &mut BenchmarkGroup<'_, WallTime>) {
    let a = Model::try_new(Params::<f64>::paper()).expect("paper parameters are valid");
    let mut p = Params::<f64>::paper();
    p.body_mass *= 1.2;
    let b = Model::try_new(p).expect("valid parameters");
    let models = ModelX2::new(&a, &b);
    let xs = inputs::<f64>();
    group.bench_function("f64x2/rk4_step_two_runs", |bch| {
        let mut k = 0;
        bch.iter(|| {
            k = (k + 1) & (INPUTS - 1);
            let ((sa, ta), (sb, tb)) = black_box((xs[k], xs[(k + 512) & (INPUTS - 1)]));
            let s = rk4_step(
                &models.under(F64x2::new(ta, tb)),
                F64x2::splat(0.0),
                &ModelX2::join(&sa, &sb),
                F64x2::splat(1e-3),
            );
            ModelX2::split(&s)
        });
    });
    group.bench_function("f64/sin_cos_twip", |bch| {
        let mut k = 0;
        bch.iter(|| {
            k = (k + 1) & (INPUTS - 1);
            twip_core::trig::sin_cos_f64(black_box(xs[k].0.theta))
        });
    });
    group.bench_function("f64/sin_cos_libm", |bch| {
        let mut k = 0;
        bch.iter(|| {
            k = (k + 1) & (INPUTS - 1);
            black_box(xs[k].0.theta).sin_cos()
        });
    });
}

fn integrate(c: &mut Criterion) {
    // How much work one dopri5_advance is, for reading the timing (printed once).
    let model = Model::try_new(Params::<f64>::paper()).expect("paper parameters are valid");
    let (mut acc, mut rej) = (0u64, 0u64);
    for (s, tau) in inputs::<f64>() {
        let sys = |_t: f64, x: &State<f64>| model.derivative(x, tau);
        if let Ok(o) = dopri5_advance(&sys, 0.0, &s, 1e-3, 1e-3, &Dopri5Config::default()) {
            acc += u64::from(o.accepted);
            rej += u64::from(o.rejected);
        }
    }
    eprintln!(
        "dopri5_advance over 1 ms from h0 = 1 ms (f64, default tolerances): {:.2} accepted + {:.2} rejected substeps on average",
        acc as f64 / INPUTS as f64,
        rej as f64 / INPUTS as f64
    );
    let mut g = c.benchmark_group("integrate");
    steps::<f64>(&mut g, "f64");
    steps::<f32>(&mut g, "f32");
    two_runs(&mut g);
    g.finish();
}

criterion_group!(benches, integrate);
criterion_main!(benches);
