//! Figures, animation and report written by the built binary: valid files of the stated size,
//! not blank, curves inside the axes, byte-identical across runs, and the report robust to
//! whatever a directory holds.

use crate::common::*;
use std::path::{Path, PathBuf};

/// A short Fig. 4 run (2 s) into `dir/res`, with `extra` arguments.
fn short_run(dir: &Path, extra: &[&str]) -> PathBuf {
    let sc = root().join("scenarios/fig4.toml");
    let mut args = vec!["simulate", sc.to_str().unwrap(), "--out", "res", "--set", "simulation.duration=2"];
    args.extend(extra);
    let o = twip(dir, &args);
    assert!(o.status.success(), "{}", stderr(&o));
    dir.join("res")
}

/// The plotting frames of a stacked figure, found from the image alone: the long black vertical
/// lines give the left and right edges, the long black horizontal lines between them the tops and
/// bottoms of the panels.
fn frames(w: u32, h: u32, rgb: &[u8]) -> Vec<[i64; 4]> {
    let black = |x: u32, y: u32| {
        let i = ((y * w + x) * 3) as usize;
        rgb[i..i + 3] == [0, 0, 0]
    };
    let columns: Vec<u32> =
        (0..w).filter(|&x| (0..h).filter(|&y| black(x, y)).count() as u32 > h / 3).collect();
    assert!(columns.len() >= 2, "no frame columns found");
    let (left, right) = (columns[0], *columns.last().unwrap());
    let span = right - left;
    let rows: Vec<u32> =
        (0..h).filter(|&y| (left..=right).filter(|&x| black(x, y)).count() as u32 > span * 9 / 10).collect();
    // Runs of adjacent rows are one line (the axis and the frame may lie side by side).
    let mut lines: Vec<(u32, u32)> = Vec::new();
    for y in rows {
        match lines.last_mut() {
            Some(l) if l.1 + 1 == y => l.1 = y,
            _ => lines.push((y, y)),
        }
    }
    assert!(lines.len().is_multiple_of(2), "unpaired frame lines {lines:?}");
    lines
        .chunks(2)
        .map(|p| [i64::from(left), i64::from(p[0].0), i64::from(right), i64::from(p[1].1)])
        .collect()
}

/// Checks a stacked time-series PNG: size, ink, white margins, curves only inside the panels
/// (legend swatches only in the key band above a panel, between it and the panel before).
fn check_stack_png(path: &Path, panels: std::ops::RangeInclusive<usize>) -> (u32, u32) {
    let (w, h, rgb) = decode_png(path);
    assert_eq!(w, 1200, "{}", path.display());
    assert!(h >= 900, "{}: height {h}", path.display());
    let share = ink(&rgb);
    assert!(share > 0.03, "{}: nearly blank ({share:.4} inked)", path.display());
    let f = frames(w, h, &rgb);
    assert!(panels.contains(&f.len()), "{}: {} panels found: {f:?}", path.display(), f.len());
    for y in 0..h {
        for x in 0..w {
            let i = ((y * w + x) * 3) as usize;
            let p = &rgb[i..i + 3];
            if x < 6 || y < 6 || x + 6 >= w || y + 6 >= h || x + 24 >= w {
                assert_eq!(p, [255, 255, 255], "{}: margin pixel at ({x}, {y})", path.display());
            }
            if saturated(p) {
                let (x, y) = (i64::from(x), i64::from(y));
                let key = (0..f.len()).any(|k| {
                    let above = if k == 0 { 0 } else { f[k - 1][3] + 2 };
                    x >= f[k][0] && x <= f[k][2] && y >= above && y <= f[k][1] - 4
                });
                let inside =
                    key || f.iter().any(|r| x >= r[0] - 1 && x <= r[2] + 1 && y >= r[1] - 1 && y <= r[3] + 1);
                assert!(
                    inside,
                    "{}: curve pixel {p:?} at ({x}, {y}) outside the panels {f:?}",
                    path.display()
                );
            }
        }
    }
    (w, h)
}

