//! The path follower: the robot's pose in, both channels' setpoints out.
//!
//! # Path coordinates
//!
//! The robot's position `(X, Y)` is projected onto the path by a local search around the previous
//! projection ([`Blended::project_from`]): arc length `s`, signed cross-track error `e` (positive
//! left), path heading `χ(s)` and curvature `κ(s)`. With `ψ̃ = ψ − χ` and the forward speed
//! `v = ẋ`, the unicycle in these (Serret–Frenet) coordinates is
//! ```text
//! ṡ = v cos ψ̃ / (1 − κ e),      ė = v sin ψ̃
//! ```
//! (C. Samson, "Path following and time-varying feedback stabilization of a wheeled mobile
//! robot", ICARCV 1992; A. Micaelli and C. Samson, "Trajectory tracking for unicycle-type and
//! two-steering-wheels mobile robots", INRIA RR-2097, 1993).
//!
//! # Guidance: lookahead-based line of sight
//!
//! ```text
//! ψ_c = χ(s) − atan(e / Δ)                              (the course toward a point Δ ahead on the path)
//! ψ̇_c = κ ṡ − Δ ė / (Δ² + e²)                          (its rate along the measured motion, analytic)
//! ```
//! (T. I. Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*, Wiley 2011,
//! §10.3.2; M. Breivik and T. I. Fossen, "Principles of guidance-based path following in 2D and
//! 3D", IEEE CDC-ECC 2005). Holding `ψ = ψ_c` gives `ė = −v e / sqrt(Δ² + e²)`: `|e|` falls
//! whenever the robot moves, at the rate `v/Δ` near the path, on any curvature with `|κ e| < 1`
//! (the factor `1 − κ e` is kept ≥ 0.1 far off a tight curve).
//!
//! **Why line of sight rather than Kanayama's law.** The heading of a balancing robot is a
//! second-order, fully actuated channel, tracked by a [heading
//! controller](crate::control::heading) that wants `ψ_d`, `ψ̇_d` and `ψ̈_d`. Line of sight gives an
//! absolute heading with an analytic rate, and its convergence does not depend on the heading
//! loop's gains. Kanayama's law (Kanayama, Kimura, Miyazaki & Noguchi, ICRA 1990) commands a
//! yaw *rate* `ω = ω_r + v_r (K_y e_y + K_θ sin e_θ)`: its heading would be a running integral
//! drifting from the measured one, and its `ψ̈` would need the measured accelerations.
//!
//! # The heading reference
//!
//! A critically damped second-order reference model fed `ψ_c`, `ψ̇_c` and the part of `ψ̈_c` that
//! is known without measured accelerations, the curvature's at the sum channel's reference
//! acceleration `ẍ_d` (the rest — the look-ahead term's second derivative, the curvature's jumps —
//! is left to the filter):
//! ```text
//! ψ̈_c ≈ κ ẍ_d cos ψ̃ / (1 − κ e)
//! ψ̈_d = ψ̈_c + ω_f² (ψ_c − ψ_d) + 2 ω_f (ψ̇_c − ψ̇_d)
//! ψ̇_d ← clamp(ψ̇_d + dt ψ̈_d, ±ω_max),   ψ_d ← ψ_d + dt ψ̇_d     (ψ̈_d recomputed from the clamped step)
//! ```
//! Each call returns the references *at the sample instant* (`ψ_d`, `ψ̇_d` before the update, the
//! `ψ̈_d` that carries them to the next sample; likewise `x_d` before its step, with the speed
//! `v_d` and acceleration of the coming sample), then advances them.
//! - consistent: `ψ̇_d` is exactly the sampled derivative of `ψ_d`, `ψ̈_d` of `ψ̇_d`;
//! - continuous and unwrapped: `ψ_c` is taken on the branch nearest `ψ_d`
//!   (`ψ_c = ψ_d + wrap(χ − atan(e/Δ) − ψ_d)`), so `ψ_d` never jumps by 2π, whatever the robot's
//!   heading count;
//! - no lag on a steady curve (`ψ_c` a ramp of slope `ψ̇_c`: `ψ_d = ψ_c`), none from speeding up
//!   or braking on one (the `ẍ_d` term: without it, braking to a stop at 0.5 m/s² on a 1 m
//!   circle leaves 0.9 mm of cross-track error, with it 0.02 mm), and a bounded `ψ̈_d`
//!   where `ψ̇_c` jumps (a figure-eight's crossing, a corner's ends): `2 ω_f v |Δκ|`.
//!
//! `ψ_d` and `ψ̇_d` start at the measured heading and rate.
//!
//! # The sum channel's reference
//!
//! ```text
//! s_ref = clamp(s + b + (x_d − x), 0, L)                (the robot's projection plus the reference's lead)
//! v_d ← min(v_d + a dt, profile(s_ref)),   x_d ← x_d + dt v_d,   ẍ_d = Δv_d / dt
//! ```
//! ([`SpeedLimits::profile`]), `x_d` starting at the robot's `x` and `v_d` at its forward speed at
//! the first call. The last step is cut to land on the path's end, after which `v_d = 0` and
//! [`FollowerOutput::finished`] is set. `s_ref` does not move when the robot moves along the path
//! (`s` and `x` advance together), so the reference advances as if integrated along the path;
//! the lead form takes out the extra distance the odometer `x` gathers while the robot converges
//! onto the path, so the robot stops at the path's end rather than short of it. `b` is how far
//! the robot is past the end along the end's tangent (0 before it): the projection stops at the
//! end, and without `b` a robot that overshoots the end would drag the reference with it.
//!
//! # Cost
//!
//! Per call: one projection (≤ [`super::MAX_SEARCH_PIECES`] pieces), one seek (the pieces
//! between robot and reference), one profile (≤ [`super::MAX_LOOKAHEAD_PIECES`] pieces), two
//! `atan2`, a few `sin_cos` and one `atan`.

