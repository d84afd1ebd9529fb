//! One control step (`Controller::control`) of every controller in `twip_core::control`, in
//! `f64` (the simulator) and, for the paper's cascade, `f32` (the firmware); for the cascade also
//! the step plus the `signals()` readout the simulator records.
//!
//! Each iteration feeds the next of 1024 pre-generated states and setpoints (tilts within
//! ±0.15 rad, rates within ±1 rad/s, positions along the 10 m move of Fig. 4), so branches
//! (robust-term boundary layer, fuzzy rule cells, saturations) vary as in a run. Gains of the
//! LQR-type controllers come from `twip_core::design::lqr` on the paper's robot (any stabilizing
//! gain costs the same). One more entry closes the Fig. 4 loop (cascade + one RK4 step per
//! sample, chained), the floor under a simulated sample. Run with
//! `cargo bench -p twip-core --bench control`.

use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main, measurement::WallTime};
use std::hint::black_box;
use twip_core::control::cascade::{AdaptiveRobustFuzzy, CascadeConfig};
use twip_core::control::feedback_linearization::{
    FeedbackLinearization, FeedbackLinearizationConfig, pfl_model,
};
use twip_core::control::literal::{Mode, RobustConfig, RobustController};
use twip_core::control::lqr::{StateFeedback, StateFeedbackConfig};
use twip_core::control::pd_fuzzy::{PdFuzzy, PdFuzzyConfig};
use twip_core::control::pid::{CascadePid, PidConfig};
use twip_core::control::spong::{AdaptiveBound, RobustGains};
use twip_core::control::takagi_sugeno::{Membership, TakagiSugeno, TakagiSugenoDesign};
use twip_core::design::LqrWeights;
use twip_core::fuzzy::FuzzyBalance;
use twip_core::integrate::rk4_step;
use twip_core::{
    Controller, Linearization, Model, Params, Real, Reference, Setpoint, State, Telemetry, linearize,
};

/// Number of pre-generated inputs (a power of two: the index wraps with a mask).
const INPUTS: usize = 1024;

/// `INPUTS` (state, setpoint) pairs from a fixed 64-bit LCG: the same inputs every run.
fn inputs<T: Real>() -> Vec<(State<T>, Setpoint<T>)> {
    let mut z: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut u = move || {
        z = z.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0 // in [-1, 1)
    };
    let reference = Reference::<f64>::paper();
    (0..INPUTS)
        .map(|_| {
            let t = 5.0 + 5.0 * u(); // 0..10 s: moving and holding
            let sp = reference.at(t);
            let s = State::new(sp.x + 0.2 * u(), 0.15 * u(), sp.x_dot + 0.5 * u(), u());
            let sp = Setpoint { x: T::of(sp.x), x_dot: T::of(sp.x_dot), x_ddot: T::of(sp.x_ddot) };
            (s.cast(), sp)
        })
        .collect()
}

/// Benchmarks `c.control` over the inputs; with `readout`, also `c.signals` into a row.
fn step<T: Real, C: Controller<T> + Telemetry<T>>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    mut c: C,
    readout: bool,
) {
    let xs = inputs::<T>();
    let dt = T::of(1e-3);
    let mut row = [T::zero(); 32];
    group.bench_function(name, |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) & (INPUTS - 1);
            let (s, sp) = black_box(&xs[k]);
            let tau = c.control(dt, s, sp);
            if readout {
                c.signals(&mut row);
                black_box(&row);
            }
            tau
        });
    });
}

/// An LQR gain for `lin` with the default weights.
fn gain(lin: &Linearization<f64>) -> [f64; 4] {
    LqrWeights::default().lqr(lin).expect("the paper's robot is stabilizable").k
}

fn control(c: &mut Criterion) {
    let paper = Params::<f64>::paper();
    let model = Model::try_new(paper).expect("paper parameters are valid");
    let lin = linearize(&model);
    let k_lqr = gain(&lin);
    let mut g = c.benchmark_group("control_step");

    let cascade = CascadeConfig::paper(20.0, 20.0);
    step::<f64, _>(
        &mut g,
        "f64/AdaptiveRobustFuzzy",
        AdaptiveRobustFuzzy::try_new(cascade, paper).unwrap(),
        false,
    );
    step::<f64, _>(
        &mut g,
        "f64/AdaptiveRobustFuzzy+signals",
        AdaptiveRobustFuzzy::try_new(cascade, paper).unwrap(),
        true,
    );
    step::<f32, _>(
        &mut g,
        "f32/AdaptiveRobustFuzzy",
        AdaptiveRobustFuzzy::try_new(CascadeConfig::paper(20.0, 20.0), Params::<f32>::paper()).unwrap(),
        false,
    );
    for (name, mode) in [("Projection", Mode::Projection), ("PlusFuzzy", Mode::PlusFuzzy)] {
        let config = RobustConfig {
            gains: RobustGains::diag(20.0),
            adapt: Some(AdaptiveBound::paper()),
            slotine_li: None,
            mode,
        };
        let ctl = RobustController::try_new(config, paper, FuzzyBalance::paper()).unwrap();
        step::<f64, _>(&mut g, &format!("f64/RobustController({name})"), ctl, false);
    }
    step::<f64, _>(&mut g, "f64/FuzzyBalance", FuzzyBalance::<f64>::paper(), false);
    step::<f64, _>(
        &mut g,
        "f64/StateFeedback(LQR)",
        StateFeedback::try_new(StateFeedbackConfig::from_f64(k_lqr)).unwrap(),
        false,
    );
    step::<f64, _>(&mut g, "f64/CascadePid", CascadePid::try_new(PidConfig::paper()).unwrap(), false);
    step::<f64, _>(&mut g, "f64/PdFuzzy", PdFuzzy::try_new(PdFuzzyConfig::paper()).unwrap(), false);
    for (name, membership) in [("Triangular", Membership::Triangular), ("Gaussian", Membership::Gaussian)] {
        let design = TakagiSugenoDesign { membership, ..TakagiSugenoDesign::default() };
        let config = design.config(&model).expect("the local models are stabilizable");
        step::<f64, _>(
            &mut g,
            &format!("f64/TakagiSugeno({name})"),
            TakagiSugeno::try_new(config).unwrap(),
            false,
        );
    }
    // The closed loop of Fig. 4 without the simulator around it: cascade step, then one RK4 step
    // of the plant with the torque held, each sample starting from the previous state (restarted
    // every 20 s). Its time per iteration is the floor under `twip_sim`'s fig4 run per sample.
    {
        let reference = Reference::<f64>::paper();
        let mut c = AdaptiveRobustFuzzy::try_new(cascade, paper).unwrap();
        let dt = 1e-3;
        let (mut s, mut k) = (State::<f64>::upright(), 0u32);
        g.bench_function("f64/closed_loop_sample(AdaptiveRobustFuzzy+rk4_step)", |b| {
            b.iter(|| {
                let t = f64::from(k) * dt;
                let sp = reference.at(t);
                let tau = c.control(dt, &s, &sp);
                let sys = |_t: f64, x: &State<f64>| model.derivative(x, tau);
                s = rk4_step(&sys, t, black_box(&s), dt);
                k += 1;
                if k == 20_000 {
                    (s, k) = (State::upright(), 0);
                    c.reset();
                }
                s
            });
        });
    }
    let pfl = pfl_model(&model);
    let fl = FeedbackLinearization::try_new(FeedbackLinearizationConfig { k: gain(&pfl) }, paper).unwrap();
    step::<f64, _>(&mut g, "f64/FeedbackLinearization", fl, false);
    g.finish();
}

criterion_group!(benches, control);
criterion_main!(benches);
