//! Shapes and projection against their closed forms.

use super::*;
use crate::ParamError;
use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, SQRT_2, TAU};

fn close(a: [f64; 2], b: [f64; 2], tol: f64) -> bool {
    (a[0] - b[0]).abs() <= tol && (a[1] - b[1]).abs() <= tol
}

/// A line: `start + s (cos h, sin h)`, heading `h`, curvature 0, clamped beyond its ends.
#[test]
fn a_line_is_start_plus_s_along_its_heading() {
    let line = shapes()[0];
    assert_eq!(line.length(), 3.0);
    for s in [0.0, 1.2, 3.0] {
        let p = line.at(s);
        assert!(close(p.pos, [1.0 + s * 0.5f64.cos(), 2.0 + s * 0.5f64.sin()], 1e-15), "{p:?}");
        assert_eq!((p.heading, p.curvature, p.s), (0.5, 0.0, s));
    }
    assert_eq!(line.at(-1.0).pos, [1.0, 2.0]);
    assert_eq!(line.at(9.0), line.at(3.0));
}

/// A circle: at arc length `s` the polar angle is `a0 ± s/R`, the heading that angle `± π/2`
/// (unwrapped past 2π over two turns), the curvature `±1/R`; length `2π R turns`.
#[test]
fn a_circle_runs_its_turns_with_an_unwrapped_heading() {
    for (path, sign) in [(shapes()[1], 1.0), (shapes()[2], -1.0)] {
        let Path::Circle { center, radius, start_angle, turns, .. } = path else { unreachable!() };
        assert!((path.length() - TAU * radius * turns).abs() < 1e-12);
        for f in [0.0, 0.1, 0.37, 0.5, 0.99, 1.0] {
            let s = f * path.length();
            let p = path.at(s);
            let phi = start_angle + sign * s / radius;
            let want = [center[0] + radius * phi.cos(), center[1] + radius * phi.sin()];
            assert!(close(p.pos, want, 1e-12), "{p:?} vs {want:?}");
            assert!((p.heading - (phi + sign * FRAC_PI_2)).abs() < 1e-12);
            assert_eq!(p.curvature, sign / radius);
        }
    }
    let two_turns = shapes()[1];
    assert!((two_turns.at(two_turns.length()).heading - two_turns.at(0.0).heading - 2.0 * TAU).abs() < 1e-12);
}

/// A figure-eight of radius `R` at `c` along `h`: both lobes pass through `c` (at `s = 0, 2πR,
/// 4πR`), the first's far point is `c + 2R n` (`n` the left normal), the second's `c − 2R n`; the
/// heading comes back to `h + 2π` after the first lobe and to `h` after the second; curvature
/// `+1/R` then `−1/R`; length `4πR`.
#[test]
fn a_figure_eight_is_two_tangent_circles() {
    let eight = shapes()[3];
    let Path::FigureEight { center, radius: r, heading: h } = eight else { unreachable!() };
    let n = [-h.sin(), h.cos()];
    assert!((eight.length() - 4.0 * PI * r).abs() < 1e-12);
    for s in [0.0, TAU * r, 2.0 * TAU * r] {
        assert!(close(eight.at(s).pos, center, 1e-12), "{:?} at {s}", eight.at(s));
    }
    let far = |k: f64| [center[0] + k * 2.0 * r * n[0], center[1] + k * 2.0 * r * n[1]];
    assert!(close(eight.at(PI * r).pos, far(1.0), 1e-12));
    assert!(close(eight.at(3.0 * PI * r).pos, far(-1.0), 1e-12));
    assert!((eight.at(TAU * r).heading - (h + TAU)).abs() < 1e-12);
    assert!((eight.at(2.0 * TAU * r).heading - h).abs() < 1e-12);
    assert_eq!(eight.at(PI * r).curvature, 1.0 / r);
    assert_eq!(eight.at(3.0 * PI * r).curvature, -1.0 / r);
}

