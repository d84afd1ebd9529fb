//! The top view as one panel of an animation frame: the path, the track so far, the robot now
//! (axle, wheels, heading arrow), the start, the first wheel lift once it has happened, and a
//! scale bar. Everything that does not depend on the frame's time is worked out once.

use super::{INK, MIN_HALF_AXLE, START, equal_ranges, extent, glyph, metres, pose_at, segments};
use crate::plot::draw::{DResult, GUIDE, PALETTE, font, line, nice_step};
use crate::plot::turning::{LIFT, lift_label};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use twip_sim::spatial::WheelLift;

/// What the top panel of a spatial run's animation shows, beside the side view.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    /// Axle midpoint `X` \[m\] at each sample.
    pub x: Vec<f64>,
    /// Axle midpoint `Y` \[m\] at each sample.
    pub y: Vec<f64>,
    /// Heading ψ \[rad\] at each sample.
    pub psi: Vec<f64>,
    /// The path's reference points `(X_ref, Y_ref)` \[m\], if the run follows a path.
    pub path: Option<(Vec<f64>, Vec<f64>)>,
    /// Track width \[m\], if known (the robot is then drawn to scale, or larger and says so).
    pub track_width: Option<f64>,
    /// The first wheel lift, if one would lift.
    pub lift: Option<WheelLift>,
}

/// A [`Track`] laid out in a panel of known size, ready to draw at any time.
#[derive(Clone, Debug)]
pub struct Panel {
    size: (i32, i32),
    t: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    psi: Vec<f64>,
    /// Top-left corner of the plotting box in metres (`x0`, `y1`), and pixels per metre.
    origin: (f64, f64),
    scale: f64,
    /// Left and top of the plotting box \[px\].
    at: (f64, f64),
    path: Vec<Vec<(i32, i32)>>,
    /// The track in pixels (consecutive repeats dropped), each point with its time.
    trail: Vec<(f64, (i32, i32))>,
    start: Option<(i32, i32)>,
    half: f64,
    lift: Option<(f64, (i32, i32), String)>,
    /// Scale bar: its length in metres and pixels.
    bar: (f64, i32),
    note: &'static str,
}

/// Margins of the plotting box inside the panel: left, right, top, bottom \[px\].
const BOX: (f64, f64, f64, f64) = (14.0, 14.0, 34.0, 44.0);

impl Panel {
    /// Lays out `track` (sampled at times `t`) in a panel `size` pixels large.
    #[must_use]
    pub fn new(track: &Track, t: &[f64], size: (u32, u32)) -> Self {
        let n = t.len().min(track.x.len()).min(track.y.len()).min(track.psi.len());
        let (t, x, y, psi) = (&t[..n], &track.x[..n], &track.y[..n], &track.psi[..n]);
        let actual = segments(x, y);
        let path = track.path.as_ref().map(|(a, b)| segments(a, b)).unwrap_or_default();
        let d = track.track_width.filter(|d| d.is_finite() && *d > 0.0);
        let mut b = extent(actual.iter().chain(&path).flatten());
        if let Some(d) = d {
            b = [b[0] - 0.75 * d, b[1] + 0.75 * d, b[2] - 0.75 * d, b[3] + 0.75 * d];
        }
        let (w, h) = (f64::from(size.0), f64::from(size.1));
        let (pw, ph) = ((w - BOX.0 - BOX.1).max(10.0), (h - BOX.2 - BOX.3).max(10.0));
        let fixed = 0.035 * pw.min(ph);
        let margin = 1.5 * fixed.max(MIN_HALF_AXLE) + 6.0;
        let ((x0, x1), (_, y1), scale) = equal_ranges(b, (pw, ph), margin);
        let at = (BOX.0, BOX.2);
        let to_px = |p: (f64, f64)| {
            ((at.0 + (p.0 - x0) * scale).round() as i32, (at.1 + (y1 - p.1) * scale).round() as i32)
        };
        let path = path
            .iter()
            .map(|s| {
                let mut v: Vec<(i32, i32)> = s.iter().map(|&p| to_px(p)).collect();
                v.dedup();
                v
            })
            .collect();
        let mut trail: Vec<(f64, (i32, i32))> = Vec::new();
        for (k, (&xx, &yy)) in x.iter().zip(y).enumerate() {
            if xx.is_finite() && yy.is_finite() {
                let q = to_px((xx, yy));
                if trail.last().is_none_or(|l| l.1 != q) {
                    trail.push((t[k], q));
                }
            }
        }
        let (half, note) = match d {
            Some(d) if 0.5 * d * scale >= MIN_HALF_AXLE => (0.5 * d * scale, "robot to scale"),
            Some(_) => (MIN_HALF_AXLE, "robot enlarged"),
            None => (fixed, "robot not to scale"),
        };
        let lift = track.lift.as_ref().map(|l| {
            let p = pose_at(t, x, y, psi, l.t);
            (l.t, to_px((p.x, p.y)), lift_label(l))
        });
        let len = nice_step(0.3 * (x1 - x0), 1.0);
        Self {
            size: (size.0 as i32, size.1 as i32),
            t: t.to_vec(),
            x: x.to_vec(),
            y: y.to_vec(),
            psi: psi.to_vec(),
            origin: (x0, y1),
            scale,
            at,
            path,
            start: trail.first().map(|p| p.1),
            trail,
            half,
            lift,
            bar: (len, (len * scale).round() as i32),
            note,
        }
    }

