//! One spatial run: the sampled-data loop with two channels (the planar controller on the sum of
//! the wheel torques, the heading controller on their difference) and, with a path, the follower
//! that gives both their setpoints.

use super::plant::SpatialPlant;
use super::summary::TurningMetrics;
use super::{PATH_COLUMNS, SPATIAL_COLUMNS, SpatialEvent};
use crate::effects::Actuator;
use crate::effects::sensors::SensorState;
use crate::kinds::SimController;
use crate::metrics::Metrics;
use crate::signal::TorqueSignal;
use crate::simulate::{BASE_COLUMNS, MEASUREMENT_COLUMNS, Run, SimConfig, SimError};
use crate::trajectory::Trajectory;
use std::collections::VecDeque;
use twip_core::control::heading::{HeadingController, HeadingLaw};
use twip_core::integrate::{Dopri5Config, dopri5_advance, euler_step, rk4_step};
use twip_core::path::PathFollower;
use twip_core::spatial::{SpatialModel, SpatialState};
use twip_core::{Integrator, Reference, Telemetry};

/// Where a spatial run's setpoints come from.
pub(crate) enum Steering<'a> {
    /// The planar `[reference]` on the sum channel and `[heading]` on the difference.
    Reference { position: &'a Reference<f64>, heading: super::HeadingReference },
    /// A path follower gives both.
    Path(Box<PathFollower<'a, f64>>),
}

/// Everything a spatial run needs besides its two controllers.
pub(crate) struct SpatialSetup<'a> {
    pub plant: SpatialPlant,
    pub initial: SpatialState<f64>,
    pub config: SimConfig,
    pub steering: Steering<'a>,
    pub open_loop: Option<&'a TorqueSignal>,
    /// For open-loop runs with `torque_left`/`torque_right`: the two wheels' signals.
    pub open_loop_wheels: Option<&'a [TorqueSignal; 2]>,
    pub actuator: Actuator,
    pub sensors: SensorState,
    pub log_measurement: bool,
    pub events: &'a [SpatialEvent],
    pub name: &'a str,
    pub controller_kind: &'a str,
}

/// A delay line of `n` samples (the difference channel's twin of the sensors' delay).
struct DelayLine {
    n: usize,
    queue: VecDeque<f64>,
}

impl DelayLine {
    fn push(&mut self, v: f64) -> f64 {
        if self.n == 0 {
            return v;
        }
        self.queue.push_back(v);
        if self.queue.len() > self.n { self.queue.pop_front().unwrap_or(0.0) } else { 0.0 }
    }
}

