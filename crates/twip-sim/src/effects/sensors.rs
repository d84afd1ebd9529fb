//! What the controller sees: Gaussian noise and bias per channel, a wheel encoder, tilt from a
//! gyro + accelerometer through a complementary filter, and a measurement-to-actuation delay.
//!
//! The accelerometer sits on the body at `height` above the axle and measures the specific force
//! `f = a_imu - g` in body axes; its tilt estimate is `atan2(-f·e_perp, f·e_along)`, exact at rest
//! and corrupted by the robot's own accelerations (which is why firmware fuses it with the gyro).
//! Complementary filter, as in most balancing-robot firmware:
//! `θ̂ ← α (θ̂ + ω_gyro cp) + (1 - α) θ_acc`, `α = T / (T + cp)`. The filter starts from the
//! accelerometer's angle at `t = 0`, as firmware does at boot.

use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use std::collections::VecDeque;
use twip_core::State;

/// A gyro + accelerometer pair on the body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Imu {
    /// Gyro noise standard deviation \[rad/s\].
    pub gyro_noise: f64,
    /// Gyro bias \[rad/s\].
    pub gyro_bias: f64,
    /// Accelerometer noise standard deviation per axis \[m/s²\].
    pub accel_noise: f64,
    /// Distance from the axle along the body \[m\].
    pub height: f64,
    /// Complementary-filter time constant \[s\].
    pub filter_time_constant: f64,
}

/// The sensor configuration.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sensors {
    /// Noise standard deviation per channel `[x, theta, x_dot, theta_dot]`.
    pub noise: [f64; 4],
    /// Bias per channel.
    pub bias: [f64; 4],
    /// Wheel encoder counts per revolution.
    pub encoder_counts: Option<f64>,
    /// Tilt and tilt rate from an IMU.
    pub imu: Option<Imu>,
    /// Delay from measurement to actuation, in control samples.
    pub delay: usize,
}

impl Sensors {
    /// `true` when the controller sees the true state without delay.
    #[must_use]
    pub fn is_ideal(&self) -> bool {
        self.noise == [0.0; 4] && self.bias == [0.0; 4] && self.encoder_counts.is_none() && self.imu.is_none()
    }
}

/// The sensors' running state during one run.
#[derive(Clone, Debug)]
pub struct SensorState {
    config: Sensors,
    rng: ChaCha8Rng,
    theta_hat: Option<f64>,
    prev_x: Option<f64>,
    queue: VecDeque<f64>,
}

impl SensorState {
    /// Fresh state drawing noise from `rng`.
    #[must_use]
    pub fn new(config: Sensors, rng: ChaCha8Rng) -> Self {
        Self { config, rng, theta_hat: None, prev_x: None, queue: VecDeque::with_capacity(config.delay + 1) }
    }

    fn gauss(&mut self, std: f64) -> f64 {
        if std > 0.0 {
            let n: f64 = StandardNormal.sample(&mut self.rng);
            std * n
        } else {
            0.0
        }
    }

    /// The measurement of the true state `s` whose accelerations are `acc = [x_ddot, theta_ddot]`,
    /// for wheel radius `r`, `g` gravity, sampled every `cp` seconds.
    pub fn measure(&mut self, s: &State<f64>, acc: [f64; 2], r: f64, g: f64, cp: f64) -> State<f64> {
        let c = self.config;
        let mut x = s.x;
        let mut x_dot = s.x_dot;
        if let Some(counts) = c.encoder_counts {
            let q = 2.0 * core::f64::consts::PI * r / counts;
            x = (s.x / q).round() * q;
            // Firmware differentiates the encoder: (x[k] - x[k-1]) / cp.
            x_dot = self.prev_x.map_or(0.0, |p| (x - p) / cp);
            self.prev_x = Some(x);
        }
        let (mut theta, mut theta_dot) = (s.theta, s.theta_dot);
        if let Some(imu) = c.imu {
            let gyro = s.theta_dot + imu.gyro_bias + self.gauss(imu.gyro_noise);
            let (sn, cs) = twip_core::trig::sin_cos(s.theta);
            let h = imu.height;
            // IMU acceleration in the world (x along the track, y up), minus gravity (0, -g).
            let ax = acc[0] + h * (acc[1] * cs - s.theta_dot * s.theta_dot * sn);
            let ay = -h * (acc[1] * sn + s.theta_dot * s.theta_dot * cs);
            let (fx, fy) = (ax, ay + g);
            let f_perp = fx * cs - fy * sn + self.gauss(imu.accel_noise);
            let f_along = fx * sn + fy * cs + self.gauss(imu.accel_noise);
            let theta_acc = (-f_perp).atan2(f_along);
            let alpha = imu.filter_time_constant / (imu.filter_time_constant + cp);
            let est = match self.theta_hat {
                None => theta_acc,
                Some(prev) => alpha * (prev + gyro * cp) + (1.0 - alpha) * theta_acc,
            };
            self.theta_hat = Some(est);
            theta = est;
            theta_dot = gyro;
        }
        let mut out = [x, theta, x_dot, theta_dot];
        for (i, o) in out.iter_mut().enumerate() {
            *o += c.bias[i] + self.gauss(c.noise[i]);
        }
        State::from_array(out)
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &Sensors {
        &self.config
    }

    /// `true` when the controller sees the true state (delay aside).
    #[must_use]
    pub fn is_ideal(&self) -> bool {
        self.config.is_ideal()
    }

    /// `true` when measuring needs the true accelerations (an accelerometer is fitted).
    #[must_use]
    pub fn needs_accelerations(&self) -> bool {
        self.config.imu.is_some()
    }

    /// Passes a command through the delay line: returns the command issued `delay` samples ago
    /// (0 until then).
    pub fn delay(&mut self, command: f64) -> f64 {
        if self.config.delay == 0 {
            return command;
        }
        self.queue.push_back(command);
        if self.queue.len() > self.config.delay { self.queue.pop_front().unwrap_or(0.0) } else { 0.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn accelerometer_tilt_is_exact_at_rest() {
        let imu =
            Imu { gyro_noise: 0.0, gyro_bias: 0.0, accel_noise: 0.0, height: 0.2, filter_time_constant: 0.5 };
        let cfg = Sensors { imu: Some(imu), ..Sensors::default() };
        let mut st = SensorState::new(cfg, ChaCha8Rng::seed_from_u64(1));
        let m = st.measure(&State::new(0.0, 0.3, 0.0, 0.0), [0.0, 0.0], 0.03, 9.81, 1e-3);
        assert!((m.theta - 0.3).abs() < 1e-12);
    }

    #[test]
    fn delay_line_delays() {
        let cfg = Sensors { delay: 2, ..Sensors::default() };
        let mut st = SensorState::new(cfg, ChaCha8Rng::seed_from_u64(1));
        assert_eq!([st.delay(1.0), st.delay(2.0), st.delay(3.0), st.delay(4.0)], [0.0, 0.0, 1.0, 2.0]);
    }

    #[test]
    fn encoder_quantizes_position() {
        let cfg = Sensors { encoder_counts: Some(100.0), ..Sensors::default() };
        let mut st = SensorState::new(cfg, ChaCha8Rng::seed_from_u64(1));
        let q = 2.0 * core::f64::consts::PI * 0.03 / 100.0;
        let m = st.measure(&State::new(0.7 * q, 0.0, 0.0, 0.0), [0.0; 2], 0.03, 9.81, 1e-3);
        assert!((m.x - q).abs() < 1e-15);
    }
}
