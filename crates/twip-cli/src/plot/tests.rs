//! Figures on synthetic data: sizes, not blank, data drawn only inside the plotting areas,
//! deterministic bytes, and the drawing numerics (decimation, contours, bins).

use super::*;
use twip_sim::trajectory::Trajectory;

pub(crate) mod spatial;
mod truth;

/// A synthetic run with every fixed column and a few internals.
fn synthetic(n: usize, extra: &[&str]) -> Trajectory {
    let mut cols: Vec<String> = stack::BASE_COLUMNS.iter().map(|s| s.to_string()).collect();
    cols.extend(extra.iter().map(|s| s.to_string()));
    let mut tr = Trajectory::new(cols.clone());
    for k in 0..n {
        let t = k as f64 * 0.01;
        let x_ref = 10.0 * (1.0 - (-t / 2.0).exp());
        let mut row = vec![
            t,
            x_ref - 0.1 * (3.0 * t).sin() * (-t).exp(),
            0.1 * (2.0 * t).sin() * (-0.3 * t).exp(),
            (5.0 - t).max(0.0) * 0.3,
            0.2 * (2.0 * t).cos(),
            0.02 * (7.0 * t).sin(),
            x_ref,
            0.05 * (2.0 * t).sin(),
        ];
        for (j, _) in extra.iter().enumerate() {
            row.push(((j + 1) as f64 * t).sin() / (j + 1) as f64);
        }
        tr.push(&row);
    }
    tr
}

fn meta() -> Meta {
    Meta {
        title: "Synthetic: a decaying oscillation".into(),
        subtitle: "controller: test, Λ11 = 20, K11 = 20, Mp = 0.6 kg, l = 0.15 m, r = 0.03 m".into(),
        target: Some(10.0),
        kind: Some("adaptive_robust_fuzzy".into()),
        open_loop: false,
    }
}

/// A pixel in a series colour: clearly coloured (not grey, black or white).
fn saturated(p: &[u8]) -> bool {
    let (mx, mn) = (p.iter().max().unwrap(), p.iter().min().unwrap());
    mx - mn > 60
}

/// Checks size, coverage and that every coloured pixel is inside a plotting area.
fn check(fig: &Figure, min_share: f64) {
    let (w, h) = fig.size();
    let (rgb, drawn) = fig.render_rgb().unwrap();
    assert_eq!(rgb.len(), (w * h * 3) as usize);
    assert!(!drawn.plots.is_empty());
    // Keys (legends, notes) are drawn off the data: no key overlaps a plotting area.
    for k in &drawn.keys {
        for a in &drawn.plots {
            let apart = k[2] < a[0] || k[0] > a[2] || k[3] < a[1] || k[1] > a[3];
            assert!(apart, "key {k:?} overlaps the plotting area {a:?}");
        }
    }
    let areas: Vec<[i32; 4]> = drawn.plots.iter().chain(&drawn.keys).copied().collect();
    let mut drawn = 0usize;
    for y in 0..h as i32 {
        for x in 0..w as i32 {
            let i = ((y as u32 * w + x as u32) * 3) as usize;
            let p = &rgb[i..i + 3];
            if p != [255, 255, 255] {
                drawn += 1;
            }
            if saturated(p) {
                // One pixel of tolerance: half the width of a 2-pixel line drawn along the frame.
                let inside =
                    areas.iter().any(|a| x >= a[0] - 1 && x <= a[2] + 1 && y >= a[1] - 1 && y <= a[3] + 1);
                assert!(
                    inside,
                    "coloured pixel {p:?} at ({x}, {y}) outside every plotting area and key {areas:?}"
                );
            }
            // The outer 6-pixel frame of the figure stays white.
            if x < 6 || y < 6 || x >= w as i32 - 6 || y >= h as i32 - 6 {
                assert_eq!(p, [255, 255, 255], "margin pixel at ({x}, {y})");
            }
        }
    }
    let share = drawn as f64 / (w * h) as f64;
    assert!(share > min_share, "only {share:.4} of the pixels drawn");
}

