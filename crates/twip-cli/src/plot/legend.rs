//! Legends and line styles: legend boxes and the key band above a figure, dash patterns, and the
//! fixed colour and dash of each controller kind (stable across comparisons).

use super::draw::{DResult, GUIDE, LEGEND_SIZE, PALETTE, font, line};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// A corner of a plotting area, for a legend.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Corner {
    /// Top right.
    UpperRight,
    /// Bottom right.
    LowerRight,
}

/// What a legend entry shows beside its label.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Swatch {
    /// A solid line.
    Line,
    /// A dashed line.
    Dashed,
    /// A dotted line.
    Dotted,
    /// A filled box.
    Box,
}

/// One legend entry.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// The label.
    pub label: String,
    /// The colour.
    pub color: RGBColor,
    /// The swatch.
    pub swatch: Swatch,
    /// The line width of the swatch \[px\] (that of the series it stands for).
    pub width: u32,
}

const LEGEND_PAD: i32 = 8;
const LEGEND_SAMPLE: i32 = 30;

/// Width and height \[px\] of the legend box for `entries`.
#[must_use]
pub fn legend_size(entries: &[Entry]) -> (i32, i32) {
    let text = entries.iter().map(|e| super::text::width(LEGEND_SIZE as f64, &e.label)).fold(0.0, f64::max);
    let w = LEGEND_PAD * 3 + LEGEND_SAMPLE + text.ceil() as i32 + 2;
    let h = LEGEND_PAD * 2 + entries.len() as i32 * (LEGEND_SIZE as i32 + 8) - 8;
    (w, h)
}

/// Draws a legend box in `corner` of the plotting area `area` (pixels, inclusive).
pub fn legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    area: [i32; 4],
    corner: Corner,
    entries: &[Entry],
) -> DResult<DB> {
    if entries.is_empty() {
        return Ok(());
    }
    let (w, h) = legend_size(entries);
    let m = 10;
    let x0 = area[2] - m - w;
    let y0 = match corner {
        Corner::UpperRight => area[1] + m,
        Corner::LowerRight => area[3] - m - h,
    };
    root.draw(&Rectangle::new([(x0, y0), (x0 + w, y0 + h)], WHITE.mix(0.92).filled()))?;
    root.draw(&Rectangle::new([(x0, y0), (x0 + w, y0 + h)], line(GUIDE, 1)))?;
    let left = Pos::new(HPos::Left, VPos::Center);
    for (k, e) in entries.iter().enumerate() {
        let y = y0 + LEGEND_PAD + k as i32 * (LEGEND_SIZE as i32 + 8) + LEGEND_SIZE as i32 / 2;
        let (sx0, sx1) = (x0 + LEGEND_PAD, x0 + LEGEND_PAD + LEGEND_SAMPLE);
        swatch(root, e, (sx0, sx1), y)?;
        root.draw(&Text::new(e.label.clone(), (sx1 + LEGEND_PAD, y), font(LEGEND_SIZE).pos(left)))?;
    }
    Ok(())
}

/// Draws the sample of a legend entry between `sx0` and `sx1` at height `y`.
fn swatch<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    e: &Entry,
    (sx0, sx1): (i32, i32),
    y: i32,
) -> DResult<DB> {
    let pen = line(e.color, e.width.max(1));
    match e.swatch {
        Swatch::Line => root.draw(&PathElement::new(vec![(sx0, y), (sx1, y)], pen))?,
        Swatch::Dashed => {
            root.draw(&PathElement::new(vec![(sx0, y), (sx0 + 11, y)], pen))?;
            root.draw(&PathElement::new(vec![(sx1 - 11, y), (sx1, y)], pen))?;
        }
        Swatch::Dotted => {
            for k in 0..4 {
                let x = sx0 + 1 + k * 9;
                root.draw(&PathElement::new(vec![(x, y), (x + 2, y)], pen))?;
            }
        }
        Swatch::Box => {
            root.draw(&Rectangle::new([(sx0 + 4, y - 6), (sx1 - 4, y + 6)], e.color.mix(0.6).filled()))?;
            root.draw(&Rectangle::new([(sx0 + 4, y - 6), (sx1 - 4, y + 6)], line(e.color, 1)))?;
        }
    }
    Ok(())
}

