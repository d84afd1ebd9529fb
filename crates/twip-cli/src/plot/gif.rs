//! A small animated-GIF writer for frames drawn with a known set of colours.
//!
//! plotters' own GIF backend quantizes every frame with NeuQuant and stores it whole, which is slow
//! (tens of ms a frame) and large. Our frames are drawn with a handful of colours plus their
//! anti-aliased blends with the background, so one fixed global palette (those colours blended
//! with white in 16 steps, a grey ramp and a coarse colour cube) is exact enough, and a 32³ lookup
//! table maps pixels to it quickly. Each frame stores only the rectangle that changed since the
//! previous one, unchanged pixels inside it transparent; identical frames merge into one longer
//! frame. LZW compression, the expensive part, runs on all cores; everything is integer
//! arithmetic and each frame's bytes depend only on the frames, so the file is byte-identical from
//! run to run and for any number of threads.

use anyhow::{Context, Result};
use gif::{DisposalMethod, Encoder, Frame, Repeat};
use std::borrow::Cow;

const TRANSPARENT: u8 = 255;

/// Worker threads for the parallel parts (rendering and compressing frames).
#[must_use]
pub fn threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get()).clamp(1, 8)
}

/// The fixed palette and a 32³ lookup table into it.
pub struct Palette {
    flat: Vec<u8>,
    lut: Vec<u8>,
}

fn colors(base: &[(u8, u8, u8)]) -> Vec<(u8, u8, u8)> {
    let mut p: Vec<(u8, u8, u8)> = Vec::new();
    let add = |c: (u8, u8, u8), p: &mut Vec<(u8, u8, u8)>| {
        if p.len() < 255 && !p.contains(&c) {
            p.push(c);
        }
    };
    for g in 0..=32u32 {
        let v = (g * 255 / 32) as u8;
        add((v, v, v), &mut p);
    }
    for &(r, g, b) in base {
        for k in 0..16u32 {
            let mix = |c: u8| ((c as u32 * (15 - k) + 255 * k) / 15) as u8;
            add((mix(r), mix(g), mix(b)), &mut p);
        }
    }
    // Whatever is left: a 5-level colour cube for stray blends between two colours.
    for r in 0..5u32 {
        for g in 0..5u32 {
            for b in 0..5u32 {
                add(((r * 255 / 4) as u8, (g * 255 / 4) as u8, (b * 255 / 4) as u8), &mut p);
            }
        }
    }
    p
}

impl Palette {
    /// A palette for frames drawn mostly in the `base` colours on white (at most 255 colours;
    /// index 255 is transparent).
    #[must_use]
    pub fn new(base: &[(u8, u8, u8)]) -> Self {
        let pal = colors(base);
        let mut flat = Vec::with_capacity(768);
        for i in 0..256 {
            let (r, g, b) = pal.get(i).copied().unwrap_or((255, 255, 255));
            flat.extend([r, g, b]);
        }
        let mut lut = vec![0u8; 1 << 15];
        for (key, slot) in lut.iter_mut().enumerate() {
            let c = |s: usize| (((key >> s) & 31) * 255 / 31) as i32;
            let (r, g, b) = (c(10), c(5), c(0));
            let mut best = (i32::MAX, 0u8);
            for (i, &(pr, pg, pb)) in pal.iter().enumerate() {
                let (dr, dg, db) = (r - pr as i32, g - pg as i32, b - pb as i32);
                // Weighted like the eye: green matters most.
                let d = 3 * dr * dr + 4 * dg * dg + 2 * db * db;
                if d < best.0 {
                    best = (d, i as u8);
                }
            }
            *slot = best.1;
        }
        Self { flat, lut }
    }

    /// Palette indices of an RGB buffer.
    #[must_use]
    pub fn index(&self, rgb: &[u8]) -> Vec<u8> {
        rgb.chunks_exact(3)
            .map(|p| {
                self.lut[((p[0] as usize >> 3) << 10) | ((p[1] as usize >> 3) << 5) | (p[2] as usize >> 3)]
            })
            .collect()
    }
}

/// Encodes RGB frames of one size into an animated GIF that loops forever.
pub struct GifWriter {
    enc: Encoder<Vec<u8>>,
    palette: Palette,
    w: usize,
    h: usize,
    /// The last frame shown (RGB).
    shown: Option<Vec<u8>>,
    /// The last frame, waiting for its final delay (uncompressed).
    pending: Option<Frame<'static>>,
}