use super::angle;
use super::shapes::{Blended, Piece};
use super::speed::SpeedLimits;
use super::{Path, PathPoint, fields};
use crate::control::heading::HeadingSetpoint;
use crate::real::{clamp, wrap_angle};
use crate::spatial::SpatialState;
use crate::{ParamError, Real, Setpoint};

/// Settings of [`PathFollower`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FollowerConfig<T> {
    /// The top speed along the path [m/s] ([`fields::SPEED`]).
    pub speed: T,
    /// The largest acceleration and deceleration along the path [m/s²] ([`fields::MAX_ACCEL`]).
    pub max_accel: T,
    /// The largest lateral acceleration `v² |κ|` [m/s²] ([`fields::MAX_LATERAL_ACCEL`]).
    pub max_lateral_accel: T,
    /// The largest yaw rate: of the path (`v |κ|`) and of the heading reference [rad/s]
    /// ([`fields::MAX_YAW_RATE`]).
    pub max_yaw_rate: T,
    /// The line-of-sight look-ahead distance `Δ` \[m\] ([`fields::LOOKAHEAD`]).
    pub lookahead: T,
    /// The heading reference filter's bandwidth `ω_f` [rad/s] ([`fields::HEADING_BANDWIDTH`]).
    pub heading_bandwidth: T,
    /// The half-width of the projection's search window \[m\] ([`fields::WINDOW`]): larger than
    /// the distance the robot covers in a sample, smaller than half a loop of the path.
    pub window: T,
    /// The radius of the arcs that blend a polyline's corners \[m\] ([`fields::CORNER_RADIUS`]).
    pub corner_radius: T,
}

impl<T: Real> FollowerConfig<T> {
    /// For the paper's robot: 0.5 m/s, 0.5 m/s² (a quasi-steady tilt of 0.063 rad), 1.5 m/s²
    /// lateral (a third of the wheel-lift value), 2 rad/s, look-ahead 0.3 m (guidance at
    /// `v/Δ = 1.7 rad/s`), reference filter 8 rad/s, window 0.5 m, corners 0.3 m.
    #[must_use]
    pub fn paper() -> Self {
        Self {
            speed: T::of(0.5),
            max_accel: T::of(0.5),
            max_lateral_accel: T::of(1.5),
            max_yaw_rate: T::of(2.0),
            lookahead: T::of(0.3),
            heading_bandwidth: T::of(8.0),
            window: T::of(0.5),
            corner_radius: T::of(0.3),
        }
    }

    /// Checks every setting against its range ([`fields`]); the error names the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        fields::SPEED.check(self.speed)?;
        fields::MAX_ACCEL.check(self.max_accel)?;
        fields::MAX_LATERAL_ACCEL.check(self.max_lateral_accel)?;
        fields::MAX_YAW_RATE.check(self.max_yaw_rate)?;
        fields::LOOKAHEAD.check(self.lookahead)?;
        fields::HEADING_BANDWIDTH.check(self.heading_bandwidth)?;
        fields::WINDOW.check(self.window)?;
        fields::CORNER_RADIUS.check(self.corner_radius)?;
        Ok(())
    }

    /// The speed profile's limits.
    #[must_use]
    pub const fn limits(&self) -> SpeedLimits<T> {
        SpeedLimits {
            speed: self.speed,
            max_accel: self.max_accel,
            max_lateral_accel: self.max_lateral_accel,
            max_yaw_rate: self.max_yaw_rate,
        }
    }
}

