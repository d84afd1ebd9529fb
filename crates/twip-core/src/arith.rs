//! The arithmetic the shared kernels are written over, so that one kernel serves a scalar and a
//! vector of lanes alike.
//!
//! The plant's accelerations ([`crate::Model`]), the sine/cosine polynomials ([`crate::trig`]),
//! the state's `+ - *` ([`crate::State`]) and the RK4 step ([`crate::integrate::rk4_step`]) need
//! only what [`Arith`] offers. Every [`Real`] has it (`splat` is [`Real::of`]), which is all the
//! plain, one-run path uses; [`crate::lanes::F64x2`] (two runs at once, for the simulator's sweeps)
//! has it too. `Real` itself knows nothing of lanes.

use crate::Real;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// The operations a kernel needs: `+ - * /`, negation and constants.
pub trait Arith:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    /// The constant `v` (rounded to nearest for `f32`), in every lane.
    fn splat(v: f64) -> Self;
}

impl<T: Real> Arith for T {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        T::of(v)
    }
}
