//! The log's signals made ready for both estimators: zero-phase filtered, differentiated, and
//! the measurement noise of each channel estimated.

use crate::filter::{Biquad, derivative, second_derivative, zero_phase};
use crate::log::ExperimentLog;

/// The filtered signals of one log.
#[derive(Clone, Debug)]
pub(crate) struct Prepared<'a> {
    /// The log.
    pub log: &'a ExperimentLog,
    /// The sample period \[s\].
    pub h: f64,
    /// The filter, for the torque.
    pub filter: Biquad,
    /// The filter's cutoff \[Hz\].
    pub cutoff: f64,
    /// Padding at each end, and the number of samples dropped at each end of the regression.
    pub pad: usize,
    /// Filtered wheel travel and its two derivatives.
    pub x: [Vec<f64>; 3],
    /// Filtered tilt and its two derivatives.
    pub theta: [Vec<f64>; 3],
    /// The filtered gyro, when logged.
    pub gyro: Option<Vec<f64>>,
    /// Noise standard deviation of `x`, `theta` and (if logged) `theta_dot`, from what the
    /// filter removes.
    pub noise: [f64; 3],
}

/// Root-mean-square deviation of `v` from its mean (0 for an empty slice).
pub(crate) fn rms_about_mean(v: &[f64]) -> f64 {
    let n = v.len().max(1) as f64;
    let mean = v.iter().sum::<f64>() / n;
    (v.iter().map(|a| (a - mean).powi(2)).sum::<f64>() / n).sqrt()
}

/// The cutoff of the zero-phase filter \[Hz\] for a log sampled at `fs`: 5 Hz (a tenth of the
/// rate below 50 Hz) — above a balancing robot's motion (its unstable pole and its closed loop lie
/// near 1 Hz), low enough that the second derivatives of a noisy tilt stay usable (their noise
/// grows with the cube of the cutoff).
#[must_use]
pub fn cutoff(fs: f64) -> f64 {
    (0.1 * fs).min(5.0)
}

impl<'a> Prepared<'a> {
    /// Filters and differentiates the log's signals at the default [`cutoff`].
    pub fn new(log: &'a ExperimentLog) -> Self {
        Self::with_cutoff(log, cutoff(1.0 / log.period))
    }

    /// Filters and differentiates the log's signals at cutoff `fc` \[Hz\]. With a gyro, the tilt's
    /// rate and acceleration come from the gyro (one derivative less of a noisy signal).
    pub fn with_cutoff(log: &'a ExperimentLog, fc: f64) -> Self {
        let h = log.period;
        let fs = 1.0 / h;
        let filter = Biquad::butterworth_low_pass(fc, fs);
        let pad = ((3.0 * fs / fc).ceil() as usize).max(6);
        let three = |u: &[f64]| {
            let f = zero_phase(&filter, u, pad);
            let d = derivative(&f, h);
            let dd = second_derivative(&f, h);
            [f, d, dd]
        };
        let x = three(&log.x);
        let mut theta = three(&log.theta);
        let gyro = log.theta_dot.as_deref().map(|g| zero_phase(&filter, g, pad));
        if let Some(g) = &gyro {
            theta[2] = derivative(g, h);
            theta[1].clone_from(g);
        }
        // Noise: what a filter at four times the cutoff removes (the motion lies far below both).
        let wide = Biquad::butterworth_low_pass((4.0 * fc).min(0.45 * fs), fs);
        let rms_removed = |u: &[f64]| {
            let f = zero_phase(&wide, u, pad);
            let n = u.len().saturating_sub(2 * pad).max(1);
            let s: f64 = u.iter().zip(&f).skip(pad).take(n).map(|(a, b)| (a - b) * (a - b)).sum();
            // The wide filter keeps a part of white noise below its cutoff: correct for it.
            let kept = (4.0 * fc).min(0.45 * fs) / (0.5 * fs);
            (s / n as f64 / (1.0 - kept).max(0.1)).sqrt()
        };
        let noise =
            [rms_removed(&log.x), rms_removed(&log.theta), log.theta_dot.as_deref().map_or(0.0, rms_removed)];
        Self { log, h, filter, pad, cutoff: fc, x, theta, gyro, noise }
    }

    /// The output-error weights `1 / sigma` of `x`, `theta` and the gyro (0 when not logged),
    /// from the estimated noise levels.
    pub fn noise_weights(&self) -> [f64; 3] {
        let w = |sigma: f64| 1.0 / sigma.max(1e-9);
        [
            w(self.noise[0]),
            w(self.noise[1]),
            if self.log.theta_dot.is_some() { w(self.noise[2]) } else { 0.0 },
        ]
    }

    /// The torque acting on the plant during sample `k` when the actuation lags the command by
    /// `delay` samples (zero before the log's first command arrives).
    pub fn applied(&self, delay: usize) -> Vec<f64> {
        let tau = &self.log.tau;
        (0..tau.len()).map(|k| if k >= delay { tau[k - delay] } else { 0.0 }).collect()
    }

    /// The filtered state at sample `k`, with the tilt bias `bias` removed.
    pub fn state(&self, k: usize, bias: f64) -> twip_core::State<f64> {
        let theta_dot = self.gyro.as_ref().map_or(self.theta[1][k], |g| g[k]);
        twip_core::State::new(self.x[0][k], self.theta[0][k] - bias, self.x[1][k], theta_dot)
    }
}
