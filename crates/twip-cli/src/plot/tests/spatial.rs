//! The spatial run's pictures on a synthetic run: a robot once round a circle of radius 1 m
//! following a circular path, its left wheel lifting for a while. The top view (one scale on both
//! axes, the lift marked), the turning figure (its panels and the lift), the animation's top view
//! and the internals figure leaving the spatial columns alone.

use super::*;
use twip_sim::spatial::{PATH_COLUMNS, SPATIAL_COLUMNS, WheelLift};

/// When the left wheel starts to lift, and how long it stays up.
const LIFT_AT: f64 = 2.5;
const LIFT_FOR: f64 = 0.4;
/// Duration of the lap \[s\].
const LAP: f64 = 8.0;

/// A lap round the circle of radius `1 + wobble` about `(0, 1)` counter-clockwise from the
/// origin, sampled every 10 ms, with the path (radius 1) and a controller signal after it.
pub(crate) fn circle(wobble: f64) -> Trajectory {
    let mut cols: Vec<String> = stack::BASE_COLUMNS.iter().map(|s| s.to_string()).collect();
    cols.extend(SPATIAL_COLUMNS.iter().chain(&PATH_COLUMNS).map(|s| s.to_string()));
    cols.push("sigma".into());
    let mut tr = Trajectory::new(cols);
    let w = 2.0 * std::f64::consts::PI / LAP;
    for k in 0..=800 {
        let t = k as f64 * 0.01;
        let a = w * t;
        let r = 1.0 + wobble * (3.0 * a).sin();
        let (x, y) = (r * a.sin(), 1.0 - r * a.cos());
        let up = (LIFT_AT..LIFT_AT + LIFT_FOR).contains(&t);
        let n_left = if up { -0.8 } else { 4.0 + (t - LIFT_AT).abs() };
        let tau = 0.05 * (2.0 * t).sin();
        tr.push(&[
            t,
            w * t,
            0.02 * (3.0 * t).sin(),
            w,
            0.06 * (3.0 * t).cos(),
            2.0 * tau,
            w * t,
            0.0,
            // X, Y, psi, psi_dot, tau_left, tau_right, psi_ref, psi_dot_ref, N_left, N_right
            x,
            y,
            a,
            w,
            tau - 0.01,
            tau + 0.01,
            a + 0.01,
            w,
            n_left,
            14.0 - n_left,
            // X_ref, Y_ref, cross_track, heading_error, sigma
            a.sin(),
            1.0 - a.cos(),
            1.0 - r,
            0.01 * (2.0 * t).cos(),
            0.1 * t.sin(),
        ]);
    }
    tr
}

fn lift() -> WheelLift {
    WheelLift { t: LIFT_AT, wheel: "left" }
}

/// The points of every `<polyline>` drawn in `stroke` (`#rrggbb`) in an SVG.
fn polylines(svg: &str, stroke: &str) -> Vec<Vec<(f64, f64)>> {
    svg.split("<polyline")
        .skip(1)
        .filter(|el| el.split("/>").next().is_some_and(|e| e.contains(&format!("stroke=\"{stroke}\""))))
        .map(|el| {
            let pts = el.split("points=\"").nth(1).and_then(|p| p.split('"').next()).unwrap_or("");
            pts.split_whitespace()
                .filter_map(|xy| {
                    let (x, y) = xy.split_once(',')?;
                    Some((x.parse().ok()?, y.parse().ok()?))
                })
                .collect()
        })
        .collect()
}

#[test]
fn top_view_of_a_circle_has_one_scale_on_both_axes() {
    let fig = top_view(&circle(0.0), &meta(), Some(0.16), Some(&lift())).unwrap().unwrap();
    check(&fig, 0.01);
    let svg = String::from_utf8(fig.render(Format::Svg).unwrap()).unwrap();
    assert!(svg.contains("X [m]") && svg.contains("Y [m]"), "axis titles");
    assert!(svg.contains("left wheel lifts at t = 2.5 s"), "the lift's label");
    for words in [
        "path (reference)",
        "axle midpoint",
        "robot every 0.5 s",
        "robot at the end",
        "start",
        "heading ψ 0° at the start, 360° at the end",
        "top view · ",
    ] {
        assert!(svg.contains(words), "{words}");
    }
    // The track (the palette's first colour; the legend's swatch has two points) is a circle: as
    // wide as high in pixels.
    let track: Vec<(f64, f64)> =
        polylines(&svg, "#0072B2").into_iter().filter(|l| l.len() > 2).flatten().collect();
    assert!(track.len() > 20, "{} points", track.len());
    let b = top_view::extent(&track);
    let (w, h) = (b[1] - b[0], b[3] - b[2]);
    assert!(w > 200.0, "the circle is {w} px wide");
    assert!((w - h).abs() <= 1.0, "{w} px wide but {h} px high");
    // The lift's cross is red, inside the plot.
    let (rgb, areas) = fig.render_rgb().unwrap();
    let plot = areas.plots[0];
    let (fw, _) = fig.size();
    let red = (plot[1]..plot[3])
        .flat_map(|y| (plot[0]..plot[2]).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let i = ((y as u32 * fw + x as u32) * 3) as usize;
            rgb[i..i + 3] == [200, 30, 30]
        })
        .count();
    assert!(red > 30, "{red} red pixels");
}