/// What [`PathFollower::follow`] returns for one sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FollowerOutput<T> {
    /// The sum channel's setpoint in twip's arc-length coordinate `x` (what the planar
    /// controller tracks with `τ_left + τ_right`).
    pub setpoint: Setpoint<T>,
    /// The heading setpoint (what a heading controller tracks with `τ_right − τ_left`).
    pub heading: HeadingSetpoint<T>,
    /// The path point nearest the robot (its projection).
    pub reference: PathPoint<T>,
    /// Signed cross-track error \[m\], positive left of the path.
    pub cross_track: T,
    /// `ψ − χ(s)` wrapped to `(−π, π]` \[rad\].
    pub heading_error: T,
    /// The reference is at the path's end, at rest.
    pub finished: bool,
}

/// The state of [`PathFollower`]. [`Default`] is the reset: not started (the next call
/// initializes from the measured state).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FollowerState<T> {
    /// Whether a sample has been taken since the reset.
    pub started: bool,
    /// The piece of the last projection (where the next search starts).
    pub cursor: Piece<T>,
    /// The last projection's arc length \[m\].
    pub s: T,
    /// The sum channel's position reference `x_d` \[m\].
    pub x_ref: T,
    /// Its speed `v_d` [m/s].
    pub v_ref: T,
    /// The heading reference `ψ_d` \[rad\].
    pub psi_ref: T,
    /// Its rate `ψ̇_d` [rad/s].
    pub psi_dot_ref: T,
    /// The reference's last step has been taken (it is at the path's end from the next sample).
    pub finished: bool,
}

/// Follows a [`Path`]: line-of-sight guidance on the projection, a consistent heading reference
/// and a curvature-aware speed profile; see the module docs.
///
/// ```
/// use twip_core::path::{FollowerConfig, Path, PathFollower};
/// use twip_core::spatial::SpatialState;
///
/// let path = Path::Line { start: [0.0, 0.0], heading: 0.0, length: 5.0 };
/// let mut f = PathFollower::try_new(FollowerConfig::<f32>::paper(), path).unwrap();
/// // 0.2 m left of the line, at rest: steer right, start rolling.
/// let robot = SpatialState { py: 0.2, ..SpatialState::default() };
/// let out = f.follow(1e-3, &robot);
/// assert!((out.cross_track - 0.2).abs() < 1e-6 && out.heading.psi_ddot < 0.0);
/// assert!(out.setpoint.x_dot > 0.0 && !out.finished);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathFollower<'a, T> {
    config: FollowerConfig<T>,
    path: Blended<'a, T>,
    first: Piece<T>,
    length: T,
    state: FollowerState<T>,
}

impl<'a, T: Real> PathFollower<'a, T> {
    /// The follower of `path` with the given settings; fails (naming the field) if a setting or
    /// the path is invalid. Walks a polyline once (its length).
    pub fn try_new(config: FollowerConfig<T>, path: Path<'a, T>) -> Result<Self, ParamError> {
        config.validate()?;
        path.validate()?;
        let path = path.blended(config.corner_radius);
        let first = path.first().ok_or(ParamError::OutOfRange {
            field: fields::POINT_COUNT.name,
            range: fields::POINT_COUNT.range,
        })?;
        let length = path.length();
        Ok(Self { config, path, first, length, state: FollowerState::default() })
    }

    /// The settings.
    #[must_use]
    pub const fn config(&self) -> &FollowerConfig<T> {
        &self.config
    }

