//! The simulated plant: the true model, how commands enter it, and the physical effects acting
//! on it (friction, disturbances, slope, motor).

use crate::effects::{Disturbance, Friction, Motor};
use twip_core::{Model, State};

/// How the controller's command reaches the plant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Actuation {
    /// The real robot: one motor torque through `B = [1/r, -1]`.
    #[default]
    Underactuated,
    /// A fictitious twin whose two generalized forces are applied directly (Spong's setting).
    FullyActuated,
}

/// The command held by the zero-order hold between control samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Command {
    /// Motor torque command \[N·m\] (the motor model, if any, turns it into the wheel torque).
    Torque(f64),
    /// Generalized force `[f_x [N], f_theta [N·m]]` (fully actuated twin only).
    Generalized([f64; 2]),
}

/// The continuous plant the simulator integrates.
#[derive(Clone, Debug, PartialEq)]
pub struct Plant {
    /// The true model (parameters the controller may not know).
    pub model: Model<f64>,
    /// How commands enter.
    pub actuation: Actuation,
    /// Wheel and bearing friction.
    pub friction: Option<Friction>,
    /// External disturbances (wind gusts already drawn).
    pub disturbances: Vec<Disturbance>,
    /// Ground inclination \[rad\], positive uphill toward +x (`Model::accelerations_on_slope`).
    pub slope: f64,
    /// DC motor between the torque command and the wheel.
    pub motor: Option<Motor>,
}

impl Plant {
    /// The bare plant: the true model, actuated by an ideal motor, no effects.
    #[must_use]
    pub fn new(model: Model<f64>) -> Self {
        Self {
            model,
            actuation: Actuation::Underactuated,
            friction: None,
            disturbances: Vec::new(),
            slope: 0.0,
            motor: None,
        }
    }

    /// The torque the wheel receives for a held torque command in state `s`.
    #[must_use]
    pub fn wheel_torque(&self, s: &State<f64>, tau_cmd: f64) -> f64 {
        match &self.motor {
            Some(m) => m.torque(tau_cmd, s.x_dot / self.model.params().wheel_radius - s.theta_dot),
            None => tau_cmd,
        }
    }

    /// `true` when no effect acts on the plant: no friction, disturbance, slope or motor.
    #[inline]
    #[must_use]
    pub fn is_bare(&self) -> bool {
        self.friction.is_none() && self.disturbances.is_empty() && self.slope == 0.0 && self.motor.is_none()
    }

    /// The state derivative at time `t` under `command`.
    #[inline]
    #[must_use]
    pub fn derivative(&self, t: f64, s: &State<f64>, command: Command) -> State<f64> {
        if self.is_bare() {
            // The general path below with every effect absent performs exactly these operations
            // (bit for bit); the common case skips its branches and calls, and the function stays
            // small enough to inline.
            return match command {
                Command::Torque(tau) => self.model.derivative(s, tau),
                Command::Generalized(f) => self.model.derivative_generalized(s, f),
            };
        }
        self.derivative_with_effects(t, s, command)
    }

    /// [`Plant::derivative`] with friction, disturbances, slope and motor.
    #[inline(never)]
    fn derivative_with_effects(&self, t: f64, s: &State<f64>, command: Command) -> State<f64> {
        let r = self.model.params().wheel_radius;
        let mut f = match command {
            Command::Torque(tau) => self.model.torque_force(self.wheel_torque(s, tau)),
            Command::Generalized(f) => f,
        };
        if let Some(fr) = &self.friction {
            let d = fr.force(s, r);
            f = [f[0] + d[0], f[1] + d[1]];
        }
        for dist in &self.disturbances {
            let d = dist.force(t, s, self.slope, r);
            f = [f[0] + d[0], f[1] + d[1]];
        }
        // On level ground (`slope == 0`) this is `Model::derivative_generalized`, bit for bit.
        let [xdd, tdd] = self.model.accelerations_on_slope(s, f, self.slope);
        State::new(s.x_dot, s.theta_dot, xdd, tdd)
    }
}
