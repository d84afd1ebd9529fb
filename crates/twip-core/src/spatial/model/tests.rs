use super::*;
use crate::State;
use crate::integrate::rk4_step;

fn model() -> SpatialModel<f64> {
    SpatialModel::try_new(SpatialParams::paper()).unwrap()
}

fn state(theta: f64, x_dot: f64, theta_dot: f64, psi_dot: f64) -> SpatialState<f64> {
    SpatialState { px: 0.4, py: -0.2, psi: 0.7, x: 1.1, theta, x_dot, theta_dot, psi_dot }
}

#[test]
fn equal_torques_without_a_yaw_rate_are_the_planar_model_bit_for_bit() {
    let m = model();
    for (theta, x_dot, theta_dot, tau) in
        [(0.3, 0.7, -0.4, 0.05), (-1.2, -2.0, 3.0, -0.3), (0.0, 0.0, 0.0, 0.0)]
    {
        let s = state(theta, x_dot, theta_dot, 0.0);
        let [xdd, tdd, pdd] = m.accelerations(&s, m.torque_force(tau / 2.0, tau / 2.0));
        let [pxdd, ptdd] = m.planar().accelerations(&s.planar(), m.planar().torque_force(tau));
        assert_eq!((xdd.to_bits(), tdd.to_bits()), (pxdd.to_bits(), ptdd.to_bits()));
        assert_eq!(pdd, 0.0);
    }
}

#[test]
fn a_larger_right_torque_turns_counter_clockwise() {
    let m = model();
    let d = m.derivative(&SpatialState::default(), 0.01, 0.03);
    assert!(d.psi_dot > 0.0);
    let d = m.derivative(&SpatialState::default(), 0.03, 0.01);
    assert!(d.psi_dot < 0.0);
}

/// The accelerations substituted back into the equations of docs/TURNING.md (written out here
/// term by term from the physical parameters, not from `YawPi`) leave no residual.
#[test]
fn accelerations_solve_the_equations_of_motion() {
    let m = model();
    let p = m.params();
    let q = &p.planar;
    let (mw, jw, mp, jp, l, r, g) = (
        q.wheel_mass,
        q.wheel_inertia,
        q.body_mass,
        q.body_inertia,
        q.com_distance,
        q.wheel_radius,
        q.gravity,
    );
    let (d, i1, i3, jd) = (p.track_width, p.body_roll_inertia, p.body_yaw_inertia, p.wheel_diametral_inertia);
    let s = state(0.3, 0.7, -0.4, 1.3);
    let (tl, tr) = (0.05, -0.02);
    let [xdd, tdd, pdd] = m.accelerations(&s, m.torque_force(tl, tr));
    let (sn, cs) = s.theta.sin_cos();
    let pi1 = mw + mp + jw / (r * r);
    let j = (mw + jw / (r * r)) * d * d / 4.0 + jd + i3 * cs * cs + (i1 + mp * l * l) * sn * sn;
    let kk = mp * l * l + i1 - i3;
    let e1 = pi1 * xdd + mp * l * cs * tdd
        - mp * l * sn * (s.theta_dot.powi(2) + s.psi_dot.powi(2))
        - (tl + tr) / r;
    let e2 = mp * l * cs * xdd + (jp + mp * l * l) * tdd - mp * g * l * sn - kk * sn * cs * s.psi_dot.powi(2)
        + (tl + tr);
    let e3 = j * pdd + 2.0 * kk * sn * cs * s.theta_dot * s.psi_dot + mp * l * sn * s.x_dot * s.psi_dot
        - d / (2.0 * r) * (tr - tl);
    assert!(e1.abs() < 1e-12 && e2.abs() < 1e-12 && e3.abs() < 1e-12, "{e1} {e2} {e3}");
}

/// Power balance: the motors' power `tau_l (phi_l' - theta') + tau_r (phi_r' - theta')` with the
/// wheel spins `phi' = (x_dot ∓ d/2 psi_dot) / r` is the rate of change of the energy.
#[test]
fn the_energy_changes_by_the_motors_power() {
    let m = model();
    let (r, d) = (m.params().planar.wheel_radius, m.params().track_width);
    let s = state(0.3, 0.7, -0.4, 1.3);
    let (tl, tr) = (0.05, -0.02);
    let ds = m.derivative(&s, tl, tr);
    let h = 1e-6;
    let e_dot = (m.energy(&(s + ds * h)) - m.energy(&(s - ds * h))) / (2.0 * h);
    let phi_l = (s.x_dot - d / 2.0 * s.psi_dot) / r;
    let phi_r = (s.x_dot + d / 2.0 * s.psi_dot) / r;
    let power = tl * (phi_l - s.theta_dot) + tr * (phi_r - s.theta_dot);
    assert!((e_dot - power).abs() < 1e-8, "{e_dot} {power}");
}

#[test]
fn the_unforced_model_conserves_energy() {
    let m = model();
    let sys = |_t: f64, s: &SpatialState<f64>| m.derivative(s, 0.0, 0.0);
    let mut s = SpatialState { theta: 0.1, x_dot: 0.2, psi_dot: 3.0, ..SpatialState::default() };
    let e0 = m.energy(&s);
    let h = 1e-4;
    for i in 0..15_000 {
        s = rk4_step(&sys, f64::from(i) * h, &s, h);
    }
    let drift = ((m.energy(&s) - e0) / e0).abs();
    assert!(drift < 1e-9, "relative energy drift {drift:e}");
}

