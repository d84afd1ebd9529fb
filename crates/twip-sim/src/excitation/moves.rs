//! Position moves: the setpoint steps between `+amplitude` and `−amplitude` (relative to the
//! reference) every half period, each step a minimum-jerk move over `transition`, and returns to
//! the reference at the excitation's end.
//!
//! The offset is a sum of minimum-jerk steps `Δ_j S((t − t_j) / T)` (the core's
//! [`ReferenceKind::MinJerk`], `S = 10 s³ − 15 s⁴ + 6 s⁵`), so its position, velocity and
//! acceleration are consistent everywhere (controllers that use `x_dot_d`, `x_ddot_d` see a
//! smooth setpoint): `t_j = start + j · period / 2` while `t_j < end`, `Δ_0 = +A`, then
//! `Δ_j = ∓2A`, and at `end` the step back to 0.

use twip_core::{Reference, ReferenceKind, Setpoint};

/// `[excitation.moves]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Moves {
    /// How far the setpoint moves either side of the reference \[m\].
    pub amplitude: f64,
    /// The time from one move to the same side again \[s\] (a move every half period).
    pub period: f64,
    /// How long each move takes \[s\], at most half the period.
    pub transition: f64,
}

impl Moves {
    /// The level after step `j` (`+A` after even steps, `−A` after odd ones; 0 before the first).
    fn level(&self, j: i64) -> f64 {
        match j {
            ..0 => 0.0,
            j if j % 2 == 0 => self.amplitude,
            _ => -self.amplitude,
        }
    }

    /// The minimum-jerk step from `from` to `to` begun at `t0`, at `t`.
    fn step(&self, from: f64, to: f64, t0: f64, t: f64) -> Setpoint<f64> {
        Reference { kind: ReferenceKind::MinJerk, start: from, target: to, duration: self.transition }
            .at(t - t0)
    }

    /// The setpoint offset at `t` for an excitation from `start` to `end` \[s\].
    #[must_use]
    pub fn offset(&self, start: f64, end: f64, t: f64) -> Setpoint<f64> {
        if !(t > start) || !(end > start) {
            return Setpoint::default();
        }
        let half = 0.5 * self.period;
        // Steps 0 .. n − 1 begin before `end`; the one in progress (or last finished) is `j`.
        let n = ((end - start) / half).ceil().max(1.0) as i64;
        let j = (((t - start) / half).floor() as i64).min(n - 1);
        let now = self.step(self.level(j - 1), self.level(j), start + j as f64 * half, t);
        let back = self.step(0.0, -self.level(n - 1), end, t);
        Setpoint { x: now.x + back.x, x_dot: now.x_dot + back.x_dot, x_ddot: now.x_ddot + back.x_ddot }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_setpoint_has_consistent_derivatives_and_visits_both_sides() {
        let m = Moves { amplitude: 0.1, period: 4.0, transition: 1.0 };
        let (start, end) = (1.0, 10.5);
        let h = 1e-5;
        let mut t = 0.0;
        let (mut lo, mut hi) = (0.0f64, 0.0f64);
        while t < 14.0 {
            let [a, b, c] = [t - h, t, t + h].map(|s| m.offset(start, end, s));
            let v_fd = (c.x - a.x) / (2.0 * h);
            let a_fd = (c.x_dot - a.x_dot) / (2.0 * h);
            assert!((v_fd - b.x_dot).abs() < 1e-6, "t = {t}: {v_fd} vs {}", b.x_dot);
            assert!((a_fd - b.x_ddot).abs() < 1e-4, "t = {t}: {a_fd} vs {}", b.x_ddot);
            (lo, hi) = (lo.min(b.x), hi.max(b.x));
            t += 0.0137;
        }
        assert!((hi - 0.1).abs() < 1e-12 && (lo + 0.1).abs() < 1e-12, "{lo} {hi}");
        // At rest on the levels, back to the reference after the end.
        assert_eq!(m.offset(start, end, 2.5), Setpoint { x: 0.1, x_dot: 0.0, x_ddot: 0.0 });
        assert_eq!(m.offset(start, end, 4.5).x, -0.1);
        assert_eq!(m.offset(start, end, 12.0), Setpoint::default());
        assert_eq!(m.offset(start, end, 0.5), Setpoint::default());
    }

    #[test]
    fn an_end_during_a_move_still_returns_smoothly() {
        // The last step (at 3.0) is still moving when the return begins at 3.5.
        let m = Moves { amplitude: 0.2, period: 4.0, transition: 2.0 };
        let s = m.offset(1.0, 3.5, 10.0);
        assert!(s.x.abs() < 1e-15 && s.x_dot == 0.0);
        let mid = m.offset(1.0, 3.5, 3.75);
        assert!(mid.x.abs() <= 0.2 + 1e-12);
    }
}