#[test]
fn response_has_five_panels_inside_the_figure() {
    let fig = response(&synthetic(2001, &[]), &meta()).unwrap();
    let (w, h) = fig.size();
    assert_eq!(w, 1200);
    assert!((1300..1700).contains(&h), "height {h}");
    let (_, drawn) = fig.render_rgb().unwrap();
    let areas = drawn.plots;
    assert_eq!(areas.len(), 5);
    // Shared time axis: every panel spans the same pixel columns.
    assert!(areas.iter().all(|a| a[0] == areas[0][0] && a[2] == areas[0][2]));
    check(&fig, 0.02);
}

#[test]
fn internals_groups_signals() {
    let tr = synthetic(801, &["sigma", "rho_hat", "u", "e_n", "de_n", "u_n", "w1", "w2", "w3", "mystery"]);
    let fig = internals(&tr, &meta()).unwrap().unwrap();
    let areas = fig.render_rgb().unwrap().1.plots;
    // theta_ref, sigma, rho_hat, u (one unit each, both kg), (e_n, de_n, u_n), (w1, w2, w3), mystery.
    assert_eq!(areas.len(), 7);
    check(&fig, 0.02);
    assert!(internals(&synthetic(10, &[]), &meta()).unwrap().is_none());
}

#[test]
fn lyapunov_columns_get_panels() {
    let tr = synthetic(300, &["V", "V_dot", "V_dot_bound", "x_norm"]);
    let fig = internals(&tr, &meta()).unwrap().unwrap();
    let areas = fig.render_rgb().unwrap().1.plots;
    assert_eq!(areas.len(), 4); // theta_ref, V, (V_dot, bound), x_norm
}

#[test]
fn overlay_of_three_runs() {
    let (a, b, c) = (synthetic(500, &[]), synthetic(400, &[]), synthetic(300, &[]));
    let run = |label, trajectory| OverlayRun { label, kind: label, trajectory, fell_at: None };
    let fig = overlay(&[run("first", &a), run("second", &b), run("third", &c)], &meta()).unwrap();
    check(&fig, 0.02);
    assert!(overlay(&[], &meta()).is_err());
}

#[test]
fn svg_is_well_formed_with_size_and_no_font_files() {
    let fig = response(&synthetic(500, &[]), &meta()).unwrap();
    let (w, h) = fig.size();
    let svg = String::from_utf8(fig.render(Format::Svg).unwrap()).unwrap();
    assert!(svg.starts_with("<svg"));
    assert!(svg.contains(&format!("width=\"{w}\"")) && svg.contains(&format!("height=\"{h}\"")));
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("θ − θ_ref [rad]"));
    assert!(!svg.contains("http://") || svg.matches("http://").count() == svg.matches("xmlns").count());
}

#[test]
fn rendering_is_deterministic() {
    let tr = synthetic(700, &["sigma", "w1", "w2"]);
    for fmt in [Format::Png, Format::Svg] {
        let a = response(&tr, &meta()).unwrap().render(fmt).unwrap();
        let b = response(&tr, &meta()).unwrap().render(fmt).unwrap();
        assert_eq!(a, b, "{fmt:?}");
        let a = internals(&tr, &meta()).unwrap().unwrap().render(fmt).unwrap();
        let b = internals(&tr, &meta()).unwrap().unwrap().render(fmt).unwrap();
        assert_eq!(a, b, "{fmt:?}");
    }
}

