//! Identification of logs simulated by twip itself, with its own effects: issue 15's "Done
//! means" experiment — encoder 2048 counts/rev, tilt noise 0.002 rad and bias 0.003 rad, gyro
//! noise 0.02 rad/s, a 1–2 sample delay, rolling and bearing friction, a 200 Hz LQR designed on a
//! model 20–25 % wrong, 60 s, closed loop, with `[excitation]` (PRBS, multisine, position moves) —
//! for the paper's robot, the person-sized Segway and a hobby robot. The log is what firmware
//! streams: the measured `x_meas, theta_meas, theta_dot_meas` and the commanded `tau_cmd`.
//! (The logs of `tools/identify/make_logs.py`, made outside twip, are `independent_logs.rs`.)
//!
//! Bounds from the issue: every pi within ±3 %, the viscous friction terms within ±30 %, the delay
//! exact; and the tilt bias to within 3e-4 rad.

#![allow(clippy::needless_range_loop)] // parallel arrays: pi and its truth

mod experiment;

use twip_ident::{Options, identify};

fn check(r: &experiment::Robot) {
    let (log, max_theta) = experiment::log(r, 60.0);
    let start = std::time::Instant::now();
    let id = identify(&log, &Options::new(r.params.wheel_radius)).unwrap();
    let truth = r.params.pi().0;
    println!(
        "{} (max |theta| {max_theta:.3} rad, {:.2} s): delay {} (true {}), theta_bias {:.5} ± {:.1e}",
        r.name,
        start.elapsed().as_secs_f64(),
        id.delay_samples,
        r.delay,
        id.theta_bias.value,
        id.theta_bias.ci95
    );
    let f = &id.friction;
    let est = [f.wheel_viscous, f.wheel_coulomb, f.bearing_viscous, f.bearing_coulomb];
    for i in 0..4 {
        println!(
            "  pi{}: error {:+.2e} (95 % ± {:.1e} rel)",
            i + 1,
            id.pi[i] / truth[i] - 1.0,
            id.pi_ci95[i] / truth[i]
        );
    }
    for (i, n) in ["wheel_viscous", "wheel_coulomb", "bearing_viscous", "bearing_coulomb"].iter().enumerate()
    {
        println!(
            "  {n}: {:.4e} (true {:.3e}) error {:+.3}",
            est[i].value,
            r.friction[i],
            est[i].value / r.friction[i] - 1.0
        );
    }
    assert_eq!(id.delay_samples, r.delay, "{}: delay", r.name);
    for i in 0..4 {
        let e = id.pi[i] / truth[i] - 1.0;
        assert!(e.abs() < 0.03, "{}: pi{} error {e:+.3e}", r.name, i + 1);
    }
    for i in [0, 2] {
        let e = est[i].value / r.friction[i] - 1.0;
        assert!(e.abs() < 0.3, "{}: viscous friction {i} error {e:+.3}", r.name);
    }
    assert!((id.theta_bias.value - 0.003).abs() < 3e-4, "{}: bias {}", r.name, id.theta_bias.value);
}

#[test]
fn paper() {
    check(&experiment::robots()[0]);
}

#[test]
fn segway() {
    check(&experiment::robots()[1]);
}

#[test]
fn hobby() {
    check(&experiment::robots()[2]);
}
