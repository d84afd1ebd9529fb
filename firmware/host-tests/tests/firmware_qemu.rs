//! The firmware build of the core (`firmware/qemu-m4`) on an emulated Cortex-M4F.
//!
//! Builds the firmware for `thumbv7em-none-eabihf`, runs it in `qemu-system-arm` (`mps2-an386`,
//! `-icount shift=0`), and checks that
//! - the f32 closed loop on the target follows the host simulator's f64 run of the same scenario
//!   (the paper's Fig. 4 task over the firmware's 10 s horizon: the 8 s move and 2 s at the target) within [`TOL_THETA`] / [`TOL_X`],
//! - one step of the paper's cascade costs fewer than [`BUDGET`] instructions,
//! - the instruction counter is calibrated (a hand-counted block measures right),
//! - the minimal example of `docs/EMBEDDED.md` runs.
//!
//! Without `qemu-system-arm` or the `thumbv7em-none-eabihf` standard library the test says
//! `SKIPPED ...` on the real standard error (shown in the normal `cargo test` output) and passes,
//! unless `CI=true` (as `.ci/run` runs): then it fails.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const TARGET: &str = "thumbv7em-none-eabihf";
/// Instructions one step of the paper's cascade may cost (the issue's budget).
const BUDGET: u64 = 3000;
/// Allowed |θ_f32 − θ_f64| over the printed horizon [rad].
const TOL_THETA: f64 = 1e-3;
/// Allowed |x_f32 − x_f64| over the printed horizon [m].
const TOL_X: f64 = 1e-3;
/// The firmware's horizon [s] and CSV spacing [s] (`STEPS`, `PRINT_EVERY` in `src/main.rs`).
const DURATION: f64 = 10.0;
const PRINT_PERIOD: f64 = 0.01;
/// Wall-clock limit for one QEMU run; the closed loop takes about 2 s.
const QEMU_TIMEOUT: Duration = Duration::from_secs(120);

/// The firmware's scenario as a host scenario: paper robot (true = nominal), Fig. 4 controller
/// and task, RK4 at the control period, 10 s.
const SCENARIO: &str = r#"
name = "Fig. 4 over the firmware's horizon"

[simulation]
duration = 10.0
dt = 0.001
control_period = 0.001
integrator = "rk4"

[reference]
kind = "min_jerk"
target = 10.0
duration = 8.0

[controller]
kind = "adaptive_robust_fuzzy"
lambda = [20, 20]
k = [20, 20]
time_scale = 25.0
rho = 0.3
eps = 0.5
theta_max = 0.4

[controller.fuzzy]
e_scale = 0.5
de_scale = 2.5
u_scale = 1.0
defuzz = "centroid"

[controller.adapt]
gamma = 1.0
leak = 0.1
rho0 = 0.3
rho_max = 1.0
"#;

/// The repository root (this crate is `firmware/host-tests`).
fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

/// Skips (says so and returns `true`) or, on CI (`CI` set to anything but empty, `0` or
/// `false`), fails. The line is written to the process's standard error itself: the test harness
/// captures `println!`/`eprintln!` of a passing test, not a write to the stream.
fn missing(what: &str) -> bool {
    use std::io::Write;
    let ci = std::env::var("CI")
        .is_ok_and(|v| !matches!(v.trim().to_ascii_lowercase().as_str(), "" | "0" | "false"));
    assert!(!ci, "{what} (CI is set, so this is a failure; .ci/run installs it)");
    let _ = writeln!(std::io::stderr(), "SKIPPED firmware_qemu: {what} (under CI=true this fails)");
    true
}

