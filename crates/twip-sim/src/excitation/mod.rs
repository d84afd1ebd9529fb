//! The excitation of an identification experiment (`[excitation]`): a PRBS and a multisine
//! added to the torque command, and position moves added to the setpoint.
//!
//! [`Excitation`] is the validated, `Copy` configuration; [`ExcitationTable`] is what one run
//! uses, built once at setup (the torque per control sample, deterministic from the seed, so the
//! sample loop computes and allocates nothing for it) and what `twip excite` writes out for the
//! firmware. The sampled-data loop adds [`ExcitationTable::torque`] to the controller's command
//! *before* the delay line and the actuator limits (a robot's firmware adds it to its command
//! and logs the sum), and [`ExcitationTable::offset`] to the setpoint the controller sees.
//! [`design`] sizes the amplitudes for `twip excite`.

pub mod design;
mod moves;
mod multisine;
mod prbs;

pub use moves::Moves;
pub use multisine::{Multisine, Spacing};
pub use prbs::{DEFAULT_ORDER, Lfsr, MAX_ORDER, MIN_ORDER, Prbs, TAPS};

use twip_core::Setpoint;

/// `excitation.start` when not given \[s\]: the robot settles first.
pub const DEFAULT_START: f64 = 1.0;
/// `excitation.prbs.hold` when not given, in control periods.
pub const DEFAULT_HOLD_PERIODS: u32 = 2;
/// `excitation.multisine.f_min` when not given \[Hz\].
pub const DEFAULT_F_MIN: f64 = 0.2;
/// `excitation.multisine.f_max` when not given \[Hz\].
pub const DEFAULT_F_MAX: f64 = 10.0;
/// `excitation.multisine.count` when not given.
pub const DEFAULT_COUNT: u32 = 20;
/// `excitation.moves.period` when not given \[s\]: long, slow moves, so that within a tilt bound
/// the robot still cruises at several speeds, which is what separates viscous from Coulomb
/// friction in an identification (docs/IDENTIFY.md: on excite-paper, 10 s gave the viscous terms
/// +81 % and −32 % off, 30 s +4 % and −1 %).
pub const DEFAULT_MOVES_PERIOD: f64 = 30.0;
/// `excitation.moves.transition` when not given, as a share of the period.
pub const DEFAULT_TRANSITION_SHARE: f64 = 0.25;

/// The validated `[excitation]`: a window and up to three signals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Excitation {
    /// When the excitation begins \[s\] (the robot settles before).
    pub start: f64,
    /// When it ends \[s\] (the moves return to the reference then).
    pub end: f64,
    /// The seed of the PRBS's starting state.
    pub seed: u64,
    /// `±amplitude` bits on the torque.
    pub prbs: Option<Prbs>,
    /// A sum of cosines on the torque.
    pub multisine: Option<Multisine>,
    /// Steps of the position setpoint.
    pub moves: Option<Moves>,
}

impl Excitation {
    /// Whether anything is added to the torque (a PRBS or a multisine).
    #[must_use]
    pub fn has_torque(&self) -> bool {
        self.prbs.is_some() || self.multisine.is_some()
    }

    /// This excitation with every amplitude multiplied by `factor`.
    #[must_use]
    pub fn scaled(mut self, factor: f64) -> Self {
        if let Some(p) = self.prbs.as_mut() {
            p.amplitude *= factor;
        }
        if let Some(m) = self.multisine.as_mut() {
            m.amplitude *= factor;
        }
        if let Some(m) = self.moves.as_mut() {
            m.amplitude *= factor;
        }
        self
    }

    /// The table of a run sampled every `control_period` for `samples` samples after the initial
    /// one (as [`crate::simulate::SimConfig::samples`] counts them).
    #[must_use]
    pub fn table(&self, control_period: f64, samples: u64) -> ExcitationTable {
        let cp = control_period;
        let last = usize::try_from(samples).unwrap_or(usize::MAX);
        // The samples at or after `start` and before `end`.
        let index = |t: f64| ((t / cp - 1e-6).ceil().max(0.0) as usize).min(last.saturating_add(1));
        let (first, stop) = (index(self.start), index(self.end));
        let n = stop.saturating_sub(first);
        let mut torque = if self.has_torque() { vec![0.0; n] } else { Vec::new() };
        if let Some(p) = self.prbs {
            let hold = ((p.hold / cp).round() as usize).max(1);
            let mut lfsr = Lfsr::new(p.order, self.seed);
            let mut bit = false;
            for (k, v) in torque.iter_mut().enumerate() {
                if k % hold == 0 {
                    bit = lfsr.next_bit();
                }
                *v += if bit { p.amplitude } else { -p.amplitude };
            }
        }
        if let Some(m) = self.multisine {
            for (v, s) in torque.iter_mut().zip(m.samples(n, cp)) {
                *v += s;
            }
        }
        ExcitationTable { first, torque, config: *self }
    }
}