/// [`KINKED`] as drawn: length `2 + 2 + √2`, the corners where they are. Blended with `ρ = 0.3`:
/// each corner of turn `α` loses `2 ρ tan(|α|/2)` of line and gains an arc of `ρ |α|`; the first
/// arc's midpoint is `(2 − ρ, ρ) + ρ (cos, sin)(−π/4)`; curvatures `+1/ρ`, `−1/ρ`.
#[test]
fn a_polyline_as_drawn_and_blended() {
    let path = Path::Polyline(&KINKED);
    assert!((path.length() - (4.0 + SQRT_2)).abs() < 1e-12);
    assert!(close(path.at(2.0).pos, [2.0, 0.0], 1e-15));
    let p = path.at(3.0);
    assert!(close(p.pos, [2.0, 1.0], 1e-15) && (p.heading - FRAC_PI_2).abs() < 1e-15);
    assert!((path.at(path.length()).heading - FRAC_PI_4).abs() < 1e-15);

    let rho = 0.3;
    let b = path.blended(rho);
    let (t1, t2) = (rho, rho * (PI / 8.0).tan());
    let want = (2.0 - t1) + rho * FRAC_PI_2 + (2.0 - t1 - t2) + rho * FRAC_PI_4 + (SQRT_2 - t2);
    assert!((b.length() - want).abs() < 1e-12, "{} vs {want}", b.length());
    let mid = b.at(2.0 - t1 + rho * FRAC_PI_4);
    let c = [2.0 - rho + rho * (-FRAC_PI_4).cos(), rho + rho * (-FRAC_PI_4).sin()];
    assert!(close(mid.pos, c, 1e-12), "{mid:?} vs {c:?}");
    assert!((mid.curvature - 1.0 / rho).abs() < 1e-12 && (mid.heading - FRAC_PI_4).abs() < 1e-12);
    let second = b.at(2.0 - t1 + rho * FRAC_PI_2 + 2.0 - t1 - t2 + 0.01);
    assert!((second.curvature + 1.0 / rho).abs() < 1e-12);
    assert!(close(b.at(b.length()).pos, [3.0, 3.0], 1e-12));
    // Segments too short for the radius: the tangent length is capped at half the shorter one.
    let short = [[0.0f64, 0.0], [0.2, 0.0], [0.2, 5.0]];
    let p = Path::Polyline(&short).blended(0.3).at(0.15);
    assert!((p.curvature - 10.0).abs() < 1e-9, "{p:?}");
}

/// Every shape, blended or not, is G1: neighbouring samples `h` apart are a chord `≤ h` apart and
/// at least `2R sin(h/2R)` (the chord of the tightest arc), headings `≤ max|κ| h` apart; and
/// walking to a point from either end of the path gives the same point.
#[test]
fn every_shape_is_continuous_in_position_and_heading() {
    for path in shapes() {
        for b in [path.blended(0.0), path.blended(0.3)] {
            let len = b.length();
            let h = 1e-3;
            let kmax: f64 = 1.0 / 0.3;
            let min_chord = 2.0 / kmax * (h * kmax / 2.0).sin();
            let first = b.first().unwrap();
            let mut last = first;
            while let Some(n) = b.next(&last) {
                last = n;
            }
            let mut prev = b.at(0.0);
            let mut s = h;
            while s <= len {
                let p = b.at(s);
                let d = (p.pos[0] - prev.pos[0]).hypot(p.pos[1] - prev.pos[1]);
                assert!(d <= h * (1.0 + 1e-9), "{path:?} at {s}: {d}");
                // A sharp corner (a polyline as drawn) is where the chord may be shorter and the
                // heading jump; blended, it is an arc like any other.
                let sharp = b.corner_radius == 0.0 && matches!(path, Path::Polyline(_));
                if !sharp {
                    assert!(d >= min_chord * (1.0 - 1e-9), "{path:?} at {s}: {d}");
                    assert!((p.heading - prev.heading).abs() <= kmax * h + 1e-12, "{path:?} at {s}");
                }
                let back = b.seek(last, s);
                assert!(close(back.point(s - back.s0).pos, p.pos, 1e-12), "{path:?}: walks disagree at {s}");
                prev = p;
                s += h;
            }
        }
    }
}

