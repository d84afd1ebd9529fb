//! Counting guest instructions on QEMU's `mps2-an386` run with `-icount shift=0`.
//!
//! With `-icount shift=0` QEMU advances its virtual clock by exactly 1 ns per guest instruction,
//! and every emulated timer reads that clock. What the guest can read:
//!
//! - **DWT `CYCCNT`**: not modelled by QEMU. The registers accept the enable writes without a
//!   fault, but `CYCCNT` stays 0 ([`dwt_cyccnt_counts`] checks this at start-up).
//! - **SysTick** with the processor clock: modelled, clocked from the board's 25 MHz SYSCLK, so it
//!   decrements once per 40 ns of virtual time, i.e. once per **40 instructions**.
//!   [`Counter::calibrate`] measures that ratio on a hand-counted loop instead of assuming it.
//!
//! A 40-instruction tick is too coarse for a ~2,000-instruction control step, so
//! [`Counter::instructions`] runs the work `REPS` times back to back between two SysTick reads and
//! subtracts the same loop without the work: each read is off by less than one tick, so the
//! difference is within ±1 tick, i.e. ±`40 / REPS` = ±1 instruction per run. Everything is
//! deterministic, so the same binary prints the same counts every time.

use core::arch::asm;
use core::hint::black_box;
use cortex_m::peripheral::{DCB, DWT, SYST, syst::SystClkSource};

/// How many times each measured piece of work is repeated.
pub const REPS: u32 = 40;

/// The SysTick current value register is 24 bits wide.
const MASK: u32 = 0x00FF_FFFF;

/// Instructions in one run of [`known_block`].
pub const KNOWN_BLOCK: u32 = 3001;

/// Exactly `2 n` instructions after the argument is in a register: `n` times `subs` + `bne`.
#[inline(never)]
pub fn spin(n: u32) {
    // SAFETY: a register-only countdown loop; it touches no memory and no stack.
    unsafe {
        asm!("2:", "subs {0}, #1", "bne 2b", inout(reg) n => _, options(nomem, nostack));
    }
}

/// A block of exactly [`KNOWN_BLOCK`] = 3001 instructions: `movw` then 1500 × (`subs`, `bne`).
#[inline(always)]
pub fn known_block() {
    // SAFETY: as in `spin`.
    unsafe {
        asm!("movw {0}, #1500", "2:", "subs {0}, #1", "bne 2b", out(reg) _, options(nomem, nostack));
    }
}

/// No instructions, but the compiler must keep it: the empty loop of an overhead measurement.
#[inline(always)]
pub fn nothing() {
    // SAFETY: an empty instruction sequence.
    unsafe { asm!("", options(nomem, nostack, preserves_flags)) }
}

/// Ticks for `n` back-to-back runs of `f` (kept out of line so the two reads bracket only the loop).
#[inline(never)]
fn ticks<F: FnMut()>(n: u32, mut f: F) -> u32 {
    let n = black_box(n);
    let t0 = SYST::get_current();
    for _ in 0..n {
        f();
    }
    let t1 = SYST::get_current();
    t0.wrapping_sub(t1) & MASK
}

/// The SysTick-based instruction counter.
pub struct Counter {
    /// Instructions per SysTick tick, measured by [`Counter::calibrate`].
    per_tick: u32,
    /// The raw calibration: instructions of the loop and the ticks they took.
    pub calibration: (u32, u32),
}

/// Why the counter could not be calibrated.
#[derive(Debug)]
pub struct NotInstructionCounted {
    /// Instructions of the calibration loop.
    pub instructions: u32,
    /// SysTick ticks it took.
    pub ticks: u32,
}

impl Counter {
    /// Starts SysTick free-running from the processor clock and measures instructions per tick
    /// on a 2,000,000-instruction loop. Fails unless the ratio is a whole number within 0.1 %,
    /// which is what `-icount shift=0` gives (without `-icount` the ratio follows host speed).
    pub fn calibrate(mut syst: SYST) -> Result<Self, NotInstructionCounted> {
        syst.disable_interrupt();
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(MASK);
        syst.clear_current();
        syst.enable_counter();
        let k = 1_000_000;
        let t = ticks(1, || spin(black_box(k)));
        let instructions = 2 * k;
        let per_tick = (instructions + t / 2) / t.max(1);
        let err = (per_tick * t).abs_diff(instructions);
        // The loop's call and argument set-up add a few instructions: well under one tick.
        if per_tick == 0 || err * 1000 > instructions {
            return Err(NotInstructionCounted { instructions, ticks: t });
        }
        // Dropping `syst` leaves SysTick running: nothing else in the program uses it.
        Ok(Self { per_tick, calibration: (instructions, t) })
    }

    /// Instructions per SysTick tick.
    #[must_use]
    pub fn per_tick(&self) -> u32 {
        self.per_tick
    }

    /// Instructions of one run of `work` minus one run of `overhead` (rounded to the nearest
    /// instruction), each timed over [`REPS`] runs. `overhead` must do everything `work` does
    /// except the part being measured (e.g. the copy of the controller state).
    pub fn instructions<W: FnMut(), O: FnMut()>(&self, work: W, overhead: O) -> u32 {
        let a = ticks(REPS, work);
        let b = ticks(REPS, overhead);
        (a.saturating_sub(b) * self.per_tick + REPS / 2) / REPS
    }
}

/// Whether DWT `CYCCNT` advances after being enabled (it does not on QEMU).
pub fn dwt_cyccnt_counts(dcb: &mut DCB, dwt: &mut DWT) -> bool {
    dcb.enable_trace();
    dwt.enable_cycle_counter();
    let a = DWT::cycle_count();
    spin(1000);
    DWT::cycle_count() != a
}

/// Peak stack bytes used by `f`: paints `SPAN` bytes below the current stack pointer, runs `f`,
/// and finds the lowest word `f` overwrote. `f` must call an out-of-line function for its frame
/// to land below this one. Returns `None` if `f` used all of the painted span.
#[inline(never)]
pub fn stack_bytes<F: FnOnce()>(f: F) -> Option<u32> {
    const PAINT: u32 = 0xCCCC_CCCC;
    const SPAN: usize = 16 * 1024;
    let sp = cortex_m::register::msp::read() as usize;
    let bottom = (sp - SPAN) & !3;
    // SAFETY: with interrupts off nothing lives below the stack pointer; the 4 MiB RAM region
    // holds far more than SPAN below it.
    unsafe {
        for a in (bottom..sp).step_by(4) {
            core::ptr::write_volatile(a as *mut u32, PAINT);
        }
    }
    f();
    let used_from = (bottom..sp)
        .step_by(4)
        // SAFETY: the same span, still valid RAM.
        .find(|&a| unsafe { core::ptr::read_volatile(a as *const u32) } != PAINT)
        .unwrap_or(sp);
    (used_from > bottom).then_some((sp - used_from) as u32)
}
