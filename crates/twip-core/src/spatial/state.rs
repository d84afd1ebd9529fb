//! The spatial state `[X, Y, psi, x, theta, x_dot, theta_dot, psi_dot]`.

use crate::arith::Arith;
use crate::integrate::OdeState;
use crate::{Real, State};
use core::ops::{Add, Mul, Sub};

/// State of the spatial robot, in the fixed order `[X, Y, psi, x, theta, x_dot, theta_dot,
/// psi_dot]` (docs/TURNING.md).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpatialState<T> {
    /// World position `X` of the axle midpoint \[m\].
    pub px: T,
    /// World position `Y` of the axle midpoint \[m\].
    pub py: T,
    /// Heading `psi`, counter-clockwise from the world `X` axis \[rad\].
    pub psi: T,
    /// Arc length travelled by the axle midpoint \[m\] (the planar model's `x`).
    pub x: T,
    /// Body pitch from the upright, positive leaning toward the heading \[rad\].
    pub theta: T,
    /// Forward speed along the heading [m/s].
    pub x_dot: T,
    /// Pitch rate [rad/s].
    pub theta_dot: T,
    /// Yaw rate [rad/s].
    pub psi_dot: T,
}

impl<T: Copy> SpatialState<T> {
    /// The components as an array in the conventional order.
    #[must_use]
    pub const fn to_array(self) -> [T; 8] {
        [self.px, self.py, self.psi, self.x, self.theta, self.x_dot, self.theta_dot, self.psi_dot]
    }

    /// A state from an array in the conventional order.
    #[must_use]
    pub const fn from_array(a: [T; 8]) -> Self {
        let [px, py, psi, x, theta, x_dot, theta_dot, psi_dot] = a;
        Self { px, py, psi, x, theta, x_dot, theta_dot, psi_dot }
    }

    /// The planar part `[x, theta, x_dot, theta_dot]`.
    #[must_use]
    pub const fn planar(&self) -> State<T> {
        State { x: self.x, theta: self.theta, x_dot: self.x_dot, theta_dot: self.theta_dot }
    }
}

impl<T: Real> SpatialState<T> {
    /// The planar state `s` driven straight along the world `X` axis (`X = x`, `Y = psi = 0`, no
    /// yaw rate).
    #[must_use]
    pub fn from_planar(s: &State<T>) -> Self {
        let z = T::zero();
        Self {
            px: s.x,
            py: z,
            psi: z,
            x: s.x,
            theta: s.theta,
            x_dot: s.x_dot,
            theta_dot: s.theta_dot,
            psi_dot: z,
        }
    }

    /// `true` when every component is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }

    /// Largest absolute component (the infinity norm).
    #[must_use]
    pub fn max_abs(&self) -> T {
        self.to_array().iter().fold(T::zero(), |m, v| m.max(v.abs()))
    }
}

fn zip8<T: Copy>(a: [T; 8], b: [T; 8], f: impl Fn(T, T) -> T) -> [T; 8] {
    let [a0, a1, a2, a3, a4, a5, a6, a7] = a;
    let [b0, b1, b2, b3, b4, b5, b6, b7] = b;
    [f(a0, b0), f(a1, b1), f(a2, b2), f(a3, b3), f(a4, b4), f(a5, b5), f(a6, b6), f(a7, b7)]
}

impl<T: Arith> Add for SpatialState<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::from_array(zip8(self.to_array(), o.to_array(), |a, b| a + b))
    }
}

impl<T: Arith> Sub for SpatialState<T> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::from_array(zip8(self.to_array(), o.to_array(), |a, b| a - b))
    }
}

impl<T: Arith> Mul<T> for SpatialState<T> {
    type Output = Self;
    #[inline]
    fn mul(self, k: T) -> Self {
        Self::from_array(self.to_array().map(|v| v * k))
    }
}

impl<T: Real> OdeState<T> for SpatialState<T> {
    const DIM: usize = 8;
    #[inline]
    fn component(&self, i: usize) -> T {
        self.to_array().get(i).copied().unwrap_or(T::zero())
    }
    #[inline]
    fn all_finite(&self) -> bool {
        self.is_finite()
    }
    /// Rates first (`x_dot`, `theta_dot`, `psi_dot`), then `psi`, `x`, `theta` with the new rates
    /// and the plane position along the new heading at the new speed.
    #[inline]
    fn symplectic_euler(&self, d: &Self, h: T) -> Self {
        let x_dot = self.x_dot + h * d.x_dot;
        let theta_dot = self.theta_dot + h * d.theta_dot;
        let psi_dot = self.psi_dot + h * d.psi_dot;
        let psi = self.psi + h * psi_dot;
        let (sn, cs) = psi.sin_cos();
        Self {
            px: self.px + h * x_dot * cs,
            py: self.py + h * x_dot * sn,
            psi,
            x: self.x + h * x_dot,
            theta: self.theta + h * theta_dot,
            x_dot,
            theta_dot,
            psi_dot,
        }
    }
}
