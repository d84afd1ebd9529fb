//! Viscous and Coulomb friction at the wheel–ground contact and in the motor bearing.
//!
//! Coulomb friction is regularized as `F_c tanh(v / width)` so the right-hand side stays smooth
//! for the integrators (a common model, e.g. Andersson, Söderberg & Björklund, "Friction models
//! for sliding dry, boundary and fluid lubricated contacts", Tribology Int. 40, 2007). Both terms
//! only ever remove energy: with `τ = 0`, `dE/dt = -v F(v) - ω T(ω) <= 0`.

use twip_core::State;

/// Friction coefficients, all `>= 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction {
    /// Viscous rolling friction on the axle \[N·s/m\].
    pub wheel_viscous: f64,
    /// Coulomb rolling friction \[N\].
    pub wheel_coulomb: f64,
    /// Viscous bearing friction on `ω = x_dot/r - theta_dot` \[N·m·s/rad\].
    pub bearing_viscous: f64,
    /// Coulomb bearing friction \[N·m\].
    pub bearing_coulomb: f64,
    /// Regularization width (m/s at the wheel, rad/s in the bearing), > 0.
    pub smoothing: f64,
}

impl Friction {
    /// The generalized friction force `[f_x, f_theta]` for wheel radius `r`.
    #[must_use]
    pub fn force(&self, s: &State<f64>, r: f64) -> [f64; 2] {
        let v = s.x_dot;
        let wheel = -(self.wheel_viscous * v + self.wheel_coulomb * (v / self.smoothing).tanh());
        let omega = s.x_dot / r - s.theta_dot;
        let tb = -(self.bearing_viscous * omega + self.bearing_coulomb * (omega / self.smoothing).tanh());
        // The bearing torque acts like the motor torque: through B = [1/r, -1].
        [wheel + tb / r, -tb]
    }
}
