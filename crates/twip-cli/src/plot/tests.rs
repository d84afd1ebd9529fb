//! Figures on synthetic data: sizes, not blank, data drawn only inside the plotting areas,
//! deterministic bytes, and the drawing numerics (decimation, contours, bins).

use super::*;
use twip_sim::trajectory::Trajectory;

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

/// A run that leaves the axes: θ to 6 rad and x to 60 m, ending at `t_end`.
fn fallen(n: usize, t_end: f64) -> Trajectory {
    let mut tr = Trajectory::new(stack::BASE_COLUMNS.iter().map(|s| s.to_string()).collect());
    for k in 0..n {
        let s = k as f64 / (n - 1) as f64;
        let t = s * t_end;
        tr.push(&[t, 60.0 * s * s, 6.0 * s * s, 120.0 * s, 12.0 * s, 5.0 * s, 0.0, 0.0]);
    }
    tr
}

#[test]
fn every_shipped_controller_has_its_own_colour_and_dash() {
    use twip_sim::kinds::Registry;
    let kinds = Registry::builtin().closed_loop_kinds();
    assert!(kinds.len() >= 11, "{kinds:?}");
    let styles: Vec<_> = kinds.iter().map(|k| draw::kind_style(k)).collect();
    for (i, a) in styles.iter().enumerate() {
        // Keyed on the name (the table), not on a position in some list of runs.
        assert!(
            draw::KIND_STYLES.iter().any(|(k, ..)| *k == kinds[i]),
            "{} has no style of its own",
            kinds[i]
        );
        for (j, b) in styles.iter().enumerate().skip(i + 1) {
            assert_ne!(a, b, "{} and {} look the same", kinds[i], kinds[j]);
        }
    }
    // A kind from outside gets a style no shipped kind has, the same every time.
    let custom = draw::kind_style("my_experiment");
    assert!(!styles.contains(&custom));
    assert_eq!(custom, draw::kind_style("my_experiment"));

    // The legend of a comparison gives each kind its style whatever the order of the runs.
    let trs: Vec<Trajectory> = kinds.iter().enumerate().map(|(i, _)| synthetic(200 + 10 * i, &[])).collect();
    let runs: Vec<OverlayRun<'_>> = kinds
        .iter()
        .zip(&trs)
        .map(|(k, tr)| OverlayRun { label: k, kind: k, trajectory: tr, fell_at: None })
        .collect();
    let legend = |runs: &[OverlayRun<'_>]| {
        let mut e: Vec<(String, plotters::style::RGBColor, draw::Swatch)> =
            overlay(runs, &meta()).unwrap().panels()[0]
                .1
                .entries
                .iter()
                .map(|e| (e.label.clone(), e.color, e.swatch))
                .collect();
        e.sort_by(|a, b| a.0.cmp(&b.0));
        e
    };
    let forward = legend(&runs);
    let reversed: Vec<OverlayRun<'_>> = runs.iter().rev().copied().collect();
    assert_eq!(forward, legend(&reversed));
    assert_eq!(
        legend(&runs[..3]),
        forward.iter().filter(|e| kinds[..3].contains(&e.0.as_str())).cloned().collect::<Vec<_>>()
    );
}

#[test]
fn a_run_that_fell_is_cut_to_the_others_axes_and_marked() {
    let (a, b) = (synthetic(2001, &[]), synthetic(1500, &[]));
    let f = fallen(300, 0.6);
    let runs = [
        OverlayRun { label: "lqr", kind: "lqr", trajectory: &a, fell_at: None },
        OverlayRun { label: "pid", kind: "pid", trajectory: &b, fell_at: None },
        OverlayRun { label: "robust", kind: "robust", trajectory: &f, fell_at: Some(0.6) },
    ];
    let fig = overlay(&runs, &meta()).unwrap();
    let panels = fig.panels();
    // θ of the others stays within ±0.11 rad, x within 0..10 m: the fallen run's 6 rad and 60 m
    // do not stretch the axes.
    let (th, x) = (panels[0].0, panels[2].0);
    assert!(th.0 > -0.2 && th.1 < 0.2, "θ axis {th:?}");
    assert!(x.0 > -1.0 && x.1 < 11.0, "x axis {x:?}");
    // Its legend entry says that it fell, and every pixel stays inside a plotting area or a key.
    let labels: Vec<&str> = panels[0].1.entries.iter().map(|e| e.label.as_str()).collect();
    assert_eq!(labels, ["lqr", "pid", "robust: fell at 0.6 s"]);
    check(&fig, 0.02);
    // Marked where it leaves the axes: the filled triangles are in the SVG as polygons.
    let svg = String::from_utf8(fig.render(Format::Svg).unwrap()).unwrap();
    assert!(svg.matches("<polygon").count() >= 3, "no exit marks");

    // A run that did not fall but runs away (x to 60 m) is cut too, with a note how far it went.
    let runs = [runs[0], runs[1], OverlayRun { fell_at: None, ..runs[2] }];
    let panels = overlay(&runs, &meta()).unwrap().panels();
    assert!(panels[2].0.1 < 11.0, "x axis {:?}", panels[2].0);
    assert!(panels[2].1.notes.iter().any(|n| n.contains("robust reaches 60 m")), "{:?}", panels[2].1.notes);
}