/// Runs the planar `controller` on the sum channel and `heading` on the difference.
pub(crate) fn simulate_spatial<C: SimController>(
    mut setup: SpatialSetup<'_>,
    controller: &mut C,
    heading: &mut Option<HeadingLaw<f64>>,
    record: bool,
) -> Result<Run, SimError> {
    let cfg = setup.config;
    let cp = cfg.control_period;
    let with_path = matches!(setup.steering, Steering::Path(_));
    let log_tau_cmd = !setup.actuator.is_ideal() || setup.sensors.config().delay > 0;
    let names = controller.signal_names();
    let heading_names: &[&str] = heading.as_ref().map_or(&[], |h| h.signal_names());
    let mut columns: Vec<String> =
        BASE_COLUMNS.iter().chain(SPATIAL_COLUMNS.iter()).map(|s| s.to_string()).collect();
    if with_path {
        columns.extend(PATH_COLUMNS.iter().map(|s| s.to_string()));
    }
    if log_tau_cmd {
        columns.extend(["tau_cmd", "delta_tau_cmd"].map(String::from));
    }
    if setup.log_measurement {
        columns.extend(MEASUREMENT_COLUMNS.map(String::from));
    }
    columns.extend(names.iter().map(|s| s.to_string()));
    columns.extend(heading_names.iter().map(|s| s.to_string()));
    let width = columns.len();
    let first_signal = width - names.len() - heading_names.len();
    let mut trajectory = record.then(|| Trajectory::new(columns));
    if let Some(tr) = trajectory.as_mut() {
        tr.reserve_rows(usize::try_from(cfg.samples()).unwrap_or(0).saturating_add(1));
    }
    let mut row = vec![0.0; width];
    let start = match &setup.steering {
        Steering::Reference { position, .. } => (position.start, position.target),
        Steering::Path(f) => (setup.initial.x, setup.initial.x + f.length()),
    };
    let mut metrics = Metrics::new(start.0, start.1);
    let mut turning = TurningMetrics::default();
    let mut delay = DelayLine { n: setup.sensors.config().delay, queue: VecDeque::new() };
    let psi0 = setup.initial.psi;
    let mut s = setup.initial;
    let (samples, substeps) = (cfg.samples(), cfg.substeps());
    let dopri5 = Dopri5Config::default();
    let mut dopri5_h = cfg.dt;
    let mut held = [0.0; 2];
    let mut previous = [0.0; 2];
    let mut next_event = 0;
    let mut steps = 0u64;
    let mut fall_time: Option<f64> = None;
    let mut t = 0.0;
    let mut k = 0u64;
    loop {
        // Measure: the planar sensors see the sum channel's state; the heading and the pose are
        // measured exactly (encoders' difference and a yaw gyro are far better than the tilt).
        let planar = s.planar();
        let measured_planar = if setup.sensors.is_ideal() {
            planar
        } else {
            let acc = if setup.sensors.needs_accelerations() {
                let d = setup.plant.derivative(t, &s, held);
                [d.x_dot, d.theta_dot]
            } else {
                [0.0; 2]
            };
            let p = setup.plant.model.params().planar;
            setup.sensors.measure(&planar, acc, p.wheel_radius, p.gravity, cp)
        };
        let measured = SpatialState {
            x: measured_planar.x,
            theta: measured_planar.theta,
            x_dot: measured_planar.x_dot,
            theta_dot: measured_planar.theta_dot,
            ..s
        };
        let (sp, hsp, path_row) = match &mut setup.steering {
            Steering::Reference { position, heading } => (position.at(t), heading.at(t, psi0), None),
            Steering::Path(f) => {
                let out = f.follow(cp, &measured);
                let r = out.reference;
                (out.setpoint, out.heading, Some([r.pos[0], r.pos[1], out.cross_track, out.heading_error]))
            }
        };
        let tau_cmd = controller.control(t, cp, &measured_planar, &sp);
        let delta_cmd = heading.as_mut().map_or(0.0, |h| h.control(cp, &measured, &hsp));
        if !tau_cmd.is_finite() || !delta_cmd.is_finite() {
            return Err(SimError::NonFiniteCommand { t });
        }
        let (sum, diff) = (setup.sensors.delay(tau_cmd), delay.push(delta_cmd));
        // Each wheel's actuator is half of `[actuator]` (limits are for both wheels together).
        let wheel = match setup.open_loop_wheels {
            Some([l, r]) => [l.at(t), r.at(t)],
            None => [0.5 * (sum - diff), 0.5 * (sum + diff)],
        };
        let limited = [0, 1].map(|i| 0.5 * setup.actuator.limit(2.0 * wheel[i], 2.0 * previous[i], cp));
        previous = limited;
        let outcome_last = fall_time.is_some() || k == samples;
        let tau = limited[0] + limited[1];
        metrics.sample(t, &planar, tau, if outcome_last { 0.0 } else { cp });
        let normal = normal_forces(&setup.plant, t, &s, if outcome_last { held } else { limited });
        turning.sample(t, s.psi, s.psi_dot, normal, path_row.map(|r| [r[2], r[3]]));
        if let Some(tr) = trajectory.as_mut() {
            let mut j = 0;
            let mut put = |v: f64| {
                row[j] = v;
                j += 1;
            };
            for v in [t, s.x, s.theta, s.x_dot, s.theta_dot, tau, sp.x, controller.theta_ref()] {
                put(v);
            }
            for v in [
                s.px,
                s.py,
                s.psi,
                s.psi_dot,
                limited[0],
                limited[1],
                hsp.psi,
                hsp.psi_dot,
                normal[0],
                normal[1],
            ] {
                put(v);
            }
            if let Some(r) = path_row {
                r.into_iter().for_each(&mut put);
            }
            if log_tau_cmd {
                put(tau_cmd);
                put(delta_cmd);
            }
            if setup.log_measurement {
                put(measured_planar.x);
                put(measured_planar.theta);
                put(measured_planar.theta_dot);
            }
            let split = first_signal + names.len();
            controller.signals(&mut row[first_signal..split]);
            if let Some(h) = heading.as_ref() {
                h.signals(&mut row[split..]);
            }
            tr.push(&row);
        }
        if outcome_last {
            break;
        }
        held = limited;
        // Advance one control period under the held torques (or the open-loop signal).
        let open_loop = setup.open_loop;
        let wheels = setup.open_loop_wheels;
        let command_at = |tt: f64| match (wheels, open_loop) {
            (Some([l, r]), _) => [l.at(tt), r.at(tt)],
            (None, Some(sig)) => {
                let v = sig.at(tt);
                [0.5 * v, 0.5 * v]
            }
            (None, None) => held,
        };
        let t0 = t;
        match cfg.integrator {
            Integrator::Rk4 | Integrator::Euler => {
                for j in 0..substeps {
                    let tj = t0 + j as f64 * cfg.dt;
                    apply_events(&mut setup.plant, setup.events, &mut next_event, tj);
                    let plant = &setup.plant;
                    let sys = |tt: f64, x: &SpatialState<f64>| plant.derivative(tt, x, command_at(tt));
                    s = if cfg.integrator == Integrator::Rk4 {
                        rk4_step(&sys, tj, &s, cfg.dt)
                    } else {
                        euler_step(&sys, tj, &s, cfg.dt)
                    };
                    steps += 1;
                    if check(&s, tj + cfg.dt, cfg.fall_angle, &mut fall_time)? {
                        break;
                    }
                }
            }
            Integrator::Dopri5 => {
                apply_events(&mut setup.plant, setup.events, &mut next_event, t0);
                let plant = &setup.plant;
                let sys = |tt: f64, x: &SpatialState<f64>| plant.derivative(tt, x, command_at(tt));
                let out = dopri5_advance(&sys, t0, &s, cp, dopri5_h, &dopri5)
                    .map_err(|source| SimError::Integrator { t: t0, source })?;
                s = out.state;
                dopri5_h = out.next_h;
                steps += u64::from(out.accepted);
                check(&s, t0 + cp, cfg.fall_angle, &mut fall_time)?;
            }
        }
        k += 1;
        t = fall_time.unwrap_or(k as f64 * cp);
    }
    let mut summary = metrics.finish(setup.name, setup.controller_kind, &s.planar(), fall_time, steps);
    summary.turning = Some(turning.finish());
    Ok(Run { summary, trajectory })
}

