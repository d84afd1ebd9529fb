//! The along-path speed profile and what its limits protect.
//!
//! # The profile
//!
//! At arc length `s` the allowed speed is the smallest of
//! ```text
//! v_lim(κ) = min(speed, sqrt(a_lat / |κ|), ω_max / |κ|)          on the piece under s
//! braking(v_lim(κ_j), s_j − s)                                     for each piece j starting ahead
//! braking(0, L − s)                                                the path's end (every path ends at rest)
//! braking(v, d)                                                    the largest speed that sampled braking at a
//!                                                                  takes to ≤ v within d (→ sqrt(v² + 2 a d) as dt → 0)
//! ```
//! the backward pass of the time-optimal speed profile along a fixed path (Bobrow, Dubowsky &
//! Gibson, "Time-optimal control of robotic manipulators along specified paths", IJRR 4(3), 1985;
//! Shin & McKay, IEEE TAC 30(6), 1985) computed on the fly. Every piece has constant curvature,
//! so the only places a limit can bind are the pieces' starts and the end: the scan visits the
//! pieces ahead, not samples of them, and is exact. It stops past the braking distance
//! `(speed + a dt)² / (2a)` (beyond it `braking(0, d) ≥ speed`: nothing can bind), or after
//! [`MAX_LOOKAHEAD_PIECES`] pieces, the next piece's start then taken as a stop (conservative).
//! `braking` is the *sampled* braking curve ([`SpeedLimits::braking`]): a speed within it can
//! always be brought below every limit ahead by losing at most `a dt` per sample, so a reference
//! that follows the profile (`v ← min(v + a dt, profile)`, then `s ← s + v dt`) never
//! decelerates harder than `a`, reaches each curve at or below its limit, and lands on the
//! path's end exactly, at rest. (The continuous curve, sampled, would ask for up to `2a` in the
//! last sample before a stop.)
//!
//! # What the limits protect
//!
//! - **`max_accel`** bounds the tilt: driving at `ẍ = a` (and turning at `ω`) the body holds
//!   the quasi-steady tilt of [`quasi_steady_tilt`],
//!   `a (π2 cos θ + r π1) = sin θ (π4 + r π2 ω² + k cos θ ω²)` (the model's first two rows with
//!   `θ̈ = θ̇ = 0`), about `0.126 a` rad per m/s² on the paper's robot (0.063 rad at the default
//!   0.5 m/s²).
//! - **`max_lateral_accel`** bounds the load transfer between the wheels. In this model the
//!   centrifugal load `v² κ` does *not* tilt the body in pitch — a steady upright turn is an
//!   equilibrium with zero torque ([`crate::spatial::linearize_spatial`]; the steady-turn tilt is
//!   0, and `quasi_steady_tilt(a = 0, ω)` returns it) — it acts about the roll axis, which the
//!   wheels' normal forces hold ([`steady_turn_normal_forces`]): the inner wheel unloads, and lifts
//!   at [`lift_lateral_acceleration`] (4.76 m/s² on the paper's robot); the default 1.5 m/s²
//!   keeps a factor 3 from it.
//! - **`max_yaw_rate`** bounds what turning adds to the balance problem: `k ω²` to the pitch's
//!   destabilizing stiffness `π4` (11 % at 2 rad/s on the paper's robot) and `π2 ω²` to the pull
//!   of the tilt on the wheels ([`crate::spatial::linearize_spatial`]), and it is the yaw rate
//!   the heading loop must follow.

use super::shapes::{Blended, Piece};
use crate::spatial::{SpatialModel, SpatialParams, SpatialState};
use crate::{Real, trig};

/// The most pieces the speed profile's look-ahead visits per evaluation.
pub const MAX_LOOKAHEAD_PIECES: usize = 32;

/// The limits of a speed profile (the [`super::FollowerConfig`] fields of the same names).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedLimits<T> {
    /// The top speed [m/s].
    pub speed: T,
    /// The largest acceleration and deceleration along the path [m/s²].
    pub max_accel: T,
    /// The largest lateral acceleration `v² |κ|` [m/s²].
    pub max_lateral_accel: T,
    /// The largest path yaw rate `v |κ|` [rad/s].
    pub max_yaw_rate: T,
}

