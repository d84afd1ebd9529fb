//! The follower closed on a kinematic unicycle ([`run_unicycle`]): convergence onto each shape
//! from 0.2 m off, the speed profile in use, the heading reference's continuity and consistency.

use super::*;
use core::f64::consts::{FRAC_PI_2, PI, TAU};

fn follower(path: Path<'_, f64>, config: FollowerConfig<f64>) -> PathFollower<'_, f64> {
    PathFollower::try_new(config, path).unwrap()
}

/// What every run must show: the cross-track error after the transient below 5 mm RMS, a
/// heading reference without jumps (each sample's step within `ω_max dt`, so no 2π) and
/// consistent with its own rates to rounding, and the end reached.
fn check(name: &str, run: &Run, config: &FollowerConfig<f64>) {
    std::eprintln!(
        "{name}: cross-track after the transient rms {:.2e} m, max {:.2e} m; largest ψ_d step {:.2e} rad; \
         inconsistency {:.1e}",
        run.rms,
        run.max,
        run.max_step,
        run.inconsistency
    );
    assert!(run.rms < 5e-3, "{name}: rms {}", run.rms);
    assert!(run.max_step <= config.max_yaw_rate * 1e-3 * (1.0 + 1e-9), "{name}: step {}", run.max_step);
    assert!(run.inconsistency < 1e-12, "{name}: {}", run.inconsistency);
    assert!(run.finished, "{name}: did not finish");
}

#[test]
fn converges_onto_a_line_from_0_2_m_off() {
    let (h, len) = (0.3f64, 8.0);
    let path = Path::Line { start: [0.0, 0.0], heading: h, length: len };
    let config = FollowerConfig::paper();
    let mut f = follower(path, config);
    let start = at_rest([-0.2 * h.sin(), 0.2 * h.cos()], h);
    let run = run_unicycle(&mut f, start, 21.0, 6.0);
    check("line", &run, &config);
    // It stops at the end (the reference's lead takes out the odometer's extra distance).
    let end = path.at(len).pos;
    let miss = (run.last.px - end[0]).hypot(run.last.py - end[1]);
    std::eprintln!("line: stopped {miss:.1e} m from the end");
    assert!(miss < 2e-3 && run.last.x_dot == 0.0, "{miss}");
}

/// Two turns counter-clockwise, starting 0.2 m outside with the heading counted one turn up
/// (`ψ = χ + 2π`): the reference stays on the robot's branch, so the robot turns the path's `4π`
/// and not a turn more, and ends with `ψ − χ ≈ 2π`.
#[test]
fn converges_onto_a_circle_and_keeps_the_robots_heading_branch() {
    let path = Path::Circle { center: [0.0, 0.0], radius: 1.0, start_angle: 0.0, turns: 2.0, ccw: true };
    let config = FollowerConfig::paper();
    let mut f = follower(path, config);
    let start = at_rest([1.2, 0.0], FRAC_PI_2 + TAU);
    let run = run_unicycle(&mut f, start, 31.0, 6.0);
    check("circle", &run, &config);
    let chi_end = path.at(path.length()).heading;
    assert!((run.last.psi - chi_end - TAU).abs() < 0.05, "{} vs {}", run.last.psi, chi_end + TAU);
    assert!((run.turned - 2.0 * TAU).abs() < 0.5, "turned {}", run.turned);
}

#[test]
fn converges_onto_a_figure_eight_through_its_crossing() {
    let h = -0.7f64;
    let path = Path::FigureEight { center: [2.0, 1.0], radius: 1.0, heading: h };
    let config = FollowerConfig::paper();
    let mut f = follower(path, config);
    // 0.2 m to the right of the crossing.
    let start = at_rest([2.0 + 0.2 * h.sin(), 1.0 - 0.2 * h.cos()], h);
    let run = run_unicycle(&mut f, start, 30.0, 6.0);
    check("figure-eight", &run, &config);
}

/// A straight, then a 90° corner blended with 0.2 m at a top speed of 1 m/s: the corner's limit is
/// `min(sqrt(1.5 · 0.2), 2 · 0.2) = 0.4 m/s`; braking at 0.5 m/s² from 1 m/s takes
/// `(1 − 0.16) / (2 · 0.5) = 0.84 m`, so it starts 0.84 m before the arc. Everywhere `v ≤ 1`,
/// `|ẍ_d| ≤ 0.5`, on the arc `v ≤ 0.4`; the robot ends at rest at the last waypoint.
#[test]
fn brakes_before_a_corner_and_stops_at_the_end() {
    let points = [[0.0, 0.0], [6.0, 0.0], [6.0, 6.0]];
    let config = FollowerConfig { speed: 1.0, corner_radius: 0.2, ..FollowerConfig::paper() };
    let mut f = follower(Path::Polyline(&points), config);
    let arc_start = 6.0 - 0.2;
    let run = run_unicycle(&mut f, at_rest([0.0, 0.0], 0.0), 20.0, 0.0);
    let mut first_brake = None;
    let mut top: f64 = 0.0;
    for &(s, kappa, v, a) in &run.profile {
        top = top.max(v);
        assert!(v <= 1.0 + 1e-12 && a.abs() <= 0.5 * (1.0 + 1e-6), "s {s}: v {v}, a {a}");
        if kappa != 0.0 {
            assert!(v <= 0.4 + 1e-9, "on the arc at s {s}: v {v}");
        }
        if a < 0.0 && first_brake.is_none() {
            first_brake = Some(s);
        }
    }
    let brake = first_brake.unwrap();
    std::eprintln!(
        "corner: top speed {top}, braking from s = {brake:.4} (arc at {arc_start}); cross-track rms {:.2e}, max {:.2e}",
        run.rms,
        run.max
    );
    assert!((top - 1.0).abs() < 1e-12);
    assert!((arc_start - brake - 0.84).abs() < 2e-3, "braking starts {} m before the arc", arc_start - brake);
    let miss = (run.last.px - 6.0).hypot(run.last.py - 6.0);
    assert!(run.finished && miss < 2e-3 && run.last.x_dot == 0.0, "{miss}");
}

/// On a circle of 0.5 m at a top speed of 1.2 m/s the lateral limit binds: `sqrt(1.5 · 0.5)`.
#[test]
fn a_tight_circle_is_driven_at_its_lateral_limit() {
    let path = Path::Circle { center: [0.0, 0.0], radius: 0.5, start_angle: PI, turns: 1.5, ccw: false };
    let config = FollowerConfig { speed: 1.2, ..FollowerConfig::paper() };
    let mut f = follower(path, config);
    let run = run_unicycle(&mut f, at_rest([-0.5, 0.0], FRAC_PI_2), 12.0, 4.0);
    let top = run.profile.iter().fold(0.0f64, |m, p| m.max(p.2));
    assert!((top - 0.75f64.sqrt()).abs() < 1e-9, "{top}");
    assert!(run.rms < 5e-3, "{}", run.rms);
}

/// Firmware precision: the follower in `f32` on the unicycle (Euler, 1 kHz) converges onto a
/// circle from 0.2 m inside.
#[test]
fn f32_follower_converges_on_a_circle() {
    let path = Path::Circle { center: [0.0f32, 0.0], radius: 1.0, start_angle: 0.0, turns: 1.0, ccw: true };
    let mut f = PathFollower::try_new(FollowerConfig::<f32>::paper(), path).unwrap();
    let mut s = SpatialState { px: 0.8f32, psi: core::f32::consts::FRAC_PI_2, ..SpatialState::default() };
    let (dt, w) = (1e-3f32, 6.0f32);
    let (mut sum2, mut n) = (0.0f64, 0.0f64);
    for k in 0..15_000 {
        let out = f.follow(dt, &s);
        if k >= 6000 {
            sum2 += f64::from(out.cross_track).powi(2);
            n += 1.0;
        }
        let h = out.heading;
        let acc = h.psi_ddot + 2.0 * w * (h.psi_dot - s.psi_dot) + w * w * (h.psi - s.psi);
        let v = out.setpoint.x_dot;
        s.psi_dot += dt * acc;
        s.psi += dt * s.psi_dot;
        s.px += dt * v * s.psi.cos();
        s.py += dt * v * s.psi.sin();
        s.x += dt * v;
        s.x_dot = v;
    }
    let rms = (sum2 / n).sqrt();
    std::eprintln!("f32 circle: rms {rms:.2e} m");
    assert!(rms < 5e-3, "{rms}");
}

#[test]
fn settings_are_validated_and_a_reset_repeats_the_run() {
    let line = Path::Line { start: [0.0, 0.0], heading: 0.0, length: 2.0 };
    let bad = FollowerConfig { lookahead: 0.0, ..FollowerConfig::<f64>::paper() };
    assert_eq!(PathFollower::try_new(bad, line).unwrap_err().field(), "lookahead");
    let bad = FollowerConfig { max_accel: f64::NAN, ..FollowerConfig::<f64>::paper() };
    assert_eq!(PathFollower::try_new(bad, line).unwrap_err().field(), "max_accel");
    let bad_path = Path::Line { start: [0.0, 0.0], heading: 0.0, length: -2.0 };
    assert_eq!(PathFollower::try_new(FollowerConfig::paper(), bad_path).unwrap_err().field(), "length");

    let mut f = follower(Path::Polyline(&KINKED), FollowerConfig::paper());
    let fresh = f;
    let start = at_rest([0.1, -0.1], 0.2);
    let a = run_unicycle(&mut f, start, 3.0, 0.0);
    assert_ne!(f, fresh);
    f.reset();
    assert_eq!(f, fresh);
    let b = run_unicycle(&mut f, start, 3.0, 0.0);
    assert_eq!(a.profile, b.profile);
    assert_eq!(a.last, b.last);
}

/// A non-finite measurement holds the references (no speed, no acceleration, NaN errors) and
/// leaves the state as it was: the next good sample continues as if it had not happened.
#[test]
fn a_non_finite_measurement_holds_the_references() {
    let path = Path::Line { start: [0.0, 0.0], heading: 0.0, length: 5.0 };
    let mut f = follower(path, FollowerConfig::paper());
    let mut g = f;
    let s = SpatialState { py: 0.1, x_dot: 0.2, ..SpatialState::default() };
    let a = f.follow(1e-3, &s);
    let _ = g.follow(1e-3, &s);
    let held = g.follow(1e-3, &SpatialState { px: f64::NAN, ..s });
    assert!(held.cross_track.is_nan() && held.setpoint.x_dot == 0.0 && held.heading.psi_ddot == 0.0);
    assert_eq!(held.setpoint.x, f.state().x_ref);
    assert_eq!(f, g);
    assert_eq!(f.follow(1e-3, &s), g.follow(1e-3, &s));
    assert!(a.cross_track == 0.1);
}

/// A robot whose position loop overshoots (the balancing cascade does: it tracks `x_d` through a
/// tilt, with some lag and overshoot) passes the path's end; the reference must not follow it
/// there but stay at the end and pull it back. Here the sum channel is an underdamped position
/// loop `ẍ = ω² (x_d − x) + 2ζω (ẋ_d − ẋ)`, `ω = 2 rad/s`, `ζ = 0.3` (overshoot ≈ 37 % of each
/// step), the heading loop as in [`run_unicycle`]. Before the fix the robot stopped 4 cm past the
/// end, where its own overshoot had dragged the reference.
#[test]
fn an_overshooting_robot_is_pulled_back_to_the_end() {
    let path = Path::Line { start: [0.0, 0.0], heading: 0.0, length: 2.0 };
    let config = FollowerConfig::paper();
    let mut f = follower(path, config);
    let (dt, w, z, wh) = (1e-3, 2.0, 0.3, 6.0);
    let mut s = at_rest([0.0, 0.0], 0.0);
    let mut max_x = 0.0f64;
    for _ in 0..20_000 {
        let out = f.follow(dt, &s);
        let (sp, h) = (out.setpoint, out.heading);
        let acc = w * w * (sp.x - s.x) + 2.0 * z * w * (sp.x_dot - s.x_dot);
        let yaw = h.psi_ddot + 2.0 * wh * (h.psi_dot - s.psi_dot) + wh * wh * (h.psi - s.psi);
        s.x_dot += dt * acc;
        s.x += dt * s.x_dot;
        s.psi_dot += dt * yaw;
        s.psi += dt * s.psi_dot;
        s.px += dt * s.x_dot * s.psi.cos();
        s.py += dt * s.x_dot * s.psi.sin();
        max_x = max_x.max(s.px);
    }
    std::eprintln!("overshoot past the end {:.3} m; final X {:.5} m", max_x - 2.0, s.px);
    assert!(max_x > 2.005, "the loop should overshoot the end for this test to mean anything");
    assert!((s.px - 2.0).abs() < 2e-3, "stopped at X = {}", s.px);
}
