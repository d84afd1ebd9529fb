//! The robot from the side, as an animated GIF: a window that follows the robot (wheel with a
//! spoke, body rod, the track with metre marks, the reference and the target) above an overview
//! strip of the whole track; for a spatial run, the top view beside it (`top_view::Panel`).

use super::draw::{PALETTE, font, line, nice_step};
use super::font as embedded;
use super::gif::{GifWriter, Palette, threads};
pub use super::top_view::Track;
use super::top_view::{Panel, START};
use anyhow::{Result, anyhow, bail};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use twip_sim::kinds::display_number as shown;

/// What to animate.
#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    /// Sample times \[s\], increasing.
    pub t: Vec<f64>,
    /// Wheel position x \[m\] at each sample.
    pub x: Vec<f64>,
    /// Tilt θ \[rad\] at each sample (positive leaning toward +x).
    pub theta: Vec<f64>,
    /// Position reference x_ref \[m\], if recorded.
    pub x_ref: Option<Vec<f64>>,
    /// The position target \[m\].
    pub target: Option<f64>,
    /// Wheel radius r \[m\].
    pub wheel_radius: f64,
    /// Axle to centre of mass l \[m\]; the body is drawn as a rod of length 2l.
    pub com_distance: f64,
    /// A title line (the scenario name).
    pub title: String,
    /// Simulated seconds per real second (1 = real time).
    pub speed: f64,
    /// Frames per second of the GIF (1..=50).
    pub fps: u32,
    /// At most this many frames (longer runs are sampled more coarsely, still in real time).
    pub max_frames: usize,
    /// Frame size \[px\]; with a [`Animation::top`] panel, the side view is `width − height`
    /// pixels wide and the top view a square of the frame's height to its right.
    pub size: (u32, u32),
    /// A spatial run's top view, drawn beside the side view (`None`: the side view alone).
    pub top: Option<Track>,
}

impl Animation {
    /// Defaults for everything but the data: real time, 25 fps, at most 600 frames, 800 × 450.
    #[must_use]
    pub fn new(t: Vec<f64>, x: Vec<f64>, theta: Vec<f64>) -> Self {
        Self {
            t,
            x,
            theta,
            x_ref: None,
            target: None,
            wheel_radius: 0.03,
            com_distance: 0.15,
            title: String::new(),
            speed: 1.0,
            fps: 25,
            max_frames: 600,
            size: (800, 450),
            top: None,
        }
    }
}

/// Frame times [s of simulated time] and each frame's display time \[cs\], real time at `speed`.
pub(super) fn schedule(t0: f64, t1: f64, speed: f64, fps: u32, max_frames: usize) -> (Vec<f64>, Vec<u32>) {
    let span = (t1 - t0).max(0.0);
    let mut step = speed / fps as f64;
    let mut n = (span / step).floor() as usize + 1;
    if n > max_frames {
        n = max_frames.max(2);
        step = span / (n - 1) as f64;
    }
    let times: Vec<f64> = (0..n).map(|k| (t0 + k as f64 * step).min(t1)).collect();
    // Real seconds per frame = step / speed; round the running total so delays add up exactly.
    let cs = |k: usize| (k as f64 * step / speed * 100.0).round() as i64;
    // The last frame shows the final state; its time on screen is the hold added by the caller.
    let delays = (0..n).map(|k| if k + 1 == n { 0 } else { (cs(k + 1) - cs(k)).max(2) as u32 }).collect();
    (times, delays)
}

/// Linear interpolation of `v` over `t` at time `at` (clamped to the ends).
pub(super) fn interp(t: &[f64], v: &[f64], at: f64) -> f64 {
    let n = t.len().min(v.len());
    if n == 0 {
        return 0.0;
    }
    let k = t[..n].partition_point(|&s| s <= at);
    if k == 0 {
        return v[0];
    }
    if k >= n {
        return v[n - 1];
    }
    let (ta, tb) = (t[k - 1], t[k]);
    let s = if tb > ta { (at - ta) / (tb - ta) } else { 0.0 };
    v[k - 1] + s * (v[k] - v[k - 1])
}

fn fmt_m(v: f64, step: f64) -> String {
    let d = if step >= 1.0 { 0 } else { (-step.log10().floor()) as usize };
    let s = format!("{v:.d$}");
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') { "0".into() } else { s }
}

const BODY: RGBColor = PALETTE[0];
const REF: RGBColor = PALETTE[1];
const TARGET: RGBColor = RGBColor(200, 30, 30);
const WHEEL: RGBColor = RGBColor(60, 60, 60);
const WHEEL_FILL: RGBColor = RGBColor(205, 205, 205);
const GROUND: RGBColor = RGBColor(120, 120, 120);
const STRIP: RGBColor = RGBColor(238, 238, 238);

