//! Regions of attraction: which initial tilts and tilt rates each controller recovers from.
//!
//! Every cell of a grid over `initial.theta` × `initial.theta_dot` is one run of the scenario
//! with those two keys overridden (and, for each of several controllers, `controller.kind`).
//!
//! **Recovered** means: the run completed without falling (`|theta|` never exceeded the fall
//! angle), and `|theta| < 0.05 rad` ([`UPRIGHT_ANGLE`]) at every control sample of the last
//! `hold` seconds of the run (`t >= duration - hold`; 1 s by default). The cell's
//! **time to upright** is then the start of that final upright stretch: the first sample from
//! which `|theta|` stays below 0.05 rad to the end. Other outcomes: `fell`; `not_upright` (did
//! not fall but was not held upright over the last `hold` seconds); `error` (the scenario did not
//! validate or the simulation failed).
//!
//! ```
//! use twip_sim::study::roa::{Outcome, Roa, RoaSpec};
//! let roa = Roa::new(RoaSpec {
//!     text: "[simulation]\nduration = 1.5\n[reference]\nkind = \"hold\"\n".into(),
//!     origin: "inline.toml".into(),
//!     overrides: vec![],
//!     controllers: vec![],
//!     theta0: "0:0:1".parse().unwrap(),
//!     theta_dot0: "0:0:1".parse().unwrap(),
//!     hold: 1.0,
//! })
//! .unwrap();
//! let cells = roa.run(1, &|_, _| {}).unwrap();
//! assert_eq!(cells[0].outcome, Outcome::Recovered);
//! ```

use super::{ArgError, VERSION, csv, exact, fnv1a64, guarded, scenario_error_text};
use crate::metrics::UPRIGHT_ANGLE;
use crate::scenario::{Edit, Scenario, ScenarioError};
use crate::simulate::run_scenario;
use rayon::prelude::*;
use serde::Serialize;
use std::fmt;
use std::str::FromStr;
use std::sync::atomic::{AtomicU64, Ordering};

/// One grid axis `a:b:n`: `n >= 1` evenly spaced values from `a` to `b` inclusive (`n = 1`:
/// just `a`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// First value.
    pub start: f64,
    /// Last value.
    pub end: f64,
    /// Number of values.
    pub points: usize,
}

impl Axis {
    /// The values, `start + (end - start)·j/(n - 1)`, the last one exactly `end`.
    #[must_use]
    pub fn values(&self) -> Vec<f64> {
        if self.points <= 1 {
            return vec![self.start];
        }
        let d = (self.points - 1) as f64;
        (0..self.points)
            .map(|j| {
                if j + 1 == self.points {
                    self.end
                } else {
                    self.start + (self.end - self.start) * (j as f64 / d)
                }
            })
            .collect()
    }
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.start, self.end, self.points)
    }
}

impl FromStr for Axis {
    type Err = ArgError;

    fn from_str(s: &str) -> Result<Self, ArgError> {
        let bad = |reason: &str| ArgError::Axis { arg: s.to_string(), reason: reason.to_string() };
        let parts: Vec<&str> = s.split(':').map(str::trim).collect();
        let [a, b, n] = parts[..] else {
            return Err(bad("not three fields separated by `:`"));
        };
        let num = |v: &str, name: &str| -> Result<f64, ArgError> {
            match v.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(bad(&format!("{name} `{v}` is not a finite number"))),
            }
        };
        let (start, end) = (num(a, "a")?, num(b, "b")?);
        let points: usize = n.parse().map_err(|_| bad(&format!("n `{n}` is not a whole number")))?;
        if points < 1 {
            return Err(bad("n must be at least 1"));
        }
        Ok(Self { start, end, points })
    }
}

/// How a cell ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Held upright over the final `hold` seconds without falling.
    Recovered,
    /// Did not fall, but was not held upright at the end.
    NotUpright,
    /// Fell.
    Fell,
    /// Invalid scenario or failed simulation.
    Error,
}

