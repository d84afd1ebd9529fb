//! The Monte Carlo sweep runner: draws each run's values, runs it, and tabulates the results.
//!
//! ```
//! use twip_sim::study::{Shard, Sweep, SweepSpec};
//! let spec = SweepSpec {
//!     text: "[simulation]\nduration = 0.2\n".into(),
//!     origin: "inline.toml".into(),
//!     overrides: vec![],
//!     vary: vec!["plant.body_mass=pct(30)".parse().unwrap()],
//!     runs: 4,
//!     seed: 1,
//!     shard: Shard::WHOLE,
//! };
//! let sweep = Sweep::new(spec).unwrap();
//! let rows = sweep.run(1, &|_done, _total| {}).unwrap();
//! assert_eq!(rows.len(), 4);
//! let csv = sweep.runs_csv(&rows);
//! assert!(csv.starts_with("run,plant.body_mass,fell,fall_time,settling_time,"));
//! ```

use super::csv::one_line;
use super::dist::{Dist, Sampler, VarySpec, scenario_value};
use super::stats::{MetricStats, Z_95, wilson_interval};
use super::{Shard, VERSION, fnv1a64, guarded, scenario_error_text};
use crate::scenario::{Edit, Scenario, ScenarioError};
use crate::simulate::{Run, SimError, run_scenario, run_scenario_pair};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};

pub use super::runs::{
    METRIC_COLUMNS, RunMetrics, RunRow, SUCCESS_DEFINITION, csv_header, parse_runs_csv, runs_csv,
};

/// What a sweep runs: the inputs that determine its results.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// The scenario file's text.
    pub text: String,
    /// Where it came from (names it in errors).
    pub origin: String,
    /// Base `--set` overrides, applied to every run before the varied values.
    pub overrides: Vec<String>,
    /// The varied keys.
    pub vary: Vec<VarySpec>,
    /// Runs in the whole sweep (all shards).
    pub runs: u64,
    /// Seed of the draws.
    pub seed: u64,
    /// Which part of the runs this process does.
    pub shard: Shard,
}

/// A sweep whose inputs could not be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// The scenario with the base overrides does not validate.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A `--vary` argument names a key or a value the scenario rejects, or repeats a key.
    #[error("--vary `{arg}`: {reason}")]
    Vary {
        /// The argument.
        arg: String,
        /// What is wrong.
        reason: String,
    },
    /// Zero runs asked for.
    #[error("--runs must be at least 1")]
    NoRuns,
    /// The worker threads could not be started.
    #[error("cannot start the worker threads: {0}")]
    Threads(String),
}

/// The settings that identify a sweep: every shard of one sweep has the same.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SweepSettings {
    /// twip version.
    pub twip_version: String,
    /// The scenario's origin (path) as given.
    pub scenario: String,
    /// [`fnv1a64`] of the scenario file text.
    pub scenario_hash: String,
    /// Runs in the whole sweep.
    pub runs: u64,
    /// Seed.
    pub seed: u64,
    /// The `--vary` arguments, as given.
    pub vary: Vec<String>,
    /// The base `--set` overrides, as given.
    pub overrides: Vec<String>,
}

/// `summary.json` of a sweep (or of one shard, or of merged shards).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepSummary {
    /// The command line that wrote this file.
    pub command: String,
    /// The sweep's identity.
    #[serde(flatten)]
    pub settings: SweepSettings,
    /// The shard these rows are (absent for merged shards).
    pub shard: Option<Shard>,
    /// The shard directories merged into this summary (empty unless merged).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub merged_from: Vec<String>,
    /// Run indices covered, `[start, end)`.
    pub run_range: [u64; 2],
    /// Rows (runs done).
    pub rows: u64,
    /// Successful runs.
    pub successes: u64,
    /// Runs that fell.
    pub fell: u64,
    /// Runs that neither fell nor settled.
    pub not_settled: u64,
    /// Runs whose scenario was invalid or whose simulation failed.
    pub errors: u64,
    /// What counts as a success.
    pub success_definition: String,
    /// `successes / rows` (null for no rows).
    pub success_rate: Option<f64>,
    /// 95 % Wilson score interval of the success rate (null for no rows).
    pub success_interval_95: Option<[f64; 2]>,
    /// How the interval is computed.
    pub interval_method: String,
    /// Statistics of each metric over the successful runs where it is present (null: no value);
    /// percentiles by linear interpolation between order statistics (type 7).
    pub metrics: BTreeMap<String, Option<MetricStats>>,
}

