//! The speed profile's limits and the turn's physics against closed forms and the model.

use super::*;
use crate::path::speed::{
    SpeedLimits, lift_lateral_acceleration, quasi_steady_tilt, steady_turn_normal_forces,
};
use crate::spatial::{SpatialModel, SpatialParams};

const LIMITS: SpeedLimits<f64> =
    SpeedLimits { speed: 1.0, max_accel: 0.5, max_lateral_accel: 1.5, max_yaw_rate: 2.0 };

/// `v_lim(κ) = min(speed, sqrt(a_lat/|κ|), ω_max/|κ|)`; `braking(v, d)` with `dt = 0` is
/// `sqrt(v² + 2ad)`, and at the sampled curve's knots (`d = a dt² m(m+1)/2` to rest) it is
/// `m a dt`. Followed one sample at a time as the follower does (`v ← min(v + a dt, braking)`,
/// then `d −= v dt`) from anywhere, it loses at most `a dt` per sample, and lands on `d = 0` at
/// rest (to a curve: reaches `v_lim` before `d` runs out).
#[test]
fn curvature_limits_and_the_sampled_braking_curve() {
    assert_eq!(LIMITS.curvature_limit(0.0), 1.0);
    assert_eq!(LIMITS.curvature_limit(-0.5), 1.0);
    assert!((LIMITS.curvature_limit(1.0) - 1.0).abs() < 1e-15);
    assert!((LIMITS.curvature_limit(-5.0) - 0.4).abs() < 1e-15);
    assert!((LIMITS.curvature_limit(2.0) - 0.75f64.sqrt()).abs() < 1e-15);
    assert!((LIMITS.braking(0.3, 2.0, 0.0) - (0.09f64 + 2.0).sqrt()).abs() < 1e-15);
    let dt = 1e-3;
    let step = 0.5 * dt;
    for m in [1.0, 2.0, 7.0, 400.0] {
        let d = step * dt * m * (m + 1.0) / 2.0;
        assert!((LIMITS.braking(0.0, d, dt) - m * step).abs() < 1e-12, "{m}");
    }
    for (v_lim, d0, v0) in [(0.0f64, 1.3f64, 0.0f64), (0.0, 0.2, 2.0), (0.4, 0.9, 1.0), (0.4, 0.0123, 0.45)] {
        let (mut d, mut v) = (d0, v0.min(LIMITS.braking(v_lim, d0, dt)));
        for _ in 0..100_000 {
            let next = (v + step).min(LIMITS.braking(v_lim, d, dt));
            assert!(v - next <= step * (1.0 + 1e-9), "decelerated {} in one sample", v - next);
            v = next;
            if v <= v_lim + 1e-12 && v_lim > 0.0 {
                break;
            }
            d -= v * dt;
            assert!(d >= -1e-15, "overran by {}", -d);
            if v == 0.0 {
                break;
            }
        }
        assert!(d.abs() < 1e-12 || (v_lim > 0.0 && d >= -1e-15), "v_lim {v_lim}: d {d}, v {v}");
        assert!(v <= v_lim + 1e-12);
    }
}

/// The profile on [`KINKED`] blended (`ρ = 0.3`, arc limit `min(sqrt(1.5 · 0.3), 2 · 0.3) = 0.6`):
/// at distance `D` before the first arc it is `braking(0.6, D)` inside the braking distance, the
/// top speed outside it; on the arc `0.6`; and `braking(0, L − s)` before the end.
#[test]
fn the_profile_brakes_for_the_curve_ahead_and_for_the_end() {
    let b = Path::Polyline(&KINKED).blended(0.3);
    let len = b.length();
    let first = b.first().unwrap();
    let arc = b.next(&first).unwrap();
    let v_arc = LIMITS.curvature_limit(arc.curvature);
    assert!((v_arc - 0.6).abs() < 1e-12);
    for d in [0.05, 0.3, 0.6, 0.9] {
        let s = arc.s0 - d;
        let want = LIMITS.braking(v_arc, d, 0.0).min(1.0);
        let got = LIMITS.profile(&b, &b.seek(first, s), s, len, 0.0);
        assert!((got - want).abs() < 1e-12, "{d}: {got} vs {want}");
    }
    let mid = arc.s0 + 0.5 * arc.length;
    assert!((LIMITS.profile(&b, &arc, mid, len, 0.0) - 0.6).abs() < 1e-12);
    let s = len - 0.1;
    let got = LIMITS.profile(&b, &b.seek(first, s), s, len, 1e-3);
    assert!((got - LIMITS.braking(0.0, 0.1, 1e-3)).abs() < 1e-12);
}

/// The lateral acceleration of [`lift_lateral_acceleration`] turning left takes the left
/// (inner) wheel's normal force from the model's moment balance to zero; below it both wheels
/// are loaded. Left turn at 1 m/s: `κ = a_lift`.
#[test]
fn the_lift_acceleration_unloads_the_inner_wheel() {
    let params = SpatialParams::<f64>::paper();
    let model = SpatialModel::try_new(params).unwrap();
    let a_lift = lift_lateral_acceleration(&params);
    let [inner, outer] = steady_turn_normal_forces(&model, 1.0, a_lift);
    assert!(inner.abs() < 1e-12 && outer > 6.0, "{inner} {outer}");
    let [inner, _] = steady_turn_normal_forces(&model, 1.0, 1.5);
    assert!(inner > 0.0);
    let [_, inner_right] = steady_turn_normal_forces(&model, 1.0, -a_lift);
    assert!(inner_right.abs() < 1e-12);
}

/// The tilt of [`quasi_steady_tilt`] with the torque `τ = r (π1 a − π2 sin θ ω²)` (the first row)
/// makes the model's accelerations exactly `ẍ = a`, `θ̈ = 0` while turning at `ω`; with `a = 0` it
/// is 0 at any yaw rate (a steady turn needs no pitch).
#[test]
fn the_quasi_steady_tilt_balances_the_model() {
    let params = SpatialParams::<f64>::paper();
    let model = SpatialModel::try_new(params).unwrap();
    let pi = params.planar.pi();
    let r = params.planar.wheel_radius;
    for (a, w) in [(0.5, 0.0), (0.5, 2.0), (-1.2, 1.0), (2.0, -3.0)] {
        let th = quasi_steady_tilt(&params, a, w);
        let tau = r * (pi.pi1() * a - pi.pi2() * th.sin() * w * w);
        let s = SpatialState { theta: th, x_dot: 0.7, psi_dot: w, ..SpatialState::default() };
        let [xdd, tdd, _] = model.accelerations(&s, model.torque_force(tau / 2.0, tau / 2.0));
        assert!((xdd - a).abs() < 1e-12 && tdd.abs() < 1e-12, "a {a}, w {w}: θ {th}, {xdd} {tdd}");
    }
    assert_eq!(quasi_steady_tilt(&params, 0.0, 2.5), 0.0);
    assert!(quasi_steady_tilt(&params, 0.5, 2.0) < quasi_steady_tilt(&params, 0.5, 0.0));
}
