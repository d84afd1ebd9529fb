//! Two runs at once: the core's half of the simulator's speed machinery.
//!
//! Monte Carlo sweeps advance two independent runs together (`twip_sim::batch`). [`F64x2`] holds
//! one value of each run; its operations are lane-wise IEEE operations (what SSE2 `addpd`, `mulpd`,
//! `divpd` compute), so a kernel written once over [`Arith`] gives, per lane, bit for bit the
//! scalar result, and the optimizer can compute both lanes with one vector instruction per
//! operation (how well it does is measured in `docs/PERFORMANCE.md`: a two-run RK4 step costs
//! about 1.6 scalar ones rather than 1). The plant's accelerations ([`crate::Model`]), the
//! sine/cosine polynomials ([`crate::trig`]) and the RK4 step ([`crate::integrate::rk4_step`]) are
//! such kernels: [`ModelX2`] is two bare plants in lanes, [`sin_cos_f64x2`] the polynomials of two
//! tilts. For plants that are not bare, [`rk4_step_pair`] interleaves two scalar RK4 steps.
//!
//! Nothing else in the core depends on this module; the one-run path never touches it.
//!
//! ```
//! use twip_core::lanes::F64x2;
//! let a = F64x2::new(1.0, 2.0) * F64x2::new(3.0, 0.5) + F64x2::new(0.25, 0.0);
//! assert_eq!(a.lanes(), [3.25, 1.0]);
//! ```

use crate::arith::Arith;
use crate::integrate::System;
use crate::model::accelerations_of;
use crate::trig::{in_range, polynomials, sin_cos_f64};
use crate::{Model, Real, State};
use core::ops::{Add, Div, Mul, Neg, Sub};

/// Two `f64` lanes, one per run; every operation acts lane by lane (written as two scalar
/// operations, which the optimizer pairs into SSE2/NEON instructions).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct F64x2([f64; 2]);

impl F64x2 {
    /// The two lanes from two values.
    #[inline(always)]
    #[must_use]
    pub const fn new(a: f64, b: f64) -> Self {
        Self([a, b])
    }

    /// The two lanes as values.
    #[inline(always)]
    #[must_use]
    pub const fn lanes(self) -> [f64; 2] {
        self.0
    }
}

macro_rules! lanewise {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for F64x2 {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                let ([a0, a1], [b0, b1]) = (self.0, o.0);
                Self([a0 $op b0, a1 $op b1])
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

impl Neg for F64x2 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let [a, b] = self.0;
        Self([-a, -b])
    }
}

impl Arith for F64x2 {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        Self([v, v])
    }
}

/// Two plants (two runs' true models) for the lanes of [`F64x2`]: the bare plant's derivative of
/// both runs at once, each lane bit for bit [`Model::derivative`] of its model.
///
/// ```
/// use twip_core::integrate::rk4_step;
/// use twip_core::arith::Arith;
/// use twip_core::lanes::{F64x2, ModelX2};
/// use twip_core::{Model, Params, State};
/// let (a, mut p) = (Model::try_new(Params::paper()).unwrap(), Params::paper());
/// p.body_mass = 0.8;
/// let b = Model::try_new(p).unwrap();
/// let (sa, sb) = (State::new(0.0, 0.1, 0.0, 0.0), State::new(1.0, -0.2, 0.3, 0.0));
/// let tau = F64x2::new(0.01, -0.02);
/// let pair = ModelX2::new(&a, &b);
/// let s2 = rk4_step(&pair.under(tau), F64x2::splat(0.0), &ModelX2::join(&sa, &sb), F64x2::splat(1e-3));
/// let (ra, rb) = ModelX2::split(&s2);
/// assert_eq!(ra, rk4_step(&|_t, s: &State<f64>| a.derivative(s, 0.01), 0.0, &sa, 1e-3));
/// assert_eq!(rb, rk4_step(&|_t, s: &State<f64>| b.derivative(s, -0.02), 0.0, &sb, 1e-3));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelX2 {
    lumped: [F64x2; 6],
}

