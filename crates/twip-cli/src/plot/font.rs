//! The embedded font: DejaVu Sans (Bitstream Vera license, `assets/fonts/LICENSE-DejaVu.txt`),
//! registered with plotters' `ab_glyph` text renderer under the family name every figure uses.

use ab_glyph::FontRef;
use anyhow::{Result, anyhow};
use plotters::style::FontStyle;
use std::sync::OnceLock;

/// The family name figures ask for.
pub const FAMILY: &str = "sans-serif";

static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the embedded font once per process (later calls are free).
pub fn register() -> Result<()> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        // Bold and oblique fall back to the regular face: one 760 kB font is enough.
        plotters::style::register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok()
    });
    if ok { Ok(()) } else { Err(anyhow!("the embedded font DejaVuSans.ttf could not be loaded")) }
}

/// The embedded face, for laying out bitmap text ourselves (see `text.rs`).
pub fn face() -> &'static FontRef<'static> {
    static FACE: OnceLock<FontRef<'static>> = OnceLock::new();
    // The bytes are compiled in and checked by the tests: failing to parse them is a build defect.
    FACE.get_or_init(|| FontRef::try_from_slice(DEJAVU_SANS).expect("the embedded DejaVuSans.ttf parses"))
}
