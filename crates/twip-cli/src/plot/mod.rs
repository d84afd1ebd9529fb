//! Figures: data in, files out.
//!
//! Every figure is first prepared as a [`Figure`] (owned data and layout, no drawing yet), then
//! rendered to PNG (plotters' bitmap backend, text through `ab_glyph` with the embedded DejaVu Sans,
//! so no system font library is needed) or SVG (text left to the viewer's fonts). Rendering is
//! deterministic: the same data gives byte-identical files (no timestamps, no hash-map order).
//! The only numerics here are the ones drawing needs: axis ranges, tick steps, decimation of long
//! series to what a pixel column can show, histogram bins and contour lines.
//!
//! - [`response`]: the paper's figure layout (θ, θ − θ_ref, x with target and x_ref, ẋ, τ);
//! - [`internals`]: the controller signals beyond the fixed columns, one panel per group of one
//!   unit (`signals.rs` says what each signal is);
//! - [`overlay`]: several runs in the response layout, one fixed style per controller kind, the
//!   axes set by the runs that did not fall;
//! - [`heatmap()`]: a continuous or categorical grid over two axes, with contour and guide lines;
//! - [`histogram`] and [`ecdf`]: distributions of a sample (Monte Carlo sweeps);
//! - [`top_view()`] and [`turning()`]: a spatial run seen from above at one scale on both axes,
//!   and its path errors, heading, wheel torques and normal forces over time.

mod draw;
mod font;
mod gif;
mod heatmap;
pub mod identify;
mod legend;
pub mod robot;
mod signals;
mod stack;
mod stats;
mod svg;
#[cfg(test)]
pub(crate) mod tests;
mod text;
mod top_view;
mod turning;

use crate::output::write_atomic;
use anyhow::{Context, Result, anyhow, bail};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

pub use heatmap::{Heatmap, OUTCOME, Scale, heatmap};
pub use stack::{OverlayRun, internals, overlay, response};
pub use stats::{Distribution, ecdf, histogram};
pub use top_view::{Track, top_view};
pub use turning::turning;

/// What a time-series figure says about its run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Meta {
    /// The title (the scenario name).
    pub title: String,
    /// One line of gains and parameters (wrapped if long).
    pub subtitle: String,
    /// The position target \[m\], drawn as a horizontal line in the x panel.
    pub target: Option<f64>,
    /// The controller kind (its internal signals' units depend on it; `None`: unknown).
    pub kind: Option<String>,
    /// The run is open loop: it follows no reference, so neither `x_ref` nor the target is drawn.
    pub open_loop: bool,
}

/// An output file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Portable Network Graphics (RGB, 8 bit).
    Png,
    /// Scalable Vector Graphics.
    Svg,
}

impl Format {
    /// The format named by a path's extension (`.png` or `.svg`, any case).
    pub fn from_path(path: &Path) -> Result<Self> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("png") => Ok(Self::Png),
            Some("svg") => Ok(Self::Svg),
            _ => bail!("{}: the figure's file name must end in .png or .svg", path.display()),
        }
    }

    /// The file extension.
    #[must_use]
    pub fn extension(self) -> &'static str {
        match self {
            Self::Png => "png",
            Self::Svg => "svg",
        }
    }
}

/// A prepared figure: render it with [`Figure::render`] or write it with [`Figure::save`].
#[derive(Clone, Debug)]
pub struct Figure {
    width: u32,
    height: u32,
    kind: Kind,
}

#[derive(Clone, Debug)]
enum Kind {
    Stack(stack::Stack),
    Heatmap(Box<heatmap::Heatmap>),
    Distribution(stats::Plot),
    TopView(Box<top_view::TopView>),
}

impl Figure {
    /// Width and height in pixels.
    #[cfg(test)]
    #[must_use]
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// A stacked figure's panels: axis range and key, top to bottom (empty for other figures).
    #[cfg(test)]
    pub(crate) fn panels(&self) -> Vec<((f64, f64), draw::Key)> {
        match &self.kind {
            Kind::Stack(s) => s.panels(),
            _ => Vec::new(),
        }
    }

    /// The figure as the bytes of a PNG or SVG file.
    pub fn render(&self, format: Format) -> Result<Vec<u8>> {
        font::register()?;
        let (w, h) = (self.width, self.height);
        match format {
            Format::Png => {
                let mut rgb = vec![0u8; w as usize * h as usize * 3];
                {
                    let root = text::Bitmap::new(&mut rgb, (w, h)).into_drawing_area();
                    self.draw_on(&root).map_err(|e| anyhow!("drawing the figure: {e}"))?;
                    root.present().map_err(|e| anyhow!("drawing the figure: {e}"))?;
                }
                encode_png(&rgb, w, h)
            }
            Format::Svg => {
                let mut svg = String::new();
                let images = std::rc::Rc::default();
                {
                    let root =
                        svg::Svg::new(&mut svg, (w, h), std::rc::Rc::clone(&images)).into_drawing_area();
                    self.draw_on(&root).map_err(|e| anyhow!("drawing the figure: {e}"))?;
                    root.present().map_err(|e| anyhow!("drawing the figure: {e}"))?;
                }
                let mut svg = svg::embed(&svg, &images.borrow());
                if !svg.ends_with('\n') {
                    svg.push('\n');
                }
                Ok(svg.into_bytes())
            }
        }
    }

    /// Writes the figure to `path` (PNG or SVG by extension) atomically.
    pub fn save(&self, path: &Path) -> Result<()> {
        let bytes = self.render(Format::from_path(path)?)?;
        write_atomic(path, &bytes).with_context(|| format!("writing the figure {}", path.display()))
    }

    /// Writes `dir/stem.png` and `dir/stem.svg`; returns both paths.
    pub fn save_pair(&self, dir: &Path, stem: &str) -> Result<[PathBuf; 2]> {
        let paths = [Format::Png, Format::Svg].map(|f| dir.join(format!("{stem}.{}", f.extension())));
        for p in &paths {
            self.save(p)?;
        }
        Ok(paths)
    }

    /// The figure as an RGB buffer, with the plotting areas it drew (for tests).
    #[cfg(test)]
    pub(crate) fn render_rgb(&self) -> Result<(Vec<u8>, draw::Areas)> {
        font::register()?;
        let (w, h) = (self.width, self.height);
        let mut rgb = vec![0u8; w as usize * h as usize * 3];
        let areas = {
            let root = text::Bitmap::new(&mut rgb, (w, h)).into_drawing_area();
            let a = self.draw_on(&root).map_err(|e| anyhow!("drawing the figure: {e}"))?;
            root.present().map_err(|e| anyhow!("drawing the figure: {e}"))?;
            a
        };
        Ok((rgb, areas))
    }

    fn draw_on<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
    ) -> draw::DResult<DB, draw::Areas> {
        root.fill(&WHITE)?;
        match &self.kind {
            Kind::Stack(s) => s.draw(root),
            Kind::Heatmap(h) => h.draw(root),
            Kind::Distribution(p) => p.draw(root),
            Kind::TopView(v) => v.draw(root),
        }
    }
}

/// Encodes an RGB buffer as PNG (deterministic: fixed filter and compression).
pub(super) fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>> {
    let mut out = Vec::with_capacity(rgb.len() / 16);
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Default);
        enc.set_filter(png::FilterType::Paeth);
        let mut wr = enc.write_header().context("encoding PNG")?;
        wr.write_image_data(rgb).context("encoding PNG")?;
        wr.finish().context("encoding PNG")?;
    }
    Ok(out)
}
