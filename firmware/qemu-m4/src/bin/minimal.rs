//! The smallest program that runs twip's balance controller on a Cortex-M4F: the example of
//! `docs/EMBEDDED.md`, and the binary whose size that page reports.
//!
//! The sensors and the motor are stand-ins: `read_state` returns fixed readings and `write_torque`
//! discards the command. On a robot, `read_state` reads the wheel encoders and the IMU,
//! `write_torque` sets the motor driver, and the body of the loop runs in a 1 kHz timer interrupt.
//! Under QEMU it runs 1000 samples flat out, prints one line with its peak stack use and exits
//! with code 0.
#![no_std]
#![no_main]

use core::hint::black_box;
use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprint, hprintln};
use panic_halt as _;
use twip_core::control::cascade::{AdaptiveRobustFuzzy, CascadeConfig};
use twip_core::{Controller, Params, Reference, State};

/// Control period [s]. The gains and the adaptation of the paper's cascade assume 1 kHz.
const DT: f32 = 1e-3;
/// The motor's torque limit [N·m]: a property of the drive, applied outside the controller.
const TAU_MAX: f32 = 1.0;

/// The measured state in SI units, order `[x, theta, x_dot, theta_dot]`: `x` = wheel radius ×
/// (encoder angle of the wheel relative to the body + `theta`) [m], `theta` = body tilt from
/// upright, positive leaning toward +x [rad] (IMU), and their rates [m/s], [rad/s].
fn read_state() -> State<f32> {
    black_box(State::new(0.0, 0.01, 0.0, 0.0))
}

/// Sends the torque command [N·m] to the motor driver; `tau > 0` drives the robot toward +x.
fn write_torque(tau: f32) {
    black_box(tau);
}

#[entry]
fn main() -> ! {
    // The controller's belief of the robot: on a real one, its measured parameters.
    let nominal = Params::<f32>::paper();
    let Ok(mut controller) = AdaptiveRobustFuzzy::try_new(CascadeConfig::paper(20.0, 20.0), nominal) else {
        fail("invalid controller settings\n")
    };
    let reference = Reference::<f32>::paper(); // 0 -> 10 m, minimum jerk over 8 s
    for k in 0..1000u32 {
        // Every DT seconds:
        let t = k as f32 * DT;
        let state = read_state();
        let tau = controller.control(DT, &state, &reference.at(t));
        if !tau.is_finite() {
            fail("non-finite torque\n");
        }
        write_torque(tau.clamp(-TAU_MAX, TAU_MAX));
    }
    // Diagnostics for the size report, not part of the example: no `core::fmt`, so that the
    // image stays what a controller needs.
    let mut digits = [0u8; 10];
    hprint!("minimal: 1000 control steps, peak stack ");
    write_bytes(decimal(peak_stack(), &mut digits));
    hprintln!(" bytes");
    debug::exit(debug::EXIT_SUCCESS);
    loop {
        cortex_m::asm::wfi();
    }
}

/// Bytes of stack used so far: cortex-m-rt's `paint-stack` filled it with `0xCCCC_CCCC` at reset.
fn peak_stack() -> u32 {
    unsafe extern "C" {
        static _stack_end: u32;
        static _stack_start: u32;
    }
    let (bottom, top) = (&raw const _stack_end as usize, &raw const _stack_start as usize);
    let lowest_used = (bottom..top)
        .step_by(4)
        // SAFETY: the stack region the linker script reserves, word-aligned.
        .find(|&a| unsafe { core::ptr::read_volatile(a as *const u32) } != 0xCCCC_CCCC)
        .unwrap_or(top);
    (top - lowest_used) as u32
}

/// `v` in decimal, in the tail of `buf`.
fn decimal(mut v: u32, buf: &mut [u8; 10]) -> &[u8] {
    let mut i = buf.len();
    loop {
        i -= 1;
        buf[i] = b'0' + (v % 10) as u8;
        v /= 10;
        if v == 0 || i == 0 {
            return &buf[i..];
        }
    }
}

fn write_bytes(b: &[u8]) {
    cortex_m_semihosting::hio::hstdout().map(|mut o| o.write_all(b)).ok();
}

fn fail(why: &str) -> ! {
    write_bytes(why.as_bytes());
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::wfi();
    }
}
