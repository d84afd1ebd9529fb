//! Allocation-free ODE steppers for the plant's state: RK4, semi-implicit Euler and adaptive
//! Dormand–Prince 5(4), for the planar [`State`] and the spatial
//! [`SpatialState`](crate::spatial::SpatialState) alike (anything that is an [`OdeState`]).
//!
//! They live in the core (not in the simulator) so that firmware running an on-target closed loop
//! integrates with exactly the same code. The steppers own neither the system nor a result buffer.

use crate::arith::Arith;
use crate::{Real, State};
use core::ops::{Add, Mul, Sub};

/// A state the integrators can step: a fixed-size vector of positions and their rates, with
/// `+`, `-` and scaling (implemented by the planar [`State`] and the spatial
/// [`SpatialState`](crate::spatial::SpatialState)).
pub trait OdeState<T>: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<T, Output = Self> {
    /// The number of components.
    const DIM: usize;
    /// Component `i` in the state's conventional order (zero past [`DIM`](Self::DIM)).
    fn component(&self, i: usize) -> T;
    /// `true` when every component is finite.
    fn all_finite(&self) -> bool;
    /// The semi-implicit Euler update from the derivative `d`: every rate first
    /// (`rate += h d_rate`), then every position with the new rates (`pos += h rate_new`).
    fn symplectic_euler(&self, d: &Self, h: T) -> Self;
}

impl<T: Real> OdeState<T> for State<T> {
    const DIM: usize = 4;
    #[inline]
    fn component(&self, i: usize) -> T {
        match i {
            0 => self.x,
            1 => self.theta,
            2 => self.x_dot,
            3 => self.theta_dot,
            _ => T::zero(),
        }
    }
    #[inline]
    fn all_finite(&self) -> bool {
        self.is_finite()
    }
    #[inline]
    fn symplectic_euler(&self, d: &Self, h: T) -> Self {
        let x_dot = self.x_dot + h * d.x_dot;
        let theta_dot = self.theta_dot + h * d.theta_dot;
        State::new(self.x + h * x_dot, self.theta + h * theta_dot, x_dot, theta_dot)
    }
}

/// A continuous-time system `s_dot = f(t, s)`: a pure function of time and state (the planar
/// [`State`] unless `S` says otherwise).
pub trait System<T: Arith, S = State<T>> {
    /// The time derivative of `s` at time `t`.
    fn derivative(&self, t: T, s: &S) -> S;
}

impl<T: Arith, S, F: Fn(T, &S) -> S> System<T, S> for F {
    fn derivative(&self, t: T, s: &S) -> S {
        self(t, s)
    }
}

/// The integration method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Classical fixed-step fourth-order Runge–Kutta.
    #[default]
    Rk4,
    /// Fixed-step semi-implicit (symplectic) Euler: velocities first, positions with the new velocities.
    Euler,
    /// Adaptive Dormand–Prince 5(4) with error control, covering each step with as many substeps as needed.
    Dopri5,
}

/// One classical RK4 step of size `h` from `(t, s)`.
#[must_use]
#[inline(always)]
pub fn rk4_step<T: Arith, V, S>(sys: &S, t: T, s: &V, h: T) -> V
where
    V: Copy + Add<Output = V> + Mul<T, Output = V>,
    S: System<T, V>,
{
    let half = T::splat(0.5);
    let k1 = sys.derivative(t, s);
    let k2 = sys.derivative(t + half * h, &(*s + k1 * (half * h)));
    let k3 = sys.derivative(t + half * h, &(*s + k2 * (half * h)));
    let k4 = sys.derivative(t + h, &(*s + k3 * h));
    *s + (k1 + (k2 + k3) * T::splat(2.0) + k4) * (h / T::splat(6.0))
}

/// One semi-implicit Euler step: `v += h a(t, x, v)`, then `x += h v_new`.
#[must_use]
pub fn euler_step<T: Real, V: OdeState<T>, S: System<T, V>>(sys: &S, t: T, s: &V, h: T) -> V {
    let d = sys.derivative(t, s);
    s.symplectic_euler(&d, h)
}