/// Computes `summary.json` from rows.
#[must_use]
pub fn summarize(
    settings: &SweepSettings,
    command: &str,
    shard: Option<Shard>,
    run_range: Range<u64>,
    rows: &[RunRow],
) -> SweepSummary {
    let n = rows.len() as u64;
    let ok: Vec<&RunMetrics> = rows.iter().filter_map(|r| r.result.as_ref().ok()).collect();
    let successes: Vec<&RunMetrics> = ok.iter().copied().filter(|m| m.success()).collect();
    let fell = ok.iter().filter(|m| m.fell).count() as u64;
    let s = successes.len() as u64;
    let mut metrics = BTreeMap::new();
    for (j, name) in METRIC_COLUMNS[1..].iter().enumerate() {
        let values: Vec<f64> = successes.iter().filter_map(|m| m.numeric()[j]).collect();
        metrics.insert((*name).to_string(), MetricStats::of(&values));
    }
    SweepSummary {
        command: command.to_string(),
        settings: settings.clone(),
        shard,
        merged_from: Vec::new(),
        run_range: [run_range.start, run_range.end],
        rows: n,
        successes: s,
        fell,
        not_settled: ok.len() as u64 - fell - s,
        errors: n - ok.len() as u64,
        success_definition: SUCCESS_DEFINITION.to_string(),
        success_rate: (n > 0).then(|| s as f64 / n as f64),
        success_interval_95: wilson_interval(s, n, Z_95),
        interval_method: format!("Wilson score interval, z = {Z_95}"),
        metrics,
    }
}

/// A sweep ready to run: the scenario validated and every `--vary` checked against it.
#[derive(Debug, Clone)]
pub struct Sweep {
    spec: SweepSpec,
    /// The scenario with the base overrides: each run is it with the run's draws as typed edits.
    base: Scenario,
    samplers: Vec<Sampler>,
    keys: Vec<String>,
}

impl Sweep {
    /// Validates the scenario with the base overrides, resolves `pct` against the scenario's own
    /// values, and checks each varied key once with a representative value (its own value where
    /// the scenario has one, else the middle of the range or the mean, and every element of a
    /// list), so an unknown key or a value of the wrong type is reported before any run.
    pub fn new(spec: SweepSpec) -> Result<Self, SweepError> {
        if spec.runs == 0 {
            return Err(SweepError::NoRuns);
        }
        let base = Scenario::from_toml_str(&spec.text, &spec.origin, &spec.overrides)?;
        let mut samplers = Vec::new();
        let mut probes = Vec::new();
        for (j, v) in spec.vary.iter().enumerate() {
            let bad = |reason: String| SweepError::Vary { arg: v.arg.clone(), reason };
            if spec.vary[..j].iter().any(|w| w.key == v.key) {
                return Err(bad(format!("`{}` is varied twice", v.key)));
            }
            let own = match (scenario_value(&base, &v.key), &v.dist) {
                (Ok(own), _) => own,
                (Err(_), Dist::List(_)) => None,
                (Err(e), _) => return Err(bad(e)),
            };
            let s = Sampler::new(v, own).map_err(bad)?;
            probes.push(s.probes(own));
            samplers.push(s);
        }
        let with = |j: usize, value: &str| -> Result<Vec<Edit>, String> {
            spec.vary
                .iter()
                .enumerate()
                .map(|(i, v)| {
                    Edit::parse(&format!("{}={}", v.key, if i == j { value } else { &probes[i][0] }))
                })
                .collect()
        };
        for (j, v) in spec.vary.iter().enumerate() {
            for value in &probes[j] {
                let bad = |reason: String| SweepError::Vary {
                    arg: v.arg.clone(),
                    reason: format!("the scenario does not accept `{}={value}`: {reason}", v.key),
                };
                let edits = with(j, value).map_err(bad)?;
                base.edited(&edits).map_err(|e| bad(e.to_string()))?;
            }
        }
        let keys = spec.vary.iter().map(|v| v.key.clone()).collect();
        Ok(Self { spec, base, samplers, keys })
    }

