//! Position reference trajectories `x_d(t)` with their first two derivatives.

use crate::Real;

/// Desired position, velocity and acceleration at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Setpoint<T> {
    /// Desired position `x_d` \[m\].
    pub x: T,
    /// Desired velocity `x_dot_d` [m/s].
    pub x_dot: T,
    /// Desired acceleration `x_ddot_d` [m/s²].
    pub x_ddot: T,
}

/// The shape of a reference trajectory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReferenceKind {
    /// Quintic minimum-jerk rest-to-rest move from `start` to `target` over `duration`.
    MinJerk,
    /// A step from `start` to `target` at `t = 0`.
    Step,
    /// Hold `start` forever.
    Hold,
}

/// A reference trajectory for the wheel position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference<T> {
    /// Shape of the trajectory.
    pub kind: ReferenceKind,
    /// Initial position \[m\].
    pub start: T,
    /// Final position \[m\].
    pub target: T,
    /// Duration of the move \[s\] (min-jerk only; must be > 0).
    pub duration: T,
}

impl<T: Real> Reference<T> {
    /// The paper's task: from 0 to 10 m, minimum-jerk over 8 s.
    #[must_use]
    pub fn paper() -> Self {
        Self { kind: ReferenceKind::MinJerk, start: T::zero(), target: T::of(10.0), duration: T::of(8.0) }
    }

    /// The setpoint at time `t` \[s\].
    ///
    /// ```
    /// use twip_core::{Reference, ReferenceKind};
    /// let r = Reference::<f64>::paper();
    /// assert_eq!(r.at(4.0).x, 5.0);          // half-way at half time
    /// assert_eq!(r.at(9.0).x, 10.0);         // then holds the target
    /// ```
    #[must_use]
    pub fn at(&self, t: T) -> Setpoint<T> {
        let z = T::zero();
        match self.kind {
            ReferenceKind::Hold => Setpoint { x: self.start, x_dot: z, x_ddot: z },
            ReferenceKind::Step => Setpoint { x: self.target, x_dot: z, x_ddot: z },
            ReferenceKind::MinJerk => {
                let d = self.duration;
                let dx = self.target - self.start;
                if !(d > z) || t >= d {
                    return Setpoint { x: self.target, x_dot: z, x_ddot: z };
                }
                if t <= z {
                    return Setpoint { x: self.start, x_dot: z, x_ddot: z };
                }
                let s = t / d;
                let (s2, s3) = (s * s, s * s * s);
                let c = T::of;
                // x = 10 s^3 - 15 s^4 + 6 s^5 and its derivatives.
                let p = s3 * (c(10.0) - c(15.0) * s + c(6.0) * s2);
                let v = s2 * (c(30.0) - c(60.0) * s + c(30.0) * s2) / d;
                let a = s * (c(60.0) - c(180.0) * s + c(120.0) * s2) / (d * d);
                Setpoint { x: self.start + dx * p, x_dot: dx * v, x_ddot: dx * a }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_jerk_derivatives_match_finite_differences() {
        let r = Reference::<f64>::paper();
        let h = 1e-5;
        for &t in &[0.5, 2.0, 4.0, 6.3, 7.9] {
            let v_fd = (r.at(t + h).x - r.at(t - h).x) / (2.0 * h);
            let a_fd = (r.at(t + h).x_dot - r.at(t - h).x_dot) / (2.0 * h);
            assert!((v_fd - r.at(t).x_dot).abs() < 1e-6);
            assert!((a_fd - r.at(t).x_ddot).abs() < 1e-5);
        }
        // Closed form: peak velocity 1.875 dx/d at mid-move.
        assert!((r.at(4.0).x_dot - 1.875 * 10.0 / 8.0).abs() < 1e-12);
        assert_eq!(r.at(0.0), Setpoint::default());
    }
}
