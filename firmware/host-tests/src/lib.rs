//! The host side of the firmware in `firmware/qemu-m4`: what its tests share. They build the
//! firmware, run it in QEMU and compare it with the host simulator (`docs/EMBEDDED.md`):
//! - `tests/firmware_qemu.rs`: the planar cascade in closed loop (`src/main.rs`) and the minimal
//!   example (`src/bin/minimal.rs`);
//! - `tests/firmware_turning.rs`: the spatial robot on the figure-eight (`src/bin/turning.rs`).
//!
//! `cargo test -p twip-firmware-tests -- --nocapture` prints every number they check.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The firmware's target.
pub const TARGET: &str = "thumbv7em-none-eabihf";
/// Wall-clock limit for one QEMU run; the closed loops take a few seconds.
pub const QEMU_TIMEOUT: Duration = Duration::from_secs(120);

/// The repository root (this crate is `firmware/host-tests`).
#[must_use]
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

/// Skips (says so and returns `true`) or, on CI (`CI` set to anything but empty, `0` or
/// `false`), fails. The line is written to the process's standard error itself: the test harness
/// captures `println!`/`eprintln!` of a passing test, not a write to the stream.
///
/// # Panics
/// Under CI.
#[must_use]
pub fn missing(test: &str, what: &str) -> bool {
    use std::io::Write;
    let ci = std::env::var("CI")
        .is_ok_and(|v| !matches!(v.trim().to_ascii_lowercase().as_str(), "" | "0" | "false"));
    assert!(!ci, "{what} (CI is set, so this is a failure; .ci/run installs it)");
    let _ = writeln!(std::io::stderr(), "SKIPPED {test}: {what} (under CI=true this fails)");
    true
}

/// Whether `qemu-system-arm` runs.
#[must_use]
pub fn qemu_present() -> bool {
    Command::new("qemu-system-arm")
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// Whether the standard library of [`TARGET`] is installed.
#[must_use]
pub fn target_installed() -> bool {
    let Ok(out) = Command::new("rustc").args(["--print", "sysroot"]).output() else { return false };
    let sysroot = String::from_utf8_lossy(&out.stdout).trim().to_string();
    Path::new(&sysroot).join("lib/rustlib").join(TARGET).join("lib").is_dir()
}

/// `true` when the test named `test` must be skipped: QEMU or the target is missing
/// ([`missing`] says so, or fails under CI).
#[must_use]
pub fn skip(test: &str) -> bool {
    if !qemu_present() && missing(test, "qemu-system-arm is not installed (apt-get install qemu-system-arm)")
    {
        return true;
    }
    !target_installed()
        && missing(test, &format!("the {TARGET} target is not installed (rustup target add {TARGET})"))
}

/// `<the outer target dir>/firmware`: a build directory of its own, so the nested cargo never
/// waits for the lock the outer `cargo test` holds.
fn firmware_target_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    // <target>/<profile>/deps/<test binary>
    let target = exe.ancestors().nth(3).map(Path::to_path_buf).unwrap_or_else(|| root().join("target"));
    target.join("firmware")
}

/// Builds every firmware binary and returns the directory holding them.
///
/// # Panics
/// If the build fails.
#[must_use]
pub fn build_firmware() -> PathBuf {
    let dir = root().join("firmware/qemu-m4");
    let target_dir = firmware_target_dir();
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let t0 = Instant::now();
    let out = Command::new(cargo)
        .current_dir(&dir) // picks up firmware/qemu-m4/.cargo/config.toml
        // Not `--locked`: a dependency added to twip-core must not fail this test; cargo keeps
        // the versions pinned in firmware/qemu-m4/Cargo.lock and only adds what is new.
        .args(["build", "--release", "--target", TARGET])
        .env("CARGO_TARGET_DIR", &target_dir)
        // Host flags (e.g. `-C target-cpu=native`) must not reach the cross build.
        .env_remove("RUSTFLAGS")
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .env_remove("CARGO_BUILD_RUSTFLAGS")
        .env_remove("CARGO_BUILD_TARGET")
        .output()
        .expect("run cargo");
    assert!(out.status.success(), "firmware build failed:\n{}", String::from_utf8_lossy(&out.stderr));
    println!("firmware build: {:.1} s", t0.elapsed().as_secs_f64());
    target_dir.join(TARGET).join("release")
}

/// Runs an ELF in QEMU; returns (success, stdout).
///
/// # Panics
/// If QEMU cannot be started or the run exceeds [`QEMU_TIMEOUT`].
#[must_use]
pub fn run_qemu(elf: &Path) -> (bool, String) {
    let t0 = Instant::now();
    let mut child = Command::new("qemu-system-arm")
        .args(["-cpu", "cortex-m4", "-machine", "mps2-an386", "-nographic"])
        .args(["-semihosting-config", "enable=on,target=native", "-icount", "shift=0"])
        .arg("-kernel")
        .arg(elf)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start qemu-system-arm");
    // Read stdout on a thread so a chatty guest cannot block on a full pipe.
    let mut stdout = child.stdout.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        stdout.read_to_string(&mut s).map(|_| s)
    });
    let status = loop {
        if let Some(st) = child.try_wait().unwrap() {
            break st;
        }
        if t0.elapsed() > QEMU_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{} did not finish within {QEMU_TIMEOUT:?}", elf.display());
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let out = reader.join().unwrap().unwrap();
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    println!(
        "qemu {}: {:.1} s, {status}",
        elf.file_name().unwrap().to_string_lossy(),
        t0.elapsed().as_secs_f64()
    );
    if !err.trim().is_empty() {
        println!("qemu stderr: {err}");
    }
    (status.success(), out)
}

