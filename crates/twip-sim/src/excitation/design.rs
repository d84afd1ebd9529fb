//! The experiment `twip excite` designs: a stabilizing LQR from the user's rough guess of the
//! robot, and an excitation sized from the guess so that the tilt stays within a bound.
//!
//! From a scenario (its `[plant]` is what the rehearsal simulates; the guess is the controller's
//! belief, `[controller.nominal]`, which defaults to `[plant]` as everywhere in twip) the
//! experiment's scenario is written as a table: `kind = "lqr"` with `[controller.nominal]` = the
//! guess (the file's own `q` and `r` if it already runs an LQR), the control period `1 / rate`,
//! the duration, a held position (`[reference] kind = "hold"`), the robot at rest upright (no
//! `[initial]`), the file's effects, and `[excitation]` with the chosen signals (the file's own
//! `[excitation]` keys kept, but for the amplitudes).
//!
//! **Sizing.** The closed loop of the guess is linearized at the upright and sampled exactly
//! (zero-order hold at the control period, the sensors' delay line included): `s[k+1] = Ad s[k] +
//! Bd u[k − d]`, `u = −K (s − s_ref) + e`. Each signal's peak tilt per unit amplitude `p_i` is
//! that loop's largest `|θ|` under the signal's own table; the amplitudes start at `1 / p_i` (each
//! signal alone would tilt the robot equally) and are scaled together so that the predicted peak
//! of their sum is [`TARGET_SHARE`] × the bound, then rounded down to three significant digits.
//! Friction, noise and the plant's nonlinearity are left to the rehearsal: `twip excite` simulates
//! the experiment and, where the tilt passes the bound, scales the amplitudes down
//! ([`Experiment::rescaled`]) and runs it again.

use crate::kinds::ControllerConfig;
use crate::scenario::{Scenario, ScenarioError};
use twip_core::design::{self, Mat4, Vec4};
use twip_core::params::PARAM_NAMES;
use twip_core::{Model, Params, linearize};

use super::{Excitation, ExcitationTable};

/// The predicted peak tilt the amplitudes are sized for, as a share of the bound.
pub const TARGET_SHARE: f64 = 0.7;

/// The signal names `--signals` takes, in table order.
pub const SIGNAL_NAMES: [&str; 3] = ["prbs", "multisine", "moves"];

/// Which signals the experiment uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Signals {
    /// `[excitation.prbs]` on the torque.
    pub prbs: bool,
    /// `[excitation.multisine]` on the torque.
    pub multisine: bool,
    /// `[excitation.moves]` on the setpoint.
    pub moves: bool,
}

impl Signals {
    /// All three.
    pub const ALL: Self = Self { prbs: true, multisine: true, moves: true };

    /// A comma-separated list of [`SIGNAL_NAMES`] (at least one).
    pub fn parse(list: &str) -> Result<Self, String> {
        let mut s = Self { prbs: false, multisine: false, moves: false };
        for name in list.split(',').map(str::trim).filter(|n| !n.is_empty()) {
            match name {
                "prbs" => s.prbs = true,
                "multisine" => s.multisine = true,
                "moves" => s.moves = true,
                _ => {
                    return Err(format!(
                        "unknown signal `{name}`; allowed: {} (comma-separated)",
                        SIGNAL_NAMES.join(", ")
                    ));
                }
            }
        }
        if s == (Self { prbs: false, multisine: false, moves: false }) {
            return Err(format!("name at least one signal: {}", SIGNAL_NAMES.join(", ")));
        }
        Ok(s)
    }

    /// The signals of a scenario's own `[excitation]`, or all three when it has none.
    #[must_use]
    pub fn of(sc: &Scenario) -> Self {
        sc.excitation.map_or(Self::ALL, |e| Self {
            prbs: e.prbs.is_some(),
            multisine: e.multisine.is_some(),
            moves: e.moves.is_some(),
        })
    }

    fn names(self) -> Vec<&'static str> {
        let on = [self.prbs, self.multisine, self.moves];
        SIGNAL_NAMES.iter().zip(on).filter(|(_, on)| *on).map(|(n, _)| *n).collect()
    }
}

