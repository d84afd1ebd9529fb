//! The unknowns of the identification and the model that predicts a log from them.
//!
//! The plant is twip's own (`twip_sim::plant::Plant`: eqs 4.3/4.4 with the `[friction]` model of
//! `twip_sim::effects::Friction`), so an identified robot pastes into a scenario as it is.

use twip_core::integrate::rk4_step;
use twip_core::{Model, Pi, State};
use twip_sim::effects::Friction;
use twip_sim::plant::{Command, Plant};

/// Number of unknowns.
pub const N_UNKNOWNS: usize = 9;

/// The unknowns' names, in the order of [`Unknowns::values`]: the lumped parameters, the four
/// `[friction]` coefficients and the tilt sensor's bias (`theta_meas = theta + theta_bias`).
pub const UNKNOWN_NAMES: [&str; N_UNKNOWNS] = [
    "pi1",
    "pi2",
    "pi3",
    "pi4",
    "wheel_viscous",
    "wheel_coulomb",
    "bearing_viscous",
    "bearing_coulomb",
    "theta_bias",
];

/// Indices into [`Unknowns::values`].
pub mod index {
    /// First of the four lumped parameters.
    pub const PI: usize = 0;
    /// First of the four friction coefficients.
    pub const FRICTION: usize = 4;
    /// The tilt bias.
    pub const BIAS: usize = 8;
}

/// One value of every unknown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unknowns {
    /// In the order of [`UNKNOWN_NAMES`].
    pub values: [f64; N_UNKNOWNS],
}

impl Unknowns {
    /// The lumped parameters.
    #[must_use]
    pub fn pi(&self) -> Pi<f64> {
        let v = &self.values;
        Pi([v[0], v[1], v[2], v[3]])
    }

    /// The friction coefficients `[wheel_viscous, wheel_coulomb, bearing_viscous, bearing_coulomb]`.
    #[must_use]
    pub fn friction(&self) -> [f64; 4] {
        let v = &self.values;
        [v[4], v[5], v[6], v[7]]
    }

    /// The tilt bias \[rad\].
    #[must_use]
    pub fn theta_bias(&self) -> f64 {
        self.values[index::BIAS]
    }
}

/// The plant these unknowns describe, on wheels of radius `r`, with Coulomb friction smoothed
/// over `smoothing` (`None` when `pi` is not physical).
#[must_use]
pub fn plant(u: &Unknowns, r: f64, smoothing: f64) -> Option<Plant> {
    let model = Model::try_new(u.pi().equivalent_params(r)?).ok()?;
    let [wheel_viscous, wheel_coulomb, bearing_viscous, bearing_coulomb] = u.friction();
    let mut p = Plant::new(model);
    p.friction = Some(Friction { wheel_viscous, wheel_coulomb, bearing_viscous, bearing_coulomb, smoothing });
    Some(p)
}

/// Integrates `plant` from `s0` over one sample of length `h` under the held torque `tau`, in
/// `substeps` RK4 steps.
#[must_use]
#[inline]
pub fn step(plant: &Plant, s0: &State<f64>, tau: f64, h: f64, substeps: usize) -> State<f64> {
    let sys = |t: f64, s: &State<f64>| plant.derivative(t, s, Command::Torque(tau));
    let hs = h / substeps as f64;
    let mut s = *s0;
    for _ in 0..substeps {
        s = rk4_step(&sys, 0.0, &s, hs);
    }
    s
}