#[test]
fn internals_say_what_each_signal_is_with_one_unit_per_panel() {
    use twip_sim::kinds::Registry;
    for kind in Registry::builtin().closed_loop_kinds() {
        let text = format!("[simulation]\nduration = 0.01\n[controller]\nkind = \"{kind}\"\n");
        let sc = twip_sim::Scenario::from_toml_str(&text, "test", &[]).unwrap();
        let tr = twip_sim::run_scenario(&sc, true).unwrap().trajectory.unwrap();
        for c in tr.columns().iter().filter(|c| !stack::BASE_COLUMNS.contains(&c.as_str())) {
            let g = signals::group_of(Some(kind), c);
            let g = g.unwrap_or_else(|| panic!("{kind}: signal `{c}` is not described in plot/signals.rs"));
            assert!(!g.unit.is_empty() && !g.what.is_empty(), "{kind}: {c}");
        }
    }
    // One name, two meanings: ρ̂ bounds a mass in the cascade, the whole parameter error in
    // Spong's law.
    assert_eq!(signals::group_of(Some("adaptive_robust_fuzzy"), "rho_hat").unwrap().unit, "kg");
    assert_eq!(signals::group_of(Some("robust"), "rho_hat").unwrap().unit, "mixed SI");
    assert!(signals::group_of(None, "rho_hat").is_none());
    // Every group's members share its one unit: ρ̂ and u are in panels of their own.
    let g = signals::group_of(Some("slotine_li"), "u").unwrap();
    assert_eq!(g.members.len(), 1);
    assert_eq!(g.axis_label(), "u [kg]");
    // The firing strengths are explained, strongest first.
    let w = signals::group_of(Some("fuzzy"), "w1").unwrap();
    assert!(w.what.contains("firing strengths") && w.legend("w1").contains("strongest"));

    // The run's title stands alone (one line, as in response.png); "controller internals" leads
    // the subtitle.
    let m = Meta {
        title: "Fig. 4: adaptive-robust + fuzzy, Lambda = K = diag(20, 20), from rest".into(),
        ..meta()
    };
    assert_eq!(draw::wrap(&m.title, draw::TITLE_SIZE, 1200 - 80).len(), 1);
    let tr = synthetic(300, &["rho_hat", "u", "w1", "w2", "w3"]);
    let fig = internals(&tr, &m).unwrap().unwrap();
    let svg = String::from_utf8(fig.render(Format::Svg).unwrap()).unwrap();
    assert!(
        svg.contains(&m.title.replace('&', "&amp;"))
            && svg.contains("controller internals · controller: test")
    );
    assert!(svg.contains("ρ̂ [kg]") && svg.contains("u [kg]") && svg.contains("w1 strongest"));
}

#[test]
fn an_open_loop_response_draws_no_reference_and_no_target() {
    let tr = synthetic(300, &[]);
    let closed = response(&tr, &meta()).unwrap().panels();
    let labels: Vec<&str> = closed[2].1.entries.iter().map(|e| e.label.as_str()).collect();
    assert_eq!(labels, ["x", "x_ref", "target 10 m"]);
    let open = response(&tr, &Meta { open_loop: true, ..meta() }).unwrap().panels();
    assert!(open[2].1.is_empty(), "{:?}", open[2].1);
    // Labels round for display: no 16-digit floats.
    let m = Meta { target: Some(10.000000000000002), ..meta() };
    let labels: Vec<String> =
        response(&tr, &m).unwrap().panels()[2].1.entries.iter().map(|e| e.label.clone()).collect();
    assert_eq!(labels[2], "target 10 m");
}

/// The Table 1 surface on an `n × n` grid over [-1, 1]², as the surface figure evaluates it.
fn table1_surface(n: usize) -> (Vec<f64>, Vec<f64>) {
    let engine = twip_core::fuzzy::Mamdani::<f64, 5>::table1();
    let xs: Vec<f64> = (0..n).map(|i| -1.0 + 2.0 * i as f64 / (n - 1) as f64).collect();
    let v = xs
        .iter()
        .flat_map(|&de| xs.iter().map(move |&e| (e, de)))
        .map(|(e, de)| engine.evaluate(e, de, twip_core::fuzzy::Defuzzifier::Centroid))
        .collect();
    (xs, v)
}