/// Points placed at known offsets along the normal come back with their arc length and signed
/// offset (left positive): on a line, on both circles (outside a counter-clockwise circle is
/// right, outside a clockwise one left), in the second turn of a two-turn circle when the hint is
/// there, and beyond a line's start (arc length 0, the offset from the start's tangent).
#[test]
fn projections_recover_arc_length_and_offset() {
    for path in shapes() {
        let len = path.length();
        for f in [0.05, 0.3, 0.62, 0.9] {
            let s = f * len;
            let p = path.at(s);
            for d in [0.25, -0.15] {
                let q = [p.pos[0] - d * p.heading.sin(), p.pos[1] + d * p.heading.cos()];
                let proj = path.project(q, s + 0.05, 0.2);
                assert!((proj.s - s).abs() < 1e-9 * len, "{path:?}: s {} vs {s}", proj.s);
                assert!((proj.cross_track - d).abs() < 1e-12, "{path:?}: e {} vs {d}", proj.cross_track);
                assert_eq!(proj.heading, proj.point.heading);
            }
        }
    }
    let line = shapes()[0];
    let (c, sn) = (0.5f64.cos(), 0.5f64.sin());
    let before = line.project([1.0 - c - 0.2 * sn, 2.0 - sn + 0.2 * c], 0.0, 1.0);
    assert!(before.s == 0.0 && (before.cross_track - 0.2).abs() < 1e-12, "{before:?}");
}

/// The window keeps the projection local: on a figure-eight at its crossing the start (`s ≈ 0`),
/// the middle (`2πR`) and the end (`4πR`) are all at the centre, and the hint decides; on a
/// two-turn circle the turn of the hint is kept.
#[test]
fn the_window_keeps_the_projection_on_the_hinted_lap() {
    let eight = shapes()[3];
    let Path::FigureEight { center, radius: r, .. } = eight else { unreachable!() };
    let p = [center[0] + 0.01, center[1] - 0.02];
    for hint in [0.02, TAU * r - 0.03, TAU * r + 0.03, 2.0 * TAU * r - 0.02] {
        let proj = eight.project(p, hint, 0.3);
        assert!((proj.s - hint).abs() < 0.1, "hint {hint}: projected to {}", proj.s);
    }
    let circle = shapes()[1];
    let p = circle.at(1.0);
    let late = circle.project(p.pos, 1.0 + TAU * 1.5, 0.5);
    assert!((late.s - (1.0 + TAU * 1.5)).abs() < 1e-9, "{late:?}");
}

#[test]
fn shapes_are_validated_naming_the_field() {
    for p in shapes() {
        assert_eq!(p.validate(), Ok(()));
    }
    let bad = |p: Path<'_, f64>| p.validate().unwrap_err().field();
    assert_eq!(bad(Path::Line { start: [0.0, 0.0], heading: 0.0, length: 0.0 }), "length");
    assert_eq!(
        Path::Line { start: [f64::NAN, 0.0], heading: 0.0, length: 1.0 }.validate(),
        Err(ParamError::NonFinite("start"))
    );
    assert_eq!(
        bad(Path::Circle { center: [0.0, 0.0], radius: -1.0, start_angle: 0.0, turns: 1.0, ccw: true }),
        "radius"
    );
    assert_eq!(
        bad(Path::Circle { center: [0.0, 0.0], radius: 1.0, start_angle: 0.0, turns: 0.0, ccw: true }),
        "turns"
    );
    assert_eq!(bad(Path::FigureEight { center: [0.0, 0.0], radius: 0.0, heading: 0.0 }), "radius");
    assert_eq!(bad(Path::Polyline(&[[0.0, 0.0]])), "point_count");
    assert_eq!(bad(Path::Polyline(&[[0.0, 0.0], [0.0, 0.0], [1.0, 0.0]])), "segment_length");
    assert_eq!(bad(Path::Polyline(&[[0.0, 0.0], [1.0, 0.0], [0.5, 0.0]])), "corner_turn");
    assert_eq!(bad(Path::Polyline(&[[0.0, 0.0], [1.0, f64::INFINITY]])), "points");
}