/// Checks that an SVG is well formed (balanced tags) and has the given size.
fn check_svg(path: &Path, w: u32, h: u32) {
    let svg = std::fs::read_to_string(path).unwrap();
    assert!(svg.starts_with("<svg"), "{}", path.display());
    let head = &svg[..svg.find('>').unwrap()];
    assert!(head.contains(&format!("width=\"{w}\"")) && head.contains(&format!("height=\"{h}\"")), "{head}");
    let mut stack: Vec<String> = Vec::new();
    let mut rest = svg.as_str();
    while let Some(i) = rest.find('<') {
        let j = rest[i..]
            .find('>')
            .map(|j| i + j)
            .unwrap_or_else(|| panic!("unclosed tag in {}", path.display()));
        let tag = &rest[i + 1..j];
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(stack.pop().as_deref(), Some(name.trim()), "{}: mismatched </{name}>", path.display());
        } else if !tag.ends_with('/') && !tag.starts_with('?') && !tag.starts_with('!') {
            stack.push(tag.split_whitespace().next().unwrap_or("").to_string());
        }
        rest = &rest[j + 1..];
    }
    assert!(stack.is_empty(), "{}: unclosed {stack:?}", path.display());
    assert!(svg.contains("<text") && svg.contains("<polyline"), "{}", path.display());
}

