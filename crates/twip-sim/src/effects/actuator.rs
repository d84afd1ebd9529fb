//! The actuator between the controller's torque command and the wheel: torque and rate limits,
//! and an optional DC motor behind a voltage-mode driver.
//!
//! Motor (quasi-static, no inductance): the wheel receives `τ = G k_t (V - G k_t ω) / R`, with
//! `ω = x_dot/r - theta_dot` the wheel rate relative to the body and `V` the driver's voltage,
//! clamped to the supply `±V_s` (Franklin, Powell & Emami-Naeini, "Feedback Control of Dynamic
//! Systems", DC motor model). Two drivers:
//! - `"current"` (torque control, as FOC/current-loop drivers do): `V = R τ_cmd / (G k_t) + G k_t ω`,
//!   so `τ = τ_cmd` until the supply runs out of headroom at speed;
//! - `"voltage"` (a bare H-bridge): `V = R τ_cmd / (G k_t)`, so back-EMF brakes the wheel at speed.

/// A DC motor with gearbox and supply limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motor {
    /// Winding resistance \[Ω\].
    pub resistance: f64,
    /// Torque constant = back-EMF constant \[N·m/A\].
    pub torque_constant: f64,
    /// Gear ratio.
    pub gear_ratio: f64,
    /// Supply voltage \[V\].
    pub supply_voltage: f64,
    /// `true` for a current-controlled (back-EMF compensating) driver, `false` for voltage mode.
    pub current_mode: bool,
}

impl Motor {
    /// The driver's voltage for a torque command at relative wheel rate `omega` \[rad/s\].
    #[must_use]
    pub fn voltage(&self, tau_cmd: f64, omega: f64) -> f64 {
        let gk = self.gear_ratio * self.torque_constant;
        let emf = if self.current_mode { gk * omega } else { 0.0 };
        (self.resistance * tau_cmd / gk + emf).clamp(-self.supply_voltage, self.supply_voltage)
    }

    /// The torque at the wheel for a held command at relative wheel rate `omega` \[rad/s\].
    #[must_use]
    pub fn torque(&self, tau_cmd: f64, omega: f64) -> f64 {
        let gk = self.gear_ratio * self.torque_constant;
        gk * (self.voltage(tau_cmd, omega) - gk * omega) / self.resistance
    }
}

/// Torque limit, rate limit and motor; all optional.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Actuator {
    /// Largest |torque| \[N·m\].
    pub torque_limit: Option<f64>,
    /// Largest torque change per second \[N·m/s\].
    pub rate_limit: Option<f64>,
    /// DC motor model.
    pub motor: Option<Motor>,
}

impl Actuator {
    /// `true` when the actuator changes the controller's command in any way.
    #[must_use]
    pub fn is_ideal(&self) -> bool {
        self.torque_limit.is_none() && self.rate_limit.is_none() && self.motor.is_none()
    }

    /// The command after the rate limit (relative to `previous`, over `period`) and the torque limit.
    #[must_use]
    pub fn limit(&self, command: f64, previous: f64, period: f64) -> f64 {
        let mut tau = command;
        if let Some(rate) = self.rate_limit {
            let d = rate * period;
            tau = tau.clamp(previous - d, previous + d);
        }
        if let Some(lim) = self.torque_limit {
            tau = tau.clamp(-lim, lim);
        }
        tau
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_apply_in_order() {
        let a = Actuator { torque_limit: Some(0.1), rate_limit: Some(10.0), motor: None };
        assert_eq!(a.limit(1.0, 0.0, 1e-3), 0.01);
        assert_eq!(a.limit(1.0, 0.095, 1e-3), 0.1);
        assert_eq!(a.limit(-1.0, -0.2, 1e-3), -0.1);
    }

    #[test]
    fn motor_at_standstill_delivers_the_command_and_back_emf_brakes() {
        let m = Motor {
            resistance: 2.0,
            torque_constant: 0.02,
            gear_ratio: 30.0,
            supply_voltage: 12.0,
            current_mode: false,
        };
        assert!((m.torque(0.05, 0.0) - 0.05).abs() < 1e-12);
        assert!(m.torque(0.05, 10.0) < 0.05);
        // Saturated supply: V = 12 V gives at most G kt 12 / R = 3.6 N m.
        assert!((m.torque(100.0, 0.0) - 3.6).abs() < 1e-12);
        // The current-mode driver delivers the command at speed until the supply runs out.
        let c = Motor { current_mode: true, ..m };
        assert!((c.torque(0.05, 10.0) - 0.05).abs() < 1e-12);
        assert!(c.torque(0.05, 19.9) < 0.05);
    }
}