/// Settings of the adaptive Dormand–Prince integrator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dopri5Config<T> {
    /// Relative tolerance per component.
    pub rtol: T,
    /// Absolute tolerance per component.
    pub atol: T,
    /// Smallest substep allowed before giving up \[s\].
    pub h_min: T,
    /// Largest number of substeps (accepted or rejected) per call.
    pub max_substeps: u32,
}

impl<T: Real> Default for Dopri5Config<T> {
    fn default() -> Self {
        Self { rtol: T::of(1e-9), atol: T::of(1e-12), h_min: T::of(1e-12), max_substeps: 100_000 }
    }
}

/// Why an adaptive integration could not cover its interval.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum StepError {
    /// The error estimate could not be met above the minimum substep, or the state became non-finite.
    StepSizeUnderflow,
    /// More substeps were needed than allowed.
    TooManySubsteps,
}

impl core::fmt::Display for StepError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::StepSizeUnderflow => f.write_str("adaptive step size fell below its minimum"),
            Self::TooManySubsteps => f.write_str("adaptive integrator needed too many substeps"),
        }
    }
}

impl core::error::Error for StepError {}

/// Result of [`dopri5_advance`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dopri5Outcome<T, V = State<T>> {
    /// State at the end of the interval.
    pub state: V,
    /// Suggested first substep for the next interval.
    pub next_h: T,
    /// Accepted substeps taken.
    pub accepted: u32,
    /// Rejected substeps.
    pub rejected: u32,
}

// Dormand–Prince 5(4) tableau (Hairer, Nørsett & Wanner, Solving ODEs I, Table 5.2).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error coefficients: fifth-order minus fourth-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// One Dormand–Prince trial step: the fifth-order solution and its error estimate.
fn dopri5_trial<T: Real, V: OdeState<T>, S: System<T, V>>(sys: &S, t: T, s: &V, k1: &V, h: T) -> (V, V, V) {
    let c = T::of;
    let k2 = sys.derivative(t + c(C2) * h, &(*s + *k1 * (c(A21) * h)));
    let k3 = sys.derivative(t + c(C3) * h, &(*s + (*k1 * c(A31) + k2 * c(A32)) * h));
    let k4 = sys.derivative(t + c(C4) * h, &(*s + (*k1 * c(A41) + k2 * c(A42) + k3 * c(A43)) * h));
    let k5 =
        sys.derivative(t + c(C5) * h, &(*s + (*k1 * c(A51) + k2 * c(A52) + k3 * c(A53) + k4 * c(A54)) * h));
    let k6 = sys.derivative(
        t + h,
        &(*s + (*k1 * c(A61) + k2 * c(A62) + k3 * c(A63) + k4 * c(A64) + k5 * c(A65)) * h),
    );
    let y5 = *s + (*k1 * c(B1) + k3 * c(B3) + k4 * c(B4) + k5 * c(B5) + k6 * c(B6)) * h;
    let k7 = sys.derivative(t + h, &y5);
    let err = (*k1 * c(E1) + k3 * c(E3) + k4 * c(E4) + k5 * c(E5) + k6 * c(E6) + k7 * c(E7)) * h;
    (y5, err, k7)
}