/// What `twip excite` asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Request {
    /// The largest `|θ|` allowed \[rad\].
    pub tilt_bound: f64,
    /// The experiment's length \[s\].
    pub duration: f64,
    /// The control rate \[Hz\].
    pub rate: f64,
    /// The signals.
    pub signals: Signals,
}

/// A designed experiment: its validated scenario and what the sizing predicted.
#[derive(Clone, Debug)]
pub struct Experiment {
    /// The experiment as a scenario (its `text` is the complete file, loadable on its own).
    pub scenario: Scenario,
    /// The guess the controller and the sizing were made on.
    pub guess: Params<f64>,
    /// The largest `|θ|` the linearized, sampled closed loop of the guess predicts \[rad\].
    pub predicted_peak: f64,
    /// Each signal's predicted peak tilt per unit amplitude (rad per N·m, rad per m), in the
    /// order of [`SIGNAL_NAMES`] (`None`: not used).
    pub unit_peaks: [Option<f64>; 3],
    /// The request.
    pub request: Request,
    /// The sampled loop the predictions are made on.
    model: SampledLoop,
    /// The experiment's table (before the amplitudes are written).
    table: toml::Table,
}

impl Experiment {
    /// Designs the experiment for `sc` (see the [module](self)); errors name the key at fault.
    pub fn design(sc: &Scenario, request: &Request) -> Result<Self, ScenarioError> {
        let r = request;
        if sc.spatial.is_some() {
            return Err(sc.error_at(
                "plant.model",
                "`twip excite` designs experiments for the planar model only (one torque): use `model = \"planar\"`",
            ));
        }
        if !(r.tilt_bound > 0.0 && r.tilt_bound < sc.sim.fall_angle) {
            return Err(ScenarioError::at_key(
                &sc.origin,
                "",
                format!(
                    "--tilt-bound must be in (0, {}) rad, below simulation.fall_angle (got {})",
                    sc.sim.fall_angle, r.tilt_bound
                ),
            ));
        }
        let guess = sc.controller.nominal().copied().unwrap_or(sc.params);
        let table = experiment_table(sc, r, &guess)?;
        // First with unit amplitudes: the validated signals give each one's unit response.
        let unit = load(sc, r, &with_amplitudes(&table, r.signals, [1.0; 3]))?;
        let model = SampledLoop::of(&unit)?;
        let ex = unit.excitation.unwrap_or_else(|| unreachable!("the experiment has [excitation]"));
        let alone = [
            ex.prbs.map(|p| Excitation { prbs: Some(p), multisine: None, moves: None, ..ex }),
            ex.multisine.map(|m| Excitation { prbs: None, multisine: Some(m), moves: None, ..ex }),
            ex.moves.map(|m| Excitation { prbs: None, multisine: None, moves: Some(m), ..ex }),
        ];
        let unit_peaks = alone.map(|a| a.map(|a| model.peak(&unit, &a)));
        if unit_peaks.iter().flatten().any(|p| !(*p > 0.0)) {
            return Err(
                sc.error_at("excitation", "a signal of the experiment does not move the robot at all")
            );
        }
        // Equal shares of tilt, then together to the target.
        let share = unit_peaks.map(|p| p.map_or(0.0, |p| 1.0 / p));
        let together = model.peak(&unit, &ex_with(&ex, share));
        let scale = TARGET_SHARE * r.tilt_bound / together;
        let mut exp =
            Self { scenario: unit, guess, predicted_peak: 0.0, unit_peaks, request: *r, model, table };
        exp.set_amplitudes(sc, share.map(|a| a * scale))?;
        Ok(exp)
    }

    /// This experiment with every amplitude multiplied by `factor` (in (0, 1]), rounded down again.
    pub fn rescaled(&self, sc: &Scenario, factor: f64) -> Result<Self, ScenarioError> {
        let mut exp = self.clone();
        exp.set_amplitudes(sc, self.amplitudes().map(|a| a * factor))?;
        Ok(exp)
    }

    /// The amplitudes in the order of [`SIGNAL_NAMES`] (N·m, N·m, m; 0 for a signal not used).
    #[must_use]
    pub fn amplitudes(&self) -> [f64; 3] {
        let e = self.scenario.excitation.unwrap_or_else(|| unreachable!("the experiment has [excitation]"));
        [
            e.prbs.map_or(0.0, |p| p.amplitude),
            e.multisine.map_or(0.0, |m| m.amplitude),
            e.moves.map_or(0.0, |m| m.amplitude),
        ]
    }

