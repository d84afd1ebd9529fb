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

use twip_firmware_tests::{build_firmware, image_sizes, parse, run_qemu, skip};

/// Instructions one step of the paper's cascade may cost (the issue's budget).
const BUDGET: u64 = 3000;
/// Allowed |θ_f32 − θ_f64| over the printed horizon [rad].
const TOL_THETA: f64 = 1e-3;
/// Allowed |x_f32 − x_f64| over the printed horizon [m].
const TOL_X: f64 = 1e-3;
/// The firmware's horizon [s] and CSV spacing [s] (`STEPS`, `PRINT_EVERY` in `src/main.rs`).
const DURATION: f64 = 10.0;
const PRINT_PERIOD: f64 = 0.01;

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

#[test]
fn firmware_closed_loop_on_a_cortex_m4_matches_the_host_and_fits_the_budget() {
    if skip("firmware_qemu") {
        return;
    }
    let bin = build_firmware();

    // The closed loop.
    let elf = bin.join("twip-firmware-qemu-m4");
    let (ok, out) = run_qemu(&elf);
    assert!(ok, "the firmware failed:\n{out}");
    let r = parse(&out, "t,x,theta,x_dot,theta_dot,tau");

    // Calibration: SysTick ticks once per 40 instructions and a 3001-instruction block measures so.
    r.check_calibration();

    // The budget.
    r.print();
    let cascade = r.counts("adaptive_robust_fuzzy");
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
        let _ = r.counts(name);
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
