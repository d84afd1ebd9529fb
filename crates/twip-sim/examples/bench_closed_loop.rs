//! Times a 10 s closed loop at 1 kHz of the paper's robot under LQR state feedback, for
//! `bench/compare/run.py`, which integrates the same model and gain with python-control and SciPy.
//!
//! ```text
//! cargo run --release --example bench_closed_loop -p twip-sim -- [REPEATS]
//! ```
//!
//! The scenario: the paper's robot and nominal parameters, `kind = "lqr"` with the default
//! weights (`Q = diag(10, 10, 1, 0.1)`, `r = 10`, designed by `twip_core::design::lqr` at load
//! time), from `theta = 0.1 rad` at rest, holding `x = 0`, 10 s, RK4 with `dt = 1 ms`.
//! Two twip runs are timed (median over `REPEATS`, default 101):
//!
//! - `continuous`: the closed-loop ODE `s' = f(s, -K s)` (feedback evaluated at every RK4 stage),
//!   10,000 RK4 steps of 1 ms: the same ODE the Python side integrates;
//! - `sampled`: `twip_sim::run_scenario`, the simulator's sampled-data loop (the controller
//!   sampled every 1 ms, its torque held over the step), recording off.
//!
//! It prints one JSON object with the model constants and the gain (so the Python side uses
//! exactly these numbers), the states of both runs every 0.1 s (from untimed runs) and the medians.

use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;
use twip_core::integrate::rk4_step;
use twip_core::{Model, State};
use twip_sim::kinds::ControllerConfig;
use twip_sim::{Scenario, run_scenario};

/// The scenario (TOML), also printed into the JSON.
const SCENARIO: &str = r#"name = "LQR closed loop for bench/compare"
[initial]
theta = 0.1
[simulation]
duration = 10.0
dt = 0.001
control_period = 0.001
integrator = "rk4"
[reference]
kind = "hold"
[controller]
kind = "lqr"
"#;

/// Every how many steps a state is reported for the agreement check (every 0.1 s).
const EVERY: u64 = 100;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn fmt_state(s: &State<f64>) -> String {
    format!("[{:?},{:?},{:?},{:?}]", s.x, s.theta, s.x_dot, s.theta_dot)
}

fn main() -> ExitCode {
    let repeats: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(101).max(1);
    let sc = match Scenario::from_toml_str(SCENARIO, "bench_closed_loop.rs", &[]) {
        Ok(sc) => sc,
        Err(e) => {
            eprintln!("bench_closed_loop: {e}");
            return ExitCode::FAILURE;
        }
    };
    let ControllerConfig::StateFeedback(twip_sim::kinds::StateFeedbackSettings { config, .. }) =
        &sc.controller
    else {
        eprintln!("bench_closed_loop: the scenario did not build an LQR controller");
        return ExitCode::FAILURE;
    };
    let k = config.k;
    let Ok(model) = Model::try_new(sc.params) else {
        eprintln!("bench_closed_loop: invalid parameters");
        return ExitCode::FAILURE;
    };
    let (h, steps) = (sc.sim.dt, sc.sim.samples());
    let x0 = sc.initial;
    // tau = -K (s - s_ref) with s_ref = 0 (holding x = 0), at every stage.
    let sys = |_t: f64, s: &State<f64>| {
        let tau = -(k[0] * s.x + k[1] * s.theta + k[2] * s.x_dot + k[3] * s.theta_dot);
        model.derivative(s, tau)
    };
    let continuous = |x0: State<f64>| {
        let mut s = x0;
        for i in 0..steps {
            s = rk4_step(&sys, i as f64 * h, &s, h);
        }
        s
    };
    // Untimed reference runs: the states every `EVERY` steps, for the agreement check.
    let mut cont_states = vec![x0];
    let mut s = x0;
    for i in 0..steps {
        s = rk4_step(&sys, i as f64 * h, &s, h);
        if (i + 1) % EVERY == 0 {
            cont_states.push(s);
        }
    }
    let sampled_states: Vec<State<f64>> = match run_scenario(&sc, true) {
        Ok(run) => run
            .trajectory
            .map(|tr| tr.rows().step_by(EVERY as usize).map(|r| State::new(r[1], r[2], r[3], r[4])).collect())
            .unwrap_or_default(),
        Err(e) => {
            eprintln!("bench_closed_loop: {e}");
            return ExitCode::FAILURE;
        }
    };
    let list = |v: &[State<f64>]| v.iter().map(fmt_state).collect::<Vec<_>>().join(",");
    let time = |f: &dyn Fn()| {
        median(
            (0..repeats)
                .map(|_| {
                    let t0 = Instant::now();
                    f();
                    t0.elapsed().as_secs_f64()
                })
                .collect(),
        )
    };
    let t_cont = time(&|| {
        black_box(continuous(black_box(x0)));
    });
    let t_sampled = time(&|| {
        black_box(run_scenario(black_box(&sc), false).ok());
    });
    let pi = model.pi();
    let p = model.params();
    println!(
        "{{\"scenario\":{:?},\"pi\":[{:?},{:?},{:?},{:?}],\"wheel_radius\":{:?},\"k\":[{:?},{:?},{:?},{:?}],\"x0\":{},\"duration_s\":{:?},\"dt_s\":{:?},\"steps\":{steps},\"repeats\":{repeats},\
\"every_s\":{:?},\"continuous\":{{\"states\":[{}],\"median_s\":{t_cont:e}}},\"sampled\":{{\"states\":[{}],\"median_s\":{t_sampled:e}}}}}",
        SCENARIO,
        pi.pi1(),
        pi.pi2(),
        pi.pi3(),
        pi.pi4(),
        p.wheel_radius,
        k[0],
        k[1],
        k[2],
        k[3],
        fmt_state(&x0),
        sc.sim.duration,
        h,
        EVERY as f64 * h,
        list(&cont_states),
        list(&sampled_states),
    );
    ExitCode::SUCCESS
}