    /// The excitation table of the experiment's run (what the firmware plays).
    #[must_use]
    pub fn table(&self) -> ExcitationTable {
        self.scenario.excitation_table().unwrap_or_else(|| unreachable!("the experiment has [excitation]"))
    }

    fn set_amplitudes(&mut self, sc: &Scenario, amplitudes: [f64; 3]) -> Result<(), ScenarioError> {
        let rounded = amplitudes.map(round_down);
        let r = &self.request;
        self.scenario = load(sc, r, &with_amplitudes(&self.table, r.signals, rounded))?;
        let ex = self.scenario.excitation.unwrap_or_else(|| unreachable!("the experiment has [excitation]"));
        self.predicted_peak = self.model.peak(&self.scenario, &ex);
        Ok(())
    }
}

/// `ex` with the amplitudes `a` (in the order of [`SIGNAL_NAMES`]).
fn ex_with(ex: &Excitation, a: [f64; 3]) -> Excitation {
    let mut e = *ex;
    if let Some(p) = e.prbs.as_mut() {
        p.amplitude = a[0];
    }
    if let Some(m) = e.multisine.as_mut() {
        m.amplitude = a[1];
    }
    if let Some(m) = e.moves.as_mut() {
        m.amplitude = a[2];
    }
    e
}

/// `v` rounded down to three significant digits (a number a person can read off a table).
fn round_down(v: f64) -> f64 {
    if !(v > 0.0) || !v.is_finite() {
        return 0.0;
    }
    let unit = 10f64.powi(v.log10().floor() as i32 - 2);
    let digits = (v / unit * (1.0 + 1e-12)).floor();
    format!("{digits}e{}", v.log10().floor() as i32 - 2).parse().unwrap_or(v)
}

/// The experiment's table without amplitudes (see the [module](self)).
fn experiment_table(sc: &Scenario, r: &Request, guess: &Params<f64>) -> Result<toml::Table, ScenarioError> {
    use toml::Value;
    let mut t = sc.table();
    t.insert("name".into(), Value::String(format!("identification experiment: {}", sc.name)));
    t.remove("initial");
    let mut reference = toml::Table::new();
    reference.insert("kind".into(), Value::String("hold".into()));
    t.insert("reference".into(), Value::Table(reference));
    let mut ctl = toml::Table::new();
    ctl.insert("kind".into(), Value::String("lqr".into()));
    if let Some(old) = t
        .get("controller")
        .and_then(Value::as_table)
        .filter(|c| c.get("kind").and_then(Value::as_str) == Some("lqr"))
    {
        for key in ["q", "r"] {
            if let Some(v) = old.get(key) {
                ctl.insert(key.into(), v.clone());
            }
        }
    }
    let nominal: toml::Table =
        PARAM_NAMES.iter().zip(guess.to_array()).map(|(n, v)| ((*n).to_string(), Value::Float(v))).collect();
    ctl.insert("nominal".into(), Value::Table(nominal));
    t.insert("controller".into(), Value::Table(ctl));
    if !(r.rate.is_finite() && r.rate > 0.0 && r.duration.is_finite() && r.duration > 0.0) {
        return Err(ScenarioError::at_key(
            &sc.origin,
            "",
            format!("--rate and --duration must be positive numbers (got {} Hz, {} s)", r.rate, r.duration),
        ));
    }
    let cp = 1.0 / r.rate;
    let substeps = (cp / sc.sim.dt * (1.0 - 1e-9)).ceil().max(1.0);
    let sim = t.entry("simulation").or_insert_with(|| Value::Table(toml::Table::new()));
    if let Value::Table(sim) = sim {
        sim.insert("duration".into(), Value::Float(r.duration));
        sim.insert("control_period".into(), Value::Float(cp));
        sim.insert("dt".into(), Value::Float(cp / substeps));
    }
    // The file's own `[excitation]` keys stay (but for the signals not asked for).
    let mut ex = t.get("excitation").and_then(Value::as_table).cloned().unwrap_or_default();
    for (name, on) in SIGNAL_NAMES.iter().zip([r.signals.prbs, r.signals.multisine, r.signals.moves]) {
        if on {
            ex.entry(*name).or_insert_with(|| Value::Table(toml::Table::new()));
        } else {
            ex.remove(*name);
        }
    }
    t.insert("excitation".into(), Value::Table(ex));
    Ok(t)
}

