//! The heading laws against closed forms and the exact yaw row. Each test names where its
//! expected value comes from.

use super::*;
use crate::control::spong::AdaptiveBound;
use crate::design::lqr;
use crate::spatial::{SpatialModel, SpatialParams, SpatialState, linearize_spatial};
use crate::{Telemetry, linearize};
use nalgebra::{SMatrix, SVector};

fn paper() -> SpatialParams<f64> {
    SpatialParams::paper()
}

fn model(p: SpatialParams<f64>) -> SpatialModel<f64> {
    SpatialModel::try_new(p).unwrap()
}

fn state(theta: f64, x_dot: f64, theta_dot: f64, psi: f64, psi_dot: f64) -> SpatialState<f64> {
    SpatialState { px: 0.3, py: -0.1, psi, x: 2.0, theta, x_dot, theta_dot, psi_dot }
}

/// States and setpoints covering tilts, speeds, turning rates and both error signs.
const CASES: [([f64; 5], [f64; 3]); 4] = [
    ([0.3, 0.7, -0.4, 0.2, 1.3], [0.5, 0.2, -1.0]),
    ([-0.9, -1.5, 2.0, -3.0, -3.0], [-2.0, 1.0, 4.0]),
    ([0.05, 0.0, 0.1, 7.0, 0.0], [6.5, 0.5, 0.0]),
    ([0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
];

fn case(c: &([f64; 5], [f64; 3])) -> (SpatialState<f64>, HeadingSetpoint<f64>) {
    let ([th, v, thd, psi, w], [pd, wd, ad]) = *c;
    (state(th, v, thd, psi, w), HeadingSetpoint { psi: pd, psi_dot: wd, psi_ddot: ad })
}

/// The model's yaw acceleration under the torque difference `d_tau` (no sum torque).
fn psi_ddot(m: &SpatialModel<f64>, s: &SpatialState<f64>, d_tau: f64) -> f64 {
    m.accelerations(s, m.torque_force(-d_tau / 2.0, d_tau / 2.0))[2]
}

/// The robot with every mass and inertia multiplied by `f` and the wheel radius by `g` (which
/// changes the lever `d/2r` and the wheels' share of the yaw inertia).
fn scaled(f: f64, g: f64) -> SpatialParams<f64> {
    let mut p = paper();
    let q = &mut p.planar;
    for v in [&mut q.wheel_mass, &mut q.wheel_inertia, &mut q.body_mass, &mut q.body_inertia] {
        *v *= f;
    }
    for v in [&mut p.body_roll_inertia, &mut p.body_yaw_inertia, &mut p.wheel_diametral_inertia] {
        *v *= f;
    }
    p.planar.wheel_radius *= g;
    p
}

/// Computed torque (Spong, Hutchinson & Vidyasagar §8.3): on a plant equal to the belief the yaw
/// row becomes `ë = −2ζω ė − ω² e` exactly, at any tilt, speed and yaw rate.
#[test]
fn pd_on_its_own_belief_gives_the_chosen_error_dynamics() {
    let m = model(paper());
    let mut c = HeadingPd::try_new(HeadingPdConfig { omega_n: 4.0, zeta: 0.8, belief: paper() }).unwrap();
    for k in &CASES {
        let (s, sp) = case(k);
        let d_tau = c.control(1e-3, &s, &sp);
        let (e, ed) = (s.psi - sp.psi, s.psi_dot - sp.psi_dot);
        let want = sp.psi_ddot - 2.0 * 0.8 * 4.0 * ed - 16.0 * e;
        let got = psi_ddot(&m, &s, d_tau);
        assert!((got - want).abs() < 1e-10 * want.abs().max(1.0), "{got} vs {want}");
        let mut sig = [0.0; 4];
        c.signals(&mut sig);
        assert_eq!([sig[0], sig[1], sig[3]], [e, ed, d_tau]);
        assert!((sig[2] - want).abs() < 1e-12 * want.abs().max(1.0));
    }
}

/// Test A1: the gains the design module computes on the belief's yaw block equal the closed form
/// of the double integrator's LQR (derived in the `lqr` module docs from the three scalar CARE
/// equations), for several weights and beliefs.
#[test]
fn lqr_gains_equal_the_double_integrator_closed_form() {
    for belief in [paper(), scaled(1.3, 0.7), scaled(0.7, 1.3)] {
        let b = yaw_input_gain(&model(belief));
        for (q1, q2, r) in [(1.0, 0.0, 1000.0), (4.0, 0.3, 10.0), (1e-2, 1e-3, 1e4), (50.0, 2.0, 0.5)] {
            let c = HeadingLqr::try_new(HeadingLqrConfig { q_psi: q1, q_psi_dot: q2, r, belief }).unwrap();
            let want = double_integrator_lqr(b, [q1, q2], r);
            for (g, w) in c.gains().iter().zip(want) {
                assert!((g - w).abs() < 1e-9 * w, "{:?} vs {want:?} (q = {q1}, {q2}, r = {r})", c.gains());
            }
        }
    }
    // The paper default: k1 = sqrt(1/1000), k2 = sqrt(2 k1 / b), b = (d/2r)/a = 970.9.
    let c = HeadingLqr::try_new(HeadingLqrConfig::<f64>::paper()).unwrap();
    let b = yaw_input_gain(&model(paper()));
    assert!((b - (0.16 / 0.06) / 2.7467e-3).abs() < 1e-6 * b);
    assert!((c.gains()[1] - (2.0 * 1e-3f64.sqrt() / b).sqrt()).abs() < 1e-12);
}

type M6 = SMatrix<f64, 6, 6>;
type M12 = SMatrix<f64, 12, 12>;
type B6 = SMatrix<f64, 6, 2>;

/// The stabilizing CARE solution of a 6-state, 2-input problem, written here because the design
/// module is sized for the planar robot: the sign function of the Hamiltonian (Newton with
/// determinant scaling, Byers 1987), its stable subspace by least squares (Roberts 1971), then
/// Newton–Kleinman steps with the Lyapunov equations in their 36×36 Kronecker form.
fn care6(a: &M6, b: &B6, q: &M6, r: f64) -> M6 {
    let g = b * b.transpose() / r;
    let mut h = M12::zeros();
    h.fixed_view_mut::<6, 6>(0, 0).copy_from(a);
    h.fixed_view_mut::<6, 6>(0, 6).copy_from(&(-g));
    h.fixed_view_mut::<6, 6>(6, 0).copy_from(&(-q));
    h.fixed_view_mut::<6, 6>(6, 6).copy_from(&(-a.transpose()));
    let mut z = h;
    let mut scaling = true;
    for _ in 0..100 {
        let inv = z.try_inverse().unwrap();
        let c = if scaling { z.determinant().abs().powf(1.0 / 12.0) } else { 1.0 };
        let next = (z / c + inv * c) * 0.5;
        let delta = (next - z).norm() / next.norm();
        z = next;
        scaling = delta > 1e-2;
        if delta < 1e-14 {
            break;
        }
    }
    let id = M6::identity();
    let mut lhs = SMatrix::<f64, 12, 6>::zeros();
    lhs.fixed_view_mut::<6, 6>(0, 0).copy_from(&z.fixed_view::<6, 6>(0, 6));
    lhs.fixed_view_mut::<6, 6>(6, 0).copy_from(&(z.fixed_view::<6, 6>(6, 6) + id));
    let mut rhs = SMatrix::<f64, 12, 6>::zeros();
    rhs.fixed_view_mut::<6, 6>(0, 0).copy_from(&(-(z.fixed_view::<6, 6>(0, 0) + id)));
    rhs.fixed_view_mut::<6, 6>(6, 0).copy_from(&(-z.fixed_view::<6, 6>(6, 0)));
    let p = lhs.svd(true, true).solve(&rhs, 1e-14).unwrap();
    let mut p = (p + p.transpose()) * 0.5;
    let residual = |p: &M6| a.transpose() * p + p * a - p * g * p + q;
    for _ in 0..4 {
        let f = a - g * p;
        // vec(Fᵀ X + X F) = (I ⊗ Fᵀ + Fᵀ ⊗ I) vec(X), column-major vec.
        let mut kron = SMatrix::<f64, 36, 36>::zeros();
        for i in 0..6 {
            for j in 0..6 {
                for k in 0..6 {
                    kron[(6 * j + i, 6 * j + k)] += f[(k, i)];
                    kron[(6 * j + i, 6 * k + i)] += f[(k, j)];
                }
            }
        }
        let res = residual(&p);
        let rhs = SVector::<f64, 36>::from_iterator(res.iter().map(|v| -v));
        let x = kron.lu().solve(&rhs).unwrap();
        let x = M6::from_iterator(x.iter().copied());
        p += (x + x.transpose()) * 0.5;
    }
    assert!(residual(&p).norm() < 1e-9 * p.norm(), "CARE residual {}", residual(&p).norm());
    p
}

/// Test A2: with `Q` block-diagonal in the planar states `[x, θ, ẋ, θ̇]` and the yaw states
/// `[ψ, ψ̇]` and `R = diag(r_w, r_w)`, the 6-state, 2-input LQR of `linearize_spatial(model, 0, 0)`
/// separates into the sum and difference channels (`u_Σ = τL + τR`, `u_Δ = τR − τL`,
/// `r_w (τL² + τR²) = (r_w/2)(u_Σ² + u_Δ²)`): the difference row `K_R − K_L` restricted to
/// `(ψ, ψ̇)` is [`HeadingLqr`]'s gain with `r = r_w / 2`, and the sum row `K_L + K_R` on the
/// planar states is the planar LQR with `r_w / 2`.
#[test]
fn lqr_gains_equal_the_difference_channel_of_the_two_wheel_lqr() {
    let m = model(paper());
    let lin = linearize_spatial(&m, 0.0, 0.0);
    let a = M6::from_fn(|i, j| lin.a[i][j]);
    let b = B6::from_fn(|i, j| lin.b[i][j]);
    // Reduced order [x, θ, ψ, ẋ, θ̇, ψ̇]; the planar states are 0, 1, 3, 4.
    let planar = [0, 1, 3, 4];
    let q_planar = [10.0, 10.0, 1.0, 0.1];
    for (q_psi, q_psi_dot, r_w) in [(1.0, 0.0, 2000.0), (3.0, 0.05, 20.0)] {
        let mut q = M6::zeros();
        for (i, w) in planar.iter().zip(q_planar) {
            q[(*i, *i)] = w;
        }
        q[(2, 2)] = q_psi;
        q[(5, 5)] = q_psi_dot;
        let p = care6(&a, &b, &q, r_w);
        let k = b.transpose() * p / r_w;
        let diff = |j: usize| k[(1, j)] - k[(0, j)];
        let sum = |j: usize| k[(1, j)] + k[(0, j)];
        let cfg = HeadingLqrConfig { q_psi, q_psi_dot, r: r_w / 2.0, belief: paper() };
        let [k1, k2] = HeadingLqr::try_new(cfg).unwrap().gains();
        assert!((diff(2) - k1).abs() < 1e-9, "{} vs {k1}", diff(2));
        assert!((diff(5) - k2).abs() < 1e-9, "{} vs {k2}", diff(5));
        // The channels do not mix: no planar state in the difference, no yaw state in the sum.
        for &j in &planar {
            assert!(diff(j).abs() < 1e-9, "K_diff[{j}] = {}", diff(j));
        }
        assert!(sum(2).abs() < 1e-9 && sum(5).abs() < 1e-9);
        let mut qp = [[0.0; 4]; 4];
        for (i, w) in q_planar.into_iter().enumerate() {
            qp[i][i] = w;
        }
        let pl = linearize(m.planar());
        let kp = lqr(&pl.a, &pl.b, &qp, r_w / 2.0).unwrap().k;
        for (pi, &j) in planar.iter().enumerate() {
            assert!((sum(j) - kp[pi]).abs() < 1e-8 * kp[pi].abs().max(1.0), "{} vs {}", sum(j), kp[pi]);
        }
    }
}

/// The LQR law term by term: `−k1 e − k2 ė + J_b(θ) ψ̈_d / lever_b` (module docs).
#[test]
fn lqr_law_is_feedback_plus_inertia_feedforward() {
    let mut c = HeadingLqr::try_new(HeadingLqrConfig::<f64>::paper()).unwrap();
    let yaw = *model(paper()).yaw_pi();
    let lever = model(paper()).yaw_lever();
    let [k1, k2] = c.gains();
    for k in &CASES {
        let (s, sp) = case(k);
        let got = c.control(1e-3, &s, &sp);
        let want = -k1 * (s.psi - sp.psi) - k2 * (s.psi_dot - sp.psi_dot)
            + yaw.inertia(s.theta.sin()) * sp.psi_ddot / lever;
        assert!((got - want).abs() < 1e-14, "{got} vs {want}");
    }
}

/// Spong's identity on the yaw row (the model test `the_yaw_regressor_makes_spongs_lyapunov_…`):
/// with the belief equal to the plant and `ρ̂ = 0`, the law's torque gives
/// `d/dt (½ J σ²) = −k σ²` exactly, computed from the model's own yaw acceleration.
#[test]
fn robust_on_its_own_belief_without_a_bound_decreases_v_as_minus_k_sigma_squared() {
    let m = model(paper());
    let yaw = *m.yaw_pi();
    let bound = AdaptiveBound { gamma: 0.0, leak: 0.0, rho0: 0.0, rho_max: 0.0 };
    let cfg = HeadingRobustConfig { lambda: 3.0, k: 0.05, eps: 0.1, bound, belief: paper() };
    let mut c = HeadingRobust::try_new(cfg).unwrap();
    for k in &CASES {
        let (s, sp) = case(k);
        let d_tau = c.control(1e-3, &s, &sp);
        let (e, ed) = (s.psi - sp.psi, s.psi_dot - sp.psi_dot);
        let sigma = ed + 3.0 * e;
        let accel_r = sp.psi_ddot - 3.0 * ed;
        let (sn, cs) = s.theta.sin_cos();
        let j = yaw.inertia(sn);
        let j_dot = 2.0 * yaw.k() * sn * cs * s.theta_dot;
        let v_dot = j * sigma * (psi_ddot(&m, &s, d_tau) - accel_r) + 0.5 * j_dot * sigma * sigma;
        let want = -0.05 * sigma * sigma;
        assert!((v_dot - want).abs() < 1e-12 * want.abs().max(1.0), "{v_dot} vs {want}");
        assert_eq!(c.state().rho_hat, 0.0);
    }
}

/// The prescribed balance motion the yaw-row tests turn under: tilt, its rate, forward speed.
fn motion(t: f64) -> (f64, f64, f64) {
    (0.15 * (1.3 * t).sin(), 0.15 * 1.3 * (1.3 * t).cos(), 0.5 + 0.4 * (0.7 * t).sin())
}

/// A heading reference that keeps turning (unwrapped past 2π) with its exact derivatives.
fn reference(t: f64) -> HeadingSetpoint<f64> {
    HeadingSetpoint {
        psi: 1.2 * (0.8 * t).sin() + 0.6 * t,
        psi_dot: 0.96 * (0.8 * t).cos() + 0.6,
        psi_ddot: -0.768 * (0.8 * t).sin(),
    }
}

/// Closes `c` on the true yaw row (RK4, 1 kHz, torque held over the sample) under [`motion`],
/// tracking [`reference`] from a 0.3 rad error; returns, after `settle` seconds, the largest
/// `|σ|` (with slope `lambda`), the largest and the RMS `|e|`, and the largest third signal of
/// the law (`|w|` for [`HeadingRobust`]).
fn run_yaw_row<C: HeadingController<f64> + Telemetry<f64>>(
    c: &mut C,
    truth: &SpatialModel<f64>,
    lambda: f64,
    settle: f64,
) -> (f64, f64, f64, f64) {
    let (yaw, lever) = (*truth.yaw_pi(), truth.yaw_lever());
    let dt = 1e-3;
    let (mut psi, mut w) = (0.3, 0.0);
    let (mut sigma_max, mut e_max, mut e_sum2, mut n) = (0.0f64, 0.0f64, 0.0, 0.0);
    let mut third_max = 0.0f64;
    let mut sig = [0.0; 5];
    for i in 0..10_000 {
        let t = f64::from(i) * dt;
        let (th, thd, v) = motion(t);
        let sp = reference(t);
        let d_tau = c.control(dt, &state(th, v, thd, psi, w), &sp);
        if t >= settle {
            c.signals(&mut sig);
            third_max = third_max.max(sig[2].abs());
        }
        let rate = |t: f64, psi_dot: f64| {
            let (th, thd, v) = motion(t);
            let (sn, cs) = th.sin_cos();
            (lever * d_tau - (2.0 * yaw.k() * sn * cs * thd + yaw.pi2() * sn * v) * psi_dot) / yaw.inertia(sn)
        };
        let (k1p, k1w) = (w, rate(t, w));
        let (k2p, k2w) = (w + 0.5 * dt * k1w, rate(t + 0.5 * dt, w + 0.5 * dt * k1w));
        let (k3p, k3w) = (w + 0.5 * dt * k2w, rate(t + 0.5 * dt, w + 0.5 * dt * k2w));
        let (k4p, k4w) = (w + dt * k3w, rate(t + dt, w + dt * k3w));
        psi += dt / 6.0 * (k1p + 2.0 * k2p + 2.0 * k3p + k4p);
        w += dt / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
        let sp = reference(t + dt);
        let (e, ed) = (psi - sp.psi, w - sp.psi_dot);
        if t + dt >= settle {
            sigma_max = sigma_max.max((ed + lambda * e).abs());
            e_max = e_max.max(e.abs());
            e_sum2 += e * e;
            n += 1.0;
        }
    }
    (sigma_max, e_max, (e_sum2 / n).sqrt(), third_max)
}

/// Spong's theorem with ±30 % belief errors: with `ρ0 ≥ ‖π/β − π0‖` (the lever error folded into
/// the parameters, module docs) the closed yaw row (prescribed tilt and speed, a 2-state ODE)
/// enters the ultimate bound `σ² ≤ (J_max/J_min) ρ_max ε / (4k)` and the heading error
/// `|e| ≤ |σ|_max / λ`, from a 0.3 rad initial error, within 3 s — and stays inside the
/// boundary layer `|w| ≤ ε` from then on.
#[test]
fn robust_with_30_percent_belief_errors_converges_into_the_boundary_layer() {
    let belief = paper();
    let pi0 = model(belief).yaw_pi().0;
    let lever_b = model(belief).yaw_lever();
    for (f, g) in [(1.3, 1.0), (0.7, 1.0), (1.3, 0.7), (0.7, 1.3)] {
        let truth = model(scaled(f, g));
        let beta = truth.yaw_lever() / lever_b;
        let pi_eff = truth.yaw_pi().0.map(|p| p / beta);
        let need = pi_eff.iter().zip(pi0).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
        let mut cfg = HeadingRobustConfig::<f64>::paper();
        cfg.bound.rho0 = cfg.bound.rho0.max(1.05 * need);
        cfg.bound.rho_max = cfg.bound.rho_max.max(cfg.bound.rho0);
        let mut c = HeadingRobust::try_new(cfg).unwrap();
        let (sigma_max, e_max, e_rms, w_max) = run_yaw_row(&mut c, &truth, cfg.lambda, 3.0);
        let yaw = truth.yaw_pi();
        let j_ratio = yaw.inertia(0.15f64.sin()) / yaw.a();
        let sigma_bound = (j_ratio * cfg.bound.rho_max * cfg.eps / (4.0 * cfg.k)).sqrt();
        std::eprintln!(
            "f = {f}, g = {g}: need rho >= {need:.4}; |sigma| <= {sigma_max:.2e} (bound {sigma_bound:.3}), \
             |e| <= {e_max:.2e} rad, rms {e_rms:.2e} rad, |w| <= {w_max:.2e} (eps {})",
            cfg.eps
        );
        assert!(w_max <= cfg.eps, "left the boundary layer: |w| = {w_max}");
        assert!(sigma_max <= sigma_bound, "{sigma_max} > {sigma_bound}");
        assert!(e_max <= sigma_bound / cfg.lambda, "{e_max}");
        assert!(c.state().rho_hat >= cfg.bound.rho0, "the bound fell below rho0");
    }
}

/// The other two laws on the same true row. The PD's computed torque is exact with an exact
/// belief (errors at the integration's level) and degrades gracefully with a 30 % error; the LQR,
/// a linear design with only the inertia feedforward, is left with the uncompensated
/// `C ψ̇` (tilt oscillating ±0.15 rad while turning at up to 1.6 rad/s) — its error is bounded,
/// not small, which is what the test checks.
#[test]
fn pd_and_lqr_track_on_the_true_row() {
    let exact = model(paper());
    let wrong = model(scaled(1.3, 0.7));
    let mut pd = HeadingPd::try_new(HeadingPdConfig::<f64>::paper()).unwrap();
    let (_, e_exact, _, _) = run_yaw_row(&mut pd, &exact, 6.0, 3.0);
    pd.reset();
    let (_, e_wrong, _, _) = run_yaw_row(&mut pd, &wrong, 6.0, 3.0);
    std::eprintln!("pd: |e| after 3 s {e_exact:.2e} rad (exact belief), {e_wrong:.2e} rad (30 % off)");
    assert!(e_exact < 1e-4 && e_wrong < 0.05, "{e_exact} {e_wrong}");
    let mut lq = HeadingLqr::try_new(HeadingLqrConfig::<f64>::paper()).unwrap();
    let (_, e_lqr, _, _) = run_yaw_row(&mut lq, &exact, 6.0, 3.0);
    std::eprintln!("lqr: |e| after 3 s {e_lqr:.2e} rad (exact belief; no Coriolis compensation)");
    assert!(e_lqr < 0.15, "{e_lqr}");
}

/// The adaptive bound (spong.rs): `ρ̂` grows while `|w| > 0`, is capped at `ρ_max`, and leaks
/// back toward `ρ0` but never below it.
#[test]
fn the_bound_grows_with_the_error_and_leaks_back_to_rho0() {
    let mut c = HeadingRobust::try_new(HeadingRobustConfig::<f64>::paper()).unwrap();
    let bound = c.config().bound;
    // Turning at 1 rad/s away from a resting reference: ψ̈_r = −λ ė ≠ 0, so w ≠ 0 (at rest on a
    // resting reference the regressor, and with it w, vanishes whatever the error).
    let turning = SpatialState { psi: 0.5, psi_dot: 1.0, ..SpatialState::default() };
    for _ in 0..2000 {
        c.control(1e-3, &turning, &HeadingSetpoint::default());
    }
    let grown = c.state().rho_hat;
    assert!(grown > bound.rho0 && grown <= bound.rho_max, "{grown}");
    for _ in 0..20_000 {
        c.control(1e-3, &SpatialState::default(), &HeadingSetpoint::default());
        assert!(c.state().rho_hat >= bound.rho0);
    }
    assert!((c.state().rho_hat - bound.rho0).abs() < 1e-3 * bound.rho0, "{}", c.state().rho_hat);
    c.reset();
    assert_eq!(c.state(), &HeadingRobustState::initial(&bound));
}

#[test]
fn invalid_settings_are_rejected_naming_the_field() {
    let pd = HeadingPdConfig { omega_n: -1.0, ..HeadingPdConfig::<f64>::paper() };
    assert_eq!(HeadingPd::try_new(pd).unwrap_err().field(), "omega_n");
    let pd = HeadingPdConfig { zeta: f64::NAN, ..HeadingPdConfig::<f64>::paper() };
    assert_eq!(HeadingPd::try_new(pd), Err(ParamError::NonFinite("zeta")));
    let lq = HeadingLqrConfig { q_psi: 0.0, ..HeadingLqrConfig::<f64>::paper() };
    assert_eq!(HeadingLqr::try_new(lq).unwrap_err().field(), "q_psi");
    let lq = HeadingLqrConfig { q_psi_dot: -1.0, ..HeadingLqrConfig::<f32>::paper() };
    assert_eq!(HeadingLqr::try_new(lq).unwrap_err().field(), "q_psi_dot");
    let mut belief = paper();
    belief.track_width = 0.0;
    let lq = HeadingLqrConfig { belief, ..HeadingLqrConfig::paper() };
    assert_eq!(HeadingLqr::try_new(lq).unwrap_err().field(), "track_width");
    let mut rb = HeadingRobustConfig::<f64>::paper();
    rb.bound.rho_max = 0.5 * rb.bound.rho0;
    assert_eq!(HeadingRobust::try_new(rb).unwrap_err().field(), "rho_max");
    let rb = HeadingRobustConfig { eps: 0.0, ..HeadingRobustConfig::<f64>::paper() };
    assert_eq!(HeadingRobust::try_new(rb).unwrap_err().field(), "eps");
    assert_eq!(HeadingLaw::paper(HeadingKind::Pd, belief).unwrap_err().field(), "track_width");
}

/// Every law through [`HeadingLaw`]: the enum returns what the law returns, reports its kind and
/// its signals, and a reset restores the value `paper` built (a second run repeats the first).
#[test]
fn heading_law_dispatches_and_resets() {
    for info in HEADING_KINDS {
        assert_eq!(HeadingKind::from_name(info.name), Some(info.kind));
        assert_eq!(info.kind.summary(), info.summary);
        let fresh = HeadingLaw::<f64>::paper(info.kind, paper()).unwrap();
        assert_eq!(fresh.kind(), info.kind);
        let mut law = fresh;
        let run = |law: &mut HeadingLaw<f64>| -> std::vec::Vec<f64> {
            let mut out = std::vec::Vec::new();
            for k in &CASES {
                let (s, sp) = case(k);
                out.push(law.control(1e-3, &s, &sp));
                let mut sig = [0.0; 5];
                law.signals(&mut sig);
                out.extend_from_slice(&sig);
            }
            out
        };
        let first = run(&mut law);
        assert!(first.iter().all(|v| v.is_finite()));
        assert_eq!(law.signal_names()[0], "psi_err");
        law.reset();
        assert_eq!(law, fresh, "{}", info.name);
        assert_eq!(run(&mut law), first);
    }
}

/// Firmware precision: every law in `f32` gives the `f64` torque to single-precision accuracy,
/// and a NaN measurement commands no torque difference.
#[test]
fn f32_laws_agree_with_f64() {
    let belief32 = SpatialParams::<f32>::paper();
    for info in HEADING_KINDS {
        let mut a = HeadingLaw::<f64>::paper(info.kind, paper()).unwrap();
        let mut b = HeadingLaw::<f32>::paper(info.kind, belief32).unwrap();
        for k in &CASES {
            let (s, sp) = case(k);
            let s32 = SpatialState::from_array(s.to_array().map(|v| v as f32));
            let sp32 = HeadingSetpoint {
                psi: sp.psi as f32,
                psi_dot: sp.psi_dot as f32,
                psi_ddot: sp.psi_ddot as f32,
            };
            let (x, y) = (a.control(1e-3, &s, &sp), b.control(1e-3, &s32, &sp32));
            assert!((x - f64::from(y)).abs() < 1e-4 * x.abs().max(1e-3), "{}: {x} vs {y}", info.name);
        }
        let nan = SpatialState { psi: f32::NAN, ..SpatialState::default() };
        assert_eq!(b.control(1e-3, &nan, &HeadingSetpoint::default()), 0.0);
    }
}