/// What a measuring firmware binary printed (`src/main.rs`, `src/bin/turning.rs`).
pub struct Report {
    /// The CSV rows, as many values each as the header has columns.
    pub rows: Vec<Vec<f64>>,
    /// `(what, min, median, max, samples)`.
    pub instructions: Vec<(String, u64, u64, u64, u64)>,
    /// `calibration,<key>,<values...>`.
    pub calibration: Vec<Vec<String>>,
    /// `(what, bytes)`: peak stack of one call.
    pub stack: Vec<(String, u64)>,
    /// `(what, bytes)`: size of the value.
    pub state: Vec<(String, u64)>,
}

impl Report {
    /// The instruction counts of `what`.
    ///
    /// # Panics
    /// If the firmware printed none.
    #[must_use]
    pub fn counts(&self, what: &str) -> &(String, u64, u64, u64, u64) {
        self.instructions.iter().find(|i| i.0 == what).unwrap_or_else(|| panic!("no count for {what}"))
    }

    /// Checks the instruction counter: SysTick ticks once per 40 instructions and a
    /// 3001-instruction block measures so (±1).
    ///
    /// # Panics
    /// If it does not.
    pub fn check_calibration(&self) {
        let cal =
            |key: &str| self.calibration.iter().find(|c| c[0] == key).unwrap_or_else(|| panic!("no {key}"));
        assert_eq!(cal("instructions_per_systick_tick")[1], "40");
        let known = cal("known_block");
        let (expect, got): (i64, i64) = (known[1].parse().unwrap(), known[2].parse().unwrap());
        assert!((got - expect).abs() <= 1, "the counter measures {got} for a {expect}-instruction block");
    }

    /// Prints the counts, stack and sizes.
    pub fn print(&self) {
        for (what, min, med, max, n) in &self.instructions {
            println!(
                "instructions per call, {what:<24} min {min:>6}  median {med:>6}  max {max:>6}  ({n} samples)"
            );
        }
        for (what, bytes) in &self.stack {
            println!("stack per call, {what:<24} {bytes} bytes");
        }
        for (what, bytes) in &self.state {
            println!("value, {what:<24} {bytes} bytes");
        }
    }
}

/// Parses a measuring binary's output whose CSV part starts with the line `header`.
///
/// # Panics
/// On a missing header, a malformed line or a row of another width.
#[must_use]
pub fn parse(out: &str, header: &str) -> Report {
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some(header), "firmware output:\n{out}");
    let width = header.split(',').count();
    let mut r = Report {
        rows: Vec::new(),
        instructions: Vec::new(),
        calibration: Vec::new(),
        stack: Vec::new(),
        state: Vec::new(),
    };
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        match f[0] {
            "calibration" => r.calibration.push(f[1..].iter().map(|s| s.to_string()).collect()),
            "instructions" if f[1] == "what" => {}
            "instructions" => {
                let n = |i: usize| f[i].parse::<u64>().unwrap_or_else(|e| panic!("{line}: {e}"));
                r.instructions.push((f[1].to_string(), n(2), n(3), n(4), n(5)));
            }
            "stack_bytes" => r.stack.push((f[1].to_string(), f[2].parse().unwrap())),
            "state_bytes" => r.state.push((f[1].to_string(), f[2].parse().unwrap())),
            "done" => {}
            _ if line.starts_with(|c: char| c.is_ascii_digit()) => {
                let v: Vec<f64> =
                    f.iter().map(|s| s.parse().unwrap_or_else(|e| panic!("{line}: {e}"))).collect();
                assert_eq!(v.len(), width, "not {width} columns: {line}");
                r.rows.push(v);
            }
            _ => panic!("unexpected firmware line: {line}"),
        }
    }
    r
}

/// Flash and static RAM of an ELF32 image, from its section headers: flash = allocated sections
/// below 0x2000_0000 plus the load image of `.data`; RAM = allocated sections from 0x2000_0000.
///
/// # Panics
/// If the file cannot be read or is not ELF32.
#[must_use]
pub fn image_sizes(elf: &Path) -> (u64, u64) {
    const SHF_ALLOC: u64 = 2;
    const SHT_NOBITS: u64 = 8;
    let b = std::fs::read(elf).unwrap();
    assert_eq!(&b[..5], b"\x7fELF\x01", "not an ELF32 file");
    let u16_at = |o: usize| u64::from(u16::from_le_bytes([b[o], b[o + 1]]));
    let u32_at = |o: usize| u64::from(u32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]));
    let (shoff, shentsize, shnum) = (u32_at(0x20) as usize, u16_at(0x2e) as usize, u16_at(0x30) as usize);
    let (mut flash, mut ram) = (0, 0);
    for i in 0..shnum {
        let h = shoff + i * shentsize;
        let (ty, flags, addr, size) = (u32_at(h + 4), u32_at(h + 8), u32_at(h + 12), u32_at(h + 20));
        if flags & SHF_ALLOC == 0 {
            continue;
        }
        if addr >= 0x2000_0000 {
            ram += size;
            if ty != SHT_NOBITS {
                flash += size; // initial values of .data are stored in flash
            }
        } else {
            flash += size;
        }
    }
    (flash, ram)
}
