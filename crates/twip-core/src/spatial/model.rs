//! The spatial plant: mass matrix, accelerations, energy, normal forces, the yaw row's
//! regressor and the linearization (docs/TURNING.md).

use super::{SpatialParams, SpatialState, YawPi};
use crate::model::accelerations_of;
use crate::{Model, ParamError, Real, trig};

/// The validated spatial plant: parameters, the planar [`Model`] they contain, and the yaw row's
/// lumped parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialModel<T> {
    params: SpatialParams<T>,
    planar: Model<T>,
    yaw: YawPi<T>,
    /// `d / (2 r)`: the yaw torque of a unit torque difference `tau_r - tau_l`.
    yaw_lever: T,
}

impl<T: Real> SpatialModel<T> {
    /// Validates `params` (all finite and > 0) and builds the model.
    pub fn try_new(params: SpatialParams<T>) -> Result<Self, ParamError> {
        params.validate()?;
        let planar = Model::try_new(params.planar)?;
        let yaw_lever = params.track_width / (T::of(2.0) * params.planar.wheel_radius);
        Ok(Self { params, planar, yaw: params.yaw_pi(), yaw_lever })
    }

    /// The physical parameters.
    #[must_use]
    pub const fn params(&self) -> &SpatialParams<T> {
        &self.params
    }

    /// The planar model of the same robot (the sum channel).
    #[must_use]
    pub const fn planar(&self) -> &Model<T> {
        &self.planar
    }

    /// The yaw row's lumped parameters.
    #[must_use]
    pub const fn yaw_pi(&self) -> &YawPi<T> {
        &self.yaw
    }

    /// `d / (2 r)`: the yaw torque [N·m] per N·m of torque difference `tau_r - tau_l`.
    #[must_use]
    pub const fn yaw_lever(&self) -> T {
        self.yaw_lever
    }

    /// The mass matrix `M(theta)` for the speeds `[x_dot, theta_dot, psi_dot]`.
    #[must_use]
    pub fn mass_matrix(&self, theta: T) -> [[T; 3]; 3] {
        let [[m11, m12], [m21, m22]] = self.planar.mass_matrix(theta);
        let z = T::zero();
        [[m11, m12, z], [m21, m22, z], [z, z, self.yaw.inertia(trig::sin(theta))]]
    }

    /// The generalized force `[f_x [N], f_theta [N·m], f_psi [N·m]]` of the two motor torques.
    #[must_use]
    #[inline(always)]
    pub fn torque_force(&self, tau_left: T, tau_right: T) -> [T; 3] {
        let [fx, ft] = self.planar.torque_force(tau_left + tau_right);
        [fx, ft, self.yaw_lever * (tau_right - tau_left)]
    }

    /// The accelerations `[x_ddot, theta_ddot, psi_ddot]` under the generalized force `f`.
    ///
    /// The first two rows are the planar kernel with the turn's forces added to `f`
    /// (`pi2 s psi_dot²` and `k s c psi_dot²`, exactly zero without a yaw rate); the yaw row is
    /// decoupled in `M` and solved alone.
    #[must_use]
    #[inline(always)]
    pub fn accelerations(&self, s: &SpatialState<T>, f: [T; 3]) -> [T; 3] {
        self.accelerations_on_slope(s, f, T::zero())
    }

