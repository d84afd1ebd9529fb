//! The plant state `[x, theta, x_dot, theta_dot]`.

use crate::Real;
use crate::arith::Arith;
use core::ops::{Add, Mul, Sub};

/// State of the robot, in the fixed order `[x, theta, x_dot, theta_dot]`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct State<T> {
    /// Wheel axle position along the track \[m\].
    pub x: T,
    /// Body angle from the upright, positive leaning toward `+x` \[rad\].
    pub theta: T,
    /// Wheel axle velocity [m/s].
    pub x_dot: T,
    /// Body angular rate [rad/s].
    pub theta_dot: T,
}

impl<T> State<T> {
    /// A state from its four components.
    #[must_use]
    pub const fn new(x: T, theta: T, x_dot: T, theta_dot: T) -> Self {
        Self { x, theta, x_dot, theta_dot }
    }
}

impl<T: Real> State<T> {
    /// At rest, upright, at the origin.
    #[must_use]
    pub fn upright() -> Self {
        Self::default()
    }

    /// The components as an array in the conventional order.
    #[must_use]
    pub const fn to_array(self) -> [T; 4] {
        [self.x, self.theta, self.x_dot, self.theta_dot]
    }

    /// A state from an array in the conventional order.
    #[must_use]
    pub const fn from_array(a: [T; 4]) -> Self {
        Self { x: a[0], theta: a[1], x_dot: a[2], theta_dot: a[3] }
    }

    /// `true` when every component is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.theta.is_finite() && self.x_dot.is_finite() && self.theta_dot.is_finite()
    }

    /// Largest absolute component (the infinity norm).
    #[must_use]
    pub fn max_abs(&self) -> T {
        self.x.abs().max(self.theta.abs()).max(self.x_dot.abs()).max(self.theta_dot.abs())
    }

    /// Converts every component to another float type.
    #[must_use]
    pub fn cast<U: Real>(self) -> State<U> {
        State {
            x: U::of(self.x.to_f64()),
            theta: U::of(self.theta.to_f64()),
            x_dot: U::of(self.x_dot.to_f64()),
            theta_dot: U::of(self.theta_dot.to_f64()),
        }
    }
}

impl<T: Arith> Add for State<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.theta + o.theta, self.x_dot + o.x_dot, self.theta_dot + o.theta_dot)
    }
}

impl<T: Arith> Sub for State<T> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::new(self.x - o.x, self.theta - o.theta, self.x_dot - o.x_dot, self.theta_dot - o.theta_dot)
    }
}

impl<T: Arith> Mul<T> for State<T> {
    type Output = Self;
    #[inline]
    fn mul(self, k: T) -> Self {
        Self::new(self.x * k, self.theta * k, self.x_dot * k, self.theta_dot * k)
    }
}