impl Outcome {
    /// The word used in `roa.csv`.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Recovered => "recovered",
            Self::NotUpright => "not_upright",
            Self::Fell => "fell",
            Self::Error => "error",
        }
    }
}

impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One grid cell.
#[derive(Debug, Clone, PartialEq)]
pub struct RoaCell {
    /// Controller kind.
    pub controller: String,
    /// Initial tilt \[rad\].
    pub theta0: f64,
    /// Initial tilt rate [rad/s].
    pub theta_dot0: f64,
    /// How it ended.
    pub outcome: Outcome,
    /// Start of the final upright stretch (recovered cells only) \[s\].
    pub time_to_upright: Option<f64>,
    /// Why the cell could not be run (outcome `error` only).
    pub error: Option<String>,
}

/// What a region-of-attraction study runs.
#[derive(Debug, Clone, PartialEq)]
pub struct RoaSpec {
    /// The scenario file's text.
    pub text: String,
    /// Where it came from.
    pub origin: String,
    /// Base `--set` overrides.
    pub overrides: Vec<String>,
    /// Controller kinds (`controller.kind=KIND` for each); empty: the scenario's own controller.
    pub controllers: Vec<String>,
    /// Initial tilts \[rad\].
    pub theta0: Axis,
    /// Initial tilt rates [rad/s].
    pub theta_dot0: Axis,
    /// The run must end with this many seconds upright to count as recovered \[s\].
    pub hold: f64,
}

/// A study whose inputs could not be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RoaError {
    /// The scenario with the base overrides does not validate.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The scenario does not validate with one of the controller kinds.
    #[error(
        "--controllers `{kind}`: the scenario does not validate with controller.kind = \"{kind}\": {reason}"
    )]
    Controller {
        /// The kind.
        kind: String,
        /// Why.
        reason: String,
    },
    /// A grid axis leaves the scenario's valid range.
    #[error("{flag} `{axis}`: {reason}")]
    Axis {
        /// `--theta0` or `--theta-dot0`.
        flag: &'static str,
        /// The axis.
        axis: Axis,
        /// What is wrong.
        reason: String,
    },
    /// An unusable hold time.
    #[error("--hold {hold}: {reason}")]
    Hold {
        /// The hold time \[s\].
        hold: f64,
        /// What is wrong.
        reason: String,
    },
    /// The worker threads could not be started.
    #[error("cannot start the worker threads: {0}")]
    Threads(String),
}

/// A region-of-attraction study, checked and ready to run.
#[derive(Debug, Clone)]
pub struct Roa {
    spec: RoaSpec,
    /// (label, the scenario for that kind with the base overrides) per controller; each cell is
    /// it with the cell's initial tilt and rate as typed edits.
    controllers: Vec<(String, Scenario)>,
    theta0: Vec<f64>,
    theta_dot0: Vec<f64>,
}

/// What "recovered" means (also written into `summary.json`).
pub const RECOVERED_DEFINITION: &str = "did not fall, and |theta| < 0.05 rad at every control sample of the \
     last `hold` seconds of the run; time_to_upright is the first sample from which |theta| stays \
     below 0.05 rad to the end";