    /// What validation noted about the base scenario, and a note when a varied `plant.*` key is
    /// one the controller's belief follows (then every run's controller knows its robot exactly,
    /// which is not a robustness study).
    #[must_use]
    pub fn notes(&self) -> Vec<String> {
        let mut out = self.base.notes.clone();
        let follows = |name: &str| {
            let pinned = self.base.file_value(&format!("controller.nominal.{name}")).is_some()
                || self
                    .spec
                    .overrides
                    .iter()
                    .any(|o| o.trim_start().starts_with(&format!("controller.nominal.{name}=")));
            let from_paper = self.base.file_value("controller.nominal.from").and_then(toml::Value::as_str)
                == Some("paper");
            self.base.controller.nominal().is_some() && !pinned && !from_paper
        };
        let followed: Vec<&str> =
            self.keys.iter().filter_map(|k| k.strip_prefix("plant.")).filter(|n| follows(n)).collect();
        if !followed.is_empty() {
            out.push(format!(
                "the controller's belief follows [plant], so varying plant.{} varies what the controller \
                 believes too (every run knows its robot); to study a robot the controller does not know, \
                 pin the belief: [controller.nominal] with the values, or from = \"paper\"",
                followed.join(", plant.")
            ));
        }
        out
    }

    /// The inputs.
    #[must_use]
    pub fn spec(&self) -> &SweepSpec {
        &self.spec
    }

    /// The varied keys, in order (the value columns of `runs.csv`).
    #[must_use]
    pub fn keys(&self) -> &[String] {
        &self.keys
    }

    /// The settings that identify this sweep (the same for every shard).
    #[must_use]
    pub fn settings(&self) -> SweepSettings {
        let s = &self.spec;
        SweepSettings {
            twip_version: VERSION.to_string(),
            scenario: s.origin.clone(),
            scenario_hash: fnv1a64(s.text.as_bytes()),
            runs: s.runs,
            seed: s.seed,
            vary: s.vary.iter().map(|v| v.arg.clone()).collect(),
            overrides: s.overrides.clone(),
        }
    }

    /// The run indices of this shard.
    #[must_use]
    pub fn range(&self) -> Range<u64> {
        self.spec.shard.range(self.spec.runs)
    }

    /// The varied values of run `i`, from stream `i` of the seed, formatted as passed to `--set`.
    #[must_use]
    pub fn values(&self, i: u64) -> Vec<String> {
        self.draws(i).into_iter().map(|(text, _)| text).collect()
    }