    /// [`accelerations`](Self::accelerations) on ground inclined by `slope` \[rad\] along the
    /// heading (the planar model's slope: exact while the robot drives straight; when it turns,
    /// the grade stays the one along its current heading, like a road that climbs along the path).
    #[must_use]
    #[inline(always)]
    pub fn accelerations_on_slope(&self, s: &SpatialState<T>, f: [T; 3], slope: T) -> [T; 3] {
        let (sn, cs) = trig::sin_cos(s.theta);
        let w2 = s.psi_dot * s.psi_dot;
        let yaw = &self.yaw;
        let f_x = f[0] + yaw.pi2() * sn * w2;
        let f_theta = f[1] + yaw.k() * sn * cs * w2;
        let [xdd, tdd] = if slope == T::zero() {
            accelerations_of(&self.planar.lumped(), (sn, cs), sn, s.theta_dot, [f_x, f_theta], None)
        } else {
            self.planar.accelerations_on_slope(&s.planar(), [f_x, f_theta], slope)
        };
        let damping = (T::of(2.0) * yaw.k() * sn * cs * s.theta_dot + yaw.pi2() * sn * s.x_dot) * s.psi_dot;
        let pdd = (f[2] - damping) / yaw.inertia(sn);
        [xdd, tdd, pdd]
    }

    /// The state derivative under a generalized force `f` on ground inclined by `slope` \[rad\].
    #[must_use]
    #[inline(always)]
    pub fn derivative_generalized(&self, s: &SpatialState<T>, f: [T; 3], slope: T) -> SpatialState<T> {
        let [xdd, tdd, pdd] = self.accelerations_on_slope(s, f, slope);
        let (sp, cp) = s.psi.sin_cos();
        SpatialState {
            px: s.x_dot * cp,
            py: s.x_dot * sp,
            psi: s.psi_dot,
            x: s.x_dot,
            theta: s.theta_dot,
            x_dot: xdd,
            theta_dot: tdd,
            psi_dot: pdd,
        }
    }

    /// The state derivative under the motor torques `tau_left`, `tau_right` [N·m] on level ground.
    #[must_use]
    #[inline(always)]
    pub fn derivative(&self, s: &SpatialState<T>, tau_left: T, tau_right: T) -> SpatialState<T> {
        self.derivative_generalized(s, self.torque_force(tau_left, tau_right), T::zero())
    }

    /// Total mechanical energy \[J\]: the planar model's plus `½ J(theta) psi_dot²`.
    #[must_use]
    pub fn energy(&self, s: &SpatialState<T>) -> T {
        let half = T::of(0.5);
        self.planar.energy(&s.planar()) + half * self.yaw.inertia(trig::sin(s.theta)) * s.psi_dot * s.psi_dot
    }

    /// The ground's normal forces `[N_left, N_right]` \[N\] on the wheels in state `s` with the
    /// accelerations `acc = [x_ddot, theta_ddot, psi_ddot]`: the vertical force balance of the
    /// whole robot and its moment balance about the heading axis through the axle midpoint
    /// (body and wheels, the wheels' spin momentum, the lateral contact force that turns the
    /// robot). A negative value means the model's assumption failed: that wheel would lift.
    #[must_use]
    pub fn normal_forces(&self, s: &SpatialState<T>, acc: [T; 3]) -> [T; 2] {
        let p = &self.params;
        let q = &p.planar;
        let (sn, cs) = s.theta.sin_cos();
        let (v, td, pd) = (s.x_dot, s.theta_dot, s.psi_dot);
        let [_, tdd, pdd] = acc;
        let (mw, mp, l, r) = (q.wheel_mass, q.body_mass, q.com_distance, q.wheel_radius);
        let two = T::of(2.0);
        let vertical = (mw + mp) * q.gravity - mp * l * (tdd * sn + td * td * cs);
        let (i1, i2, i3) = (p.body_roll_inertia, q.body_inertia, p.body_yaw_inertia);
        let lateral_com = v * pd + two * l * cs * td * pd + l * sn * pdd;
        let lateral_force = (mw + mp) * v * pd + mp * l * (two * cs * td * pd + sn * pdd);
        let roll = (i3 - i1) * sn * cs * pdd + td * pd * ((i3 - i1) * (cs * cs - sn * sn) - i2)
            - mp * l * cs * lateral_com
            - q.wheel_inertia / r * v * pd
            - r * lateral_force;
        let half_sum = vertical * T::of(0.5);
        let half_diff = roll / p.track_width;
        [half_sum + half_diff, half_sum - half_diff]
    }

