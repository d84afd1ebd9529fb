//! twip's spatial (turning) plant against an independent reference: `tools/turning/reference.json`.
//!
//! The expected values come from `tools/turning/reference.py`: the equations of motion of
//! `tools/turning/derive.py` (sympy; Kane's method with the nonholonomic rolling constraints,
//! checked there against Lagrange + multipliers of the full Lagrangian; normal forces by
//! Newton–Euler on the whole robot, checked against an extended Lagrangian), lambdified and
//! integrated with scipy's `solve_ivp(method="DOP853", rtol=1e-12, atol=1e-12)`. Nothing there
//! reads twip's code. Each case has constant motor torques and samples every 0.05 s over 1.5 s.
//!
//! Here each case is integrated with twip's [`SpatialModel::derivative`] twice, by RK4 at
//! `dt = 1e-4` and by adaptive Dormand–Prince 5(4) at `rtol = atol = 1e-12`, and compared at every
//! sample: every state component to 1e-6 absolute, the normal forces to 1e-6 of the robot's
//! weight (both at twip's state and, to isolate the formula, at the reference's state), the
//! energy to 1e-9 of its scale, and the unforced case's energy drift to 1e-9 relative. Run with
//! `--nocapture` to see the measured errors (docs/TURNING.md, "Verification").

use serde_json::Value;
use twip_core::Params;
use twip_core::integrate::{Dopri5Config, dopri5_advance, rk4_step};
use twip_core::spatial::{SpatialModel, SpatialParams, SpatialState};

const DATA: &str = include_str!("../../../tools/turning/reference.json");
const RK4_STEPS_PER_SAMPLE: usize = 500; // dt = 0.05 s / 500 = 1e-4 s
const STATE_TOL: f64 = 1e-6;
const FORCE_TOL: f64 = 1e-6; // relative to the weight (Mw + Mp) g
const ENERGY_TOL: f64 = 1e-9; // relative to max(|E|, weight * wheel radius)

struct Case {
    name: String,
    model: SpatialModel<f64>,
    weight: f64,
    energy_scale: f64,
    tau: (f64, f64),
    states: Vec<SpatialState<f64>>,
    forces: Vec<[f64; 2]>,
    energy: Vec<f64>,
}

fn num(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("{key} is not a number"))
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(|x| x.as_f64().expect("number")).collect()
}

fn state_of(v: &Value) -> SpatialState<f64> {
    let a: [f64; 8] = floats(v).try_into().expect("8 state components");
    SpatialState::from_array(a)
}

fn cases() -> (Vec<Case>, f64) {
    let doc: Value = serde_json::from_str(DATA).expect("reference.json parses");
    let order: Vec<&str> =
        doc["state_order"].as_array().unwrap().iter().map(|s| s.as_str().unwrap()).collect();
    assert_eq!(order, ["X", "Y", "psi", "x", "theta", "x_dot", "theta_dot", "psi_dot"]);
    let dt = num(&doc, "sample_dt");
    let cases = doc["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let p = &c["params"];
            let planar = Params {
                wheel_mass: num(p, "wheel_mass"),
                wheel_inertia: num(p, "wheel_inertia"),
                body_mass: num(p, "body_mass"),
                body_inertia: num(p, "body_inertia"),
                com_distance: num(p, "com_distance"),
                wheel_radius: num(p, "wheel_radius"),
                gravity: num(p, "gravity"),
            };
            let sp = SpatialParams::with_defaults(
                planar,
                [
                    num(p, "track_width"),
                    num(p, "body_roll_inertia"),
                    num(p, "body_yaw_inertia"),
                    num(p, "wheel_diametral_inertia"),
                ],
            );
            let weight = (planar.wheel_mass + planar.body_mass) * planar.gravity;
            let states: Vec<_> = c["states"].as_array().unwrap().iter().map(state_of).collect();
            let t = floats(&c["t"]);
            assert_eq!(t.len(), states.len());
            for (k, tk) in t.iter().enumerate() {
                assert!((tk - k as f64 * dt).abs() < 1e-12, "sample times are k * {dt}");
            }
            assert_eq!(state_of(&c["initial_state"]), states[0]);
            let forces = c["normal_forces"]
                .as_array()
                .unwrap()
                .iter()
                .map(|n| floats(n).try_into().expect("[N_left, N_right]"))
                .collect();
            let energy = floats(&c["energy"]);
            Case {
                name: c["name"].as_str().unwrap().to_owned(),
                model: SpatialModel::try_new(sp).expect("valid parameters"),
                weight,
                energy_scale: weight * planar.wheel_radius,
                tau: (num(c, "tau_left"), num(c, "tau_right")),
                states,
                forces,
                energy,
            }
        })
        .collect();
    (cases, dt)
}