impl Roa {
    /// Validates the scenario (with each controller kind), the axes against the fall angle and
    /// the hold time against the duration.
    pub fn new(spec: RoaSpec) -> Result<Self, RoaError> {
        let base = Scenario::from_toml_str(&spec.text, &spec.origin, &spec.overrides)?;
        let fall = base.sim.fall_angle;
        let theta0 = spec.theta0.values();
        if let Some(t) = theta0.iter().find(|t| t.abs() >= fall) {
            return Err(RoaError::Axis {
                flag: "--theta0",
                axis: spec.theta0,
                reason: format!(
                    "|theta0| = {} reaches the fall angle {fall} rad (simulation.fall_angle); keep the grid inside it",
                    t.abs()
                ),
            });
        }
        let theta_dot0 = spec.theta_dot0.values();
        if !(spec.hold > 0.0 && spec.hold <= base.sim.duration) {
            return Err(RoaError::Hold {
                hold: spec.hold,
                reason: format!("must be above 0 and at most simulation.duration = {} s", base.sim.duration),
            });
        }
        let controllers = if spec.controllers.is_empty() {
            vec![(base.controller.kind().to_string(), base)]
        } else {
            let mut out = Vec::new();
            // Each kind runs as `twip compare` runs it (the file's own kind with the file's
            // settings, the others with their defaults and the belief); a `controller.*`
            // override goes to the kinds that have the key.
            let names: Vec<&str> = spec.controllers.iter().map(String::as_str).collect();
            let sets = crate::scenario::overrides_for_kinds(&names, &spec.overrides)
                .map_err(|reason| RoaError::Controller { kind: names.join(","), reason })?;
            for (kind, set) in spec.controllers.iter().zip(&sets) {
                let bad = |e: crate::ScenarioError| RoaError::Controller {
                    kind: kind.clone(),
                    reason: e.to_string(),
                };
                let sc =
                    Scenario::from_toml_str_for_kind(&spec.text, &spec.origin, set, kind).map_err(bad)?;
                out.push((kind.clone(), sc));
            }
            out
        };
        Ok(Self { spec, controllers, theta0, theta_dot0 })
    }

    /// The inputs.
    #[must_use]
    pub fn spec(&self) -> &RoaSpec {
        &self.spec
    }

    /// The controller labels, in order.
    pub fn controllers(&self) -> impl Iterator<Item = &str> {
        self.controllers.iter().map(|(k, _)| k.as_str())
    }

    /// Number of cells (controllers × theta0 × theta_dot0).
    #[must_use]
    pub fn len(&self) -> usize {
        self.controllers.len() * self.theta0.len() * self.theta_dot0.len()
    }

    /// `true` for an empty grid (never: every axis has at least one point).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Cell `n` in the order controller, then theta0, then theta_dot0.
    #[must_use]
    pub fn cell(&self, n: usize) -> RoaCell {
        let per = self.theta0.len() * self.theta_dot0.len();
        let (label, base) = &self.controllers[n / per];
        let theta0 = self.theta0[(n % per) / self.theta_dot0.len()];
        let theta_dot0 = self.theta_dot0[n % self.theta_dot0.len()];
        let hold = self.spec.hold;
        let result = guarded(|| {
            let edits =
                [Edit::number("initial.theta", theta0)?, Edit::number("initial.theta_dot", theta_dot0)?];
            let sc = base.edited(&edits).map_err(|e| scenario_error_text(&e))?;
            let run = run_scenario(&sc, true)
                .map_err(|e| csv::one_line(&format!("the simulation could not be completed: {e}")))?;
            Ok(classify(&run, hold))
        });
        let (outcome, time_to_upright, error) = match result {
            Ok((o, t)) => (o, t, None),
            Err(e) => (Outcome::Error, None, Some(e)),
        };
        RoaCell { controller: label.clone(), theta0, theta_dot0, outcome, time_to_upright, error }
    }

    /// Runs every cell on a local pool of `threads` workers (0: one per core); cells come back
    /// in [`cell`](Self::cell) order. `progress(done, total)` is called after each cell.
    pub fn run(
        &self,
        threads: usize,
        progress: &(dyn Fn(u64, u64) + Sync),
    ) -> Result<Vec<RoaCell>, RoaError> {
        let pool = super::pool(threads).map_err(|e| RoaError::Threads(e.to_string()))?;
        let total = self.len() as u64;
        let done = AtomicU64::new(0);
        Ok(pool.install(|| {
            (0..self.len())
                .into_par_iter()
                .map(|n| {
                    let c = self.cell(n);
                    progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
                    c
                })
                .collect()
        }))
    }