#[test]
fn png_starts_with_the_signature() {
    let png = response(&synthetic(100, &[]), &meta()).unwrap().render(Format::Png).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn non_finite_values_and_flat_series_do_not_break_a_figure() {
    let mut tr = synthetic(200, &["flat"]);
    let mut bad = Trajectory::new(tr.columns().to_vec());
    for (k, r) in tr.rows().enumerate() {
        let mut r = r.to_vec();
        if k % 17 == 3 {
            r[2] = f64::NAN;
            r[5] = f64::INFINITY;
        }
        *r.last_mut().unwrap() = 0.25;
        bad.push(&r);
    }
    tr = bad;
    check(&response(&tr, &meta()).unwrap(), 0.01);
    check(&internals(&tr, &meta()).unwrap().unwrap(), 0.01);
    assert!(response(&Trajectory::new(tr.columns().to_vec()), &meta()).is_err());
}

#[test]
fn decimation_keeps_extremes_and_bounds_the_count() {
    let n = 100_000;
    let t: Vec<f64> = (0..n).map(|k| k as f64 / n as f64).collect();
    let mut y: Vec<f64> = t.iter().map(|t| (40.0 * t).sin()).collect();
    y[54_321] = 7.0; // a one-sample spike must survive
    let segs = draw::decimate(&t, &y, 0.0, 1.0, 500);
    assert_eq!(segs.len(), 1);
    assert!(segs[0].len() <= 4 * 501);
    assert!(segs[0].iter().any(|p| p.1 == 7.0));
    assert!(segs[0].windows(2).all(|w| w[0].0 <= w[1].0));
    y[10] = f64::NAN;
    assert_eq!(draw::decimate(&t, &y, 0.0, 1.0, 500).len(), 2);
}

#[test]
fn contours_of_a_plane_are_straight() {
    let xs: Vec<f64> = (0..21).map(|i| -1.0 + i as f64 * 0.1).collect();
    let ys = xs.clone();
    let v: Vec<f64> = ys.iter().flat_map(|&y| xs.iter().map(move |&x| x + 0.5 * y)).collect();
    let segs = heatmap::contour_segments(&xs, &ys, &v, 0.3);
    assert!(!segs.is_empty());
    for s in &segs {
        for p in s {
            assert!((p.0 + 0.5 * p.1 - 0.3).abs() < 1e-12);
        }
    }
    // A saddle cell yields two segments.
    let segs = heatmap::contour_segments(&[0.0, 1.0], &[0.0, 1.0], &[1.0, -1.0, 1.0, -1.0], 0.0);
    assert_eq!(segs.len(), 1); // equal columns: one vertical line, not a saddle
    let segs = heatmap::contour_segments(&[0.0, 1.0], &[0.0, 1.0], &[1.0, -1.0, -1.0, 1.0], 0.0);
    assert_eq!(segs.len(), 2);
}

fn surface_like(n: usize) -> Heatmap {
    let xs: Vec<f64> = (0..n).map(|i| -1.0 + 2.0 * i as f64 / (n - 1) as f64).collect();
    let ys = xs.clone();
    let values =
        ys.iter().flat_map(|&y| xs.iter().map(move |&x| -(x + y).clamp(-1.0, 1.0))).collect::<Vec<_>>();
    Heatmap {
        title: "Synthetic control surface".into(),
        subtitle: "u = -sat(e + de)".into(),
        x_label: "e_n".into(),
        y_label: "de_n".into(),
        value_label: "u_n".into(),
        contours: Heatmap::levels(&values, 8),
        xs,
        ys,
        values,
        scale: Scale::Continuous,
        guides_x: vec![-1.0, -0.5, 0.0, 0.5, 1.0],
        guides_y: vec![-1.0, -0.5, 0.0, 0.5, 1.0],
    }
}

#[test]
fn heatmap_continuous_and_categorical() {
    let h = surface_like(41);
    assert!(h.contours.len() >= 5);
    let fig = heatmap(h.clone()).unwrap();
    let (rgb, drawn) = fig.render_rgb().unwrap();
    let areas = drawn.plots;
    assert_eq!(areas.len(), 1);
    // Most of the plotting area is coloured cells.
    let a = areas[0];
    let (w, _) = fig.size();
    let mut coloured = 0;
    let mut total = 0;
    for y in a[1] + 1..a[3] {
        for x in a[0] + 1..a[2] {
            let i = ((y as u32 * w + x as u32) * 3) as usize;
            total += 1;
            coloured += usize::from(rgb[i..i + 3] != [255, 255, 255]);
        }
    }
    assert!(coloured as f64 > 0.8 * total as f64, "{coloured} of {total}");
    let mut cat = h.clone();
    cat.values = cat
        .values
        .iter()
        .map(|v| {
            if *v > 0.2 {
                1.0
            } else if v.is_nan() {
                f64::NAN
            } else {
                0.0
            }
        })
        .collect();
    cat.values[5] = f64::NAN;
    cat.scale = Scale::Categorical(vec![("balanced".into(), OUTCOME[0]), ("fell".into(), OUTCOME[2])]);
    cat.contours.clear();
    let a = heatmap(cat.clone()).unwrap().render(Format::Png).unwrap();
    let b = heatmap(cat).unwrap().render(Format::Png).unwrap();
    assert_eq!(a, b);
    let mut bad = h;
    bad.values.pop();
    assert!(heatmap(bad).is_err());
}

#[test]
fn histogram_and_ecdf() {
    // A deterministic, roughly normal sample (sum of uniforms from a fixed LCG).
    let mut s = 12345u64;
    let mut next = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let a: Vec<f64> = (0..2000).map(|_| (0..6).map(|_| next()).sum::<f64>() - 3.0).collect();
    let b: Vec<f64> = a.iter().map(|v| 0.5 * v + 1.0).chain([f64::NAN]).collect();
    let d = Distribution {
        title: "Settling time over 2000 runs".into(),
        subtitle: String::new(),
        x_label: "settling time [s]".into(),
        samples: vec![("nominal".into(), a.clone()), ("perturbed".into(), b)],
        markers: vec![("limit".into(), 2.0)],
        bins: None,
    };
    check(&histogram(&d).unwrap(), 0.02);
    check(&ecdf(&d).unwrap(), 0.01);
    let one = Distribution { samples: vec![("all equal".into(), vec![3.0; 10])], ..d.clone() };
    check(&histogram(&one).unwrap(), 0.005);
    check(&ecdf(&one).unwrap(), 0.005);
    let none = Distribution { samples: vec![("empty".into(), vec![f64::NAN])], ..d };
    assert!(histogram(&none).is_err());
}

#[test]
fn format_from_path() {
    assert_eq!(Format::from_path(Path::new("a/b.PNG")).unwrap(), Format::Png);
    assert_eq!(Format::from_path(Path::new("b.svg")).unwrap(), Format::Svg);
    assert!(Format::from_path(Path::new("b.pdf")).is_err());
    assert!(Format::from_path(Path::new("b")).is_err());
}

#[test]
fn animation_frames_are_bounded_and_deterministic() {
    let n = 3001;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.01).collect();
    let x: Vec<f64> = t.iter().map(|t| 10.0 * (1.0 - (-t / 5.0).exp())).collect();
    let th: Vec<f64> = t.iter().map(|t| 0.1 * (t * 2.0).sin()).collect();
    let mut a = robot::Animation::new(t, x, th);
    a.target = Some(10.0);
    a.title = "synthetic".into();
    a.max_frames = 40;
    a.size = (400, 240);
    let g1 = robot::gif(&a).unwrap();
    let g2 = robot::gif(&a).unwrap();
    assert_eq!(g1, g2);
    assert_eq!(&g1[..6], b"GIF89a");
    assert_eq!(u16::from_le_bytes([g1[6], g1[7]]), 400);
    assert_eq!(u16::from_le_bytes([g1[8], g1[9]]), 240);
    // Count image descriptors (frames): at most max_frames (+ nothing for the hold).
    let mut dec = ::gif::DecodeOptions::new();
    dec.set_color_output(::gif::ColorOutput::Indexed);
    let mut r = dec.read_info(&g1[..]).unwrap();
    let mut frames = 0;
    let mut total_cs = 0u32;
    while let Some(f) = r.read_next_frame().unwrap() {
        frames += 1;
        total_cs += f.delay as u32;
    }
    assert!((2..=40).contains(&frames), "{frames} frames");
    // Real time: 30 s of simulation plus the 2 s hold.
    assert!((3180..=3220).contains(&total_cs), "{total_cs} cs");
}

#[test]
fn long_runs_are_sampled_to_at_most_600_frames_in_real_time() {
    let (times, delays) = robot::schedule(0.0, 60.0, 1.0, 25, 600);
    assert_eq!(times.len(), 600);
    assert_eq!(*times.last().unwrap(), 60.0);
    assert_eq!(delays.iter().sum::<u32>(), 6000);
    let (times, delays) = robot::schedule(0.0, 20.0, 1.0, 25, 600);
    assert_eq!(times.len(), 501);
    assert!(delays[..500].iter().all(|&d| d == 4));
    let (times, delays) = robot::schedule(0.0, 10.0, 2.0, 30, 600);
    assert_eq!(times.len(), 151);
    assert_eq!(delays.iter().sum::<u32>(), 500);
}