/// One run's excitation: the torque per control sample (precomputed) and the moves.
#[derive(Clone, Debug, PartialEq)]
pub struct ExcitationTable {
    /// The first excited sample.
    first: usize,
    /// The torque of samples `first ..` (empty without a torque signal).
    torque: Vec<f64>,
    /// What it was built from.
    config: Excitation,
}

impl ExcitationTable {
    /// The torque added at control sample `k` \[N·m\] (0 outside the window).
    #[inline]
    #[must_use]
    pub fn torque(&self, k: u64) -> f64 {
        usize::try_from(k)
            .ok()
            .and_then(|k| k.checked_sub(self.first))
            .and_then(|i| self.torque.get(i))
            .copied()
            .unwrap_or(0.0)
    }

    /// The setpoint offset of the moves at `t` \[s\] (0 without moves).
    #[inline]
    #[must_use]
    pub fn offset(&self, t: f64) -> Setpoint<f64> {
        let c = &self.config;
        c.moves.map_or_else(Setpoint::default, |m| m.offset(c.start, c.end, t))
    }

    /// `sp` with the moves' offset at `t` added (`sp` itself without moves).
    #[inline]
    #[must_use]
    pub fn setpoint(&self, t: f64, sp: Setpoint<f64>) -> Setpoint<f64> {
        if self.config.moves.is_none() {
            return sp;
        }
        let o = self.offset(t);
        Setpoint { x: sp.x + o.x, x_dot: sp.x_dot + o.x_dot, x_ddot: sp.x_ddot + o.x_ddot }
    }

    /// What the table was built from.
    #[must_use]
    pub fn config(&self) -> &Excitation {
        &self.config
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn prbs_only(order: u32, hold: f64) -> Excitation {
        Excitation {
            start: 1.0,
            end: 1e9,
            seed: 3,
            prbs: Some(Prbs { amplitude: 0.05, hold, order }),
            multisine: None,
            moves: None,
        }
    }

    #[test]
    fn the_prbs_table_is_plus_or_minus_the_amplitude_with_the_maximum_period_and_a_small_mean() {
        let (cp, order, hold) = (0.005, 7, 0.01);
        let ex = prbs_only(order, hold);
        let samples = 20_000;
        let t = ex.table(cp, samples);
        assert_eq!(t.torque(199), 0.0, "nothing before the start");
        let v: Vec<f64> = (200..=samples).map(|k| t.torque(k)).collect();
        assert!(v.iter().all(|&x| x == 0.05 || x == -0.05));
        // Each bit is held two samples; the sequence repeats every 2^7 − 1 bits and no sooner.
        let period = 2 * 127;
        assert!(v.chunks(2).all(|c| c.len() < 2 || c[0] == c[1]));
        assert!((0..v.len() - period).all(|i| v[i] == v[i + period]));
        for p in 1..127 {
            assert!((0..v.len() - 2 * p).any(|i| v[i] != v[i + 2 * p]), "a shorter period {p} bits");
        }
        let mean = v[..period].iter().sum::<f64>() / period as f64;
        assert!((mean - 0.05 / 127.0).abs() < 1e-15, "{mean}");
    }

    #[test]
    fn the_table_is_deterministic_from_the_seed() {
        let ex = prbs_only(10, 0.01);
        assert_eq!(ex.table(0.005, 4000), ex.table(0.005, 4000));
        let other = Excitation { seed: 4, ..ex };
        assert_ne!(ex.table(0.005, 4000), other.table(0.005, 4000));
    }

    #[test]
    fn the_window_ends_the_torque_and_scaling_scales_everything() {
        let ex = Excitation {
            end: 2.0,
            multisine: Some(Multisine {
                amplitude: 0.01,
                f_min: 0.5,
                f_max: 5.0,
                count: 5,
                spacing: Spacing::Log,
            }),
            moves: Some(Moves { amplitude: 0.1, period: 0.8, transition: 0.2 }),
            ..prbs_only(6, 0.005)
        };
        let t = ex.table(0.005, 1000);
        assert_eq!(t.torque(400), 0.0);
        assert!(t.torque(399) != 0.0);
        let peak = (0..1000).map(|k| t.torque(k).abs()).fold(0.0, f64::max);
        assert!(peak <= 0.05 + 0.01 + 1e-15);
        let half = ex.scaled(0.5).table(0.005, 1000);
        assert!((0..1000).all(|k| (half.torque(k) - 0.5 * t.torque(k)).abs() < 1e-15));
        assert!((half.offset(1.3).x - 0.5 * t.offset(1.3).x).abs() < 1e-15);
    }
}
