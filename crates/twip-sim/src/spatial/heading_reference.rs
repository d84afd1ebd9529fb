//! `[heading]`: the heading setpoint of a spatial run that follows no path.

use twip_core::control::heading::HeadingSetpoint;
use twip_core::{Reference, ReferenceKind};

/// What the heading does when no path steers it: hold, turn by an angle, or spin at a rate.
/// Angles are unwrapped (a spin's setpoint grows without bound) and relative to the initial
/// heading.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum HeadingReference {
    /// Keep the initial heading.
    #[default]
    Hold,
    /// A minimum-jerk turn by `angle` \[rad\] over `duration` \[s\], beginning at `start` \[s\].
    Turn {
        /// When the turn begins \[s\].
        start: f64,
        /// The turn \[rad\], positive counter-clockwise.
        angle: f64,
        /// How long it takes \[s\].
        duration: f64,
    },
    /// Turning at `rate` \[rad/s\], reached by a minimum-jerk ramp of the rate over `ramp` \[s\]
    /// beginning at `start` \[s\].
    Spin {
        /// When the ramp begins \[s\].
        start: f64,
        /// The final rate \[rad/s\], positive counter-clockwise.
        rate: f64,
        /// How long the rate takes to build up \[s\].
        ramp: f64,
    },
}

/// The names of `[heading] kind`, one home.
pub const HEADING_REFERENCE_KINDS: [&str; 3] = ["hold", "turn", "spin"];

impl HeadingReference {
    /// The setpoint at time `t` \[s\] for a robot whose initial heading is `psi0` \[rad\].
    ///
    /// ```
    /// use twip_sim::spatial::HeadingReference;
    /// let spin = HeadingReference::Spin { start: 0.0, rate: 2.0, ramp: 1.0 };
    /// let sp = spin.at(3.0, 0.0);
    /// // The ramp covers half its duration at full rate: 2 * (0.5 + 2) rad.
    /// assert!((sp.psi - 5.0).abs() < 1e-12 && sp.psi_dot == 2.0 && sp.psi_ddot == 0.0);
    /// ```
    #[must_use]
    pub fn at(&self, t: f64, psi0: f64) -> HeadingSetpoint<f64> {
        match *self {
            Self::Hold => HeadingSetpoint { psi: psi0, psi_dot: 0.0, psi_ddot: 0.0 },
            Self::Turn { start, angle, duration } => {
                let r =
                    Reference { kind: ReferenceKind::MinJerk, start: psi0, target: psi0 + angle, duration };
                let sp = r.at(t - start);
                HeadingSetpoint { psi: sp.x, psi_dot: sp.x_dot, psi_ddot: sp.x_ddot }
            }
            Self::Spin { start, rate, ramp } => {
                let tau = t - start;
                if tau <= 0.0 {
                    return HeadingSetpoint { psi: psi0, psi_dot: 0.0, psi_ddot: 0.0 };
                }
                if tau >= ramp {
                    // The ramp's integral is ramp / 2 (that of the quintic 10s³ − 15s⁴ + 6s⁵).
                    return HeadingSetpoint {
                        psi: psi0 + rate * (0.5 * ramp + (tau - ramp)),
                        psi_dot: rate,
                        psi_ddot: 0.0,
                    };
                }
                let unit =
                    Reference { kind: ReferenceKind::MinJerk, start: 0.0, target: 1.0, duration: ramp };
                let m = unit.at(tau);
                let s = tau / ramp;
                // ∫₀ˢ (10u³ − 15u⁴ + 6u⁵) du = 2.5 s⁴ − 3 s⁵ + s⁶.
                let integral = ramp * s.powi(4) * (2.5 - 3.0 * s + s * s);
                HeadingSetpoint { psi: psi0 + rate * integral, psi_dot: rate * m.x, psi_ddot: rate * m.x_dot }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The setpoint's rate and acceleration are the derivatives of its angle (central differences).
    #[test]
    fn derivatives_are_consistent() {
        let refs = [
            HeadingReference::Turn { start: 0.5, angle: core::f64::consts::FRAC_PI_2, duration: 2.0 },
            HeadingReference::Spin { start: 0.2, rate: 2.0, ramp: 1.5 },
        ];
        let h = 1e-5;
        for r in refs {
            for &t in &[0.6, 1.0, 1.4, 1.69, 2.3, 3.0] {
                let (a, b, c) = (r.at(t - h, 0.3), r.at(t, 0.3), r.at(t + h, 0.3));
                assert!(((c.psi - a.psi) / (2.0 * h) - b.psi_dot).abs() < 1e-6, "{r:?} at {t}");
                assert!(((c.psi_dot - a.psi_dot) / (2.0 * h) - b.psi_ddot).abs() < 1e-5, "{r:?} at {t}");
            }
        }
        let turn = refs[0].at(10.0, 0.3);
        assert_eq!((turn.psi, turn.psi_dot), (0.3 + core::f64::consts::FRAC_PI_2, 0.0));
    }
}
