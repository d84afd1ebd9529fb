//! Real-world effects, each off by default: friction, disturbances, actuator limits and a DC motor,
//! sensor noise/bias/IMU filter/delay, and parameter-change events.
//!
//! Randomness (wind gusts, sensor noise) comes from ChaCha8 generators seeded from the scenario's
//! `seed` (one generator per effect, so enabling one effect does not change another's draws) and set
//! to the run's `noise_stream`: the same scenario and seed give bit-identical output anywhere.

pub mod actuator;
pub mod disturbance;
pub mod friction;
pub mod sensors;

pub use actuator::{Actuator, Motor};
pub use disturbance::{Disturbance, TorqueShape};
pub use friction::Friction;
pub use sensors::{Imu, Sensors};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use twip_core::Params;

/// A change of the plant's parameters at a time.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// When it takes effect: at the first integrator step starting at or after this time \[s\].
    pub time: f64,
    /// The plant's parameters from then on.
    pub params: Params<f64>,
}

/// Every optional effect of a scenario.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Effects {
    /// Wheel and bearing friction.
    pub friction: Option<Friction>,
    /// External forces and torques.
    pub disturbances: Vec<Disturbance>,
    /// Ground inclination \[rad\] (positive: uphill toward +x).
    pub slope: f64,
    /// Torque limit, rate limit, DC motor.
    pub actuator: Actuator,
    /// Noise, bias, IMU, encoder, delay.
    pub sensors: Sensors,
    /// Parameter changes, sorted by time.
    pub events: Vec<Event>,
}

/// Identifies the generator of one random effect.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoiseSource {
    /// The wind disturbance with this index in the disturbance list.
    Wind(usize),
    /// The sensors.
    Sensors,
}

/// The generator for `source`: seeded from `seed` and the source, on stream `stream`.
#[must_use]
pub fn generator(seed: u64, stream: u64, source: NoiseSource) -> ChaCha8Rng {
    let salt: u64 = match source {
        NoiseSource::Wind(i) => 0x5749_4e44_0000_0000 ^ i as u64,
        NoiseSource::Sensors => 0x5345_4e53_4f52_5300,
    };
    // SplitMix64 finalizer to decorrelate neighbouring seeds.
    let mut z = seed ^ salt;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    let mut rng = ChaCha8Rng::seed_from_u64(z);
    rng.set_stream(stream);
    rng
}