    /// The varied values of run `i` as text and as TOML values.
    fn draws(&self, i: u64) -> Vec<(String, toml::Value)> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.spec.seed);
        rng.set_stream(i);
        self.samplers.iter().map(|s| s.draw_typed(&mut rng, i)).collect()
    }

    /// The `--set` overrides of run `i`: the base ones, then `KEY=value` for each varied key.
    #[must_use]
    pub fn overrides(&self, i: u64) -> Vec<String> {
        let mut o = self.spec.overrides.clone();
        o.extend(self.keys.iter().zip(self.values(i)).map(|(k, v)| format!("{k}={v}")));
        o
    }

    /// Runs run `i` (no recording). Its scenario has `noise_stream = i`.
    #[must_use]
    pub fn run_one(&self, i: u64) -> RunRow {
        let draws = self.draws(i);
        let result = guarded(|| {
            let sc = self.scenario(i, &draws)?;
            metrics_of(run_scenario(&sc, false))
        });
        RunRow { run: i, values: draws.into_iter().map(|(text, _)| text).collect(), result }
    }

    /// Runs `i` and `j` advanced in lock step on this thread ([`run_scenario_pair`]): the same
    /// rows as two [`run_one`](Self::run_one) calls, in less time. A run whose scenario does not
    /// load runs nothing; a panic reruns both alone, so that it is reported against its own run.
    #[must_use]
    pub fn run_two(&self, i: u64, j: u64) -> [RunRow; 2] {
        let (di, dj) = (self.draws(i), self.draws(j));
        let pair = guarded(|| {
            Ok(match (self.scenario(i, &di), self.scenario(j, &dj)) {
                (Ok(a), Ok(b)) => {
                    let (ra, rb) = run_scenario_pair(&a, &b);
                    (metrics_of(ra), metrics_of(rb))
                }
                (a, b) => (
                    a.and_then(|sc| metrics_of(run_scenario(&sc, false))),
                    b.and_then(|sc| metrics_of(run_scenario(&sc, false))),
                ),
            })
        });
        let text = |d: Vec<(String, toml::Value)>| d.into_iter().map(|(t, _)| t).collect();
        match pair {
            Ok((ri, rj)) => [
                RunRow { run: i, values: text(di), result: ri },
                RunRow { run: j, values: text(dj), result: rj },
            ],
            Err(_) => [self.run_one(i), self.run_one(j)],
        }
    }

    /// The validated scenario of run `i` with its drawn `values`, on noise stream `i`.
    fn scenario(&self, i: u64, draws: &[(String, toml::Value)]) -> Result<Scenario, String> {
        let edits = self
            .keys
            .iter()
            .zip(draws)
            .map(|(k, (text, value))| Edit::new(k, text, value.clone()))
            .collect::<Result<Vec<_>, _>>()?;
        let mut sc = self.base.edited(&edits).map_err(|e| scenario_error_text(&e))?;
        sc.noise_stream = i;
        Ok(sc)
    }

    /// Runs this shard's runs on a local pool of `threads` workers (0: one per core), two at a
    /// time per worker ([`run_two`](Self::run_two)), and returns the rows ordered by run index.
    /// `progress(done, total)` is called after each pair, from the worker threads.
    pub fn run(
        &self,
        threads: usize,
        progress: &(dyn Fn(u64, u64) + Sync),
    ) -> Result<Vec<RunRow>, SweepError> {
        let pool = super::pool(threads).map_err(|e| SweepError::Threads(e.to_string()))?;
        let range = self.range();
        let total = range.end - range.start;
        let done = AtomicU64::new(0);
        let (start, end) = (range.start, range.end);
        let pairs = total.div_ceil(2);
        let rows: Vec<Vec<RunRow>> = pool.install(|| {
            (0..pairs)
                .into_par_iter()
                .map(|p| {
                    let i = start + 2 * p;
                    let rows =
                        if i + 1 < end { self.run_two(i, i + 1).to_vec() } else { vec![self.run_one(i)] };
                    let n = rows.len() as u64;
                    progress(done.fetch_add(n, Ordering::Relaxed) + n, total);
                    rows
                })
                .collect()
        });
        Ok(rows.into_iter().flatten().collect())
    }

    /// `runs.csv` of `rows`.
    #[must_use]
    pub fn runs_csv(&self, rows: &[RunRow]) -> String {
        runs_csv(&self.keys, rows)
    }

    /// `summary.json` of this shard's `rows`, written by `command`.
    #[must_use]
    pub fn summary(&self, command: &str, rows: &[RunRow]) -> SweepSummary {
        summarize(&self.settings(), command, Some(self.spec.shard), self.range(), rows)
    }
}

/// A run's metrics, or its failure as one line of text.
fn metrics_of(run: Result<Run, SimError>) -> Result<RunMetrics, String> {
    run.map(|r| RunMetrics::from(&r.summary))
        .map_err(|e| one_line(&format!("the simulation could not be completed: {e}")))
}