impl<T: Real> SpeedLimits<T> {
    /// The speed limit on a piece of curvature `kappa` [1/m]:
    /// `min(speed, sqrt(a_lat / |κ|), ω_max / |κ|)`.
    ///
    /// ```
    /// use twip_core::path::speed::SpeedLimits;
    /// let l = SpeedLimits { speed: 1.0f64, max_accel: 0.5, max_lateral_accel: 1.5, max_yaw_rate: 2.0 };
    /// assert_eq!(l.curvature_limit(0.0), 1.0);
    /// assert!((l.curvature_limit(5.0) - 0.4).abs() < 1e-15); // ω_max R = 2 × 0.2
    /// assert!((l.curvature_limit(2.0) - 0.75f64.sqrt()).abs() < 1e-15); // sqrt(a_lat R)
    /// ```
    #[must_use]
    pub fn curvature_limit(&self, kappa: T) -> T {
        let k = kappa.abs();
        if !(k > T::zero()) {
            return self.speed;
        }
        self.speed.min((self.max_lateral_accel / k).sqrt()).min(self.max_yaw_rate / k)
    }

    /// The largest speed `v` from which braking at `max_accel`, sampled every `dt` \[s\], is at
    /// or below `v_target` at a sample no farther than `distance` \[m\] (module docs; `dt = 0`
    /// gives the continuous `sqrt(v_target² + 2 a d)`).
    ///
    /// Sampled braking from `v` takes the speeds `v, v − a dt, v − 2a dt, …` for one sample each,
    /// so with `v = v_t + a dt (k + f)`, `k` a whole number and `f ∈ (0, 1]`, it covers
    /// `D = (k + 1) dt (v_t + a dt (k/2 + f))` before its first sample at or below `v_t`. `D` rises
    /// with `v`; this returns the largest `v` with `D ≤ distance`: `k` is the largest whole number
    /// with `(k + 1) dt (v_t + a dt k/2) < distance`, then `f` solves `D = distance` (at most 1).
    /// Between the speeds `v_t + a dt k` the curve is linear in `distance`; at them it is the
    /// continuous curve `sqrt((v_t + a dt/2)² + 2 a d) − a dt/2` for `v_t = 0`.
    #[must_use]
    pub fn braking(&self, v_target: T, distance: T, dt: T) -> T {
        let a = self.max_accel;
        let d = distance.max(T::zero());
        let v = v_target.max(T::zero());
        let two = T::of(2.0);
        if !(dt > T::zero()) {
            return (v * v + two * a * d).sqrt();
        }
        let step = a * dt;
        let per = d / dt; // the distance in units of one sample's travel at 1 m/s
        if !(per > v) {
            return v;
        }
        // (k + 1)(v + step k/2) < per  ⇔  (step/2) k² + (step/2 + v) k + v − per < 0.
        let b = step * T::of(0.5) + v;
        let root = (-b + (b * b - two * step * (v - per)).sqrt()) / step;
        let k = (root.ceil() - T::one()).max(T::zero());
        let f = ((per / (k + T::one()) - v) / step - k * T::of(0.5)).min(T::one()).max(T::zero());
        v + step * (k + f)
    }

    /// The profile's speed at arc length `s` on `path`, `piece` being the piece that holds `s`
    /// and `length` the path's length (module docs: at most [`MAX_LOOKAHEAD_PIECES`] pieces).
    #[must_use]
    pub fn profile(&self, path: &Blended<'_, T>, piece: &Piece<T>, s: T, length: T, dt: T) -> T {
        let dt = dt.max(T::zero());
        // Beyond (speed + a dt)² / 2a the stop alone allows the top speed: nothing can bind.
        let reach = self.speed + self.max_accel * dt;
        let horizon = reach * reach / (T::of(2.0) * self.max_accel);
        let mut v = self.curvature_limit(piece.curvature).min(self.braking(T::zero(), length - s, dt));
        let mut q = *piece;
        let mut visited = 1;
        while let Some(next) = path.next(&q) {
            let d = next.s0 - s;
            if d > horizon {
                break;
            }
            if visited == MAX_LOOKAHEAD_PIECES {
                v = v.min(self.braking(T::zero(), d, dt));
                break;
            }
            v = v.min(self.braking(self.curvature_limit(next.curvature), d, dt));
            q = next;
            visited += 1;
        }
        v
    }
}

