//! Helpers shared by the CLI tests: run the built `twip` binary in a scratch directory.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

/// A fresh, empty scratch directory unique to this test process and call.
pub fn scratch(tag: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let n = N.fetch_add(1, Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("twip-test-{}-{tag}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `twip` with `args` in `cwd`.
pub fn twip(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_twip")).current_dir(cwd).args(args).output().expect("run twip")
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Every file below `dir`, recursively.
pub fn files_below(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    if let Ok(rd) = std::fs::read_dir(dir) {
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                out.extend(files_below(&p));
            } else {
                out.push(p);
            }
        }
    }
    out
}

/// Standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The JSON file at `path`, parsed (panics with the path if it is missing or invalid).
pub fn read_json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A decoded PNG as 8-bit RGB: `(width, height, pixels)`.
pub fn decode_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut dec = png::Decoder::new(std::io::BufReader::new(file));
    dec.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = dec.read_info().unwrap_or_else(|e| panic!("{}: not a PNG: {e}", path.display()));
    let mut buf = vec![0; reader.output_buffer_size()];
    let info =
        reader.next_frame(&mut buf).unwrap_or_else(|e| panic!("{}: bad PNG data: {e}", path.display()));
    let px = &buf[..info.buffer_size()];
    let rgb = match info.color_type {
        png::ColorType::Rgb => px.to_vec(),
        png::ColorType::Rgba => px.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect(),
        png::ColorType::Grayscale => px.iter().flat_map(|&g| [g, g, g]).collect(),
        png::ColorType::GrayscaleAlpha => px.chunks_exact(2).flat_map(|p| [p[0], p[0], p[0]]).collect(),
        other => panic!("{}: unexpected PNG colour type {other:?}", path.display()),
    };
    (info.width, info.height, rgb)
}

/// The share of pixels that are not white.
pub fn ink(rgb: &[u8]) -> f64 {
    let n = rgb.len() / 3;
    rgb.chunks_exact(3).filter(|p| *p != [255, 255, 255]).count() as f64 / n.max(1) as f64
}

/// A clearly coloured pixel (a data curve), not black, grey or white.
pub fn saturated(p: &[u8]) -> bool {
    p.iter().max().unwrap() - p.iter().min().unwrap() > 60
}

/// Standard base64, written independently of the report's encoder.
pub fn base64(bytes: &[u8]) -> String {
    let alphabet: Vec<char> = ('A'..='Z').chain('a'..='z').chain('0'..='9').chain(['+', '/']).collect();
    let mut out = String::new();
    let mut bits: u32 = 0;
    let mut n = 0;
    for &b in bytes {
        bits = (bits << 8) | u32::from(b);
        n += 8;
        while n >= 6 {
            n -= 6;
            out.push(alphabet[((bits >> n) & 63) as usize]);
        }
    }
    if n > 0 {
        out.push(alphabet[((bits << (6 - n)) & 63) as usize]);
    }
    while !out.len().is_multiple_of(4) {
        out.push('=');
    }
    out
}

/// Whether this is a CI run: `CI` set to anything but empty, `0` or `false`.
pub fn on_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !matches!(v.trim().to_ascii_lowercase().as_str(), "" | "0" | "false"))
}

/// A test that cannot run here (a tool is missing): fails on CI, where `.ci/run` installs the
/// tool; elsewhere says `SKIPPED test: why` and returns, so the test passes. The line is written
/// to the process's standard error itself: the test harness captures `println!`/`eprintln!` of a
/// passing test, not a write to the stream, so the skip shows in the normal `cargo test` output.
pub fn skip_or_fail(test: &str, why: &str) {
    use std::io::Write;
    assert!(!on_ci(), "{test}: {why}; CI is set, so a missing tool is a failure");
    let _ = writeln!(std::io::stderr(), "SKIPPED {test}: {why} (under CI=true this fails)");
}
