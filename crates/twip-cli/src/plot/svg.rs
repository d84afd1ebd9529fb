//! SVG with raster layers: plotters' SVG backend, except that a bitmap (the smooth cells of a
//! continuous heatmap) becomes one embedded PNG `<image>` instead of one rectangle per pixel, as
//! plotting programs embed an image layer in a vector figure.
//!
//! plotters 0.3.7 writes a bitmap into SVG only with its `image` feature (a dependency twip does
//! not otherwise need) and draws it pixel by pixel without it. This wrapper passes every call to
//! [`SVGBackend`] but `blit_bitmap`, which draws a placeholder rectangle of a reserved colour and
//! keeps the PNG; [`embed`] then puts each image where its placeholder is, so the layer keeps its
//! place in the drawing order (under contours, guides and the frame).

use crate::output::base64;
use plotters::prelude::*;
use plotters_backend::{BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind};
use std::cell::RefCell;
use std::rc::Rc;

/// The reserved colour of a placeholder (no figure draws it otherwise).
const PLACEHOLDER: &str = "fill=\"#010203\"";

/// An SVG backend whose bitmaps become `<image>` elements (after [`embed`]).
pub struct Svg<'a> {
    inner: SVGBackend<'a>,
    images: Rc<RefCell<Vec<String>>>,
}

impl<'a> Svg<'a> {
    /// Writes into `buf`; the images it is given are collected in `images`, in drawing order.
    pub fn new(buf: &'a mut String, size: (u32, u32), images: Rc<RefCell<Vec<String>>>) -> Self {
        Self { inner: SVGBackend::with_string(buf, size), images }
    }
}

/// Replaces each placeholder of `svg` by its image, in order.
#[must_use]
pub fn embed(svg: &str, images: &[String]) -> String {
    let mut out = String::with_capacity(svg.len() + images.iter().map(String::len).sum::<usize>());
    let mut rest = svg;
    for img in images {
        let Some(at) = rest.find(PLACEHOLDER) else { break };
        let (Some(open), Some(close)) = (rest[..at].rfind("<rect"), rest[at..].find("/>")) else { break };
        out.push_str(&rest[..open]);
        out.push_str(img);
        rest = &rest[at + close + 2..];
    }
    out.push_str(rest);
    out
}

impl DrawingBackend for Svg<'_> {
    type ErrorType = <SVGBackend<'static> as DrawingBackend>::ErrorType;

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

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.fill_polygon(vert, style)
    }

    fn estimate_text_size<TStyle: BackendTextStyle>(
        &self,
        text: &str,
        style: &TStyle,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        self.inner.estimate_text_size(text, style)
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_text(text, style, pos)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        (w, h): (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let png = super::encode_png(src, w, h).map_err(|e| {
            DrawingErrorKind::DrawingError(std::io::Error::other(format!("encoding an image layer: {e}")))
        })?;
        self.images.borrow_mut().push(format!(
            "<image x=\"{}\" y=\"{}\" width=\"{w}\" height=\"{h}\" preserveAspectRatio=\"none\" href=\"data:image/png;base64,{}\"/>",
            pos.0,
            pos.1,
            base64(&png)
        ));
        let mark = RGBColor(1, 2, 3).filled();
        self.inner.draw_rect(pos, (pos.0 + w as i32, pos.1 + h as i32), &mark, true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_and_embedding() {
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
        assert_eq!(base64(b"fooba"), "Zm9vYmE=");
        let svg = "<svg><rect x=\"0\"/><rect x=\"1\" fill=\"#010203\" stroke=\"none\"/><path/></svg>";
        assert_eq!(embed(svg, &["<image/>".into()]), "<svg><rect x=\"0\"/><image/><path/></svg>");
        assert_eq!(embed(svg, &[]), svg);
    }
}