impl ModelX2 {
    /// Lane 0 from `a`, lane 1 from `b`.
    #[inline(always)]
    #[must_use]
    pub fn new(a: &Model<f64>, b: &Model<f64>) -> Self {
        let (la, lb) = (a.lumped(), b.lumped());
        let mut lumped = [F64x2::splat(0.0); 6];
        for (l, (x, y)) in lumped.iter_mut().zip(la.into_iter().zip(lb)) {
            *l = F64x2::new(x, y);
        }
        Self { lumped }
    }

    /// The derivative of both states under the motor torques `tau` (one per lane).
    #[inline(always)]
    #[must_use]
    pub fn derivative(&self, s: &State<F64x2>, tau: F64x2) -> State<F64x2> {
        let f = [tau * self.lumped[5], -tau];
        let (sn, cs) = sin_cos_f64x2(s.theta);
        let [xdd, tdd] = accelerations_of(&self.lumped, (sn, cs), sn, s.theta_dot, f, None);
        State::new(s.x_dot, s.theta_dot, xdd, tdd)
    }

    /// The [`System`] of both plants under the held torques `tau`, for [`crate::integrate`].
    #[inline(always)]
    #[must_use]
    pub fn under(&self, tau: F64x2) -> TorqueDriven<'_> {
        TorqueDriven { models: self, tau }
    }

    /// Two states as one state of lanes.
    #[inline(always)]
    #[must_use]
    pub fn join(a: &State<f64>, b: &State<f64>) -> State<F64x2> {
        State::new(
            F64x2::new(a.x, b.x),
            F64x2::new(a.theta, b.theta),
            F64x2::new(a.x_dot, b.x_dot),
            F64x2::new(a.theta_dot, b.theta_dot),
        )
    }

    /// A state of lanes as its two states.
    #[inline(always)]
    #[must_use]
    pub fn split(s: &State<F64x2>) -> (State<f64>, State<f64>) {
        let ([x0, x1], [t0, t1]) = (s.x.lanes(), s.theta.lanes());
        let ([v0, v1], [w0, w1]) = (s.x_dot.lanes(), s.theta_dot.lanes());
        (State::new(x0, t0, v0, w0), State::new(x1, t1, v1, w1))
    }
}

/// Both plants of a [`ModelX2`] under held torques: a [`System`] over lanes (time-invariant).
#[derive(Clone, Copy, Debug)]
pub struct TorqueDriven<'a> {
    models: &'a ModelX2,
    tau: F64x2,
}

impl System<F64x2> for TorqueDriven<'_> {
    #[inline(always)]
    fn derivative(&self, _t: F64x2, s: &State<F64x2>) -> State<F64x2> {
        self.models.derivative(s, self.tau)
    }
}

/// [`sin_cos_f64`] of each lane: both lanes through the polynomials at once when both are within
/// `pi/4`, lane by lane otherwise (bit for bit the scalar results either way).
#[inline(always)]
#[must_use]
pub fn sin_cos_f64x2(x: F64x2) -> (F64x2, F64x2) {
    let [a, b] = x.lanes();
    if in_range(a) && in_range(b) { polynomials(x) } else { sin_cos_f64x2_by_lane(a, b) }
}

/// [`sin_cos_f64x2`] when a lane is outside the polynomials' range (a fallen robot, or a tilt of
/// exactly zero before the first torque): rare, so kept out of the hot path.
#[cold]
#[inline(never)]
fn sin_cos_f64x2_by_lane(a: f64, b: f64) -> (F64x2, F64x2) {
    let ((sa, ca), (sb, cb)) = (sin_cos_f64(a), sin_cos_f64(b));
    (F64x2::new(sa, sb), F64x2::new(ca, cb))
}