/// Renders the animation as GIF bytes.
pub fn gif(a: &Animation) -> Result<Vec<u8>> {
    embedded::register()?;
    let n = a.t.len().min(a.x.len()).min(a.theta.len());
    if n == 0 {
        bail!("nothing to animate: the trajectory is empty");
    }
    if !(a.wheel_radius > 0.0
        && a.com_distance > 0.0
        && a.wheel_radius.is_finite()
        && a.com_distance.is_finite())
    {
        bail!("the wheel radius and the body length must be positive");
    }
    if !(a.speed > 0.0 && a.speed.is_finite()) {
        bail!("the speed must be positive (got {})", a.speed);
    }
    if !(1..=50).contains(&a.fps) {
        bail!("the frame rate must be between 1 and 50 (got {})", a.fps);
    }
    let (w, h) = a.size;
    // With a top view, the side view keeps the frame's left part: `w` is its width from here on.
    let full_w = w;
    if a.top.is_some() && w < h + 320 {
        bail!("a frame with a top view must be at least 320 px wider than high (got {w} × {h})");
    }
    let top = a.top.as_ref().map(|tr| Panel::new(tr, &a.t[..n], (h, h)));
    let w = if top.is_some() { w - h } else { w };
    let (t0, t1) = (a.t[0], a.t[n - 1]);
    let (times, delays) = schedule(t0, t1, a.speed, a.fps, a.max_frames.max(2));

    // Geometry. The robot fills about 70 % of the follow window's height.
    let (r, l) = (a.wheel_radius, a.com_distance);
    let main_top = 44.0;
    let strip_h = 64.0;
    let main_bottom = h as f64 - strip_h - 26.0;
    let ground_y = main_bottom - 34.0;
    let scale = 0.7 * (ground_y - main_top) / (2.0 * l + 2.0 * r); // px per m
    let min_wheel_px = 9.0;
    let wheel_px = (r * scale).max(min_wheel_px);
    let wheel_zoom = wheel_px / (r * scale);
    let view_w = w as f64 / scale; // m
    // The overview track: everything the robot and the target touch.
    let (mut lo, mut hi) = (0f64, 0f64);
    for &v in &a.x[..n] {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if let Some(tg) = a.target.filter(|v| v.is_finite()) {
        lo = lo.min(tg);
        hi = hi.max(tg);
    }
    let pad = ((hi - lo) * 0.04).max(view_w * 0.5);
    let (lo, hi) = (lo - pad, hi + pad);
    let strip_x0 = 40.0;
    let strip_x1 = w as f64 - 40.0;
    let strip_scale = (strip_x1 - strip_x0) / (hi - lo);
    let sx = |x: f64| strip_x0 + (x - lo) * strip_scale;
    let strip_y = h as f64 - 44.0;
    let strip_step = nice_step(hi - lo, 8.0);
    let main_step = nice_step(view_w, 6.0);
    let minor = main_step / 5.0;

    let mut colors: Vec<(u8, u8, u8)> = [BODY, REF, TARGET, WHEEL, WHEEL_FILL, GROUND, STRIP, BLACK]
        .iter()
        .map(|c| (c.0, c.1, c.2))
        .collect();
    if top.is_some() {
        colors.push((START.0, START.1, START.2));
    }
    let mut out = GifWriter::new(full_w, h, Palette::new(&colors))?;
    let err = |e: DrawingAreaErrorKind<_>| anyhow!("drawing an animation frame: {e}");
    let caption = {
        let mut c = format!("r = {} m, body 2l = {} m", shown(r), shown(2.0 * l));
        if wheel_zoom > 1.01 {
            c.push_str(&format!("; wheel drawn {wheel_zoom:.1}× larger for visibility"));
        }
        if top.is_some() {
            c.push_str("; x: arc length");
        }
        c
    };
    let draw_frame = |tk: f64, rgb: &mut [u8]| -> Result<()> {
        let x = interp(&a.t[..n], &a.x[..n], tk);
        let th = interp(&a.t[..n], &a.theta[..n], tk);
        let xr = a.x_ref.as_ref().map(|v| interp(&a.t[..n], v, tk));
        // White background by memset: much faster than a filled rectangle, in debug builds too.
        rgb.fill(255);
        {
            let root = super::text::Bitmap::new(rgb, (full_w, h)).into_drawing_area();
            let cam = x; // the window follows the robot
            let px = |xx: f64| (w as f64 / 2.0 + (xx - cam) * scale).round() as i32;
            let py = |yy: f64| yy.round() as i32;
            // Header: title and time stamp.
            root.draw(&Text::new(a.title.clone(), (14, 12), font(17))).map_err(err)?;
            root.draw(&Text::new(
                format!("t = {tk:6.2} s"),
                (w as i32 - 14, 12),
                font(20).pos(Pos::new(HPos::Right, VPos::Top)),
            ))
            .map_err(err)?;
            // Ground with marks.
            let gy = py(ground_y);
            root.draw(&PathElement::new(vec![(0, gy), (w as i32, gy)], line(GROUND, 2))).map_err(err)?;
            let first = ((cam - view_w) / minor).floor() as i64;
            let last = ((cam + view_w) / minor).ceil() as i64;
            for m in first..=last {
                let xm = m as f64 * minor;
                let qx = px(xm);
                if qx < -40 || qx > w as i32 + 40 {
                    continue;
                }
                let major = m.rem_euclid(5) == 0;
                let len = if major { 12 } else { 6 };
                root.draw(&PathElement::new(vec![(qx, gy), (qx, gy + len)], line(GROUND, 1))).map_err(err)?;
                if major {
                    root.draw(&Text::new(
                        format!("{} m", fmt_m(xm, main_step)),
                        (qx, gy + 15),
                        font(14).color(&GROUND).pos(Pos::new(HPos::Center, VPos::Top)),
                    ))
                    .map_err(err)?;
                }
            }
            // The target: a flag.
            if let Some(tg) = a.target {
                let qx = px(tg);
                if (-60..w as i32 + 60).contains(&qx) {
                    let top = py(main_top + 14.0);
                    root.draw(&PathElement::new(vec![(qx, gy), (qx, top)], line(TARGET, 2))).map_err(err)?;
                    root.draw(&Polygon::new(
                        vec![(qx, top), (qx + 26, top + 9), (qx, top + 18)],
                        TARGET.filled(),
                    ))
                    .map_err(err)?;
                    root.draw(&Text::new(
                        format!("target {} m", shown(tg)),
                        (qx + 30, top + 2),
                        font(15).color(&TARGET),
                    ))
                    .map_err(err)?;
                }
            }
            // The reference: a triangle under the ground line.
            if let Some(xr) = xr {
                let qx = px(xr);
                root.draw(&Polygon::new(
                    vec![(qx, gy + 2), (qx - 7, gy + 13), (qx + 7, gy + 13)],
                    REF.filled(),
                ))
                .map_err(err)?;
            }
            // The robot.
            let cx = px(x);
            let cy = py(ground_y - wheel_px);
            let len = 2.0 * l * scale;
            let tip = (cx + (len * th.sin()).round() as i32, cy - (len * th.cos()).round() as i32);
            let com =
                (cx + (0.5 * len * th.sin()).round() as i32, cy - (0.5 * len * th.cos()).round() as i32);
            root.draw(&PathElement::new(vec![(cx, cy), tip], line(BODY, 7))).map_err(err)?;
            root.draw(&Circle::new(com, 6, WHITE.filled())).map_err(err)?;
            root.draw(&Circle::new(com, 6, line(BODY, 2))).map_err(err)?;
            let rr = wheel_px.round() as i32;
            root.draw(&Circle::new((cx, cy), rr, WHEEL_FILL.filled())).map_err(err)?;
            root.draw(&Circle::new((cx, cy), rr, line(WHEEL, 2))).map_err(err)?;
            // Rolling without slip: the wheel turns by x / r (clockwise when moving toward +x).
            let phi = x / r;
            let spoke =
                (cx + (wheel_px * phi.sin()).round() as i32, cy - (wheel_px * phi.cos()).round() as i32);
            root.draw(&PathElement::new(vec![(cx, cy), spoke], line(WHEEL, 3))).map_err(err)?;
            root.draw(&Circle::new((cx, cy), 3, WHEEL.filled())).map_err(err)?;
            // Readout and caption.
            root.draw(&Text::new(
                format!("x = {x:6.3} m   θ = {th:+.3} rad"),
                (14, 36),
                font(15).color(&RGBColor(70, 70, 70)),
            ))
            .map_err(err)?;
            root.draw(&Text::new(
                caption.clone(),
                (14, py(main_bottom) + 2),
                font(13).color(&RGBColor(110, 110, 110)),
            ))
            .map_err(err)?;
            if xr.is_some() {
                let y = py(main_bottom) + 2;
                let x0 = w as i32 - 140;
                root.draw(&Polygon::new(
                    vec![(x0, y + 13), (x0 + 6, y + 3), (x0 + 12, y + 13)],
                    REF.filled(),
                ))
                .map_err(err)?;
                root.draw(&Text::new(
                    "reference x_ref",
                    (x0 + 18, y),
                    font(13).color(&RGBColor(110, 110, 110)),
                ))
                .map_err(err)?;
            }
            // Overview strip: the whole track, the window, the robot and the target.
            let y = py(strip_y);
            root.draw(&Rectangle::new(
                [(0, py(h as f64 - strip_h - 6.0)), (w as i32, h as i32)],
                STRIP.filled(),
            ))
            .map_err(err)?;
            let (wx0, wx1) = (sx(cam - view_w / 2.0).round() as i32, sx(cam + view_w / 2.0).round() as i32);
            root.draw(&Rectangle::new([(wx0, y - 16), (wx1.max(wx0 + 2), y + 4)], WHITE.filled()))
                .map_err(err)?;
            root.draw(&Rectangle::new([(wx0, y - 16), (wx1.max(wx0 + 2), y + 4)], line(GROUND, 1)))
                .map_err(err)?;
            root.draw(&PathElement::new(vec![(sx(lo) as i32, y), (sx(hi) as i32, y)], line(GROUND, 1)))
                .map_err(err)?;
            let first = (lo / strip_step).ceil() as i64;
            let last = (hi / strip_step).floor() as i64;
            for m in first..=last {
                let xm = m as f64 * strip_step;
                let qx = sx(xm).round() as i32;
                root.draw(&PathElement::new(vec![(qx, y), (qx, y + 5)], line(GROUND, 1))).map_err(err)?;
                root.draw(&Text::new(
                    fmt_m(xm, strip_step),
                    (qx, y + 7),
                    font(12).color(&GROUND).pos(Pos::new(HPos::Center, VPos::Top)),
                ))
                .map_err(err)?;
            }
            if let Some(tg) = a.target {
                let qx = sx(tg).round() as i32;
                root.draw(&PathElement::new(vec![(qx, y), (qx, y - 18)], line(TARGET, 2))).map_err(err)?;
                root.draw(&Polygon::new(
                    vec![(qx, y - 18), (qx + 10, y - 14), (qx, y - 10)],
                    TARGET.filled(),
                ))
                .map_err(err)?;
            }
            let qx = sx(x).round() as i32;
            root.draw(&PathElement::new(
                vec![
                    (qx, y - 4),
                    (qx + (12.0 * th.sin()).round() as i32, y - 4 - (12.0 * th.cos()).round() as i32),
                ],
                line(BODY, 3),
            ))
            .map_err(err)?;
            root.draw(&Circle::new((qx, y - 3), 3, WHEEL.filled())).map_err(err)?;
            root.draw(&Text::new("m", (w as i32 - 30, y + 7), font(12).color(&GROUND))).map_err(err)?;
            root.present().map_err(err)?;
        }
        if let Some(panel) = &top {
            // Clear what the side view drew past its edge, then draw the top view there.
            let side = w as usize * 3;
            for row in rgb.chunks_exact_mut(full_w as usize * 3) {
                row[side..].fill(255);
            }
            let root = super::text::Bitmap::new(rgb, (full_w, h)).into_drawing_area();
            panel.draw(&root.clone().shrink((w, 0), (h, h)), tk).map_err(err)?;
            root.present().map_err(err)?;
        }
        Ok(())
    };
    // Frames are drawn in batches on all cores, then diffed and compressed in order.
    let threads = threads();
    let batch = 16 * threads;
    let size = full_w as usize * h as usize * 3;
    for (b, chunk) in times.chunks(batch).enumerate() {
        let per = chunk.len().div_ceil(threads);
        let mut drawn: Vec<Result<Vec<Vec<u8>>>> = Vec::new();
        std::thread::scope(|s| {
            let handles: Vec<_> = chunk
                .chunks(per)
                .map(|part| {
                    s.spawn(|| -> Result<Vec<Vec<u8>>> {
                        part.iter()
                            .map(|&tk| {
                                let mut rgb = vec![0u8; size];
                                draw_frame(tk, &mut rgb).map(|()| rgb)
                            })
                            .collect()
                    })
                })
                .collect();
            drawn = handles
                .into_iter()
                .map(|h| h.join().unwrap_or_else(|_| Err(anyhow!("a frame-drawing thread panicked"))))
                .collect();
        });
        let mut frames = Vec::with_capacity(chunk.len());
        for part in drawn {
            frames.extend(part?);
        }
        let first = b * batch;
        out.frames(frames.into_iter().enumerate().map(|(i, f)| (f, delays[first + i])).collect())?;
    }
    // Hold the final state for two seconds before the loop starts again.
    out.hold(200);
    out.finish()
}