/// `table` with the amplitudes `a` (in the order of [`SIGNAL_NAMES`]) of the signals used.
fn with_amplitudes(table: &toml::Table, signals: Signals, a: [f64; 3]) -> toml::Table {
    let mut t = table.clone();
    if let Some(toml::Value::Table(ex)) = t.get_mut("excitation") {
        for name in signals.names() {
            let i = SIGNAL_NAMES.iter().position(|n| *n == name).unwrap_or(0);
            if let Some(toml::Value::Table(s)) = ex.get_mut(name) {
                s.insert("amplitude".into(), toml::Value::Float(a[i]));
            }
        }
    }
    t
}

/// The experiment's text (a header saying what it is, then the table) validated as a scenario.
fn load(sc: &Scenario, r: &Request, table: &toml::Table) -> Result<Scenario, ScenarioError> {
    let body = ordered_text(table)
        .map_err(|e| ScenarioError::at_key(&sc.origin, "", format!("cannot write the experiment: {e}")))?;
    let text = format!(
        "# The identification experiment `twip excite` designed from {}: an LQR on the guess\n\
         # [controller.nominal], and the excitation ({}) sized on it for a tilt bound of {} rad.\n\
         # `twip simulate` runs it as it stands.\n{body}",
        sc.origin,
        r.signals.names().join(", "),
        r.tilt_bound,
    );
    // An error is about a key of the user's file (or a flag): it names that file's line.
    Scenario::from_toml_str(&text, &sc.origin, &[]).map_err(|e| {
        let key = e.key.clone().unwrap_or_default();
        sc.error_at(
            &key,
            format!("{} (in the experiment: --rate {} Hz, --duration {} s)", e.message, r.rate, r.duration),
        )
    })
}

/// The order the experiment's sections are written in (any other after them, alphabetically).
const SECTION_ORDER: [&str; 15] = [
    "name",
    "description",
    "seed",
    "plant",
    "initial",
    "simulation",
    "reference",
    "controller",
    "excitation",
    "friction",
    "actuator",
    "sensors",
    "disturbance",
    "event",
    "heading",
];

/// `table` as TOML, its top-level keys in [`SECTION_ORDER`] (plain values first, as TOML needs).
fn ordered_text(table: &toml::Table) -> Result<String, toml::ser::Error> {
    let mut keys: Vec<&String> = table.keys().collect();
    let rank = |k: &str| SECTION_ORDER.iter().position(|s| *s == k).unwrap_or(SECTION_ORDER.len());
    let nested = |k: &str| matches!(table.get(k), Some(toml::Value::Table(_) | toml::Value::Array(_)));
    keys.sort_by_key(|k| (nested(k), rank(k), k.as_str()));
    let mut out = String::new();
    for k in keys {
        let mut one = toml::Table::new();
        one.insert(k.clone(), table[k.as_str()].clone());
        let part = toml::to_string(&one)?;
        if !out.is_empty() && nested(k) {
            out.push('\n');
        }
        out.push_str(&part);
    }
    Ok(out)
}

/// The guess's closed loop, linearized at the upright and sampled with a zero-order hold.
#[derive(Clone, Debug)]
struct SampledLoop {
    ad: Mat4,
    bd: Vec4,
    k: Vec4,
    delay: usize,
}

