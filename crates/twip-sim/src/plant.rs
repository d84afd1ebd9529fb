//! The simulated plant: the core model plus how the controller's command enters it.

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
    /// Motor torque [N·m].
    Torque(f64),
    /// Generalized force `[f_x \[N\], f_theta [N·m]]` (fully actuated twin only).
    Generalized([f64; 2]),
}

/// The continuous plant the simulator integrates.
#[derive(Clone, Debug, PartialEq)]
pub struct Plant {
    /// The true model (parameters the controller may not know).
    pub model: Model<f64>,
    /// How commands enter.
    pub actuation: Actuation,
}

impl Plant {
    /// A plant with the given true model, actuated by its motor.
    #[must_use]
    pub fn new(model: Model<f64>) -> Self {
        Self { model, actuation: Actuation::Underactuated }
    }

    /// The state derivative at time `t` under `command`.
    #[must_use]
    pub fn derivative(&self, _t: f64, s: &State<f64>, command: Command) -> State<f64> {
        let f = match command {
            Command::Torque(tau) => self.model.torque_force(tau),
            Command::Generalized(f) => f,
        };
        self.model.derivative_generalized(s, f)
    }
}
