//! What a spatial run adds to `summary.json`: the wheels' normal forces (and the moment one
//! would lift), the heading rate, and path-following errors.

use serde::Serialize;

/// Which wheel would lift first, and when.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct WheelLift {
    /// The first sample time at which a normal force was negative \[s\].
    pub t: f64,
    /// `"left"` or `"right"`.
    pub wheel: &'static str,
}

/// The `turning` object of a spatial run's `summary.json`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TurningSummary {
    /// The smallest normal force of either wheel over the run \[N\] (negative: a wheel would lift
    /// and the model, which keeps both wheels on the ground, is no longer valid).
    pub min_normal_force: f64,
    /// The first time a wheel would lift, if one would.
    pub wheel_lift: Option<WheelLift>,
    /// Largest `|psi_dot|` \[rad/s\].
    pub max_abs_psi_dot: f64,
    /// Heading at the end \[rad\].
    pub final_psi: f64,
    /// Root mean square cross-track error over the samples \[m\] (runs with a `[path]`).
    pub rms_cross_track: Option<f64>,
    /// Largest `|cross-track error|` \[m\] (runs with a `[path]`).
    pub max_abs_cross_track: Option<f64>,
    /// Root mean square heading error against the path's direction \[rad\] (runs with a `[path]`).
    pub rms_heading_error: Option<f64>,
}

/// Online accumulator for [`TurningSummary`].
#[derive(Clone, Copy, Debug)]
pub struct TurningMetrics {
    min_normal_force: f64,
    wheel_lift: Option<WheelLift>,
    max_abs_psi_dot: f64,
    final_psi: f64,
    samples: u64,
    path_samples: u64,
    sum_cross_track2: f64,
    max_abs_cross_track: f64,
    sum_heading_error2: f64,
}

impl Default for TurningMetrics {
    fn default() -> Self {
        Self {
            min_normal_force: f64::INFINITY,
            wheel_lift: None,
            max_abs_psi_dot: 0.0,
            final_psi: 0.0,
            samples: 0,
            path_samples: 0,
            sum_cross_track2: 0.0,
            max_abs_cross_track: 0.0,
            sum_heading_error2: 0.0,
        }
    }
}

impl TurningMetrics {
    /// Records a sample at `t`: heading `psi`, its rate, the normal forces `[N_left, N_right]`
    /// and, with a path, `[cross_track, heading_error]`.
    pub fn sample(&mut self, t: f64, psi: f64, psi_dot: f64, normal: [f64; 2], path: Option<[f64; 2]>) {
        self.samples += 1;
        self.final_psi = psi;
        self.max_abs_psi_dot = self.max_abs_psi_dot.max(psi_dot.abs());
        self.min_normal_force = self.min_normal_force.min(normal[0]).min(normal[1]);
        if self.wheel_lift.is_none() && (normal[0] < 0.0 || normal[1] < 0.0) {
            let wheel = if normal[0] <= normal[1] { "left" } else { "right" };
            self.wheel_lift = Some(WheelLift { t, wheel });
        }
        if let Some([e, h]) = path {
            self.path_samples += 1;
            self.sum_cross_track2 += e * e;
            self.max_abs_cross_track = self.max_abs_cross_track.max(e.abs());
            self.sum_heading_error2 += h * h;
        }
    }

    /// The summary of the samples recorded.
    #[must_use]
    pub fn finish(&self) -> TurningSummary {
        let path = self.path_samples > 0;
        let n = self.path_samples.max(1) as f64;
        TurningSummary {
            min_normal_force: if self.samples > 0 { self.min_normal_force } else { 0.0 },
            wheel_lift: self.wheel_lift,
            max_abs_psi_dot: self.max_abs_psi_dot,
            final_psi: self.final_psi,
            rms_cross_track: path.then(|| (self.sum_cross_track2 / n).sqrt()),
            max_abs_cross_track: path.then_some(self.max_abs_cross_track),
            rms_heading_error: path.then(|| (self.sum_heading_error2 / n).sqrt()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lift_and_path_errors() {
        let mut m = TurningMetrics::default();
        m.sample(0.0, 0.0, 1.0, [5.0, 6.0], Some([0.03, 0.0]));
        m.sample(0.1, 0.2, -2.0, [-0.5, 11.0], Some([-0.04, 0.1]));
        m.sample(0.2, 0.3, 0.0, [-1.0, 12.0], Some([0.0, 0.0]));
        let s = m.finish();
        assert_eq!(s.wheel_lift, Some(WheelLift { t: 0.1, wheel: "left" }));
        assert_eq!(s.min_normal_force, -1.0);
        assert_eq!(s.max_abs_psi_dot, 2.0);
        assert_eq!(s.final_psi, 0.3);
        assert_eq!(s.max_abs_cross_track, Some(0.04));
        // sqrt((0.03² + 0.04²) / 3) = sqrt(0.0025 / 3)
        assert!((s.rms_cross_track.unwrap() - (0.0025f64 / 3.0).sqrt()).abs() < 1e-15);
    }
}
