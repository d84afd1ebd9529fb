//! Run metrics, accumulated online at every control sample (so sweeps need no recording).

use serde::Serialize;
use twip_core::State;

/// Half-width of the settling band around the target \[m\] (1 cm).
pub const SETTLING_BAND: f64 = 0.01;
/// Tilt below which the robot counts as upright for `time_to_upright` \[rad\].
pub const UPRIGHT_ANGLE: f64 = 0.05;

/// Final state in `summary.json`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FinalState {
    /// Position \[m\].
    pub x: f64,
    /// Tilt \[rad\].
    pub theta: f64,
    /// Velocity [m/s].
    pub x_dot: f64,
    /// Tilt rate [rad/s].
    pub theta_dot: f64,
}

impl From<State<f64>> for FinalState {
    fn from(s: State<f64>) -> Self {
        Self { x: s.x, theta: s.theta, x_dot: s.x_dot, theta_dot: s.theta_dot }
    }
}

/// The metrics of one run, as written to `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub name: String,
    /// Controller kind.
    pub controller: String,
    /// `true` when `|theta|` exceeded the fall angle.
    pub fell: bool,
    /// Time of the fall \[s\], if any.
    pub fall_time: Option<f64>,
    /// State at the end of the run (at the fall, if it fell).
    pub final_state: FinalState,
    /// Largest `|theta|` over the run \[rad\].
    pub max_abs_theta: f64,
    /// Largest `|tau|` [N·m].
    pub peak_abs_tau: f64,
    /// Root mean square torque over the samples [N·m].
    pub rms_tau: f64,
    /// Control energy `∫ tau² dt` [N²·m²·s].
    pub control_energy: f64,
    /// Simulated time actually covered \[s\].
    pub duration: f64,
    /// Integrator steps taken (accepted substeps for the adaptive integrator).
    pub steps: u64,
    /// Position target \[m\].
    pub target: f64,
    /// Last entry into `|x - target| < 1 cm` (null if the run did not end inside the band) \[s\].
    pub settling_time: Option<f64>,
    /// Largest excursion past the target in the direction of travel \[m\] (0 if none).
    pub overshoot: f64,
    /// `|x - target|` at the end \[m\].
    pub final_position_error: f64,
    /// First time `|theta| < 0.05 rad` \[s\].
    pub time_to_upright: Option<f64>,
    /// Heading, wheel loads and path errors of a spatial run (absent for the planar model).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub turning: Option<crate::spatial::TurningSummary>,
}

/// Online accumulator for [`Summary`].
#[derive(Clone, Debug)]
pub struct Metrics {
    start: f64,
    target: f64,
    max_abs_theta: f64,
    peak_abs_tau: f64,
    sum_tau2: f64,
    energy: f64,
    samples: u64,
    inside_since: Option<f64>,
    max_past: f64,
    time_to_upright: Option<f64>,
    last_t: f64,
}

impl Metrics {
    /// A fresh accumulator for a move from `start` to `target` \[m\].
    #[must_use]
    pub fn new(start: f64, target: f64) -> Self {
        Self {
            start,
            target,
            max_abs_theta: 0.0,
            peak_abs_tau: 0.0,
            sum_tau2: 0.0,
            energy: 0.0,
            samples: 0,
            inside_since: None,
            max_past: 0.0,
            time_to_upright: None,
            last_t: 0.0,
        }
    }

    /// Records the sample at time `t` with state `s` and the torque `tau` held until the next
    /// sample, `hold` seconds later (0 for the final sample).
    pub fn sample(&mut self, t: f64, s: &State<f64>, tau: f64, hold: f64) {
        self.max_abs_theta = self.max_abs_theta.max(s.theta.abs());
        self.peak_abs_tau = self.peak_abs_tau.max(tau.abs());
        self.sum_tau2 += tau * tau;
        self.energy += tau * tau * hold;
        self.samples += 1;
        self.last_t = t;
        let err = s.x - self.target;
        if err.abs() < SETTLING_BAND {
            self.inside_since.get_or_insert(t);
        } else {
            self.inside_since = None;
        }
        let dir = if self.target >= self.start { 1.0 } else { -1.0 };
        self.max_past = self.max_past.max(dir * err);
        if self.time_to_upright.is_none() && s.theta.abs() < UPRIGHT_ANGLE {
            self.time_to_upright = Some(t);
        }
    }

    /// The summary, given the final state and the fall time (if it fell).
    #[must_use]
    pub fn finish(
        &self,
        name: &str,
        controller: &str,
        last: &State<f64>,
        fall_time: Option<f64>,
        steps: u64,
    ) -> Summary {
        let n = self.samples.max(1) as f64;
        Summary {
            name: name.to_string(),
            controller: controller.to_string(),
            fell: fall_time.is_some(),
            fall_time,
            final_state: (*last).into(),
            max_abs_theta: self.max_abs_theta,
            peak_abs_tau: self.peak_abs_tau,
            rms_tau: (self.sum_tau2 / n).sqrt(),
            control_energy: self.energy,
            duration: self.last_t,
            steps,
            target: self.target,
            settling_time: if fall_time.is_some() { None } else { self.inside_since },
            overshoot: self.max_past,
            final_position_error: (last.x - self.target).abs(),
            time_to_upright: self.time_to_upright,
            turning: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settling_is_last_entry_into_band() {
        let mut m = Metrics::new(0.0, 1.0);
        let xs = [0.0, 0.995, 1.02, 1.005, 1.0];
        for (i, &x) in xs.iter().enumerate() {
            m.sample(i as f64, &State::new(x, 0.0, 0.0, 0.0), 0.1, 1.0);
        }
        let s = m.finish("n", "c", &State::new(1.0, 0.0, 0.0, 0.0), None, 4);
        assert_eq!(s.settling_time, Some(3.0));
        assert!((s.overshoot - 0.02).abs() < 1e-12);
        assert_eq!(s.time_to_upright, Some(0.0));
        assert!((s.control_energy - 0.05).abs() < 1e-12);
    }
}