    /// `summary.json` of `cells`, written by `command`.
    #[must_use]
    pub fn summary(&self, command: &str, cells: &[RoaCell]) -> RoaSummary {
        let controllers = self
            .controllers()
            .map(|kind| {
                let mine: Vec<&RoaCell> = cells.iter().filter(|c| c.controller == kind).collect();
                let count = |o: Outcome| mine.iter().filter(|c| c.outcome == o).count() as u64;
                let n = mine.len() as u64;
                ControllerRoa {
                    controller: kind.to_string(),
                    cells: n,
                    recovered: count(Outcome::Recovered),
                    fraction_recovered: if n == 0 {
                        0.0
                    } else {
                        count(Outcome::Recovered) as f64 / n as f64
                    },
                    not_upright: count(Outcome::NotUpright),
                    fell: count(Outcome::Fell),
                    errors: count(Outcome::Error),
                }
            })
            .collect();
        RoaSummary {
            command: command.to_string(),
            twip_version: VERSION.to_string(),
            scenario: self.spec.origin.clone(),
            scenario_hash: fnv1a64(self.spec.text.as_bytes()),
            overrides: self.spec.overrides.clone(),
            theta0: self.spec.theta0.to_string(),
            theta_dot0: self.spec.theta_dot0.to_string(),
            hold: self.spec.hold,
            upright_angle: UPRIGHT_ANGLE,
            recovered_definition: RECOVERED_DEFINITION.to_string(),
            controllers,
        }
    }
}

/// The outcome and time to upright of a recorded run.
fn classify(run: &crate::Run, hold: f64) -> (Outcome, Option<f64>) {
    if run.summary.fell {
        return (Outcome::Fell, None);
    }
    let Some(tr) = &run.trajectory else { return (Outcome::NotUpright, None) };
    let (Some(t), Some(theta)) = (tr.column("t"), tr.column("theta")) else {
        return (Outcome::NotUpright, None);
    };
    // First sample of the final stretch with |theta| below the upright angle.
    let entry = theta.iter().rposition(|th| !(th.abs() < UPRIGHT_ANGLE)).map_or(0, |j| j + 1);
    let end = run.summary.duration;
    match t.get(entry) {
        // A 1 ns tolerance absorbs the rounding of sample times `k·control_period`.
        Some(&te) if te <= end - hold + 1e-9 => (Outcome::Recovered, Some(te)),
        _ => (Outcome::NotUpright, None),
    }
}

/// Per-controller totals in `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControllerRoa {
    /// Controller kind.
    pub controller: String,
    /// Grid cells.
    pub cells: u64,
    /// Recovered cells.
    pub recovered: u64,
    /// `recovered / cells`.
    pub fraction_recovered: f64,
    /// Cells that did not fall but were not held upright.
    pub not_upright: u64,
    /// Cells that fell.
    pub fell: u64,
    /// Cells that could not be run.
    pub errors: u64,
}

/// `summary.json` of a region-of-attraction study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RoaSummary {
    /// The command line.
    pub command: String,
    /// twip version.
    pub twip_version: String,
    /// The scenario's origin.
    pub scenario: String,
    /// FNV-1a of the scenario text.
    pub scenario_hash: String,
    /// Base overrides.
    pub overrides: Vec<String>,
    /// The theta0 axis `a:b:n` \[rad\].
    pub theta0: String,
    /// The theta_dot0 axis `a:b:n` [rad/s].
    pub theta_dot0: String,
    /// Hold time \[s\].
    pub hold: f64,
    /// Upright threshold \[rad\].
    pub upright_angle: f64,
    /// What "recovered" means.
    pub recovered_definition: String,
    /// Totals per controller.
    pub controllers: Vec<ControllerRoa>,
}

