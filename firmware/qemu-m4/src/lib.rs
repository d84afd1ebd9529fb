//! What the measurement binaries of `firmware/qemu-m4` share: the instruction counter
//! ([`icount`]), the per-call samples and their report line ([`Samples`]), why a run failed
//! ([`Failure`]) and the semihosting exit ([`exit`]).
//!
//! The binaries: `twip-firmware-qemu-m4` (`src/main.rs`, the planar cascade in closed loop and
//! the other controllers in shadow), `turning` (`src/bin/turning.rs`, the spatial robot on the
//! figure-eight) and `minimal` (`src/bin/minimal.rs`, the example of `docs/EMBEDDED.md`, which uses
//! none of this).
#![no_std]

pub mod icount;

use core::fmt;
use cortex_m_semihosting::{debug, hprintln};
use twip_core::ParamError;
use twip_core::design::DesignError;

/// Why a run failed.
pub enum Failure {
    /// A setting was rejected (what, why).
    Config(&'static str, ParamError),
    /// A gain design failed (what, why).
    Design(&'static str, DesignError),
    /// The instruction counter could not be calibrated (not run under `-icount shift=0`).
    Calibration(icount::NotInstructionCounted),
    /// A torque was not finite at sample `k`.
    NonFiniteTorque {
        /// The sample.
        k: u32,
    },
    /// The state was not finite after sample `k`.
    NonFiniteState {
        /// The sample.
        k: u32,
    },
    /// The body tilted past the fall angle after sample `k`.
    Fall {
        /// The sample.
        k: u32,
        /// The tilt \[rad\].
        theta: f32,
    },
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Config(what, e) => write!(f, "{what}: {e}"),
            Self::Design(what, e) => write!(f, "{what}: {e}"),
            Self::Calibration(c) => write!(
                f,
                "SysTick does not count instructions ({} instructions took {} ticks); run under `-icount shift=0`",
                c.instructions, c.ticks
            ),
            Self::NonFiniteTorque { k } => write!(f, "non-finite torque at sample {k}"),
            Self::NonFiniteState { k } => write!(f, "non-finite state after sample {k}"),
            Self::Fall { k, theta } => write!(f, "fall after sample {k}: theta = {theta} rad"),
        }
    }
}

/// Ends the program over semihosting: exit code 0 for `Ok`, otherwise `error: <why>` and a
/// non-zero exit code.
pub fn exit(result: Result<(), Failure>) -> ! {
    match result {
        Ok(()) => debug::exit(debug::EXIT_SUCCESS),
        Err(why) => {
            hprintln!("error: {}", why);
            debug::exit(debug::EXIT_FAILURE);
        }
    }
    loop {
        cortex_m::asm::wfi();
    }
}

/// Per-call instruction counts of one piece of work, at most `N` of them.
pub struct Samples<const N: usize> {
    name: &'static str,
    values: [u32; N],
    len: usize,
}

impl<const N: usize> Samples<N> {
    /// No counts yet.
    #[must_use]
    pub const fn new(name: &'static str) -> Self {
        Self { name, values: [0; N], len: 0 }
    }

    /// Adds a count (ignored once `N` are held).
    pub fn push(&mut self, v: u32) {
        if let Some(slot) = self.values.get_mut(self.len) {
            *slot = v;
            self.len += 1;
        }
    }

    /// Prints `instructions,<name>,<min>,<median>,<max>,<samples>` (the median is the upper one
    /// of an even count).
    pub fn report(&mut self) {
        let v = &mut self.values[..self.len];
        v.sort_unstable();
        let (min, med, max) = match v {
            [] => (0, 0, 0),
            _ => (v[0], v[v.len() / 2], v[v.len() - 1]),
        };
        hprintln!("instructions,{},{},{},{},{}", self.name, min, med, max, v.len());
    }
}