/// twip's trajectory at the reference's sample times, by RK4 (dt = 1e-4) and by Dormand–Prince.
fn integrate(c: &Case, dt: f64) -> (Vec<SpatialState<f64>>, Vec<SpatialState<f64>>) {
    let (tl, tr) = c.tau;
    let sys = |_t: f64, s: &SpatialState<f64>| c.model.derivative(s, tl, tr);
    let h = dt / RK4_STEPS_PER_SAMPLE as f64;
    let cfg = Dopri5Config { rtol: 1e-12, atol: 1e-12, h_min: 1e-14, max_substeps: 1_000_000 };
    let (mut rk, mut dp) = (vec![c.states[0]], vec![c.states[0]]);
    let (mut s, mut q, mut h_dp) = (c.states[0], c.states[0], 1e-4);
    for k in 1..c.states.len() {
        let t0 = (k - 1) as f64 * dt;
        for i in 0..RK4_STEPS_PER_SAMPLE {
            s = rk4_step(&sys, t0 + i as f64 * h, &s, h);
        }
        rk.push(s);
        let out = dopri5_advance(&sys, t0, &q, dt, h_dp, &cfg).expect("dopri5 covers the sample interval");
        q = out.state;
        h_dp = out.next_h;
        dp.push(q);
    }
    (rk, dp)
}

fn max_state_err(ours: &[SpatialState<f64>], reference: &[SpatialState<f64>]) -> (f64, usize, usize) {
    let mut worst = (0.0, 0, 0);
    for (k, (a, b)) in ours.iter().zip(reference).enumerate() {
        for (i, (x, y)) in a.to_array().iter().zip(b.to_array()).enumerate() {
            let e = (x - y).abs();
            assert!(e.is_finite(), "non-finite state at sample {k}");
            if e > worst.0 {
                worst = (e, k, i);
            }
        }
    }
    worst
}

fn normal_forces(c: &Case, s: &SpatialState<f64>) -> [f64; 2] {
    let (tl, tr) = c.tau;
    c.model.normal_forces(s, c.model.accelerations(s, c.model.torque_force(tl, tr)))
}

fn max_force_err(c: &Case, states: &[SpatialState<f64>]) -> f64 {
    let mut worst = 0.0f64;
    for (s, n_ref) in states.iter().zip(&c.forces) {
        let n = normal_forces(c, s);
        for (a, b) in n.iter().zip(n_ref) {
            worst = worst.max((a - b).abs());
        }
    }
    worst
}

const NAMES: [&str; 8] = ["X", "Y", "psi", "x", "theta", "x_dot", "theta_dot", "psi_dot"];

#[test]
fn the_spatial_model_matches_the_independent_sympy_scipy_reference() {
    let (cases, dt) = cases();
    assert!(cases.len() >= 5, "reference.json has {} cases", cases.len());
    let mut failures = Vec::new();
    for c in &cases {
        let (rk, dp) = integrate(c, dt);
        let (e_rk, k_rk, i_rk) = max_state_err(&rk, &c.states);
        let (e_dp, k_dp, i_dp) = max_state_err(&dp, &c.states);
        let f_rk = max_force_err(c, &rk) / c.weight;
        let f_dp = max_force_err(c, &dp) / c.weight;
        let f_at_ref = max_force_err(c, &c.states) / c.weight;
        let e_at_ref =
            c.states.iter().zip(&c.energy).map(|(s, e)| (c.model.energy(s) - e).abs()).fold(0.0f64, f64::max)
                / c.energy[0].abs().max(c.energy_scale);
        eprintln!(
            "{:20} state: RK4 {e_rk:.2e} ({} at t = {:.2}), DOPRI5 {e_dp:.2e} ({} at t = {:.2}); \
             normal forces / weight: RK4 {f_rk:.2e}, DOPRI5 {f_dp:.2e}, at the reference states \
             {f_at_ref:.2e}; energy at the reference states {e_at_ref:.2e}",
            c.name,
            NAMES[i_rk],
            k_rk as f64 * dt,
            NAMES[i_dp],
            k_dp as f64 * dt,
        );
        for (what, e, tol) in [
            ("state RK4", e_rk, STATE_TOL),
            ("state DOPRI5", e_dp, STATE_TOL),
            ("normal forces RK4", f_rk, FORCE_TOL),
            ("normal forces DOPRI5", f_dp, FORCE_TOL),
            ("normal forces at the reference states", f_at_ref, FORCE_TOL),
            ("energy at the reference states", e_at_ref, ENERGY_TOL),
        ] {
            if !(e <= tol) {
                failures.push(format!("{}: {what} error {e:e} > {tol:e}", c.name));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn the_unforced_spin_conserves_twips_energy() {
    let (cases, dt) = cases();
    let c = cases.iter().find(|c| c.name == "unforced_spin").expect("an unforced_spin case");
    assert_eq!(c.tau, (0.0, 0.0));
    let (rk, dp) = integrate(c, dt);
    let e0 = c.model.energy(&c.states[0]);
    let drift = |traj: &[SpatialState<f64>]| {
        traj.iter().map(|s| (c.model.energy(s) - e0).abs()).fold(0.0f64, f64::max) / e0.abs()
    };
    let reference =
        c.energy.iter().map(|e| (e - c.energy[0]).abs()).fold(0.0f64, f64::max) / c.energy[0].abs();
    let (d_rk, d_dp) = (drift(&rk), drift(&dp));
    eprintln!(
        "unforced_spin relative energy drift over 1.5 s: RK4 {d_rk:.2e}, DOPRI5 {d_dp:.2e}, reference {reference:.2e}"
    );
    assert!(d_rk < 1e-9 && d_dp < 1e-9, "RK4 {d_rk:e}, DOPRI5 {d_dp:e}");
    assert!(reference < 1e-9, "the reference itself drifts by {reference:e}");
}