/// Integrates from `t0` over `span` with adaptive Dormand–Prince 5(4), starting with substep `h0`
/// (clipped to `span`), and lands exactly on `t0 + span`.
pub fn dopri5_advance<T: Real, V: OdeState<T>, S: System<T, V>>(
    sys: &S,
    t0: T,
    s0: &V,
    span: T,
    h0: T,
    cfg: &Dopri5Config<T>,
) -> Result<Dopri5Outcome<T, V>, StepError> {
    let c = T::of;
    let t_end = t0 + span;
    let mut t = t0;
    let mut s = *s0;
    let mut h = if h0 > T::zero() { h0.min(span) } else { span };
    let mut k1 = sys.derivative(t, &s);
    let (mut accepted, mut rejected) = (0u32, 0u32);
    let mut next_h = h;
    while t < t_end {
        if accepted + rejected >= cfg.max_substeps {
            return Err(StepError::TooManySubsteps);
        }
        let last = t + h >= t_end;
        let h_try = if last { t_end - t } else { h };
        let (y5, err, k7) = dopri5_trial(sys, t, &s, &k1, h_try);
        // RMS of the scaled error over the components (Hairer's norm).
        let mut acc = T::zero();
        for i in 0..V::DIM {
            let (a, b) = (s.component(i), y5.component(i));
            let sc = cfg.atol + cfg.rtol * a.abs().max(b.abs());
            let q = err.component(i) / sc;
            acc = acc + q * q;
        }
        let en = (acc / T::of(V::DIM as f64)).sqrt();
        if !en.is_finite() || !y5.all_finite() {
            h = h_try * c(0.25);
            rejected += 1;
            if h < cfg.h_min {
                return Err(StepError::StepSizeUnderflow);
            }
            continue;
        }
        let factor =
            if en == T::zero() { c(5.0) } else { (c(0.9) * en.powf(c(-0.2))).max(c(0.2)).min(c(5.0)) };
        if en <= T::one() {
            t = if last { t_end } else { t + h_try };
            s = y5;
            k1 = k7; // first-same-as-last
            accepted += 1;
            if !last || h_try >= h {
                next_h = h_try * factor;
            }
            h = h_try * factor;
        } else {
            h = h_try * factor.min(T::one());
            rejected += 1;
            if h < cfg.h_min {
                return Err(StepError::StepSizeUnderflow);
            }
        }
    }
    Ok(Dopri5Outcome { state: s, next_h, accepted, rejected })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Model, Params};

    fn plant() -> impl System<f64> {
        let m = Model::try_new(Params::<f64>::paper()).unwrap();
        move |t: f64, s: &State<f64>| m.derivative(s, 0.02 * (20.0 * t).sin())
    }

    fn run_rk4(h: f64, t_end: f64) -> State<f64> {
        let sys = plant();
        let n = (t_end / h).round() as usize;
        let mut s = State::new(0.0, 0.05, 0.0, 0.0);
        for i in 0..n {
            s = rk4_step(&sys, i as f64 * h, &s, h);
        }
        s
    }

    #[test]
    fn rk4_is_fourth_order() {
        // Error against a 16x finer RK4 solution; halving h must divide it by ~2^4 = 16.
        let t_end = 0.5;
        // Steps are powers of two so every run lands exactly on t_end.
        let fine = run_rk4(1.0 / 8192.0, t_end);
        let e = |h: f64| (run_rk4(h, t_end) - fine).max_abs();
        let (e1, e2, e3) = (e(1.0 / 64.0), e(1.0 / 128.0), e(1.0 / 256.0));
        let slope1 = (e1 / e2).log2();
        let slope2 = (e2 / e3).log2();
        assert!((slope1 - 4.0).abs() < 0.3 && (slope2 - 4.0).abs() < 0.3, "{slope1} {slope2}");
    }

    #[test]
    fn dopri5_agrees_with_tiny_step_rk4() {
        let sys = plant();
        let s0 = State::new(0.0, 0.05, 0.0, 0.0);
        let out = dopri5_advance(&sys, 0.0, &s0, 0.5, 1e-3, &Dopri5Config::default()).unwrap();
        let reference = run_rk4(1e-4, 0.5);
        assert!((out.state - reference).max_abs() < 1e-8, "{:?}", out.state - reference);
        assert!(out.accepted > 1);
    }

    #[test]
    fn euler_is_first_order() {
        let sys = plant();
        let run = |h: f64| {
            let n = (0.2 / h).round() as usize;
            let mut s = State::new(0.0, 0.05, 0.0, 0.0);
            for i in 0..n {
                s = euler_step(&sys, i as f64 * h, &s, h);
            }
            s
        };
        let fine = run_rk4(1e-4, 0.2);
        let slope = ((run(1e-3) - fine).max_abs() / (run(5e-4) - fine).max_abs()).log2();
        assert!((slope - 1.0).abs() < 0.2, "{slope}");
    }
}
