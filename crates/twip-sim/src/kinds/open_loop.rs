//! `"open_loop"`: no feedback, the torque is a function of time.

use super::SimController;
use super::common::key;
use super::{ControllerConfig, KeyDoc, Kind, KindCx, KindEntry};
use crate::scenario::ScenarioError;
use crate::signal::{TorqueSignal, parse_torque_csv, parse_wheel_torques_csv};
use serde::Deserialize;
use std::path::PathBuf;
use twip_core::{ParamError, Params, Setpoint, State, Telemetry};

const KEYS: [KeyDoc; 3] = [
    key(
        "torque",
        "{ kind = \"constant\", value = 0 }",
        "the torque [N·m]: { kind = \"constant\", value }, { kind = \"sine\", amplitude, omega, phase } or { kind = \"file\", path } (CSV t,tau, relative to the scenario); with the spatial model split equally between the wheels",
        false,
    ),
    key(
        "torque_left",
        "(none)",
        "spatial model: the left wheel's torque [N·m], the same shapes as torque, or { kind = \"file\", path } with CSV t,tau_left,tau_right (then torque_right is the file's third column and is not given)",
        false,
    ),
    key(
        "torque_right",
        "(none)",
        "spatial model: the right wheel's torque [N·m], the same shapes as torque",
        false,
    ),
];

/// Open loop.
pub(super) static ENTRY: KindEntry = KindEntry {
    name: "open_loop",
    summary: "no feedback: the torque is a function of time (a constant, a sine, or a CSV file)",
    key_groups: &[&KEYS],
    closed_loop: false,
    fully_actuated: true,
    validate,
};

/// `[controller]` with `kind = "open_loop"`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OpenLoopSpec {
    /// The torque signal.
    pub torque: Option<TorqueSpec>,
    /// The left wheel's torque (spatial model).
    pub torque_left: Option<TorqueSpec>,
    /// The right wheel's torque (spatial model).
    pub torque_right: Option<TorqueSpec>,
}

/// An open-loop torque signal.
#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TorqueSpec {
    /// `{ kind = "constant", value }` [N·m].
    Constant {
        /// [N·m]
        #[serde(default)]
        value: f64,
    },
    /// `{ kind = "sine", amplitude, omega, phase }`.
    Sine {
        /// [N·m]
        amplitude: f64,
        /// [rad/s]
        omega: f64,
        /// \[rad\]
        #[serde(default)]
        phase: f64,
    },
    /// `{ kind = "file", path }`: CSV `t,tau`, linearly interpolated; relative to the scenario file.
    File {
        /// Path of the CSV file.
        path: String,
    },
}

/// The validated settings of `"open_loop"`.
#[derive(Clone, Debug, PartialEq)]
pub struct OpenLoopSettings {
    /// The torque as a function of time (with `wheels`: their sum).
    pub signal: TorqueSignal,
    /// The left and right wheels' torques, when given (spatial model only).
    pub wheels: Option<[TorqueSignal; 2]>,
}

fn validate(cx: &KindCx<'_, '_>, table: toml::Table) -> Result<ControllerConfig, ScenarioError> {
    let spec: OpenLoopSpec = cx.spec(table)?;
    let ctx = cx.ctx;
    let wheels = match (spec.torque_left, spec.torque_right) {
        (None, None) => None,
        (Some(TorqueSpec::File { path }), right) => {
            if right.is_some() {
                return Err(ctx.err(
                    "controller.torque_right",
                    "is the third column of torque_left's file (t,tau_left,tau_right); give one or the other",
                ));
            }
            let p = resolve(cx, &path);
            let key = "controller.torque_left.path";
            let text = std::fs::read_to_string(&p)
                .map_err(|e| ctx.err(key, format!("cannot read `{}`: {e}", p.display())))?;
            Some(
                parse_wheel_torques_csv(&text)
                    .map_err(|e| ctx.err(key, format!("`{}`: {e}", p.display())))?,
            )
        }
        (left, right) => {
            Some([torque(cx, "controller.torque_left", left)?, torque(cx, "controller.torque_right", right)?])
        }
    };
    if wheels.is_some() && spec.torque.is_some() {
        return Err(ctx.err(
            "controller.torque",
            "give torque (both wheels together) or torque_left/torque_right, not both",
        ));
    }
    let signal = match &wheels {
        Some([l, r]) => TorqueSignal::Sum(Box::new([l.clone(), r.clone()])),
        None => torque(cx, "controller.torque", spec.torque)?,
    };
    Ok(ControllerConfig::OpenLoop(OpenLoopSettings { signal, wheels }))
}

/// A path in the scenario, relative to its directory.
fn resolve(cx: &KindCx<'_, '_>, path: &str) -> PathBuf {
    match &cx.ctx.dir {
        Some(d) => d.join(path),
        None => PathBuf::from(path),
    }
}

fn torque(
    cx: &KindCx<'_, '_>,
    section: &str,
    spec: Option<TorqueSpec>,
) -> Result<TorqueSignal, ScenarioError> {
    let ctx = cx.ctx;
    let key = |f: &str| format!("{section}.{f}");
    Ok(match spec {
        None => TorqueSignal::Constant { value: 0.0 },
        Some(TorqueSpec::Constant { value }) => {
            TorqueSignal::Constant { value: ctx.finite(&key("value"), Some(value), 0.0)? }
        }
        Some(TorqueSpec::Sine { amplitude, omega, phase }) => TorqueSignal::Sine {
            amplitude: ctx.finite(&key("amplitude"), Some(amplitude), 0.0)?,
            omega: ctx.finite(&key("omega"), Some(omega), 0.0)?,
            phase: ctx.finite(&key("phase"), Some(phase), 0.0)?,
        },
        Some(TorqueSpec::File { path }) => {
            let p = resolve(cx, &path);
            let text = std::fs::read_to_string(&p)
                .map_err(|e| ctx.err(&key("path"), format!("cannot read `{}`: {e}", p.display())))?;
            parse_torque_csv(&text).map_err(|e| ctx.err(&key("path"), format!("`{}`: {e}", p.display())))?
        }
    })
}

impl Kind for OpenLoopSettings {
    type Controller = OpenLoop;

    fn kind(&self) -> &'static str {
        ENTRY.name
    }

    fn build(&self) -> Result<Self::Controller, ParamError> {
        Ok(OpenLoop { signal: self.signal.clone() })
    }

    fn subtitle(&self) -> String {
        "controller: open_loop".to_string()
    }

    fn value(&self, _key: &str) -> Option<f64> {
        None
    }

    fn nominal(&self) -> Option<&Params<f64>> {
        None
    }
}

/// An open-loop "controller": reports `tau(t)` at each sample (the loop evaluates the signal at
/// every integrator stage itself). The one controller that reads the clock, so it is a
/// [`SimController`] only.
#[derive(Clone, Debug, PartialEq)]
pub struct OpenLoop {
    /// The torque signal.
    pub signal: TorqueSignal,
}

impl Telemetry<f64> for OpenLoop {}

impl SimController for OpenLoop {
    fn control(&mut self, t: f64, _dt: f64, _s: &State<f64>, _sp: &Setpoint<f64>) -> f64 {
        self.signal.at(t)
    }
    fn reset(&mut self) {}
}
