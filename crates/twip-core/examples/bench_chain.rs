//! The latency chains behind a simulated sample (`docs/PERFORMANCE.md`, "What bounds a simulated
//! sample"): each loop feeds every sample's result into the next, as a simulation does, and
//! prints the median time per sample of 9 repeats.
//!
//! ```text
//! cargo run --release --example bench_chain -p twip-core
//! ```
//!
//! - `closed_loop`: the paper's cascade, then one RK4 step of the plant with the torque held
//!   (Fig. 4's loop without the simulator around it, 10 × 20 s from rest);
//! - `controller`: the cascade alone, its torque fed back into the tilt rate (no plant);
//! - `rk4_lqr`: one RK4 step per sample under a state-feedback law that costs 2 ns, tracking a
//!   slow sine so the state never decays to subnormal numbers;
//! - `lanes_one_chain` / `lanes_two_chains`: the same RK4 + feedback loop for two runs in one
//!   `F64x2` chain, and for four runs in two interleaved chains (per run-step).
//!
//! The ablations quoted in PERFORMANCE.md (the cascade without `asin`, or with a linear law in
//! place of the fuzzy inference) are this program run after editing that line of
//! `control/cascade.rs`; they measure the chain, they are not controllers.

use std::hint::black_box;
use std::time::Instant;
use twip_core::arith::Arith;
use twip_core::control::cascade::{AdaptiveRobustFuzzy, CascadeConfig};
use twip_core::integrate::rk4_step;
use twip_core::lanes::{F64x2, ModelX2};
use twip_core::{Controller, Model, Params, Reference, State};

/// Median of 9 timings of `f`, each divided by `per` [ns].
fn median_ns(per: f64, mut f: impl FnMut()) -> f64 {
    let mut v: Vec<f64> = (0..9)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_secs_f64() / per * 1e9
        })
        .collect();
    v.sort_by(f64::total_cmp);
    v[4]
}

/// A slow sine `x_ref(k)` by rotation (no libm on the chain).
struct Sine {
    s: f64,
    c: f64,
    ws: f64,
    wc: f64,
}

impl Sine {
    fn new() -> Self {
        Self { s: 0.0, c: 1.0, ws: 0.002f64.sin(), wc: 0.002f64.cos() }
    }
    fn next(&mut self) -> f64 {
        (self.s, self.c) = (self.s * self.wc + self.c * self.ws, self.c * self.wc - self.s * self.ws);
        self.s
    }
}

/// A stabilizing state feedback of the paper's robot (its LQR gain, rounded).
fn feedback<T: Arith>(s: &State<T>, x_ref: T) -> T {
    T::splat(1.0) * (s.x - x_ref)
        + T::splat(2.351) * s.theta
        + T::splat(0.80656) * s.x_dot
        + T::splat(0.38612) * s.theta_dot
}

fn main() {
    let paper = Params::<f64>::paper();
    let model = Model::try_new(paper).expect("paper parameters are valid");
    let reference = Reference::<f64>::paper();
    let mut c = AdaptiveRobustFuzzy::try_new(CascadeConfig::paper(20.0, 20.0), paper).expect("valid");
    let dt = 1e-3;
    let closed_loop = median_ns(200_000.0, || {
        for _ in 0..10 {
            let mut s = State::<f64>::upright();
            c.reset();
            for k in 0..20_000u32 {
                let t = f64::from(k) * dt;
                let tau = c.control(dt, &s, &reference.at(t));
                s = rk4_step(&|_t: f64, x: &State<f64>| model.derivative(x, tau), t, black_box(&s), dt);
            }
            black_box(s);
        }
    });
    let controller = median_ns(200_000.0, || {
        for _ in 0..10 {
            let mut s = State::<f64>::new(0.0, 0.01, 0.0, 0.0);
            c.reset();
            for k in 0..20_000u32 {
                let t = f64::from(k) * dt;
                let tau = c.control(dt, &s, &reference.at(t));
                s.theta_dot = 0.999 * s.theta_dot + tau;
            }
            black_box(s);
        }
    });
    let rk4_lqr = median_ns(200_000.0, || {
        let (mut s, mut r) = (State::new(0.0, 0.05, 0.0, 0.0), Sine::new());
        for _ in 0..200_000 {
            let tau = feedback(&s, r.next());
            s = rk4_step(&|_t: f64, x: &State<f64>| model.derivative(x, tau), 0.0, black_box(&s), dt);
        }
        black_box(s);
    });
    let mut heavier = paper;
    heavier.body_mass *= 1.2;
    let pair = ModelX2::new(&model, &Model::try_new(heavier).expect("valid"));
    let s0 = ModelX2::join(&State::new(0.0, 0.05, 0.0, 0.0), &State::new(0.0, -0.05, 0.0, 0.0));
    let h = F64x2::splat(dt);
    let one_chain = median_ns(2.0 * 200_000.0, || {
        let (mut s, mut r) = (s0, Sine::new());
        for _ in 0..200_000 {
            let x = r.next();
            let tau = feedback(&s, F64x2::new(x, 0.5 * x));
            s = rk4_step(&pair.under(tau), F64x2::splat(0.0), black_box(&s), h);
        }
        black_box(s);
    });
    let two_chains = median_ns(4.0 * 200_000.0, || {
        let (mut s, mut u, mut r) = (s0, s0, Sine::new());
        for _ in 0..200_000 {
            let x = r.next();
            let (ts, tu) = (feedback(&s, F64x2::new(x, 0.5 * x)), feedback(&u, F64x2::new(0.7 * x, 0.3 * x)));
            s = rk4_step(&pair.under(ts), F64x2::splat(0.0), black_box(&s), h);
            u = rk4_step(&pair.under(tu), F64x2::splat(0.0), black_box(&u), h);
        }
        black_box((s, u));
    });
    println!(
        "{{\"closed_loop_ns\":{closed_loop:.1},\"controller_ns\":{controller:.1},\"rk4_lqr_ns\":{rk4_lqr:.1},\"lanes_one_chain_ns_per_run\":{one_chain:.1},\"lanes_two_chains_ns_per_run\":{two_chains:.1}}}"
    );
}