    /// The path as followed (corners blended).
    #[must_use]
    pub const fn path(&self) -> &Blended<'a, T> {
        &self.path
    }

    /// The followed path's length \[m\].
    #[must_use]
    pub const fn length(&self) -> T {
        self.length
    }

    /// The state (what [`reset`](Self::reset) clears).
    #[must_use]
    pub const fn state(&self) -> &FollowerState<T> {
        &self.state
    }

    /// Returns to the state before the first sample (the configuration and path are kept).
    pub fn reset(&mut self) {
        self.state = FollowerState::default();
    }

    /// What a sample with an unusable (non-finite) measurement returns: the references held where
    /// they are (no speed, no acceleration), the last projection, and NaN errors; the state is
    /// left as it was, so the next good sample continues from it.
    fn hold(&self) -> FollowerOutput<T> {
        let st = &self.state;
        let z = T::zero();
        let piece = if st.started { st.cursor } else { self.first };
        FollowerOutput {
            setpoint: Setpoint { x: st.x_ref, x_dot: z, x_ddot: z },
            heading: HeadingSetpoint { psi: st.psi_ref, psi_dot: z, psi_ddot: z },
            reference: piece.point(st.s - piece.s0),
            cross_track: T::nan(),
            heading_error: T::nan(),
            finished: st.finished,
        }
    }

    /// One sample: the setpoints for the measured state `s`, `dt` \[s\] after the previous sample
    /// (a `dt` that is not > 0 advances nothing; a non-finite measurement holds the references and
    /// reports NaN errors).
    pub fn follow(&mut self, dt: T, s: &SpatialState<T>) -> FollowerOutput<T> {
        let c = self.config;
        let z = T::zero();
        let dt = if dt > z { dt } else { z };
        let used = [s.px, s.py, s.psi, s.x, s.x_dot, s.psi_dot];
        if !used.iter().all(|v| v.is_finite()) {
            return self.hold();
        }
        let st = &mut self.state;
        if !st.started {
            *st = FollowerState {
                started: true,
                cursor: self.first,
                s: z,
                x_ref: s.x,
                v_ref: s.x_dot.max(z),
                psi_ref: s.psi,
                psi_dot_ref: s.psi_dot,
                finished: false,
            };
        }
        let (proj, cursor) = self.path.project_from(st.cursor, [s.px, s.py], st.s, c.window);
        st.cursor = cursor;
        st.s = proj.s;

        // Sum channel: the reference's path position, the profile there, the speed over the
        // coming sample.
        // Past the path's end the projection stays at the end; the robot's own arc length goes
        // on along the end's tangent, so that a robot that overshoots the end (a balancing
        // position loop does) does not drag the reference beyond it.
        let beyond = if proj.s >= self.length {
            let (sn, cs) = angle::sin_cos(proj.heading);
            ((s.px - proj.point.pos[0]) * cs + (s.py - proj.point.pos[1]) * sn).max(z)
        } else {
            z
        };
        let s_ref = clamp(proj.s + beyond + (st.x_ref - s.x), z, self.length);
        let remaining = self.length - s_ref;
        let (x_ref, v_old, finished) = (st.x_ref, st.v_ref, st.finished);
        let mut v = if finished {
            z
        } else {
            let piece = self.path.seek(cursor, s_ref);
            let limit = c.limits().profile(&self.path, &piece, s_ref, self.length, dt);
            (v_old + c.max_accel * dt).min(limit).max(z)
        };
        if dt > z && !finished && v * dt >= remaining {
            v = remaining / dt;
            st.finished = true;
        }
        st.x_ref = x_ref + v * dt;
        st.v_ref = v;
        let x_ddot = if dt > z { (v - v_old) / dt } else { z };

        // Difference channel: line of sight, its rate, the reference filter.
        let (e, chi, kappa) = (proj.cross_track, proj.heading, proj.point.curvature);
        let delta = c.lookahead;
        let (sn, cs) = angle::sin_cos(s.psi - chi);
        let stretch = cs / (T::one() - kappa * e).max(T::of(0.1));
        let s_dot = s.x_dot * stretch;
        let e_dot = s.x_dot * sn;
        // ψ̈_c's share from the curvature at the sum channel's reference acceleration.
        let psi_c_ddot = kappa * x_ddot * stretch;
        let target = chi - e.atan2(delta);
        let (psi_d, rate_d) = (st.psi_ref, st.psi_dot_ref);
        let psi_c = psi_d + wrap_angle(target - psi_d);
        let psi_c_dot = kappa * s_dot - delta * e_dot / (delta * delta + e * e);
        let wf = c.heading_bandwidth;
        let mut psi_ddot = psi_c_ddot + wf * wf * (psi_c - psi_d) + T::of(2.0) * wf * (psi_c_dot - rate_d);
        if dt > z {
            let rate = clamp(rate_d + dt * psi_ddot, -c.max_yaw_rate, c.max_yaw_rate);
            psi_ddot = (rate - rate_d) / dt;
            st.psi_dot_ref = rate;
            st.psi_ref = psi_d + dt * rate;
        }
        FollowerOutput {
            setpoint: Setpoint { x: x_ref, x_dot: v, x_ddot },
            heading: HeadingSetpoint { psi: psi_d, psi_dot: rate_d, psi_ddot },
            reference: proj.point,
            cross_track: e,
            heading_error: wrap_angle(s.psi - chi),
            finished,
        }
    }
}