impl SampledLoop {
    fn of(exp: &Scenario) -> Result<Self, ScenarioError> {
        let k = match &exp.controller {
            ControllerConfig::StateFeedback(s) => s.config.k,
            _ => unreachable!("the experiment runs an LQR"),
        };
        let nominal = exp.controller.nominal().copied().unwrap_or(exp.params);
        let model = Model::try_new(nominal).map_err(|e| exp.error_at("controller.nominal", e.to_string()))?;
        let lin = linearize(&model);
        let d = design::zoh(&lin.a, &lin.b, exp.sim.control_period)
            .map_err(|e| exp.error_at("simulation.control_period", e.to_string()))?;
        let sampled = Self { ad: d.a, bd: d.b, k, delay: exp.effects.sensors.delay };
        // The loop must settle from a lean: to a hundredth within a minute.
        let minute = (60.0 / exp.sim.control_period).ceil() as usize;
        let (_, last) = sampled.respond(minute, [0.0, 0.01, 0.0, 0.0], |_| (0.0, [0.0; 4]));
        if !(last < 1e-4) {
            return Err(exp.error_at(
                "simulation.control_period",
                format!(
                    "the LQR designed on the guess does not stabilize the sampled loop ({} Hz, {} samples of delay): raise --rate or shorten the delay",
                    1.0 / exp.sim.control_period,
                    sampled.delay
                ),
            ));
        }
        Ok(sampled)
    }

    /// The largest `|θ|` of the loop under the excitation `ex` of the experiment `exp`.
    fn peak(&self, exp: &Scenario, ex: &Excitation) -> f64 {
        let cp = exp.sim.control_period;
        let table = ex.table(cp, exp.sim.samples());
        self.respond(exp.sim.samples() as usize + 1, [0.0; 4], |k| {
            let o = table.offset(k as f64 * cp);
            (table.torque(k as u64), [o.x, 0.0, o.x_dot, 0.0])
        })
        .0
    }

    /// Runs `n` samples from `s0` with `input(k) = (torque, s_ref)`: the largest `|θ|` and the
    /// last `|θ|`.
    fn respond(&self, n: usize, s0: Vec4, input: impl Fn(usize) -> (f64, Vec4)) -> (f64, f64) {
        let mut s = s0;
        let mut queue = std::collections::VecDeque::from(vec![0.0; self.delay]);
        let mut peak = s[1].abs();
        for k in 0..n {
            let (e, r) = input(k);
            let u = e - (0..4).map(|i| self.k[i] * (s[i] - r[i])).sum::<f64>();
            queue.push_back(u);
            let u = queue.pop_front().unwrap_or(0.0);
            let mut next = [0.0; 4];
            for (i, n) in next.iter_mut().enumerate() {
                *n = (0..4).map(|j| self.ad[i][j] * s[j]).sum::<f64>() + self.bd[i] * u;
            }
            s = next;
            peak = peak.max(s[1].abs());
            if !peak.is_finite() {
                return (f64::INFINITY, f64::INFINITY);
            }
        }
        (peak, s[1].abs())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn amplitudes_round_down_to_three_digits() {
        assert_eq!(round_down(0.012_345), 0.0123);
        assert_eq!(round_down(1.0), 1.0);
        assert_eq!(round_down(987.65), 987.0);
        assert_eq!(round_down(0.0), 0.0);
    }

    #[test]
    fn signals_parse() {
        assert_eq!(
            Signals::parse("prbs, moves").unwrap(),
            Signals { prbs: true, multisine: false, moves: true }
        );
        assert!(Signals::parse("prbs,chirp").unwrap_err().contains("allowed: prbs, multisine, moves"));
        assert!(Signals::parse("").is_err());
    }

    #[test]
    fn the_predicted_peak_is_the_target_and_the_experiment_loads_on_its_own() {
        let sc = Scenario::default_with(&[]).unwrap();
        let r = Request { tilt_bound: 0.1, duration: 10.0, rate: 200.0, signals: Signals::ALL };
        let exp = Experiment::design(&sc, &r).unwrap();
        assert!(exp.predicted_peak <= TARGET_SHARE * 0.1 + 1e-12, "{}", exp.predicted_peak);
        assert!(exp.predicted_peak > 0.95 * TARGET_SHARE * 0.1, "{}", exp.predicted_peak);
        assert!(exp.amplitudes().iter().all(|a| *a > 0.0), "{:?}", exp.amplitudes());
        let again = Scenario::from_toml_str(&exp.scenario.text, "again.toml", &[]).unwrap();
        assert_eq!(again.excitation, exp.scenario.excitation);
        assert_eq!(again.controller.kind(), "lqr");
        assert_eq!(again.sim.control_period, 0.005);
        let half = exp.rescaled(&sc, 0.5).unwrap();
        assert!((half.predicted_peak / exp.predicted_peak - 0.5).abs() < 0.01);
    }
}