fn qemu_present() -> bool {
    Command::new("qemu-system-arm")
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

fn target_installed() -> bool {
    let Ok(out) = Command::new("rustc").args(["--print", "sysroot"]).output() else { return false };
    let sysroot = String::from_utf8_lossy(&out.stdout).trim().to_string();
    Path::new(&sysroot).join("lib/rustlib").join(TARGET).join("lib").is_dir()
}

/// `<the outer target dir>/firmware`: a build directory of its own, so the nested cargo never
/// waits for the lock the outer `cargo test` holds.
fn firmware_target_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    // <target>/<profile>/deps/<test binary>
    let target = exe.ancestors().nth(3).map(Path::to_path_buf).unwrap_or_else(|| root().join("target"));
    target.join("firmware")
}

/// Builds both firmware binaries and returns the directory holding them.
fn build_firmware() -> PathBuf {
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
fn run_qemu(elf: &Path) -> (bool, String) {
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

/// What the closed-loop firmware printed.
struct Report {
    /// Rows `t, x, theta, x_dot, theta_dot, tau`.
    rows: Vec<[f64; 6]>,
    /// `(what, min, median, max, samples)`.
    instructions: Vec<(String, u64, u64, u64, u64)>,
    /// `calibration,<key>,<values...>`.
    calibration: Vec<Vec<String>>,
    /// `(controller, bytes)`: peak stack of one `control` call.
    stack: Vec<(String, u64)>,
    /// `(controller, bytes)`: size of the controller value.
    state: Vec<(String, u64)>,
}

fn parse(out: &str) -> Report {
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("t,x,theta,x_dot,theta_dot,tau"), "firmware output:\n{out}");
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
                r.rows.push(v.try_into().unwrap_or_else(|_| panic!("not 6 columns: {line}")));
            }
            _ => panic!("unexpected firmware line: {line}"),
        }
    }
    r
}

/// Flash and static RAM of an ELF32 image, from its section headers: flash = allocated sections
/// below 0x2000_0000 plus the load image of `.data`; RAM = allocated sections from 0x2000_0000.
fn image_sizes(elf: &Path) -> (u64, u64) {
    let b = std::fs::read(elf).unwrap();
    assert_eq!(&b[..5], b"\x7fELF\x01", "not an ELF32 file");
    let u16_at = |o: usize| u64::from(u16::from_le_bytes([b[o], b[o + 1]]));
    let u32_at = |o: usize| u64::from(u32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]));
    let (shoff, shentsize, shnum) = (u32_at(0x20) as usize, u16_at(0x2e) as usize, u16_at(0x30) as usize);
    const SHF_ALLOC: u64 = 2;
    const SHT_NOBITS: u64 = 8;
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

