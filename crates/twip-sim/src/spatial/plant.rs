//! The simulated spatial plant: the true two-wheeled model and the effects acting on it, wheel by
//! wheel.
//!
//! Each effect of the planar plant acts here on each wheel: `[friction]`'s coefficients and
//! `[actuator.motor]` describe both wheels together (as `wheel_mass` and `wheel_inertia` do), so
//! each wheel gets half of them at its own speed `v ∓ (d/2) psi_dot`. Disturbances act on the sum
//! channel along the heading. With equal wheel torques and no yaw rate every force is the planar
//! plant's, so the planar results are reproduced (`tests/spatial_planar.rs`).

use crate::effects::{Disturbance, Friction, Motor};
use twip_core::spatial::{SpatialModel, SpatialState};

/// The continuous spatial plant the simulator integrates.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialPlant {
    /// The true model.
    pub model: SpatialModel<f64>,
    /// Wheel and bearing friction (both wheels together).
    pub friction: Option<Friction>,
    /// External disturbances (wind gusts already drawn), along the heading.
    pub disturbances: Vec<Disturbance>,
    /// Ground inclination along the heading \[rad\].
    pub slope: f64,
    /// The two wheels' motors together (each wheel has half).
    pub motor: Option<Motor>,
}

impl SpatialPlant {
    /// The bare plant of `model`: ideal motors, no effects.
    #[must_use]
    pub fn new(model: SpatialModel<f64>) -> Self {
        Self { model, friction: None, disturbances: Vec::new(), slope: 0.0, motor: None }
    }

    /// The two wheels' speeds over the ground `[v_left, v_right]` [m/s].
    #[must_use]
    pub fn wheel_speeds(&self, s: &SpatialState<f64>) -> [f64; 2] {
        let half = 0.5 * self.model.params().track_width * s.psi_dot;
        [s.x_dot - half, s.x_dot + half]
    }

    /// The torques the wheels receive `[tau_left, tau_right]` for held commands in state `s`: each
    /// wheel's motor is half of `[actuator.motor]`, at that wheel's rate relative to the body.
    #[must_use]
    pub fn wheel_torques(&self, s: &SpatialState<f64>, command: [f64; 2]) -> [f64; 2] {
        match &self.motor {
            None => command,
            Some(m) => {
                let r = self.model.params().planar.wheel_radius;
                let v = self.wheel_speeds(s);
                [0, 1].map(|i| 0.5 * m.torque(2.0 * command[i], v[i] / r - s.theta_dot))
            }
        }
    }

    /// The state derivative at time `t` under the held wheel torque commands `[tau_left, tau_right]`.
    #[must_use]
    pub fn derivative(&self, t: f64, s: &SpatialState<f64>, command: [f64; 2]) -> SpatialState<f64> {
        let [tl, tr] = self.wheel_torques(s, command);
        let mut f = self.model.torque_force(tl, tr);
        let r = self.model.params().planar.wheel_radius;
        if let Some(fr) = &self.friction {
            let d = self.friction_force(fr, s);
            f = [f[0] + d[0], f[1] + d[1], f[2] + d[2]];
        }
        let planar = s.planar();
        for dist in &self.disturbances {
            let d = dist.force(t, &planar, self.slope, r);
            f = [f[0] + d[0], f[1] + d[1], f[2]];
        }
        self.model.derivative_generalized(s, f, self.slope)
    }

    /// The generalized friction force `[f_x, f_theta, f_psi]`: each wheel's rolling and bearing
    /// friction (half of the coefficients) at that wheel's speed.
    fn friction_force(&self, fr: &Friction, s: &SpatialState<f64>) -> [f64; 3] {
        let r = self.model.params().planar.wheel_radius;
        let half = Friction {
            wheel_viscous: 0.5 * fr.wheel_viscous,
            wheel_coulomb: 0.5 * fr.wheel_coulomb,
            bearing_viscous: 0.5 * fr.bearing_viscous,
            bearing_coulomb: 0.5 * fr.bearing_coulomb,
            smoothing: fr.smoothing,
        };
        let v = self.wheel_speeds(s);
        // Each wheel's friction as the planar formula gives it at that wheel's speed, `[F + T/r,
        // -T]` for a ground force F and a bearing torque T. T turns the robot as a motor torque
        // does (`±lever T`), F acts at the contact `±d/2` from the midpoint (`±(d/2) F`); with
        // `d/2 = lever r` the two add up to `±(d/2)` times the first component.
        let [fl, fr_] =
            [0, 1].map(|i| half.force(&twip_core::State::new(0.0, s.theta, v[i], s.theta_dot), r));
        let f_psi = 0.5 * self.model.params().track_width * (fr_[0] - fl[0]);
        [fl[0] + fr_[0], fl[1] + fr_[1], f_psi]
    }
}
