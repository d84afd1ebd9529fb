//! Validation of the real-world effects: `[friction]`, `[[disturbance]]`, `[actuator]`,
//! `[sensors]`, `[[event]]`.

use super::error::ScenarioError;
use super::spec::{ActuatorSpec, ChannelSpec, DisturbanceSpec, EventSpec, FrictionSpec, SensorsSpec};
use super::validate::{Context, params};
use crate::effects::{Actuator, Disturbance, Effects, Event, Friction, Imu, Motor, Sensors, TorqueShape};
use twip_core::Params;

/// Validates every effect; `plant` gives the defaults that depend on the robot (push height…).
pub(super) fn effects(
    ctx: &Context<'_>,
    friction: Option<&FrictionSpec>,
    disturbances: &[DisturbanceSpec],
    actuator: Option<&ActuatorSpec>,
    sensors: Option<&SensorsSpec>,
    events: &[EventSpec],
    plant: &Params<f64>,
) -> Result<Effects, ScenarioError> {
    let mut out =
        Effects { friction: friction.map(|f| self::friction(ctx, f)).transpose()?, ..Effects::default() };
    let mut slope_seen = false;
    for (i, d) in disturbances.iter().enumerate() {
        let k = |f: &str| format!("disturbance[{i}].{f}");
        match d {
            DisturbanceSpec::Push { force, height, start, duration } => {
                out.disturbances.push(Disturbance::Push {
                    force: ctx.finite(&k("force"), Some(*force), 0.0)?,
                    height: ctx.nonnegative(&k("height"), *height, plant.com_distance)?,
                    start: ctx.nonnegative(&k("start"), Some(*start), 0.0)?,
                    duration: ctx.positive(&k("duration"), Some(*duration), 0.1)?,
                })
            }
            DisturbanceSpec::Wind { mean, gust_std, gust_time_constant, height } => {
                out.disturbances.push(Disturbance::Wind {
                    mean: ctx.finite(&k("mean"), Some(*mean), 0.0)?,
                    gust_std: ctx.nonnegative(&k("gust_std"), Some(*gust_std), 0.0)?,
                    time_constant: ctx.positive(&k("gust_time_constant"), *gust_time_constant, 0.5)?,
                    height: ctx.nonnegative(&k("height"), *height, plant.com_distance)?,
                    gusts: Vec::new(),
                    period: 0.0,
                })
            }
            DisturbanceSpec::Torque { shape, value, amplitude, omega, phase, start, duration } => {
                let start = ctx.nonnegative(&k("start"), *start, 0.0)?;
                let shape = match ctx.choice(&k("shape"), Some(shape), "step", &["step", "pulse", "sine"])? {
                    "pulse" => TorqueShape::Pulse {
                        value: ctx.finite(&k("value"), *value, 0.0)?,
                        start,
                        duration: ctx.positive(&k("duration"), *duration, 0.1)?,
                    },
                    "sine" => TorqueShape::Sine {
                        amplitude: ctx.finite(&k("amplitude"), *amplitude, 0.0)?,
                        omega: ctx.finite(&k("omega"), *omega, 0.0)?,
                        phase: ctx.finite(&k("phase"), *phase, 0.0)?,
                        start,
                    },
                    _ => TorqueShape::Step { value: ctx.finite(&k("value"), *value, 0.0)?, start },
                };
                out.disturbances.push(Disturbance::Torque(shape));
            }
            DisturbanceSpec::Slope { angle } => {
                if slope_seen {
                    return Err(ctx.err(&k("kind"), "only one \"slope\" disturbance is allowed"));
                }
                slope_seen = true;
                let a = ctx.finite(&k("angle"), Some(*angle), 0.0)?;
                if a.abs() >= core::f64::consts::FRAC_PI_4 {
                    return Err(ctx.err(&k("angle"), format!("must be in (-pi/4, pi/4) rad (got {a})")));
                }
                out.slope = a;
            }
        }
    }
    if let Some(a) = actuator {
        out.actuator = self::actuator(ctx, a)?;
        if let Some(c) = a.encoder_counts {
            let c = ctx.positive("actuator.encoder_counts", Some(c), 1.0)?;
            out.sensors.encoder_counts = Some(c);
        }
    }
    if let Some(s) = sensors {
        let enc = out.sensors.encoder_counts;
        out.sensors = self::sensors(ctx, s, plant)?;
        out.sensors.encoder_counts = enc;
    }
    for (i, e) in events.iter().enumerate() {
        let time = ctx.nonnegative(&format!("event[{i}].time"), Some(e.time), 0.0)?;
        if e.plant.actuation.is_some() {
            return Err(ctx.err(&format!("event[{i}].plant.actuation"), "cannot change during a run"));
        }
        // Unspecified fields keep their values from before the event.
        let prev = out.events.last().map_or(*plant, |ev: &Event| ev.params);
        let mut spec = e.plant.clone();
        spec.fill(prev.to_array());
        let p = params(ctx, &format!("event[{i}].plant"), &spec)?;
        if out.events.last().is_some_and(|ev| ev.time > time) {
            return Err(ctx.err(&format!("event[{i}].time"), "events must be listed in time order"));
        }
        out.events.push(Event { time, params: p });
    }
    Ok(out)
}