#[test]
fn equal_ranges_share_one_scale_and_keep_the_margin() {
    // A wide extent on a square area: x sets the scale, y gets the extra range.
    let ((x0, x1), (y0, y1), s) = top_view::equal_ranges([0.0, 10.0, -1.0, 1.0], (500.0, 500.0), 20.0);
    assert!((s - 46.0).abs() < 1e-9, "{s}");
    assert!(((x1 - x0) * s - 500.0).abs() < 1e-9 && ((y1 - y0) * s - 500.0).abs() < 1e-9);
    assert!((x0 + x1).abs() / 2.0 - 5.0 < 1e-9 && (y0 + y1).abs() < 1e-9);
    assert!((0.0 - x0) * s >= 20.0 - 1e-9 && (x1 - 10.0) * s >= 20.0 - 1e-9);
    // A point, or nothing at all, still gives a usable window.
    let (_, _, s) = top_view::equal_ranges([2.0, 2.0, 3.0, 3.0], (400.0, 300.0), 10.0);
    assert!(s.is_finite() && s > 0.0);
    let (_, _, s) = top_view::equal_ranges(top_view::extent(&[]), (400.0, 300.0), 10.0);
    assert!(s.is_finite() && s > 0.0);
}

#[test]
fn top_view_without_track_width_path_or_lift() {
    let mut tr = Trajectory::new(circle(0.05).columns()[..8 + SPATIAL_COLUMNS.len()].to_vec());
    for r in circle(0.05).rows() {
        tr.push(&r[..8 + SPATIAL_COLUMNS.len()]);
    }
    let fig = top_view(&tr, &meta(), None, None).unwrap().unwrap();
    check(&fig, 0.01);
    let svg = String::from_utf8(fig.render(Format::Svg).unwrap()).unwrap();
    assert!(svg.contains("robot not to scale"));
    assert!(!svg.contains("path (reference)") && !svg.contains("wheel lifts"));
    // A tiny robot on a large track is drawn larger than scale, and the key says so.
    let svg = String::from_utf8(
        top_view(&circle(0.0), &meta(), Some(0.001), None).unwrap().unwrap().render(Format::Svg).unwrap(),
    )
    .unwrap();
    assert!(svg.contains("larger than scale (track width 0.001 m)"), "zoom note");
    // Planar runs have no top view and no turning figure.
    assert!(top_view(&synthetic(100, &[]), &meta(), Some(0.16), None).unwrap().is_none());
    assert!(turning(&synthetic(100, &[]), &meta(), None).unwrap().is_none());
}