/// The first and one-past-last pixel where rows `a` and `b` (RGB) differ, if they do. Compares
/// 16-pixel blocks first (a `memcmp`), so unchanged stretches cost little even in debug builds.
fn changed_span(a: &[u8], b: &[u8]) -> Option<(usize, usize)> {
    if a == b {
        return None;
    }
    const B: usize = 48;
    let n = a.len();
    let mut i = 0;
    while i + B <= n && a[i..i + B] == b[i..i + B] {
        i += B;
    }
    while a[i] == b[i] {
        i += 1;
    }
    let mut j = n;
    while j >= i + B && a[j - B..j] == b[j - B..j] {
        j -= B;
    }
    while a[j - 1] == b[j - 1] {
        j -= 1;
    }
    Some((i / 3, (j - 1) / 3 + 1))
}

impl GifWriter {
    /// A writer for `w × h` frames with this palette.
    pub fn new(w: u32, h: u32, palette: Palette) -> Result<Self> {
        let mut enc =
            Encoder::new(Vec::new(), w as u16, h as u16, &palette.flat).context("starting the GIF")?;
        enc.set_repeat(Repeat::Infinite).context("starting the GIF")?;
        Ok(Self { enc, palette, w: w as usize, h: h as usize, shown: None, pending: None })
    }

    /// The part of `rgb` that differs from the frame shown, as palette indices with unchanged
    /// pixels transparent; `None` when nothing changed.
    fn delta(&self, rgb: &[u8], delay: u16) -> Option<Frame<'static>> {
        let (w, h) = (self.w, self.h);
        let frame = |left: usize, top: usize, width: usize, height: usize, px: Vec<u8>| Frame {
            left: left as u16,
            top: top as u16,
            width: width as u16,
            height: height as u16,
            buffer: Cow::Owned(px),
            transparent: Some(TRANSPARENT),
            dispose: DisposalMethod::Keep,
            delay,
            ..Frame::default()
        };
        let Some(shown) = &self.shown else {
            return Some(frame(0, 0, w, h, self.palette.index(rgb)));
        };
        let (mut x0, mut y0, mut x1, mut y1) = (w, h, 0, 0);
        for y in 0..h {
            let row = y * w * 3..(y + 1) * w * 3;
            if let Some((a, b)) = changed_span(&rgb[row.clone()], &shown[row]) {
                x0 = x0.min(a);
                x1 = x1.max(b);
                y0 = y0.min(y);
                y1 = y1.max(y + 1);
            }
        }
        if x0 >= x1 {
            return None;
        }
        let mut px = Vec::with_capacity((x1 - x0) * (y1 - y0));
        for y in y0..y1 {
            let span = (y * w + x0) * 3..(y * w + x1) * 3;
            let (new, old) = (&rgb[span.clone()], &shown[span]);
            let idx = self.palette.index(new);
            for (k, i) in idx.into_iter().enumerate() {
                px.push(if new[3 * k..3 * k + 3] == old[3 * k..3 * k + 3] { TRANSPARENT } else { i });
            }
        }
        Some(frame(x0, y0, x1 - x0, y1 - y0, px))
    }

    /// Adds RGB frames (`w × h × 3` bytes) in order, each with its display time \[cs\]; a frame
    /// equal to the one before only lengthens it.
    pub fn frames(&mut self, batch: Vec<(Vec<u8>, u32)>) -> Result<()> {
        let mut ready: Vec<Frame<'static>> = Vec::new();
        for (rgb, delay) in batch {
            let delay_cs = delay.min(u32::from(u16::MAX)) as u16;
            match self.delta(&rgb, delay_cs) {
                None => {
                    if let Some(p) = self.pending.as_mut() {
                        p.delay = p.delay.saturating_add(delay_cs);
                    }
                }
                Some(f) => {
                    ready.extend(self.pending.replace(f));
                    self.shown = Some(rgb);
                }
            }
        }
        self.write(ready)
    }

    /// Compresses `frames` on all cores, then writes them in order.
    fn write(&mut self, mut frames: Vec<Frame<'static>>) -> Result<()> {
        let per = frames.len().div_ceil(threads()).max(1);
        std::thread::scope(|s| {
            for chunk in frames.chunks_mut(per) {
                s.spawn(move || chunk.iter_mut().for_each(Frame::make_lzw_pre_encoded));
            }
        });
        for f in &frames {
            self.enc.write_lzw_pre_encoded_frame(f).context("encoding a GIF frame")?;
        }
        Ok(())
    }

    /// Makes the last frame stay `extra_cs` hundredths of a second longer.
    pub fn hold(&mut self, extra_cs: u32) {
        if let Some(p) = self.pending.as_mut() {
            p.delay = p.delay.saturating_add(extra_cs.min(u32::from(u16::MAX)) as u16);
        }
    }

    /// Finishes the file and returns its bytes.
    pub fn finish(mut self) -> Result<Vec<u8>> {
        let last: Vec<Frame<'static>> = self.pending.take().into_iter().collect();
        self.write(last)?;
        self.enc.into_inner().context("finishing the GIF")
    }
}
