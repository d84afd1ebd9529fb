//! Energy conservation of the unforced, frictionless plant (an analytic invariant).

use twip_core::integrate::rk4_step;
use twip_core::{Model, Params, State};

fn drift(model: &Model<f64>, s0: State<f64>, h: f64, t_end: f64) -> f64 {
    let sys = |_t: f64, s: &State<f64>| model.derivative(s, 0.0);
    let e0 = model.energy(&s0);
    let mut s = s0;
    let mut worst = 0.0f64;
    let n = (t_end / h).round() as usize;
    for i in 0..n {
        s = rk4_step(&sys, i as f64 * h, &s, h);
        worst = worst.max((model.energy(&s) - e0).abs());
    }
    worst / e0.abs()
}

#[test]
fn energy_is_conserved_with_rk4_at_0_1_ms() {
    // The bound: relative drift < 1e-9 over 1 s with RK4 at 0.1 ms.
    let model = Model::try_new(Params::<f64>::paper()).unwrap();
    // Swinging below the horizontal while rolling: every term of the energy is exercised.
    let s0 = State::new(0.0, 2.2, 0.4, 1.5);
    let d = drift(&model, s0, 1e-4, 1.0);
    assert!(d < 1e-9, "relative energy drift {d:e}");
    // Falling from near upright through the horizontal.
    let d = drift(&model, State::new(0.0, 0.3, 0.0, 0.0), 1e-4, 0.6);
    assert!(d < 1e-9, "relative energy drift {d:e}");
}

#[test]
fn energy_drift_shrinks_with_the_step() {
    // A could-fail check that the invariant is really being measured: a 100x coarser step drifts more.
    let model = Model::try_new(Params::<f64>::paper()).unwrap();
    let s0 = State::new(0.0, 2.2, 0.4, 1.5);
    assert!(drift(&model, s0, 1e-2, 1.0) > 100.0 * drift(&model, s0, 1e-4, 1.0));
}