/// How a series' line is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Dash {
    /// Unbroken.
    Solid,
    /// 10 px dashes, 6 px gaps.
    Dashed,
    /// 2 px dots, 6 px gaps.
    Dotted,
}

impl Dash {
    /// The legend swatch of a line drawn this way.
    #[must_use]
    pub fn swatch(self) -> Swatch {
        match self {
            Self::Solid => Swatch::Line,
            Self::Dashed => Swatch::Dashed,
            Self::Dotted => Swatch::Dotted,
        }
    }
}

/// Okabe–Ito colours by name, for the run styles.
const INK: RGBColor = RGBColor(0, 0, 0);
const BLUE: RGBColor = PALETTE[0];
const VERMILLION: RGBColor = PALETTE[1];
const GREEN: RGBColor = PALETTE[2];
const PURPLE: RGBColor = PALETTE[3];
const ORANGE: RGBColor = PALETTE[4];
const SKY: RGBColor = PALETTE[5];

/// The line of every shipped closed-loop kind in a comparison, keyed by the kind's name so that a
/// controller looks the same in every figure whatever the order or number of runs: families share
/// a colour and differ in the dash (the paper's cascade and its Slotine–Li twin, LQR and its
/// discrete twin, the fuzzy balance law alone and with PD).
pub const KIND_STYLES: [(&str, RGBColor, Dash); 11] = [
    ("adaptive_robust_fuzzy", INK, Dash::Solid),
    ("slotine_li", INK, Dash::Dashed),
    ("robust", VERMILLION, Dash::Solid),
    ("fuzzy", GREEN, Dash::Solid),
    ("pd_fuzzy", GREEN, Dash::Dashed),
    ("lqr", BLUE, Dash::Solid),
    ("dlqr", BLUE, Dash::Dashed),
    ("pole_placement", SKY, Dash::Solid),
    ("takagi_sugeno", SKY, Dash::Dashed),
    ("pid", ORANGE, Dash::Solid),
    ("feedback_linearization", PURPLE, Dash::Solid),
];

/// Styles no shipped kind uses, for kinds from outside (chosen by a hash of the name).
const SPARE_STYLES: [(RGBColor, Dash); 7] = [
    (VERMILLION, Dash::Dashed),
    (ORANGE, Dash::Dashed),
    (PURPLE, Dash::Dashed),
    (BLUE, Dash::Dotted),
    (VERMILLION, Dash::Dotted),
    (GREEN, Dash::Dotted),
    (PURPLE, Dash::Dotted),
];

/// The colour and dash of a run of controller `kind` in a comparison: fixed per shipped kind
/// ([`KIND_STYLES`]), and a deterministic spare style (FNV-1a of the name) for any other.
#[must_use]
pub fn kind_style(kind: &str) -> (RGBColor, Dash) {
    if let Some((_, c, d)) = KIND_STYLES.iter().find(|(k, _, _)| *k == kind) {
        return (*c, *d);
    }
    let h =
        kind.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3));
    SPARE_STYLES[(h % SPARE_STYLES.len() as u64) as usize]
}

/// A key above a plotting area: a caption (left), legend entries in a grid of equal columns
/// (right-aligned; on the caption's row when they fit beside it), then one line per note
/// (left-aligned). Drawn outside the data.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Key {
    /// What the panel shows, in words.
    pub caption: Option<String>,
    /// Legend entries.
    pub entries: Vec<Entry>,
    /// Lines of text (e.g. which curves leave the axes).
    pub notes: Vec<String>,
}

const KEY_ROW: i32 = LEGEND_SIZE as i32 + 8;
const KEY_GAP: i32 = 22;

