//! External disturbances: pushes and wind on the body, torque added at the motor, and the
//! generalized forces they produce.
//!
//! A horizontal force `F` at height `h` above the axle on the body, with the ground inclined by
//! `α`, does virtual work `F (cos α δx + h cos θ δθ)`: generalized force `[F cos α, F h cos θ]`.
//! Wind gusts are an Ornstein–Uhlenbeck process (first-order-filtered white noise) with standard
//! deviation `gust_std` and correlation time `T`, sampled exactly on the control grid,
//! `g[k+1] = a g[k] + gust_std sqrt(1 - a²) n[k]`, `a = exp(-cp / T)`, and held over each sample.

use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use twip_core::State;

/// Shape of a torque disturbance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TorqueShape {
    /// `value` from `start` on.
    Step {
        /// \[N·m\]
        value: f64,
        /// \[s\]
        start: f64,
    },
    /// `value` during `[start, start + duration)`.
    Pulse {
        /// \[N·m\]
        value: f64,
        /// \[s\]
        start: f64,
        /// \[s\]
        duration: f64,
    },
    /// `amplitude sin(omega (t - start) + phase)` from `start` on.
    Sine {
        /// \[N·m\]
        amplitude: f64,
        /// \[rad/s\]
        omega: f64,
        /// \[rad\]
        phase: f64,
        /// \[s\]
        start: f64,
    },
}

impl TorqueShape {
    /// The torque at time `t`.
    #[must_use]
    pub fn at(&self, t: f64) -> f64 {
        match *self {
            Self::Step { value, start } => {
                if t >= start {
                    value
                } else {
                    0.0
                }
            }
            Self::Pulse { value, start, duration } => {
                if t >= start && t < start + duration {
                    value
                } else {
                    0.0
                }
            }
            Self::Sine { amplitude, omega, phase, start } => {
                if t >= start {
                    amplitude * (omega * (t - start) + phase).sin()
                } else {
                    0.0
                }
            }
        }
    }
}

/// One disturbance.
#[derive(Clone, Debug, PartialEq)]
pub enum Disturbance {
    /// A horizontal force on the body during `[start, start + duration)`.
    Push {
        /// \[N\]
        force: f64,
        /// Height above the axle \[m\].
        height: f64,
        /// \[s\]
        start: f64,
        /// \[s\]
        duration: f64,
    },
    /// Wind: mean plus gusts, on the body at a height.
    Wind {
        /// Mean force \[N\].
        mean: f64,
        /// Gust standard deviation \[N\].
        gust_std: f64,
        /// Gust correlation time \[s\].
        time_constant: f64,
        /// Height above the axle \[m\].
        height: f64,
        /// Gust force per control sample \[N\] (filled by [`Disturbance::realize`]).
        gusts: Vec<f64>,
        /// The control period the gusts are sampled on \[s\].
        period: f64,
    },
    /// A torque added to the motor torque.
    Torque(TorqueShape),
}

impl Disturbance {
    /// Draws the random part (wind gusts) for `samples` control periods of length `period`.
    pub fn realize(&mut self, rng: &mut ChaCha8Rng, samples: usize, period: f64) {
        if let Self::Wind { gust_std, time_constant, gusts, period: p, .. } = self {
            *p = period;
            gusts.clear();
            gusts.reserve(samples + 1);
            let a = (-period / *time_constant).exp();
            let b = *gust_std * (1.0 - a * a).sqrt();
            // Start in the stationary distribution.
            let n0: f64 = StandardNormal.sample(rng);
            let mut g = *gust_std * n0;
            for _ in 0..=samples {
                gusts.push(g);
                let n: f64 = StandardNormal.sample(rng);
                g = a * g + b * n;
            }
        }
    }

    /// The horizontal force and its height at time `t`, if this acts on the body.
    #[must_use]
    pub fn body_force(&self, t: f64) -> Option<(f64, f64)> {
        match self {
            Self::Push { force, height, start, duration } => {
                (t >= *start && t < start + duration).then_some((*force, *height))
            }
            Self::Wind { mean, height, gusts, period, .. } => {
                let k = if *period > 0.0 { (t / period).floor().max(0.0) as usize } else { 0 };
                let g = gusts.get(k).or(gusts.last()).copied().unwrap_or(0.0);
                Some((mean + g, *height))
            }
            Self::Torque(_) => None,
        }
    }

    /// The generalized force `[f_x, f_theta]` at time `t` on ground inclined by `slope`, for wheel radius `r`.
    #[must_use]
    pub fn force(&self, t: f64, s: &State<f64>, slope: f64, r: f64) -> [f64; 2] {
        match self {
            Self::Torque(shape) => {
                let tau = shape.at(t);
                [tau / r, -tau]
            }
            _ => match self.body_force(t) {
                Some((f, h)) => [f * slope.cos(), f * h * s.theta.cos()],
                None => [0.0, 0.0],
            },
        }
    }
}