/// The wheels' normal forces in state `s` under the wheel torque commands `command`.
fn normal_forces(plant: &SpatialPlant, t: f64, s: &SpatialState<f64>, command: [f64; 2]) -> [f64; 2] {
    let d = plant.derivative(t, s, command);
    plant.model.normal_forces(s, [d.x_dot, d.theta_dot, d.psi_dot])
}

/// An error for a non-finite state, `true` (and the fall time noted) for a fall.
fn check(
    s: &SpatialState<f64>,
    te: f64,
    fall_angle: f64,
    fall_time: &mut Option<f64>,
) -> Result<bool, SimError> {
    if !s.is_finite() {
        return Err(SimError::NonFiniteState { t: te, state: s.planar().to_array() });
    }
    let fell = s.theta.abs() > fall_angle;
    if fell {
        *fall_time = Some(te);
    }
    Ok(fell)
}

/// Applies the events due at `t` to the plant's model.
fn apply_events(plant: &mut SpatialPlant, events: &[SpatialEvent], next: &mut usize, t: f64) {
    while let Some(e) = events.get(*next) {
        if e.time > t + 1e-9 {
            break;
        }
        // Event parameters were validated at load time.
        if let Ok(model) = SpatialModel::try_new(e.params) {
            plant.model = model;
        }
        *next += 1;
    }
}