/// The row layout of a [`Key`].
struct KeyLayout {
    cols: usize,
    col: i32,
    /// The entries start on the caption's row.
    shared: bool,
    /// Rows in all.
    rows: usize,
}

impl Key {
    /// `true` when there is nothing to draw.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.caption.is_none() && self.entries.is_empty() && self.notes.is_empty()
    }

    fn layout(&self, width: i32) -> KeyLayout {
        let col = self
            .entries
            .iter()
            .map(|e| {
                LEGEND_SAMPLE + LEGEND_PAD + super::text::width(LEGEND_SIZE as f64, &e.label).ceil() as i32
            })
            .max()
            .unwrap_or(0)
            + KEY_GAP;
        let n = self.entries.len();
        let cols = ((width + KEY_GAP) / col.max(1)).clamp(1, n.max(1) as i32) as usize;
        let entry_rows = n.div_ceil(cols);
        let caption_w = self.caption.as_ref().map_or(0, |c| caption_width(c) + KEY_GAP);
        let shared = entry_rows == 1 && caption_w + n as i32 * col - KEY_GAP <= width;
        let caption_rows = usize::from(self.caption.is_some() && !shared);
        KeyLayout { cols, col, shared, rows: caption_rows + entry_rows + self.notes.len() }
    }

    /// The height \[px\] of the key over a plotting area `width` pixels wide (0 when empty).
    #[must_use]
    pub fn height(&self, width: u32) -> u32 {
        if self.is_empty() {
            return 0;
        }
        self.layout(width as i32).rows as u32 * KEY_ROW as u32 + 2
    }

    /// Draws the key in the band `[x0, x1]` from `y0` down; returns the rectangle it covers.
    pub fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        (x0, x1): (i32, i32),
        y0: i32,
    ) -> DResult<DB, [i32; 4]> {
        let KeyLayout { cols, col, shared, .. } = self.layout(x1 - x0);
        let used = (cols.min(self.entries.len()) as i32 * col - KEY_GAP).max(0);
        let left = Pos::new(HPos::Left, VPos::Center);
        let mut bounds = [i32::MAX, y0, i32::MIN, y0];
        let grow = |b: &mut [i32; 4], xa: i32, xb: i32, y: i32| {
            *b = [b[0].min(xa), b[1], b[2].max(xb), y + KEY_ROW / 2];
        };
        let mut row = 0;
        if let Some(c) = &self.caption {
            let y = y0 + KEY_ROW / 2;
            root.draw(&Text::new(c.clone(), (x0, y), font(LEGEND_SIZE).pos(left)))?;
            grow(&mut bounds, x0, x0 + caption_width(c), y);
            row = usize::from(!shared);
        }
        for (k, e) in self.entries.iter().enumerate() {
            let (r, c) = ((row + k / cols) as i32, (k % cols) as i32);
            let (sx0, y) = (x1 - used + c * col, y0 + r * KEY_ROW + KEY_ROW / 2);
            let sx1 = sx0 + LEGEND_SAMPLE;
            swatch(root, e, (sx0, sx1), y)?;
            root.draw(&Text::new(e.label.clone(), (sx1 + LEGEND_PAD, y), font(LEGEND_SIZE).pos(left)))?;
            let w = super::text::width(LEGEND_SIZE as f64, &e.label).ceil() as i32;
            grow(&mut bounds, sx0, sx1 + LEGEND_PAD + w, y);
        }
        row += self.entries.len().div_ceil(cols);
        for n in &self.notes {
            let y = y0 + row as i32 * KEY_ROW + KEY_ROW / 2;
            root.draw(&Text::new(
                n.clone(),
                (x0, y),
                font(LEGEND_SIZE).color(&RGBColor(60, 60, 60)).pos(left),
            ))?;
            grow(&mut bounds, x0, x0 + caption_width(n), y);
            row += 1;
        }
        Ok(bounds)
    }
}

fn caption_width(text: &str) -> i32 {
    super::text::width(LEGEND_SIZE as f64, text).ceil() as i32
}
