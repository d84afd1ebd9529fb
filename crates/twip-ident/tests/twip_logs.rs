//! Identification of logs made with twip's own plant (tests/common).

#![allow(clippy::needless_range_loop)] // parallel arrays: pi, its truth, its interval

mod common;

use common::{Experiment, Noise, rel};
use twip_ident::{Options, identify};

fn report(name: &str, e: &Experiment) -> twip_ident::Identified {
    let (log, max_theta) = e.run();
    let t0 = std::time::Instant::now();
    let id = identify(&log, &Options::new(e.params.wheel_radius)).unwrap();
    let truth = e.params.pi().0;
    let f = e.friction;
    println!(
        "{name}: max|theta| {max_theta:.3}, {:.2} s, delay {} (true {}), bias {:.5} ± {:.5}",
        t0.elapsed().as_secs_f64(),
        id.delay_samples,
        e.delay,
        id.theta_bias.value,
        id.theta_bias.ci95
    );
    for i in 0..4 {
        println!(
            "  pi{}: {:.6e} ± {:.2e} rel err {:+.2e}",
            i + 1,
            id.pi[i],
            id.pi_ci95[i],
            rel(id.pi[i], truth[i])
        );
    }
    let fr = &id.friction;
    for (n, est, t) in [
        ("wv", fr.wheel_viscous, f.wheel_viscous),
        ("wc", fr.wheel_coulomb, f.wheel_coulomb),
        ("bv", fr.bearing_viscous, f.bearing_viscous),
        ("bc", fr.bearing_coulomb, f.bearing_coulomb),
    ] {
        println!("  {n}: {:.4e} ± {:.2e} (true {t:.3e}) rel {:+.3}", est.value, est.ci95, rel(est.value, t));
    }
    println!("  LS start {:?}", id.method.least_squares);
    println!("  fit {:?}, iterations {}", id.fit.estimation, id.method.iterations);
    id
}

#[test]
fn noise_free_paper() {
    let e = Experiment::paper(Noise::NONE);
    let id = report("paper clean", &e);
    for i in 0..4 {
        assert!(rel(id.pi[i], e.params.pi().0[i]).abs() < 1e-3);
    }
}

#[test]
fn noisy_paper() {
    let e = Experiment::paper(Noise::ISSUE);
    let id = report("paper noisy", &e);
    for i in 0..4 {
        assert!(rel(id.pi[i], e.params.pi().0[i]).abs() < 0.03);
    }
}