/// Runs a whole sweep (`spec.shard` of it) on `threads` workers with recording off, and returns
/// the rows: the entry point for benchmarks.
pub fn run_sweep(spec: SweepSpec, threads: usize) -> Result<Vec<RunRow>, SweepError> {
    Sweep::new(spec)?.run(threads, &|_, _| {})
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(runs: u64, vary: &[&str], shard: Shard) -> SweepSpec {
        SweepSpec {
            text: "[simulation]\nduration = 0.3\n[reference]\nkind = \"hold\"\n".into(),
            origin: "t.toml".into(),
            overrides: vec!["initial.theta=0.02".into()],
            vary: vary.iter().map(|v| v.parse().unwrap()).collect(),
            runs,
            seed: 5,
            shard,
        }
    }

    #[test]
    fn rows_are_a_function_of_the_run_index_only() {
        let vary =
            ["plant.body_mass=pct(30)", "initial.theta_dot=normal(0,0.1)", "plant.gravity=list(9.81,9.7)"];
        let whole = Sweep::new(spec(6, &vary, Shard::WHOLE)).unwrap();
        let rows1 = whole.run(1, &|_, _| {}).unwrap();
        let rows2 = whole.run(2, &|_, _| {}).unwrap();
        assert_eq!(whole.runs_csv(&rows1), whole.runs_csv(&rows2));
        let mut parts = Vec::new();
        for k in 0..4 {
            let s = Sweep::new(spec(6, &vary, Shard { index: k, count: 4 })).unwrap();
            parts.extend(s.run(2, &|_, _| {}).unwrap());
        }
        assert_eq!(parts, rows1);
        // Run in pairs (`run_two`), each row is the row of that run alone.
        assert_eq!(rows1, (0..6).map(|i| whole.run_one(i)).collect::<Vec<_>>());
        assert_eq!(
            rows1.iter().map(|r| r.values[2].as_str()).collect::<Vec<_>>(),
            ["9.81", "9.7", "9.81", "9.7", "9.81", "9.7"]
        );
        // Different runs draw different values; pct stays within ±30 % of the paper's mass.
        let m: Vec<f64> = rows1.iter().map(|r| r.values[0].parse().unwrap()).collect();
        assert!(m.windows(2).all(|w| w[0] != w[1]));
        let paper = twip_core::Params::<f64>::paper().body_mass;
        assert!(m.iter().all(|v| (v / paper - 1.0).abs() <= 0.3));
        assert!(rows1.iter().all(|r| r.result.is_ok()), "{rows1:?}");
    }

    #[test]
    fn the_csv_round_trips_and_failures_are_rows() {
        // Masses drawn around 0 are often invalid: those runs are failure rows, not an abort.
        let s = Sweep::new(spec(8, &["plant.body_mass=uniform(-0.5,0.5)"], Shard::WHOLE)).unwrap();
        let progress = AtomicU64::new(0);
        let rows = s
            .run(2, &|done, total| {
                assert!(done <= total && total == 8);
                progress.fetch_max(done, Ordering::Relaxed);
            })
            .unwrap();
        assert_eq!(progress.load(Ordering::Relaxed), 8);
        let bad = rows.iter().filter(|r| r.result.is_err()).count();
        assert!(bad > 0 && bad < 8, "{bad}");
        assert!(rows.iter().filter_map(|r| r.result.as_ref().err()).all(|e| e.contains("plant.body_mass")));
        let text = s.runs_csv(&rows);
        assert_eq!(text.lines().count(), 9);
        let (keys, back) = parse_runs_csv(&text).unwrap();
        assert_eq!(keys, ["plant.body_mass"]);
        assert_eq!(back, rows);
        let sum = s.summary("cmd", &rows);
        assert_eq!((sum.rows, sum.errors), (8, bad as u64));
        assert_eq!(sum.successes + sum.fell + sum.not_settled + sum.errors, 8);
        // summary.json reads back (serde_json's float parsing may differ in the last bit, so
        // compare the text it writes again; merge recomputes statistics from runs.csv anyway).
        let json = serde_json::to_string(&sum).unwrap();
        let again: SweepSummary = serde_json::from_str(&json).unwrap();
        assert_eq!((&again.settings, again.shard, again.rows), (&sum.settings, sum.shard, sum.rows));
    }

    #[test]
    fn bad_vary_keys_are_refused_before_any_run() {
        let err = |v: &[&str]| Sweep::new(spec(2, v, Shard::WHOLE)).unwrap_err().to_string();
        let e = err(&["plant.body_mas=uniform(0.5,1)"]);
        assert!(
            e.starts_with("--vary `plant.body_mas=uniform(0.5,1)`") && e.contains("unknown field"),
            "{e}"
        );
        let e = err(&["plant.body_mas=pct(10)"]);
        assert!(e.contains("spelled right"), "{e}");
        let e = err(&["initial.theta=pct(10)", "initial.theta=pct(20)"]);
        assert!(e.contains("varied twice"), "{e}");
        let e = err(&["reference.kind=pct(10)"]);
        assert!(e.contains("not a number"), "{e}");
        let e = err(&["controller.kind=list(fuzzy,fuzy)"]);
        assert!(e.contains("controller.kind=fuzy"), "{e}");
        assert!(matches!(Sweep::new(spec(0, &[], Shard::WHOLE)), Err(SweepError::NoRuns)));
    }
}