#[test]
fn firmware_closed_loop_on_a_cortex_m4_matches_the_host_and_fits_the_budget() {
    if !qemu_present() && missing("qemu-system-arm is not installed (apt-get install qemu-system-arm)") {
        return;
    }
    if !target_installed()
        && missing(&format!("the {TARGET} target is not installed (rustup target add {TARGET})"))
    {
        return;
    }
    let bin = build_firmware();

    // The closed loop.
    let elf = bin.join("twip-firmware-qemu-m4");
    let (ok, out) = run_qemu(&elf);
    assert!(ok, "the firmware failed:\n{out}");
    let r = parse(&out);

    // Calibration: SysTick ticks once per 40 instructions and a 3001-instruction block measures so.
    let cal = |key: &str| r.calibration.iter().find(|c| c[0] == key).unwrap_or_else(|| panic!("no {key}"));
    assert_eq!(cal("instructions_per_systick_tick")[1], "40", "{out}");
    let known = cal("known_block");
    let (expect, got): (i64, i64) = (known[1].parse().unwrap(), known[2].parse().unwrap());
    assert!((got - expect).abs() <= 1, "the counter measures {got} for a {expect}-instruction block");

    // The budget.
    for (what, min, med, max, n) in &r.instructions {
        println!(
            "instructions per call, {what:<22} min {min:>6}  median {med:>6}  max {max:>6}  ({n} samples)"
        );
    }
    for (what, bytes) in &r.stack {
        println!("stack per control call, {what:<22} {bytes} bytes");
    }
    for (what, bytes) in &r.state {
        println!("controller value, {what:<22} {bytes} bytes");
    }
    let cascade = r.instructions.iter().find(|i| i.0 == "adaptive_robust_fuzzy").expect("cascade count");
    assert_eq!(cascade.4, 1000);
    assert!(cascade.3 < BUDGET, "a cascade step costs up to {} instructions (budget {BUDGET})", cascade.3);
    for name in [
        "robust_projection",
        "robust_plus_fuzzy",
        "fuzzy_balance",
        "lqr",
        "pid",
        "pd_fuzzy",
        "feedback_linearization",
        "takagi_sugeno",
    ] {
        assert!(r.instructions.iter().any(|i| i.0 == name), "no count for {name}");
    }

    // f32 on the target against f64 on the host, at every printed time.
    let expected_rows = (DURATION / PRINT_PERIOD).round() as usize + 1;
    assert_eq!(r.rows.len(), expected_rows, "CSV rows");
    let sc = twip_sim::Scenario::from_toml_str(SCENARIO, "<firmware scenario>", &[]).unwrap();
    let run = twip_sim::run_scenario(&sc, true).unwrap();
    assert!(!run.summary.fell);
    let traj = run.trajectory.unwrap();
    let col = |name: &str| traj.column(name).unwrap_or_else(|| panic!("no column {name}"));
    let (t, x, theta, tau) = (col("t"), col("x"), col("theta"), col("tau"));
    let mut worst = [0.0f64; 3]; // |dx|, |dtheta|, |dtau|
    let mut growth = String::new();
    let mut window = [0.0f64; 2];
    for (i, row) in r.rows.iter().enumerate() {
        let j = (row[0] / 1e-3).round() as usize;
        assert!((t[j] - row[0]).abs() < 1e-9, "time {} vs {}", row[0], t[j]);
        let d = [(row[1] - x[j]).abs(), (row[2] - theta[j]).abs(), (row[5] - tau[j]).abs()];
        for k in 0..3 {
            worst[k] = worst[k].max(d[k]);
        }
        window = [window[0].max(d[0]), window[1].max(d[1])];
        if i > 0 && i % 100 == 0 {
            growth.push_str(&format!(
                "  t <= {:.1} s: max |dx| = {:.2e} m, max |dtheta| = {:.2e} rad\n",
                row[0], window[0], window[1]
            ));
            window = [0.0; 2];
        }
    }
    println!("f32 target vs f64 host, per 1 s window:\n{growth}");
    println!(
        "over {DURATION} s: max |dx| = {:.2e} m, max |dtheta| = {:.2e} rad, max |dtau| = {:.2e} N m",
        worst[0], worst[1], worst[2]
    );
    assert!(worst[0] < TOL_X, "|x_f32 - x_f64| reached {:.3e} m", worst[0]);
    assert!(worst[1] < TOL_THETA, "|theta_f32 - theta_f64| reached {:.3e} rad", worst[1]);

    // The minimal example, and the sizes docs/EMBEDDED.md quotes.
    let minimal = bin.join("minimal");
    let (ok, out) = run_qemu(&minimal);
    assert!(ok && out.contains("minimal: 1000 control steps"), "the minimal example failed:\n{out}");
    let peak_stack: u64 = out
        .split("peak stack ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no peak stack in {out}"));
    println!("minimal: peak stack {peak_stack} bytes");
    assert!(peak_stack < 4096, "the minimal example needs {peak_stack} bytes of stack");
    for e in [&minimal, &elf] {
        let (flash, ram) = image_sizes(e);
        println!(
            "{}: flash {flash} bytes, static RAM {ram} bytes (+ stack)",
            e.file_name().unwrap().to_string_lossy()
        );
    }
    let (flash, ram) = image_sizes(&minimal);
    assert!(flash < 64 * 1024 && ram < 1024, "the minimal image grew: flash {flash}, RAM {ram} bytes");
}