#[test]
fn turning_figure_panels_and_lift() {
    let tr = circle(0.02);
    let fig = turning(&tr, &meta(), Some(&lift())).unwrap().unwrap();
    let (_, areas) = fig.render_rgb().unwrap();
    // cross-track, heading error, ψ, dψ/dt, τ, N.
    assert_eq!(areas.plots.len(), 6);
    check(&fig, 0.02);
    let panels = fig.panels();
    let labels: Vec<Vec<String>> =
        panels.iter().map(|(_, k)| k.entries.iter().map(|e| e.label.clone()).collect()).collect();
    assert_eq!(labels[2], ["ψ", "ψ_ref"]);
    assert_eq!(labels[3], ["dψ/dt", "dψ/dt_ref"]);
    assert_eq!(labels[4], ["τ_L left", "τ_R right"]);
    assert_eq!(labels[5][..2], ["N_L left", "N_R right"]);
    // The zero line of the normal forces is in range and drawn heavy.
    let (range, key) = &panels[5];
    assert!(range.0 < 0.0 && range.1 > 0.0);
    assert!(key.entries[2].width >= 2 && key.entries[2].label.starts_with("0"));
    assert!(key.notes[0].starts_with("left wheel lifts at t = 2.5 s"), "{:?}", key.notes);
    // Cross-track error in centimetres: the 2 cm wobble spans about ±2.
    let (ct, _) = panels[0];
    assert!(ct.0 < -1.9 && ct.0 > -2.5 && ct.1 > 1.9 && ct.1 < 2.5, "{ct:?}");
    let svg = String::from_utf8(fig.render(Format::Svg).unwrap()).unwrap();
    for words in ["cross-track error [cm]", "heading error [deg]", "ψ [rad]", "N [N]", "turning · "] {
        assert!(svg.contains(words), "{words}");
    }
    // The lift is shaded: one span, from the first negative sample to the first one after.
    let col = |c: &str| tr.column(c).unwrap();
    let spans = turning::lift_spans(&col("t"), &col(SPATIAL_COLUMNS[8]), &col(SPATIAL_COLUMNS[9]));
    assert_eq!(spans.len(), 1);
    assert!((spans[0].0 - LIFT_AT).abs() < 1e-9 && (spans[0].1 - (LIFT_AT + LIFT_FOR)).abs() < 0.011);
    // Without a path: no path panels.
    let mut no_path = Trajectory::new(tr.columns()[..8 + SPATIAL_COLUMNS.len()].to_vec());
    for r in tr.rows() {
        no_path.push(&r[..8 + SPATIAL_COLUMNS.len()]);
    }
    let fig = turning(&no_path, &meta(), None).unwrap().unwrap();
    assert_eq!(fig.panels().len(), 4);
}

#[test]
fn internals_leave_the_spatial_columns_to_the_turning_figures() {
    let fig = internals(&circle(0.0), &meta()).unwrap().unwrap();
    // sigma alone (theta_ref is zero): none of X, Y, psi, ..., heading_error.
    assert_eq!(fig.panels().len(), 1);
}

#[test]
fn spatial_animation_has_a_top_view_beside_the_side_view() {
    let tr = circle(0.02);
    let col = |c: &str| tr.column(c).unwrap();
    let mut a = robot::Animation::new(col("t"), col("x"), col("theta"));
    a.max_frames = 12;
    a.size = (760, 300);
    a.top = Some(Track {
        x: col(SPATIAL_COLUMNS[0]),
        y: col(SPATIAL_COLUMNS[1]),
        psi: col(SPATIAL_COLUMNS[2]),
        path: Some((col(PATH_COLUMNS[0]), col(PATH_COLUMNS[1]))),
        track_width: Some(0.16),
        lift: Some(lift()),
    });
    let g = robot::gif(&a).unwrap();
    assert_eq!(g, robot::gif(&a).unwrap(), "deterministic");
    assert_eq!((u16::from_le_bytes([g[6], g[7]]), u16::from_le_bytes([g[8], g[9]])), (760, 300));
    // The last frame: the right square holds the whole track (blue) and the lift's cross (red).
    let mut dec = ::gif::DecodeOptions::new();
    dec.set_color_output(::gif::ColorOutput::RGBA);
    let mut r = dec.read_info(&g[..]).unwrap();
    let mut screen = vec![255u8; 760 * 300 * 4];
    while let Some(f) = r.read_next_frame().unwrap() {
        let (l, t, w) = (f.left as usize, f.top as usize, f.width as usize);
        for (k, px) in f.buffer.chunks_exact(4).enumerate() {
            if px[3] > 0 {
                let i = ((t + k / w) * 760 + l + k % w) * 4;
                screen[i..i + 4].copy_from_slice(px);
            }
        }
    }
    let count = |c: [u8; 3], x0: usize, x1: usize| {
        (0..300)
            .flat_map(|y| (x0..x1).map(move |x| (y * 760 + x) * 4))
            .filter(|&i| screen[i..i + 3] == c)
            .count()
    };
    let p = draw::PALETTE[0];
    let blue = [p.0, p.1, p.2];
    assert!(count(blue, 460, 760) > 300, "the track in the top view");
    assert!(count([200, 30, 30], 460, 760) > 20, "the lift's cross and label");
    // Too narrow a frame for both views is an error, not a squeezed picture.
    a.size = (400, 300);
    assert!(robot::gif(&a).is_err());
}
