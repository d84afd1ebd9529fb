//! Maximum-length pseudo-random binary sequences (m-sequences) from a Fibonacci linear-feedback
//! shift register.
//!
//! A register of `n` bits (the order) stepped by a primitive feedback polynomial of degree `n`
//! runs through every nonzero state before it repeats: its output bit has the period
//! `2^n − 1`, with `2^(n−1)` ones and `2^(n−1) − 1` zeros in each period (so `±A` has the mean
//! `A / (2^n − 1)`), and its autocorrelation is two-valued (a flat spectrum up to about
//! `0.44 / hold` Hz for a bit held `hold` seconds). Ljung, *System Identification*, 2nd ed. 1999,
//! §13.3; the polynomials are those of Xilinx XAPP052 (Alfke, 1996), table 3.
//!
//! The step: the bit shifted out is the output; the feedback bit is the XOR of the register's
//! bits at positions `n − e` for each exponent `e` of the polynomial but 0, and enters at the
//! top. For order 10 (the default), the polynomial is `x^10 + x^7 + 1`: period 1023.

/// The exponents (besides the constant term) of a primitive polynomial for each order from
/// [`MIN_ORDER`] to [`MAX_ORDER`]: `TAPS[n − MIN_ORDER]` for order `n` (`x^n + ... + 1`).
pub const TAPS: [&[u32]; 19] = [
    &[2, 1],
    &[3, 2],
    &[4, 3],
    &[5, 3],
    &[6, 5],
    &[7, 6],
    &[8, 6, 5, 4],
    &[9, 5],
    &[10, 7],
    &[11, 9],
    &[12, 6, 4, 1],
    &[13, 4, 3, 1],
    &[14, 5, 3, 1],
    &[15, 14],
    &[16, 15, 13, 4],
    &[17, 14],
    &[18, 11],
    &[19, 6, 2, 1],
    &[20, 17],
];

/// The smallest register order.
pub const MIN_ORDER: u32 = 2;
/// The largest register order (a period of 1 048 575 bits).
pub const MAX_ORDER: u32 = 20;
/// The order of `[excitation.prbs]` when not given: period 1023 bits.
pub const DEFAULT_ORDER: u32 = 10;

/// `[excitation.prbs]`: `±amplitude` on the torque command, one bit of an m-sequence per `hold`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prbs {
    /// The torque's ±amplitude \[N·m\].
    pub amplitude: f64,
    /// How long each bit is held \[s\]: a whole number of control periods.
    pub hold: f64,
    /// The register's order `n` ([`MIN_ORDER`]..=[`MAX_ORDER`]): the period is `2^n − 1` bits.
    pub order: u32,
}

impl Prbs {
    /// The sequence's period in bits, `2^order − 1`.
    #[must_use]
    pub fn period_bits(&self) -> u64 {
        (1u64 << self.order) - 1
    }
}

/// A Fibonacci shift register of one order, stepping its primitive polynomial ([`TAPS`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Lfsr {
    state: u32,
    order: u32,
    /// The bit positions `n − e` fed back, as a mask.
    mask: u32,
}

impl Lfsr {
    /// The register of `order` (clamped to [`MIN_ORDER`]..=[`MAX_ORDER`]) started from a nonzero
    /// state drawn from `seed`: every seed starts the same m-sequence at some phase.
    #[must_use]
    pub fn new(order: u32, seed: u64) -> Self {
        let order = order.clamp(MIN_ORDER, MAX_ORDER);
        let taps = TAPS[(order - MIN_ORDER) as usize];
        let mask = taps.iter().fold(0u32, |m, &e| m | (1 << (order - e)));
        let states = (1u64 << order) - 1;
        let state = (splitmix(seed) % states + 1) as u32;
        Self { state, order, mask }
    }

    /// The next output bit (the one shifted out).
    pub fn next_bit(&mut self) -> bool {
        let out = self.state & 1 == 1;
        let feedback = (self.state & self.mask).count_ones() & 1;
        self.state = (self.state >> 1) | (feedback << (self.order - 1));
        out
    }

    /// The register's state (never 0).
    #[must_use]
    pub fn state(&self) -> u32 {
        self.state
    }
}

/// SplitMix64's finalizer: neighbouring seeds give unrelated starting states.
fn splitmix(seed: u64) -> u64 {
    let mut z = seed ^ 0x5052_4253_0000_0000;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_order_has_the_maximum_period() {
        for order in MIN_ORDER..=MAX_ORDER {
            let mut r = Lfsr::new(order, 7);
            let first = r.state();
            let mut period = 0u64;
            let mut ones = 0u64;
            loop {
                ones += u64::from(r.next_bit());
                period += 1;
                if r.state() == first {
                    break;
                }
                assert!(period < 1 << order, "order {order}: no return to the start");
            }
            assert_eq!(period, (1 << order) - 1, "order {order}");
            assert_eq!(ones, 1 << (order - 1), "order {order}: ones per period");
        }
    }

    #[test]
    fn seeds_start_the_same_sequence_at_other_phases() {
        let bits = |seed| {
            let mut r = Lfsr::new(5, seed);
            (0..62).map(|_| r.next_bit()).collect::<Vec<_>>()
        };
        let (a, b) = (bits(1), bits(2));
        assert_ne!(a[..31], b[..31]);
        // b's first period appears in a's two periods: the same sequence, shifted.
        assert!((0..31).any(|s| a[s..s + 31] == b[..31]));
        assert_eq!(bits(1), a, "deterministic");
    }
}