    /// The yaw row's regressor `Y` with `Y · [a, k, pi2] = J(theta) psi_ddot_r
    /// + ½ J_dot (psi_dot + psi_dot_r) + pi2 sin(theta) x_dot psi_dot`, `J_dot = 2 k s c theta_dot`:
    /// the generalized yaw torque a Spong/Slotine–Li law computes for the reference rates
    /// `psi_dot_r`, `psi_ddot_r`. With `sigma = psi_dot - psi_dot_r` and `u = Y pi - K sigma`, the
    /// yaw row gives `J sigma_dot = -½ J_dot sigma - K sigma`, so `V = ½ J sigma²` has
    /// `V_dot = -K sigma²` exactly (docs/TURNING.md).
    #[must_use]
    pub fn yaw_regressor(s: &SpatialState<T>, psi_dot_r: T, psi_ddot_r: T) -> [T; 3] {
        let (sn, cs) = trig::sin_cos(s.theta);
        [
            psi_ddot_r,
            sn * sn * psi_ddot_r + sn * cs * s.theta_dot * (s.psi_dot + psi_dot_r),
            sn * s.x_dot * s.psi_dot,
        ]
    }
}

/// The linearization `z_dot = A z + B [tau_left, tau_right]` of the spatial plant in the
/// reduced state `z = [x, theta, psi, x_dot, theta_dot, psi_dot]` (the plane position follows
/// from the heading) at the upright, driving at `x_dot = v0` and turning at `psi_dot = w0`
/// (every such motion is an equilibrium with zero torque: the turn's forces vanish upright).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialLinearization<T> {
    /// State matrix.
    pub a: [[T; 6]; 6],
    /// Input matrix (columns: `tau_left`, `tau_right`).
    pub b: [[T; 2]; 6],
}

/// Linearizes `model` at the upright, at speed `v0` [m/s] and yaw rate `w0` [rad/s]. At
/// `v0 = w0 = 0` the yaw block `[psi, psi_dot]` decouples from the planar one (which is then
/// [`crate::linearize()`]'s); turning adds `k w0²` to the pitch stiffness, `pi2 w0²` to the pull of
/// the tilt on the wheels, and couples the tilt into the yaw row by `-pi2 v0 w0`.
#[must_use]
pub fn linearize_spatial<T: Real>(model: &SpatialModel<T>, v0: T, w0: T) -> SpatialLinearization<T> {
    let pi = model.planar().pi();
    let yaw = model.yaw_pi();
    let r = model.params().planar.wheel_radius;
    let (p1, p2, p3, p4) = (pi.pi1(), pi.pi2(), pi.pi3(), pi.pi4());
    let det = p1 * p3 - p2 * p2;
    let (z, o) = (T::zero(), T::one());
    // Stiffness of the forces on theta: d f_x / d theta, d f_theta / d theta, d f_psi / d theta.
    let (kx, kt, kp) = (p2 * w0 * w0, p4 + yaw.k() * w0 * w0, -p2 * v0 * w0);
    // The inverse of the planar block [[p1, p2], [p2, p3]] times a force [fx, ft].
    let solve = |fx: T, ft: T| ((p3 * fx - p2 * ft) / det, (p1 * ft - p2 * fx) / det);
    let (xt, tt) = solve(kx, kt);
    let pt = kp / yaw.a();
    let lever = model.yaw_lever();
    let (xb, tb) = solve(o / r, -o);
    let (pbl, pbr) = (-lever / yaw.a(), lever / yaw.a());
    SpatialLinearization {
        a: [
            [z, z, z, o, z, z],
            [z, z, z, z, o, z],
            [z, z, z, z, z, o],
            [z, xt, z, z, z, z],
            [z, tt, z, z, z, z],
            [z, pt, z, z, z, z],
        ],
        b: [[z, z], [z, z], [z, z], [xb, xb], [tb, tb], [pbl, pbr]],
    }
}

#[cfg(test)]
mod tests;