fn friction(ctx: &Context<'_>, f: &FrictionSpec) -> Result<Friction, ScenarioError> {
    Ok(Friction {
        wheel_viscous: ctx.nonnegative("friction.wheel_viscous", f.wheel_viscous, 0.0)?,
        wheel_coulomb: ctx.nonnegative("friction.wheel_coulomb", f.wheel_coulomb, 0.0)?,
        bearing_viscous: ctx.nonnegative("friction.bearing_viscous", f.bearing_viscous, 0.0)?,
        bearing_coulomb: ctx.nonnegative("friction.bearing_coulomb", f.bearing_coulomb, 0.0)?,
        smoothing: ctx.positive("friction.smoothing", f.smoothing, 0.01)?,
    })
}

fn actuator(ctx: &Context<'_>, a: &ActuatorSpec) -> Result<Actuator, ScenarioError> {
    let opt = |key: &str, v: Option<f64>| v.map(|v| ctx.positive(key, Some(v), 1.0)).transpose();
    let motor = match &a.motor {
        None => None,
        Some(m) => Some(Motor {
            resistance: ctx.positive("actuator.motor.resistance", m.resistance, 2.7)?,
            torque_constant: ctx.positive("actuator.motor.torque_constant", m.torque_constant, 0.0038)?,
            gear_ratio: ctx.positive("actuator.motor.gear_ratio", m.gear_ratio, 30.0)?,
            supply_voltage: ctx.positive("actuator.motor.supply_voltage", m.supply_voltage, 12.0)?,
            current_mode: ctx.choice(
                "actuator.motor.driver",
                m.driver.as_deref(),
                "current",
                &["current", "voltage"],
            )? == "current",
        }),
    };
    Ok(Actuator {
        torque_limit: opt("actuator.torque_limit", a.torque_limit)?,
        rate_limit: opt("actuator.rate_limit", a.rate_limit)?,
        motor,
    })
}

fn channels(
    ctx: &Context<'_>,
    section: &str,
    c: Option<&ChannelSpec>,
    nonneg: bool,
) -> Result<[f64; 4], ScenarioError> {
    let c = c.copied().unwrap_or_default();
    let names = ["x", "theta", "x_dot", "theta_dot"];
    let vals = [c.x, c.theta, c.x_dot, c.theta_dot];
    let mut out = [0.0; 4];
    for ((o, n), v) in out.iter_mut().zip(names).zip(vals) {
        let key = format!("sensors.{section}.{n}");
        *o = if nonneg { ctx.nonnegative(&key, v, 0.0)? } else { ctx.finite(&key, v, 0.0)? };
    }
    Ok(out)
}

fn sensors(ctx: &Context<'_>, s: &SensorsSpec, plant: &Params<f64>) -> Result<Sensors, ScenarioError> {
    let delay = match s.delay {
        None => 0,
        Some(d) if (0..=1000).contains(&d) => d as usize,
        Some(d) => {
            return Err(
                ctx.err("sensors.delay", format!("must be a whole number of samples in 0..=1000 (got {d})"))
            );
        }
    };
    let imu = match &s.imu {
        None => None,
        Some(i) => Some(Imu {
            gyro_noise: ctx.nonnegative("sensors.imu.gyro_noise", i.gyro_noise, 0.0)?,
            gyro_bias: ctx.finite("sensors.imu.gyro_bias", i.gyro_bias, 0.0)?,
            accel_noise: ctx.nonnegative("sensors.imu.accel_noise", i.accel_noise, 0.0)?,
            height: ctx.nonnegative("sensors.imu.height", i.height, plant.com_distance)?,
            filter_time_constant: ctx.positive(
                "sensors.imu.filter_time_constant",
                i.filter_time_constant,
                0.5,
            )?,
        }),
    };
    Ok(Sensors {
        noise: channels(ctx, "noise", s.noise.as_ref(), true)?,
        bias: channels(ctx, "bias", s.bias.as_ref(), false)?,
        encoder_counts: None,
        imu,
        delay,
    })
}