/// Spong's theorem on the yaw row: with `u = Y pi - K sigma` the model's own yaw acceleration gives
/// `d/dt (½ J sigma²) = -K sigma²` (computed with `J_dot = 2 k s c theta_dot` and the model's
/// `psi_ddot`), for any tilt, speeds and reference.
#[test]
fn the_yaw_regressor_makes_spongs_lyapunov_function_decrease_exactly() {
    let m = model();
    let yaw = *m.yaw_pi();
    for (theta, x_dot, theta_dot, psi_dot, wr, ar) in
        [(0.3, 0.7, -0.4, 1.3, 0.2, -1.0), (-0.9, -1.5, 2.0, -3.0, 1.0, 4.0), (0.05, 0.0, 0.1, 0.0, 0.5, 0.0)]
    {
        let s = state(theta, x_dot, theta_dot, psi_dot);
        let y = SpatialModel::yaw_regressor(&s, wr, ar);
        let sigma = psi_dot - wr;
        let gain = 2.5;
        let u = y.iter().zip(yaw.0).map(|(a, b)| a * b).sum::<f64>() - gain * sigma;
        let [_, tdd, pdd] = m.accelerations(&s, [0.0, 0.0, u]);
        let _ = tdd;
        let (sn, cs) = theta.sin_cos();
        let j = yaw.inertia(sn);
        let j_dot = 2.0 * yaw.k() * sn * cs * theta_dot;
        let v_dot = j * sigma * (pdd - ar) + 0.5 * j_dot * sigma * sigma;
        assert!((v_dot + gain * sigma * sigma).abs() < 1e-12, "{v_dot} {}", -gain * sigma * sigma);
    }
}

/// The analytic linearization against central differences of the nonlinear model.
#[test]
fn the_linearization_matches_finite_differences() {
    let m = model();
    for (v0, w0) in [(0.0, 0.0), (0.5, 1.0), (-1.0, 2.5)] {
        let lin = linearize_spatial(&m, v0, w0);
        let at = |z: [f64; 6], u: [f64; 2]| {
            let s = SpatialState {
                px: 0.0,
                py: 0.0,
                psi: z[2],
                x: z[0],
                theta: z[1],
                x_dot: z[3],
                theta_dot: z[4],
                psi_dot: z[5],
            };
            let d = m.derivative(&s, u[0], u[1]);
            [d.x, d.theta, d.psi, d.x_dot, d.theta_dot, d.psi_dot]
        };
        let z0 = [0.0, 0.0, 0.0, v0, 0.0, w0];
        let h = 1e-6;
        for j in 0..6 {
            let (mut zp, mut zm) = (z0, z0);
            zp[j] += h;
            zm[j] -= h;
            let (fp, fm) = (at(zp, [0.0; 2]), at(zm, [0.0; 2]));
            for i in 0..6 {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                assert!(
                    (fd - lin.a[i][j]).abs() < 1e-6,
                    "A[{i}][{j}] {fd} vs {} at v0={v0} w0={w0}",
                    lin.a[i][j]
                );
            }
        }
        for j in 0..2 {
            let (mut up, mut um) = ([0.0; 2], [0.0; 2]);
            up[j] = h;
            um[j] = -h;
            let (fp, fm) = (at(z0, up), at(z0, um));
            for i in 0..6 {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                assert!((fd - lin.b[i][j]).abs() < 1e-5, "B[{i}][{j}] {fd} vs {}", lin.b[i][j]);
            }
        }
    }
}

#[test]
fn at_rest_the_linearization_is_the_planar_one_plus_a_decoupled_yaw_block() {
    let m = model();
    let lin = linearize_spatial(&m, 0.0, 0.0);
    let planar = crate::linearize(m.planar());
    // Reduced order [x, theta, psi, x_dot, theta_dot, psi_dot] vs planar [x, theta, x_dot, theta_dot].
    let map = [0, 1, 3, 4];
    for (pi, &si) in map.iter().enumerate() {
        for (pj, &sj) in map.iter().enumerate() {
            assert!((lin.a[si][sj] - planar.a[pi][pj]).abs() < 1e-12);
        }
        // A unit torque on either wheel is a unit of the planar total torque.
        for col in lin.b[si] {
            assert!((col - planar.b[pi]).abs() < 1e-12 * planar.b[pi].abs().max(1.0));
        }
    }
    assert_eq!(lin.a[5][1], 0.0);
}

#[test]
fn standing_still_each_wheel_carries_half_the_weight() {
    let m = model();
    let q = m.params().planar;
    let [nl, nr] = m.normal_forces(&SpatialState::default(), [0.0; 3]);
    let half = (q.wheel_mass + q.body_mass) * q.gravity / 2.0;
    assert!((nl - half).abs() < 1e-12 && (nr - half).abs() < 1e-12);
}

#[test]
fn a_left_turn_loads_the_right_wheel() {
    let m = model();
    let s = SpatialState { x_dot: 1.0, psi_dot: 2.0, ..SpatialState::default() };
    let [nl, nr] = m.normal_forces(&s, [0.0; 3]);
    assert!(nr > nl, "{nl} {nr}");
}

#[test]
fn from_planar_round_trips() {
    let p = State::new(1.0, 0.1, 0.2, -0.3);
    assert_eq!(SpatialState::from_planar(&p).planar(), p);
}

#[test]
fn f32_agrees_with_f64() {
    let m32 = SpatialModel::try_new(SpatialParams::<f32>::paper()).unwrap();
    let m64 = model();
    let s = state(0.3, 0.7, -0.4, 1.3);
    let s32 = SpatialState::from_array(s.to_array().map(|v| v as f32));
    let a = m64.derivative(&s, 0.05, -0.02).to_array();
    let b = m32.derivative(&s32, 0.05, -0.02).to_array();
    for (x, y) in a.iter().zip(b) {
        assert!((x - f64::from(y)).abs() < 1e-4 * x.abs().max(1.0), "{x} {y}");
    }
}