    /// Draws the panel at time `tk` on `area` (its size as given to [`Panel::new`]), over
    /// whatever is there: the caller clears it first.
    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, tk: f64) -> DResult<DB> {
        let (w, h) = self.size;
        let grey = RGBColor(110, 110, 110);
        area.draw(&PathElement::new(vec![(0, 0), (0, h)], line(GUIDE, 1)))?;
        area.draw(&Text::new("top view", (14, 12), font(15).color(&grey)))?;
        let (bx0, by0) = (self.at.0 as i32, self.at.1 as i32);
        let (bx1, by1) = (w - BOX.1 as i32, h - BOX.3 as i32);
        area.draw(&Rectangle::new([(bx0, by0), (bx1, by1)], line(RGBColor(200, 200, 200), 1)))?;
        for seg in &self.path {
            area.draw(&DashedPathElement::new(seg.iter().copied(), 8, 5, line(GUIDE, 2)))?;
        }
        let now = pose_at(&self.t, &self.x, &self.y, &self.psi, tk);
        let c = (
            self.at.0 + (now.x - self.origin.0) * self.scale,
            self.at.1 + (self.origin.1 - now.y) * self.scale,
        );
        let k = self.trail.partition_point(|p| p.0 <= tk);
        let mut pts: Vec<(i32, i32)> = self.trail[..k].iter().map(|p| p.1).collect();
        if now.x.is_finite() && now.y.is_finite() {
            pts.push((c.0.round() as i32, c.1.round() as i32));
        }
        area.draw(&PathElement::new(pts, line(PALETTE[0], 2)))?;
        if let Some(s) = self.start {
            area.draw(&Circle::new(s, 6, line(START, 2)))?;
        }
        if let Some((_, q, label)) = self.lift.as_ref().filter(|l| tk >= l.0) {
            area.draw(&(EmptyElement::at(*q) + Cross::new((0, 0), 7, line(LIFT, 3))))?;
            area.draw(&Text::new(
                label.clone(),
                (w - 14, 12),
                font(14).color(&LIFT).pos(Pos::new(HPos::Right, VPos::Top)),
            ))?;
        }
        if c.0.is_finite() && c.1.is_finite() {
            glyph(area, c, now.psi, self.half, INK, PALETTE[0])?;
        }
        // Scale bar and how the robot is drawn.
        let (len, px) = self.bar;
        let y = h - 22;
        area.draw(&PathElement::new(vec![(bx0, y), (bx0 + px, y)], line(INK, 2)))?;
        for xe in [bx0, bx0 + px] {
            area.draw(&PathElement::new(vec![(xe, y - 4), (xe, y + 4)], line(INK, 1)))?;
        }
        area.draw(&Text::new(
            format!("{} m · {}", metres(len, len), self.note),
            (bx0 + px + 8, y),
            font(13).color(&grey).pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
        Ok(())
    }
}