/// Two independent RK4 steps of size `h`, `a` from `(ta, sa)` and `b` from `(tb, sb)`, computed
/// stage by stage together: each result is bit for bit the [`rk4_step`](crate::integrate::rk4_step) of its system, but the
/// two dependency chains interleave, which a core executes faster than one chain after the
/// other (Monte Carlo sweeps advance runs in pairs; `docs/PERFORMANCE.md`).
///
/// ```
/// use twip_core::integrate::rk4_step;
/// use twip_core::lanes::rk4_step_pair;
/// use twip_core::State;
/// let f = |_t: f64, s: &State<f64>| State::new(s.x_dot, s.theta_dot, -s.x, -s.theta);
/// let g = |_t: f64, s: &State<f64>| State::new(s.x_dot, s.theta_dot, 0.0, 1.0);
/// let (sa, sb) = (State::new(1.0, 0.1, 0.0, 0.0), State::new(0.0, 0.0, 2.0, 0.0));
/// let (ra, rb) = rk4_step_pair((&f, 0.0, &sa), (&g, 0.5, &sb), 1e-3);
/// assert_eq!((ra, rb), (rk4_step(&f, 0.0, &sa, 1e-3), rk4_step(&g, 0.5, &sb, 1e-3)));
/// ```
#[must_use]
#[inline]
pub fn rk4_step_pair<T: Real, A: System<T>, B: System<T>>(
    (a, ta, sa): (&A, T, &State<T>),
    (b, tb, sb): (&B, T, &State<T>),
    h: T,
) -> (State<T>, State<T>) {
    let half = T::of(0.5);
    let k1a = a.derivative(ta, sa);
    let k1b = b.derivative(tb, sb);
    let k2a = a.derivative(ta + half * h, &(*sa + k1a * (half * h)));
    let k2b = b.derivative(tb + half * h, &(*sb + k1b * (half * h)));
    let k3a = a.derivative(ta + half * h, &(*sa + k2a * (half * h)));
    let k3b = b.derivative(tb + half * h, &(*sb + k2b * (half * h)));
    let k4a = a.derivative(ta + h, &(*sa + k3a * h));
    let k4b = b.derivative(tb + h, &(*sb + k3b * h));
    (
        *sa + (k1a + (k2a + k3a) * T::of(2.0) + k4a) * (h / T::of(6.0)),
        *sb + (k1b + (k2b + k3b) * T::of(2.0) + k4b) * (h / T::of(6.0)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_compute_what_scalars_compute() {
        let (a, b) = (F64x2::new(0.1, -3.7), F64x2::new(7.3, 1e-3));
        for (v, f) in [
            (a + b, (|x: f64, y: f64| x + y) as fn(f64, f64) -> f64),
            (a - b, |x, y| x - y),
            (a * b, |x, y| x * y),
            (a / b, |x, y| x / y),
        ] {
            for i in 0..2 {
                assert_eq!(v.lanes()[i].to_bits(), f(a.lanes()[i], b.lanes()[i]).to_bits());
            }
        }
        assert_eq!(-a, F64x2::new(-0.1, 3.7));
        let z = -F64x2::new(0.0, f64::NAN);
        assert!(z.lanes()[0].is_sign_negative() && z.lanes()[1].is_nan());
        assert_eq!(F64x2::splat(2.5), F64x2::new(2.5, 2.5));
    }

    #[test]
    fn lanes_give_the_scalar_bits() {
        let xs = [0.3, -0.7, 0.785, 0.8, -2.0, 1e-9, f64::NAN, 0.0];
        for &a in &xs {
            for &b in &xs {
                let (s, c) = sin_cos_f64x2(F64x2::new(a, b));
                for (i, x) in [a, b].into_iter().enumerate() {
                    let (s1, c1) = sin_cos_f64(x);
                    assert_eq!(
                        (s.lanes()[i].to_bits(), c.lanes()[i].to_bits()),
                        (s1.to_bits(), c1.to_bits()),
                        "{x}"
                    );
                }
            }
        }
    }
}
