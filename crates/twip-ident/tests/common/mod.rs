//! Closed-loop experiment logs made with twip's own plant (the independent ones come from
//! `tools/identify/make_logs.py`): a discrete LQR designed on a wrong model, a PRBS on the torque
//! and position moves, encoder quantization, tilt noise and bias, gyro noise, an actuation delay.

#![allow(dead_code)]

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use twip_core::design::{LqrWeights, dlqr, zoh};
use twip_core::integrate::rk4_step;
use twip_core::{Model, Params, State, linearize};
use twip_ident::ExperimentLog;
use twip_sim::effects::Friction;
use twip_sim::plant::{Command, Plant};

/// What the experiment's sensors add.
#[derive(Clone, Copy, Debug)]
pub struct Noise {
    pub encoder_counts: Option<f64>,
    pub theta_noise: f64,
    pub theta_bias: f64,
    pub gyro_noise: f64,
}

impl Noise {
    pub const NONE: Self = Self { encoder_counts: None, theta_noise: 0.0, theta_bias: 0.0, gyro_noise: 0.0 };
    /// Issue 15's "Done means": 2048 counts/rev, tilt noise 0.002 rad and bias 0.003 rad, gyro 0.02 rad/s.
    pub const ISSUE: Self =
        Self { encoder_counts: Some(2048.0), theta_noise: 0.002, theta_bias: 0.003, gyro_noise: 0.02 };
}

/// One experiment.
#[derive(Clone, Copy, Debug)]
pub struct Experiment {
    pub params: Params<f64>,
    pub friction: Friction,
    pub delay: usize,
    pub rate: f64,
    pub duration: f64,
    /// Factor on each of the controller's belief's masses and inertias.
    pub belief_error: f64,
    /// PRBS amplitude \[N·m\] and the move amplitude \[m\].
    pub prbs: f64,
    pub moves: f64,
    pub noise: Noise,
    pub seed: u64,
}

pub fn paper_friction() -> Friction {
    Friction {
        wheel_viscous: 0.05,
        wheel_coulomb: 0.02,
        bearing_viscous: 5e-4,
        bearing_coulomb: 0.002,
        smoothing: 0.01,
    }
}

impl Experiment {
    pub fn paper(noise: Noise) -> Self {
        Self {
            params: Params::paper(),
            friction: paper_friction(),
            delay: 2,
            rate: 200.0,
            duration: 60.0,
            belief_error: 1.22,
            prbs: 0.04,
            moves: 0.5,
            noise,
            seed: 7,
        }
    }

    /// The log and the largest true tilt.
    pub fn run(&self) -> (ExperimentLog, f64) {
        let p = self.params;
        let mut belief = p;
        for f in [
            &mut belief.wheel_mass,
            &mut belief.wheel_inertia,
            &mut belief.body_mass,
            &mut belief.body_inertia,
        ] {
            *f *= self.belief_error;
        }
        belief.com_distance /= self.belief_error;
        let h = 1.0 / self.rate;
        let lin = linearize(&Model::try_new(belief).unwrap());
        let d = zoh(&lin.a, &lin.b, h).unwrap();
        let w = LqrWeights { q: [10.0, 10.0, 1.0, 0.1], r: 10.0 };
        let k = dlqr(&d.a, &d.b, &w.q_matrix(), w.r * p.wheel_radius.powi(2) / 9e-4).unwrap().k;
        let mut plant = Plant::new(Model::try_new(p).unwrap());
        plant.friction = Some(self.friction);
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let n = (self.duration * self.rate).round() as usize + 1;
        let (mut t, mut x, mut th, mut gy, mut tau) = (vec![], vec![], vec![], vec![], vec![]);
        let mut s = State::new(0.0, 0.02, 0.0, 0.0);
        let mut queue = std::collections::VecDeque::from(vec![0.0; self.delay]);
        let mut prev_x = 0.0;
        let mut bit = 1.0;
        let mut max_theta = 0.0f64;
        let gauss = |rng: &mut ChaCha8Rng, sd: f64| {
            if sd > 0.0 { Normal::new(0.0, sd).unwrap().sample(rng) } else { 0.0 }
        };
        for i in 0..n {
            let ti = i as f64 * h;
            let xm = match self.noise.encoder_counts {
                Some(c) => {
                    let q = 2.0 * std::f64::consts::PI * p.wheel_radius / c;
                    (s.x / q).round() * q
                }
                None => s.x,
            };
            let thm = s.theta + self.noise.theta_bias + gauss(&mut rng, self.noise.theta_noise);
            let gm = s.theta_dot + gauss(&mut rng, self.noise.gyro_noise);
            let xd = if self.noise.encoder_counts.is_some() {
                if i == 0 { 0.0 } else { (xm - prev_x) / h }
            } else {
                s.x_dot
            };
            prev_x = xm;
            let x_ref = if ti < 2.0 {
                0.0
            } else if ((ti / 4.0) as i64) % 2 == 0 {
                self.moves
            } else {
                -self.moves
            };
            if rng.random::<f64>() < 0.25 {
                bit = -bit;
            }
            let u = -(k[0] * (xm - x_ref) + k[1] * thm + k[2] * xd + k[3] * gm)
                + if ti > 1.0 { self.prbs * bit } else { 0.0 };
            t.push(ti);
            x.push(xm);
            th.push(thm);
            gy.push(gm);
            tau.push(u);
            max_theta = max_theta.max(s.theta.abs());
            queue.push_back(u);
            let applied = queue.pop_front().unwrap();
            let sys = |tt: f64, st: &State<f64>| plant.derivative(tt, st, Command::Torque(applied));
            for _ in 0..10 {
                s = rk4_step(&sys, 0.0, &s, h / 10.0);
            }
        }
        (ExperimentLog::from_columns(t, x, th, tau, Some(gy)).unwrap(), max_theta)
    }
}

/// Relative error.
pub fn rel(est: f64, truth: f64) -> f64 {
    (est - truth) / truth
}
