//! Text for bitmaps: plotters' bitmap backend with our own glyph placement.
//!
//! plotters 0.3.7 draws `ab_glyph` text with each glyph's left side bearing dropped and the pen
//! position truncated per glyph, which spaces letters unevenly ("Lamb da") at figure sizes. This
//! wrapper passes every drawing call through to [`BitMapBackend`] except text, which it lays out
//! itself: sub-pixel pen positions, kerning, bearings, and the font size taken as pixels per em
//! (as SVG does, so the PNG and SVG of a figure have the same text size). It also turns
//! axis-parallel lines the right way round before passing them on (see `draw_line`).

use super::font;
use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use plotters::prelude::*;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind, FontTransform,
};

/// A bitmap backend with even letter spacing.
pub struct Bitmap<'a> {
    inner: BitMapBackend<'a>,
}

impl<'a> Bitmap<'a> {
    /// Draws into `buf` (RGB, `w × h × 3` bytes).
    pub fn new(buf: &'a mut [u8], size: (u32, u32)) -> Self {
        Self { inner: BitMapBackend::with_buffer(buf, size) }
    }
}

fn scale_for(face: &FontRef<'static>, em_px: f64) -> PxScale {
    let upem = face.units_per_em().unwrap_or(2048.0);
    PxScale::from(em_px as f32 * face.height_unscaled() / upem)
}

/// Width of `text` \[px\] at `em_px` pixels per em in the embedded font.
#[must_use]
pub fn width(em_px: f64, text: &str) -> f64 {
    f64::from(extent(font::face(), em_px, text).0)
}

/// Width and height (ascent − descent) of `text` at `em_px` pixels per em.
fn extent(face: &FontRef<'static>, em_px: f64, text: &str) -> (f32, f32) {
    let f = face.as_scaled(scale_for(face, em_px));
    let mut pen = 0f32;
    let mut prev = None;
    for c in text.chars() {
        let id = f.glyph_id(c);
        if let Some(p) = prev {
            pen += f.kern(p, id);
        }
        pen += f.h_advance(id);
        prev = Some(id);
    }
    (pen, f.ascent() - f.descent())
}

impl DrawingBackend for Bitmap<'_> {
    type ErrorType = <BitMapBackend<'static> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        // plotters-bitmap 0.3.7 fills a 1-pixel horizontal line as the rectangle from `from` to
        // `to`, which is empty when it runs right to left: contour lines (and any path drawn
        // leftwards) came out dotted. Draw every axis-parallel line in increasing order.
        let (from, to) = if (from.1 == to.1 && from.0 > to.0) || (from.0 == to.0 && from.1 > to.1) {
            (to, from)
        } else {
            (from, to)
        };
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.blit_bitmap(pos, size, src)
    }

    fn estimate_text_size<TStyle: BackendTextStyle>(
        &self,
        text: &str,
        style: &TStyle,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        let (w, h) = extent(font::face(), style.size(), text);
        Ok((w.ceil() as u32, h.ceil() as u32))
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 || text.is_empty() {
            return Ok(());
        }
        let face = font::face();
        let f = face.as_scaled(scale_for(face, style.size()));
        let (width, height) = extent(face, style.size(), text);
        let anchor = style.anchor();
        let dx = match anchor.h_pos {
            HPos::Left => 0.0,
            HPos::Center => -width / 2.0,
            HPos::Right => -width,
        };
        let dy = match anchor.v_pos {
            VPos::Top => 0.0,
            VPos::Center => -height / 2.0,
            VPos::Bottom => -height,
        };
        let trans: FontTransform = style.transform();
        let (w, h) = self.get_size();
        let mut pen = dx;
        let mut prev = None;
        let mut result = Ok(());
        for c in text.chars() {
            let id = f.glyph_id(c);
            if let Some(p) = prev {
                pen += f.kern(p, id);
            }
            prev = Some(id);
            let glyph = id.with_scale_and_position(f.scale(), point(pen, dy + f.ascent()));
            pen += f.h_advance(id);
            let Some(outline) = face.outline_glyph(glyph) else { continue };
            let b = outline.px_bounds();
            let inner = &mut self.inner;
            outline.draw(|gx, gy, coverage| {
                if result.is_err() || coverage <= 0.0 {
                    return;
                }
                let (x, y) = (b.min.x as i32 + gx as i32, b.min.y as i32 + gy as i32);
                let (x, y) = trans.transform(x, y);
                let (x, y) = (pos.0 + x, pos.1 + y);
                if x >= 0 && y >= 0 && (x as u32) < w && (y as u32) < h {
                    let alpha = color.alpha * f64::from(coverage.min(1.0));
                    result = inner.draw_pixel((x, y), BackendColor { alpha, rgb: color.rgb });
                }
            });
            std::mem::replace(&mut result, Ok(()))?;
        }
        result
    }
}