#[test]
fn simulate_writes_valid_figures_and_the_scenario() {
    let dir = scratch("figs");
    let res = short_run(&dir, &[]);
    let (w, h) = check_stack_png(&res.join("response.png"), 5..=5);
    check_svg(&res.join("response.svg"), w, h);
    let (w, h) = check_stack_png(&res.join("internals.png"), 6..=12);
    check_svg(&res.join("internals.svg"), w, h);
    let toml = std::fs::read_to_string(res.join("scenario.toml")).unwrap();
    assert!(
        toml.contains("name = \"Fig. 4") && toml.contains("--set") && toml.contains("simulation.duration=2")
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn figures_are_byte_identical_across_runs() {
    let (a, b) = (scratch("same-a"), scratch("same-b"));
    let (ra, rb) = (short_run(&a, &[]), short_run(&b, &[]));
    for f in ["response.png", "response.svg", "internals.png", "internals.svg", "scenario.toml"] {
        let (x, y) = (std::fs::read(ra.join(f)).unwrap(), std::fs::read(rb.join(f)).unwrap());
        assert!(x == y, "{f} differs between two runs of the same scenario");
    }
    std::fs::remove_dir_all(&a).ok();
    std::fs::remove_dir_all(&b).ok();
}

#[test]
fn no_plots_writes_no_figures() {
    let dir = scratch("noplots");
    let res = short_run(&dir, &["--no-plots"]);
    let names: Vec<String> =
        files_below(&res).iter().map(|p| p.file_name().unwrap().to_string_lossy().into()).collect();
    assert!(names.iter().all(|n| !n.ends_with(".png") && !n.ends_with(".svg")), "{names:?}");
    for f in ["trajectory.csv", "summary.json", "scenario.toml"] {
        assert!(names.iter().any(|n| n == f), "{f} missing: {names:?}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn lyapunov_columns_of_the_twin_get_their_panels() {
    let dir = scratch("twin");
    let sc = root().join("scenarios/twin-robust-20.toml");
    let o = twip(&dir, &["simulate", sc.to_str().unwrap(), "--out", "res", "--set", "simulation.duration=1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.join("res/trajectory.csv")).unwrap();
    assert!(csv.lines().next().unwrap().contains("V_dot_bound"));
    check_stack_png(&dir.join("res/response.png"), 5..=5);
    check_stack_png(&dir.join("res/internals.png"), 3..=16);
    let svg = std::fs::read_to_string(dir.join("res/internals.svg")).unwrap();
    assert!(svg.contains("dV/dt [W]") && svg.contains("bound (eq 2.15)"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn fuzzy_surface_plot_png_and_svg() {
    let dir = scratch("surface");
    let o = twip(&dir, &["fuzzy", "surface", "--grid", "21", "--out", "s.csv", "--plot", "s.png"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (w, h, rgb) = decode_png(&dir.join("s.png"));
    assert_eq!(w, 1000);
    assert!((800..900).contains(&h), "height {h}");
    assert!(ink(&rgb) > 0.4, "the heatmap should fill most of the figure");
    let o = twip(&dir, &["fuzzy", "surface", "--plot", "s.svg"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // With --plot and no --out only the figure is written (no table on the terminal).
    assert_eq!(stdout(&o), "figure:       s.svg\n");
    check_svg(&dir.join("s.svg"), w, h);
    let svg = std::fs::read_to_string(dir.join("s.svg")).unwrap();
    assert!(svg.contains("Table 1 fuzzy control surface"));
    // A bad extension is bad input, and nothing is written.
    let o = twip(&dir, &["fuzzy", "surface", "--out", "t.csv", "--plot", "t.pdf"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains(".png or .svg"));
    assert!(!dir.join("t.csv").exists() && !dir.join("t.pdf").exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// Frames and the total display time [cs] of a GIF.
fn gif_frames(path: &Path) -> (u16, u16, usize, u32) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::Indexed);
    let mut r = opts.read_info(std::fs::File::open(path).unwrap()).unwrap();
    let (w, h) = (r.width(), r.height());
    let (mut n, mut cs) = (0, 0u32);
    while let Some(f) = r.read_next_frame().unwrap() {
        assert!(u32::from(f.left) + u32::from(f.width) <= u32::from(w));
        assert!(u32::from(f.top) + u32::from(f.height) <= u32::from(h));
        n += 1;
        cs += u32::from(f.delay);
    }
    (w, h, n, cs)
}

#[test]
fn animate_a_run_directory() {
    let dir = scratch("anim");
    let res = short_run(&dir, &["--no-plots"]);
    let o = twip(&dir, &["animate", "res", "--fps", "10"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("robot.gif"));
    let (w, h, n, cs) = gif_frames(&res.join("robot.gif"));
    assert_eq!((w, h), (800, 450));
    assert!((2..=21).contains(&n), "{n} frames");
    // Real time: 2 s of simulation, then a 2 s hold on the final state.
    assert!((395..=405).contains(&cs), "{cs} cs");
    // Twice as fast, into another file; deterministic.
    for out in ["a.gif", "b.gif"] {
        let o = twip(&dir, &["animate", "res", "--fps", "10", "--speed", "2", "--out", out]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert_eq!(std::fs::read(dir.join("a.gif")).unwrap(), std::fs::read(dir.join("b.gif")).unwrap());
    let (_, _, _, cs) = gif_frames(&dir.join("a.gif"));
    assert!((295..=305).contains(&cs), "{cs} cs");
    // Bad input: exit code 2, a message naming the problem, nothing written.
    for (args, words) in [
        (vec!["animate", "nowhere"], "trajectory.csv"),
        (vec!["animate", "res", "--fps", "0", "--out", "c.gif"], "--fps"),
        (vec!["animate", "res", "--speed", "0", "--out", "c.gif"], "--speed"),
        (vec!["animate", "res", "--wheel-radius", "0", "--out", "c.gif"], "--wheel-radius"),
    ] {
        let o = twip(&dir, &args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(words), "{args:?}: {}", stderr(&o));
    }
    assert!(!dir.join("c.gif").exists());
    std::fs::create_dir_all(dir.join("bad")).unwrap();
    std::fs::write(dir.join("bad/trajectory.csv"), "t,x,theta\n0,0,0\n0.1,zero,0\n").unwrap();
    let o = twip(&dir, &["animate", "bad"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("trajectory.csv:3"), "{}", stderr(&o));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn animate_a_hand_written_csv_without_summary() {
    let dir = scratch("anim-csv");
    std::fs::create_dir_all(dir.join("run")).unwrap();
    let mut csv = String::from("t,x,theta\n");
    for k in 0..=300 {
        let t = k as f64 * 0.01;
        csv.push_str(&format!("{t},{},{}\n", 0.5 * t, 0.2 * (3.0 * t).sin()));
    }
    std::fs::write(dir.join("run/trajectory.csv"), csv).unwrap();
    let o = twip(&dir, &["animate", "run", "--fps", "5", "--wheel-radius", "0.005", "--body-length", "0.5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (w, h, n, cs) = gif_frames(&dir.join("run/robot.gif"));
    assert_eq!((w, h), (800, 450));
    assert!((2..=16).contains(&n), "{n} frames");
    assert!((495..=505).contains(&cs), "{cs} cs");
    std::fs::remove_dir_all(&dir).ok();
}

/// A spatial run directory written by hand: once round a circle of radius 1 m following a
/// circular path, the left wheel lifting at 2.5 s, with its summary (no scenario file).
fn spatial_run(dir: &Path) -> PathBuf {
    use twip_sim::spatial::{PATH_COLUMNS, SPATIAL_COLUMNS};
    let run = dir.join("spatial");
    std::fs::create_dir_all(&run).unwrap();
    let base = ["t", "x", "theta", "x_dot", "theta_dot", "tau", "x_ref", "theta_ref"];
    let cols: Vec<&str> = base.iter().chain(&SPATIAL_COLUMNS).chain(&PATH_COLUMNS).copied().collect();
    let mut csv = cols.join(",") + "\n";
    let w = std::f64::consts::TAU / 8.0;
    for k in 0..=400 {
        let t = k as f64 * 0.02;
        let (a, r) = (w * t, 1.0 + 0.03 * (3.0 * w * t).sin());
        let n_left = if (2.5..2.9).contains(&t) { -0.5 } else { 4.0 };
        let row = [
            t,
            a,
            0.01,
            w,
            0.0,
            0.1,
            a,
            0.0, // planar
            r * a.sin(),
            1.0 - r * a.cos(),
            a,
            w,
            0.04,
            0.06,
            a,
            w,
            n_left,
            10.0 - n_left, // spatial
            a.sin(),
            1.0 - a.cos(),
            1.0 - r,
            0.01, // path
        ];
        csv += &(row.iter().map(|v| format!("{v:?}")).collect::<Vec<_>>().join(",") + "\n");
    }
    std::fs::write(run.join("trajectory.csv"), csv).unwrap();
    let summary = serde_json::json!({"name": "circle", "controller": "lqr", "fell": false, "turning": {
        "min_normal_force": -0.5, "wheel_lift": {"t": 2.5, "wheel": "left"}, "max_abs_psi_dot": w,
        "final_psi": 6.1, "rms_cross_track": 0.021, "max_abs_cross_track": 0.03, "rms_heading_error": 0.01}});
    std::fs::write(run.join("summary.json"), summary.to_string()).unwrap();
    run
}

#[test]
fn animate_and_report_a_spatial_run_directory() {
    let dir = scratch("spatial");
    let run = spatial_run(&dir);
    let o = twip(&dir, &["animate", "spatial", "--fps", "5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The side view and a square top view beside it.
    let (w, h, n, cs) = gif_frames(&run.join("robot.gif"));
    assert_eq!((w, h), (1120, 450));
    assert!((2..=41).contains(&n), "{n} frames");
    assert!((995..=1005).contains(&cs), "{cs} cs");
    let size = std::fs::metadata(run.join("robot.gif")).unwrap().len();
    assert!(size < 2_000_000, "{size} bytes");
    let o = twip(&dir, &["report", "spatial"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(run.join("report.html")).unwrap();
    assert!(html.contains("<h2>Turning</h2>") && html.contains(">left wheel at t = 2.5 s<"), "turning table");
    assert!(html.contains("<a href=\"#turning\">Turning</a>"), "in the navigation");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn report_of_a_run_directory_is_self_contained() {
    let dir = scratch("report");
    let res = short_run(&dir, &[]);
    let o = twip(&dir, &["animate", "res", "--fps", "5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = twip(&dir, &["report", "res"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(res.join("report.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert_eq!(html.matches("<img ").count(), 3, "response, internals and the animation");
    for f in ["response.png", "internals.png", "robot.gif"] {
        let b64 = base64(&std::fs::read(res.join(f)).unwrap());
        assert!(html.contains(&b64), "{f} is not inlined byte for byte");
    }
    for words in [
        "settling_time",
        "peak_abs_tau",
        "N·m",
        "twip 0.1",
        "command:",
        "simulation.duration=2",
        "[controller]",
    ] {
        assert!(html.contains(words), "the report lacks {words:?}");
    }
    for attr in ["src=\"http", "href=\"http", "src='http", "href='http", "url(", "@import"] {
        assert!(!html.contains(attr), "the report refers outside: {attr}");
    }
    assert!(html.contains("Content-Security-Policy") && html.contains("default-src 'none'"));
    // --out elsewhere.
    let o = twip(&dir, &["report", "res", "--out", "elsewhere.html"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("elsewhere.html").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn report_of_comparison_sweep_and_odd_directories() {
    let dir = scratch("report-odd");
    let res = short_run(&dir, &[]);
    let png = std::fs::read(res.join("response.png")).unwrap();

    // A comparison: a table of rows and the subdirectories' figures.
    let cmp = dir.join("cmp");
    for sub in ["fuzzy", "robust"] {
        std::fs::create_dir_all(cmp.join(sub)).unwrap();
        std::fs::write(cmp.join(sub).join("response.png"), &png).unwrap();
    }
    std::fs::write(
        cmp.join("comparison.json"),
        r#"[{"controller": "fuzzy", "rms_tau": 0.01, "fell": false},
            {"controller": "robust", "rms_tau": 0.02, "fell": true, "fall_time": 1.5}]"#,
    )
    .unwrap();
    let o = twip(&dir, &["report", "cmp"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(cmp.join("report.html")).unwrap();
    assert!(html.contains("<h2>Comparison</h2>") && html.contains("<th>controller</th>"));
    assert!(html.contains("<h3>fuzzy</h3>") && html.contains("<h3>robust</h3>"));
    assert_eq!(html.matches("<img ").count(), 2);
    assert!(html.contains("RMS τ [N·m]") && html.contains(">1.5<"));

    // A sweep: its summary and the runs table.
    let sweep = dir.join("sweep");
    std::fs::create_dir_all(&sweep).unwrap();
    std::fs::write(
        sweep.join("summary.json"),
        r#"{"success_rate": 0.75, "runs": 4, "twip_version": "0.1.0"}"#,
    )
    .unwrap();
    std::fs::write(
        sweep.join("runs.csv"),
        "run,seed,fell,rms_tau\n0,1,0,0.01\n1,2,1,0.5\n2,3,0,0.02\n3,4,0,0.03\n",
    )
    .unwrap();
    std::fs::write(sweep.join("hist.png"), &png).unwrap();
    let o = twip(&dir, &["report", "sweep"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(sweep.join("report.html")).unwrap();
    assert!(html.contains("Sweep summary") && html.contains("success_rate") && html.contains("0.75"));
    assert!(html.contains("runs.csv: 4 rows"));
    assert_eq!(html.matches("<img ").count(), 1);

    // An empty directory still gets a page; a broken summary is reported, not fatal.
    std::fs::create_dir_all(dir.join("empty")).unwrap();
    let o = twip(&dir, &["report", "empty"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read_to_string(dir.join("empty/report.html")).unwrap().contains("none of the files"));
    std::fs::write(dir.join("empty/summary.json"), "{ broken").unwrap();
    std::fs::write(dir.join("empty/fake.png"), "not a png").unwrap();
    let o = twip(&dir, &["report", "empty"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(dir.join("empty/report.html")).unwrap();
    assert!(html.contains("summary.json could not be read") && html.contains("fake.png: not a PNG"));

    // Not a directory: bad input.
    let o = twip(&dir, &["report", "missing"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!dir.join("missing").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn default_run_writes_figures_animation_and_report() {
    let dir = scratch("default-run");
    let o = twip(&dir, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("out/fig4/response.png") && out.contains("out/fig4/robot.gif"), "{out}");
    assert!(out.contains("report:       out/fig4/report.html"), "{out}");
    let fig4 = dir.join("out/fig4");
    check_stack_png(&fig4.join("response.png"), 5..=5);
    let (w, h, n, cs) = gif_frames(&fig4.join("robot.gif"));
    assert_eq!((w, h), (800, 450));
    assert!(n <= 600, "{n} frames");
    assert!((2150..=2250).contains(&cs), "20 s real time + 2 s hold, got {cs} cs");
    let html = std::fs::read_to_string(fig4.join("report.html")).unwrap();
    assert_eq!(html.matches("<img ").count(), 3);
    assert!(fig4.join("scenario.toml").exists() && fig4.join("internals.svg").exists());
    assert!(files_below(&dir).iter().all(|p| !p.to_string_lossy().ends_with(".tmp")));
    std::fs::remove_dir_all(&dir).ok();
}