#[test]
fn contours_are_joined_into_unbroken_lines() {
    // A circle: one closed line, every segment used once.
    let xs: Vec<f64> = (0..61).map(|i| -1.5 + i as f64 * 0.05).collect();
    let v: Vec<f64> = xs.iter().flat_map(|&y| xs.iter().map(move |&x| x * x + y * y)).collect();
    let lines = heatmap::contour_lines(&xs, &xs, &v, 1.0);
    assert_eq!(lines.len(), 1);
    assert_eq!(lines[0].first(), lines[0].last());
    // (Where the circle passes through a grid point, a cell gives a segment of length zero.)
    let segments = heatmap::contour_segments(&xs, &xs, &v, 1.0).iter().filter(|s| s[0] != s[1]).count();
    assert_eq!(lines[0].len(), segments + 1);

    // The Table 1 surface (plateaus, kinks, a saddle-free odd symmetry): every contour line is
    // closed or ends on the border of the square, never in the middle of it.
    let (xs, v) = table1_surface(301);
    let on_border = |p: (f64, f64)| p.0.abs().max(p.1.abs()) > 1.0 - 1e-9;
    let levels = [-0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6];
    let mut all = Vec::new();
    for level in levels {
        let lines = heatmap::contour_lines(&xs, &xs, &v, level);
        assert!(!lines.is_empty(), "level {level}");
        for l in &lines {
            let (a, b) = (l[0], l[l.len() - 1]);
            assert!(a == b || (on_border(a) && on_border(b)), "level {level}: a line from {a:?} to {b:?}");
        }
        all.push((level, lines));
    }
    // Every level is labelled (on a 660-pixel square, labels 40 × 17 pixels, none overlapping).
    let px = |p: (f64, f64)| (((p.0 + 1.0) * 330.0) as i32, ((1.0 - p.1) * 330.0) as i32);
    let spots = heatmap::label_spots(&all, px, |_| (40, 17), [0, 0, 660, 660], 60.0);
    for level in levels {
        assert!(spots.iter().any(|(l, _)| *l == level), "level {level} has no label: {spots:?}");
    }
    for (i, a) in spots.iter().enumerate() {
        for b in &spots[i + 1..] {
            assert!((a.1.0 - b.1.0).abs() >= 40 || (a.1.1 - b.1.1).abs() >= 17, "{a:?} and {b:?} overlap");
        }
    }
}

#[test]
fn a_continuous_heatmap_is_smooth_however_coarse_its_grid() {
    // An 11 × 11 grid of a plane: cells would be 60 pixels wide; the raster changes colour by a
    // few levels per pixel at most.
    let h = surface_like(11);
    assert!((h.value_at(0.05, -0.35) - 0.3).abs() < 1e-12);
    let (w, ht) = (600u32, 600u32);
    let (_, _, cmap) = heatmap::color_map(&h.values);
    let rgb = h.raster((w, ht), (-1.1, 1.1), (-1.1, 1.1), &cmap);
    assert_eq!(rgb.len(), (w * ht * 3) as usize);
    let mut worst = 0;
    for y in 0..ht as usize {
        for x in 1..w as usize {
            let (a, b) = ((y * w as usize + x - 1) * 3, (y * w as usize + x) * 3);
            for c in 0..3 {
                worst = worst.max(rgb[a + c].abs_diff(rgb[b + c]));
            }
        }
    }
    assert!(worst <= 4, "a jump of {worst} between neighbouring pixels");

    // In SVG the smooth layer is one embedded image, not a rectangle per cell or pixel.
    let (xs, values) = table1_surface(301);
    let fig = heatmap(Heatmap { xs: xs.clone(), ys: xs, values, ..surface_like(3) }).unwrap();
    let svg = String::from_utf8(fig.render(Format::Svg).unwrap()).unwrap();
    assert_eq!(svg.matches("<image ").count(), 2, "the surface and the colour bar");
    assert!(!svg.contains("#010203"), "a placeholder was left");
    assert!(svg.len() < 1_000_000, "{} bytes", svg.len());
    assert!(svg.matches("<rect").count() < 50);
}

#[test]
fn lines_drawn_right_to_left_are_whole() {
    use plotters::prelude::*;
    let mut rgb = vec![255u8; 40 * 10 * 3];
    {
        let root = text::Bitmap::new(&mut rgb, (40, 10)).into_drawing_area();
        root.draw(&PathElement::new(vec![(35, 5), (20, 5), (5, 5)], ShapeStyle::from(&BLACK))).unwrap();
        root.present().unwrap();
    }
    let row: Vec<bool> = (0..40).map(|x| rgb[(5 * 40 + x) * 3] == 0).collect();
    assert!(row[5..=35].iter().all(|&b| b), "{row:?}");
}
