//! Figures that tell the truth: a distinct style per controller kind, runs that fell cut and
//! marked, internals with one unit per panel, open-loop runs without a target, smooth surfaces
//! with unbroken contours.

use super::*;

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
            legend::KIND_STYLES.iter().any(|(k, ..)| *k == kinds[i]),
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