/// The lateral acceleration `v² κ` [m/s²] at which the inner wheel's normal force reaches zero
/// in a steady upright turn: `(M_w + M_p) g d / (2 (M_p l + J_w / r + r (M_w + M_p)))` (the
/// moment balance of [`SpatialModel::normal_forces`] at `θ = θ̇ = 0` with no accelerations).
///
/// ```
/// use twip_core::path::speed::lift_lateral_acceleration;
/// use twip_core::spatial::SpatialParams;
/// let a = lift_lateral_acceleration(&SpatialParams::<f64>::paper());
/// assert!((a - 4.761).abs() < 1e-3, "{a}");
/// ```
#[must_use]
pub fn lift_lateral_acceleration<T: Real>(params: &SpatialParams<T>) -> T {
    let p = &params.planar;
    let m = p.wheel_mass + p.body_mass;
    let lever = p.body_mass * p.com_distance + p.wheel_inertia / p.wheel_radius + p.wheel_radius * m;
    m * p.gravity * params.track_width / (T::of(2.0) * lever)
}

/// The wheels' normal forces `[N_left, N_right]` \[N\] driving upright at `v` [m/s] on a circle
/// of curvature `kappa` [1/m] (yaw rate `v κ`, no accelerations): [`SpatialModel::normal_forces`].
#[must_use]
pub fn steady_turn_normal_forces<T: Real>(model: &SpatialModel<T>, v: T, kappa: T) -> [T; 2] {
    let s = SpatialState { x_dot: v, psi_dot: v * kappa, ..SpatialState::default() };
    model.normal_forces(&s, [T::zero(); 3])
}

/// The tilt \[rad\] the body holds while the robot accelerates at `accel` [m/s²] along its
/// heading and turns at `yaw_rate` [rad/s] (`θ̈ = θ̇ = 0`): the root near the upright of
/// `accel (π2 cos θ + r π1) = sin θ (π4 + r π2 ω² + k cos θ ω²)` (eight Newton steps from the
/// small-angle solution; clamped to `[−π/2, π/2]`). A steady turn alone (`accel = 0`) needs no
/// tilt; turning makes accelerating need less.
///
/// ```
/// use twip_core::path::speed::quasi_steady_tilt;
/// use twip_core::spatial::SpatialParams;
/// let p = SpatialParams::<f64>::paper();
/// assert_eq!(quasi_steady_tilt(&p, 0.0, 3.0), 0.0);
/// let th = quasi_steady_tilt(&p, 0.5, 0.0);
/// assert!((th - 0.0633).abs() < 1e-3, "{th}");
/// ```
#[must_use]
pub fn quasi_steady_tilt<T: Real>(params: &SpatialParams<T>, accel: T, yaw_rate: T) -> T {
    let pi = params.planar.pi();
    let k = params.yaw_pi().k();
    let r = params.planar.wheel_radius;
    let (p1, p2, p4) = (pi.pi1(), pi.pi2(), pi.pi4());
    let w2 = yaw_rate * yaw_rate;
    let stiff = p4 + r * p2 * w2;
    let mut th = (accel * (p2 + r * p1) / (stiff + k * w2)).atan();
    for _ in 0..8 {
        let (sn, cs) = trig::sin_cos(th);
        let f = sn * (stiff + k * cs * w2) - accel * (p2 * cs + r * p1);
        let df = cs * stiff + k * w2 * (cs * cs - sn * sn) + accel * p2 * sn;
        if !(df.abs() > T::zero()) {
            break;
        }
        th = th - f / df;
    }
    let half_pi = T::FRAC_PI_2();
    if th.is_finite() { crate::real::clamp(th, -half_pi, half_pi) } else { T::zero() }
}
