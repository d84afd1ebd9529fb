//! The path room against closed forms and closed loops. Each test names where its expected value
//! comes from. Shared here: the shapes under test and a kinematic unicycle to close the loop on.

mod closed_loop;
mod geometry;
mod speed;

use super::*;
use crate::spatial::SpatialState;

/// An L with a 45° kink after it: corners of +90° and −45°.
pub(super) const KINKED: [[f64; 2]; 4] = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [3.0, 3.0]];

/// One of each shape.
pub(super) fn shapes() -> [Path<'static, f64>; 5] {
    [
        Path::Line { start: [1.0, 2.0], heading: 0.5, length: 3.0 },
        Path::Circle { center: [0.5, -0.5], radius: 1.5, start_angle: 0.3, turns: 2.0, ccw: true },
        Path::Circle { center: [0.0, 0.0], radius: 0.7, start_angle: -1.0, turns: 0.75, ccw: false },
        Path::FigureEight { center: [1.0, -1.0], radius: 0.8, heading: 0.4 },
        Path::Polyline(&KINKED),
    ]
}

/// What a closed-loop run measured.
#[derive(Debug, Default)]
pub(super) struct Run {
    /// RMS and largest `|cross-track|` after `settle` \[m\].
    pub rms: f64,
    pub max: f64,
    /// Largest `|ψ_d(k+1) − ψ_d(k)|` \[rad\] and the largest inconsistency of the heading
    /// setpoint with its own rates (`ψ_d(k+1) − ψ_d(k) − dt ψ̇_d(k+1)`, `ψ̇_d(k+1) − ψ̇_d(k) −
    /// dt ψ̈_d(k)`).
    pub max_step: f64,
    pub inconsistency: f64,
    /// Every sample's `(s_ref ≈ projection s, curvature there, x_dot_d, x_ddot_d)`.
    pub profile: std::vec::Vec<(f64, f64, f64, f64)>,
    /// Whether the follower reported the end, and the robot's final state.
    pub finished: bool,
    pub last: SpatialState<f64>,
    /// The robot heading's total change \[rad\].
    pub turned: f64,
}

/// Closes `follower` on a kinematic unicycle `Ẋ = v cos ψ`, `Ẏ = v sin ψ`, `ẋ = v` with `v` the
/// sum channel's reference speed (a perfect speed loop) and the heading through the second-order
/// loop `ψ̈ = ψ̈_d + 2ζω (ψ̇_d − ψ̇) + ω² (ψ_d − ψ)`, `ω = 6 rad/s`, `ζ = 1` (what
/// [`crate::control::heading::HeadingPd`] makes of the yaw row on its own belief); 1 kHz, ten
/// semi-implicit Euler substeps per sample. Starts from `start` for `duration` seconds.
pub(super) fn run_unicycle(
    follower: &mut PathFollower<'_, f64>,
    start: SpatialState<f64>,
    duration: f64,
    settle: f64,
) -> Run {
    let (dt, w, z) = (1e-3, 6.0, 1.0);
    let mut s = start;
    let mut run = Run::default();
    let (mut sum2, mut n) = (0.0f64, 0.0f64);
    let mut prev: Option<crate::control::heading::HeadingSetpoint<f64>> = None;
    let steps = (duration / dt).round() as u32;
    for k in 0..steps {
        let t = f64::from(k) * dt;
        let out = follower.follow(dt, &s);
        let h = out.heading;
        if let Some(p) = prev {
            run.max_step = run.max_step.max((h.psi - p.psi).abs());
            let i1 = (h.psi - p.psi - dt * h.psi_dot).abs();
            let i2 = (h.psi_dot - p.psi_dot - dt * p.psi_ddot).abs();
            run.inconsistency = run.inconsistency.max(i1).max(i2);
        }
        prev = Some(h);
        if t >= settle {
            sum2 += out.cross_track * out.cross_track;
            n += 1.0;
            run.max = run.max.max(out.cross_track.abs());
        }
        run.profile.push((out.reference.s, out.reference.curvature, out.setpoint.x_dot, out.setpoint.x_ddot));
        run.finished = out.finished;
        let v = out.setpoint.x_dot;
        let sub = dt / 10.0;
        for i in 0..10 {
            let tau = f64::from(i) * sub;
            let psi_d = h.psi + h.psi_dot * tau + 0.5 * h.psi_ddot * tau * tau;
            let rate_d = h.psi_dot + h.psi_ddot * tau;
            let acc = h.psi_ddot + 2.0 * z * w * (rate_d - s.psi_dot) + w * w * (psi_d - s.psi);
            s.psi_dot += sub * acc;
            s.psi += sub * s.psi_dot;
            run.turned += sub * s.psi_dot;
            s.px += sub * v * s.psi.cos();
            s.py += sub * v * s.psi.sin();
        }
        s.x += dt * v;
        s.x_dot = v;
    }
    run.rms = (sum2 / n.max(1.0)).sqrt();
    run.last = s;
    run
}

/// The robot at rest at `p`, heading `psi`.
pub(super) fn at_rest(p: [f64; 2], psi: f64) -> SpatialState<f64> {
    SpatialState { px: p[0], py: p[1], psi, ..SpatialState::default() }
}