/// `roa.csv`: `controller,theta0,theta_dot0,outcome,time_to_upright,error`, one line per cell.
#[must_use]
pub fn roa_csv(cells: &[RoaCell]) -> String {
    let mut out = csv::line(&["controller", "theta0", "theta_dot0", "outcome", "time_to_upright", "error"]);
    for c in cells {
        out.push_str(&csv::line(&[
            c.controller.clone(),
            exact(c.theta0),
            exact(c.theta_dot0),
            c.outcome.to_string(),
            c.time_to_upright.map(exact).unwrap_or_default(),
            c.error.clone().unwrap_or_default(),
        ]));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_parse_and_space_evenly() {
        let a: Axis = "-0.5:0.5:5".parse().unwrap();
        assert_eq!(a.values(), [-0.5, -0.25, 0.0, 0.25, 0.5]);
        assert_eq!("0.1:0.9:1".parse::<Axis>().unwrap().values(), [0.1]);
        let v = "0:0.3:4".parse::<Axis>().unwrap().values();
        assert_eq!((v.len(), v[3]), (4, 0.3));
        for (bad, words) in [
            ("0:1:0", "at least 1"),
            ("0:1", "three fields"),
            ("0:x:3", "`x`"),
            ("0:1:2.5", "whole"),
            ("0:1:-1", "whole"),
        ] {
            let e = bad.parse::<Axis>().unwrap_err().to_string();
            assert!(e.starts_with(&format!("`{bad}`")) && e.contains(words) && e.contains("a:b:n"), "{e}");
        }
    }

    fn spec(controllers: &[&str]) -> RoaSpec {
        RoaSpec {
            text: "[simulation]\nduration = 2\n[reference]\nkind = \"hold\"\n".into(),
            origin: "t.toml".into(),
            overrides: vec![],
            controllers: controllers.iter().map(|s| (*s).to_string()).collect(),
            theta0: "0:1.4:3".parse().unwrap(),
            theta_dot0: "0:0:1".parse().unwrap(),
            hold: 1.0,
        }
    }

    #[test]
    fn upright_start_recovers_and_a_start_near_the_fall_angle_falls() {
        let roa = Roa::new(spec(&["adaptive_robust_fuzzy", "fuzzy"])).unwrap();
        let cells = roa.run(2, &|_, _| {}).unwrap();
        assert_eq!(cells.len(), 6);
        for c in cells.iter().filter(|c| c.theta0 == 0.0) {
            assert_eq!(c.outcome, Outcome::Recovered, "{c:?}");
            assert_eq!(c.time_to_upright, Some(0.0));
        }
        for c in cells.iter().filter(|c| c.theta0 == 1.4) {
            assert_eq!(c.outcome, Outcome::Fell, "{c:?}");
        }
        let s = roa.summary("cmd", &cells);
        assert_eq!(s.controllers.len(), 2);
        assert!(s.controllers.iter().all(|c| c.cells == 3 && c.recovered >= 1 && c.fell >= 1));
        let csv = roa_csv(&cells);
        assert!(csv.starts_with("controller,theta0,theta_dot0,outcome,time_to_upright,error\n"));
        assert!(csv.contains("\nadaptive_robust_fuzzy,0.0,0.0,recovered,0.0,\n"), "{csv}");
    }

    #[test]
    fn bad_grids_and_kinds_are_refused() {
        let mut s = spec(&[]);
        s.theta0 = "0:1.6:2".parse().unwrap();
        assert!(Roa::new(s).unwrap_err().to_string().contains("--theta0 `0:1.6:2`: |theta0| = 1.6"));
        let e = Roa::new(spec(&["magic"])).unwrap_err().to_string();
        assert!(e.starts_with("--controllers `magic`") && e.contains("open_loop"), "{e}");
        let mut s = spec(&[]);
        s.hold = 3.0;
        assert!(Roa::new(s).unwrap_err().to_string().contains("--hold 3"));
    }
}
