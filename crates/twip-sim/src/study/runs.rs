//! The rows of a sweep: one run's metrics ([`RunMetrics`]), its row ([`RunRow`]), and
//! `runs.csv` written and read back (what `twip merge` joins byte-identically).

use super::csv::{self, one_line};
use crate::metrics::Summary;

/// The metric columns of `runs.csv`, in order (the fields of [`Summary`] that describe a run).
pub const METRIC_COLUMNS: [&str; 12] = [
    "fell",
    "fall_time",
    "settling_time",
    "overshoot",
    "final_position_error",
    "max_abs_theta",
    "peak_abs_tau",
    "rms_tau",
    "control_energy",
    "time_to_upright",
    "duration",
    "steps",
];

/// What counts as a successful run (also written into `summary.json`).
pub const SUCCESS_DEFINITION: &str = "did not fall and settled: settling_time is present, i.e. the run \
     ended inside the 1 cm band around the target (a run whose scenario is invalid or whose \
     simulation failed is a failure)";

/// The metrics of one run, flattened from [`Summary`].
#[derive(Debug, Clone, PartialEq)]
pub struct RunMetrics {
    /// `|theta|` exceeded the fall angle.
    pub fell: bool,
    /// Time of the fall \[s\].
    pub fall_time: Option<f64>,
    /// Last entry into the 1 cm band around the target, if the run ended inside it \[s\].
    pub settling_time: Option<f64>,
    /// Largest excursion past the target \[m\].
    pub overshoot: f64,
    /// `|x - target|` at the end \[m\].
    pub final_position_error: f64,
    /// Largest `|theta|` \[rad\].
    pub max_abs_theta: f64,
    /// Largest `|tau|` [N·m].
    pub peak_abs_tau: f64,
    /// RMS torque [N·m].
    pub rms_tau: f64,
    /// `∫ tau² dt` [N²·m²·s].
    pub control_energy: f64,
    /// First time `|theta| < 0.05 rad` \[s\].
    pub time_to_upright: Option<f64>,
    /// Simulated time covered \[s\].
    pub duration: f64,
    /// Integrator steps.
    pub steps: u64,
}

impl From<&Summary> for RunMetrics {
    fn from(s: &Summary) -> Self {
        Self {
            fell: s.fell,
            fall_time: s.fall_time,
            settling_time: s.settling_time,
            overshoot: s.overshoot,
            final_position_error: s.final_position_error,
            max_abs_theta: s.max_abs_theta,
            peak_abs_tau: s.peak_abs_tau,
            rms_tau: s.rms_tau,
            control_energy: s.control_energy,
            time_to_upright: s.time_to_upright,
            duration: s.duration,
            steps: s.steps,
        }
    }
}

impl RunMetrics {
    /// Success: did not fall and settled (see [`SUCCESS_DEFINITION`]).
    #[must_use]
    pub fn success(&self) -> bool {
        !self.fell && self.settling_time.is_some()
    }

    /// The numeric metrics (every column of [`METRIC_COLUMNS`] but `fell`), `None` where absent.
    #[must_use]
    pub fn numeric(&self) -> [Option<f64>; 11] {
        [
            self.fall_time,
            self.settling_time,
            Some(self.overshoot),
            Some(self.final_position_error),
            Some(self.max_abs_theta),
            Some(self.peak_abs_tau),
            Some(self.rms_tau),
            Some(self.control_energy),
            self.time_to_upright,
            Some(self.duration),
            Some(self.steps as f64),
        ]
    }

    fn cells(&self) -> Vec<String> {
        let opt = |v: Option<f64>| v.map(super::exact).unwrap_or_default();
        let mut out = vec![self.fell.to_string()];
        out.extend(self.numeric()[..10].iter().map(|v| opt(*v)));
        out.push(self.steps.to_string());
        out
    }

    fn from_cells(cells: &[String]) -> Result<Self, String> {
        let num = |j: usize| -> Result<Option<f64>, String> {
            let c = cells[j].trim();
            if c.is_empty() {
                return Ok(None);
            }
            c.parse::<f64>().map(Some).map_err(|_| format!("{} `{c}` is not a number", METRIC_COLUMNS[j]))
        };
        let req = |j: usize| num(j)?.ok_or_else(|| format!("{} is empty", METRIC_COLUMNS[j]));
        let fell = match cells[0].trim() {
            "true" => true,
            "false" => false,
            other => return Err(format!("fell `{other}` is neither true nor false")),
        };
        Ok(Self {
            fell,
            fall_time: num(1)?,
            settling_time: num(2)?,
            overshoot: req(3)?,
            final_position_error: req(4)?,
            max_abs_theta: req(5)?,
            peak_abs_tau: req(6)?,
            rms_tau: req(7)?,
            control_energy: req(8)?,
            time_to_upright: num(9)?,
            duration: req(10)?,
            steps: cells[11]
                .trim()
                .parse()
                .map_err(|_| format!("steps `{}` is not an integer", cells[11]))?,
        })
    }
}

/// One row of `runs.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRow {
    /// Run index (its random stream).
    pub run: u64,
    /// The varied values, in the order of the `--vary` arguments, exactly as passed to `--set`.
    pub values: Vec<String>,
    /// The metrics, or why the run could not be done (invalid scenario, failed simulation).
    pub result: Result<RunMetrics, String>,
}

impl RunRow {
    /// See [`SUCCESS_DEFINITION`].
    #[must_use]
    pub fn success(&self) -> bool {
        self.result.as_ref().is_ok_and(RunMetrics::success)
    }
}

/// The header of `runs.csv` for the varied `keys`.
#[must_use]
pub fn csv_header(keys: &[String]) -> Vec<String> {
    let mut h = vec!["run".to_string()];
    h.extend(keys.iter().cloned());
    h.extend(METRIC_COLUMNS.iter().map(|c| (*c).to_string()));
    h.push("success".into());
    h.push("error".into());
    h
}

/// `runs.csv`: a header, then one line per row in the order given (numbers exact, empty cells
/// for absent values).
#[must_use]
pub fn runs_csv(keys: &[String], rows: &[RunRow]) -> String {
    let mut out = csv::line(&csv_header(keys));
    for r in rows {
        let mut cells = vec![r.run.to_string()];
        cells.extend(r.values.iter().cloned());
        match &r.result {
            Ok(m) => {
                cells.extend(m.cells());
                cells.push(m.success().to_string());
                cells.push(String::new());
            }
            Err(e) => {
                cells.extend(std::iter::repeat_n(String::new(), METRIC_COLUMNS.len()));
                cells.push("false".into());
                cells.push(one_line(e));
            }
        }
        out.push_str(&csv::line(&cells));
    }
    out
}

/// Reads `runs.csv` back: the varied keys and the rows. Errors give the line.
pub fn parse_runs_csv(text: &str) -> Result<(Vec<String>, Vec<RunRow>), String> {
    let records = csv::parse(text).map_err(|(l, e)| format!("line {l}: {e}"))?;
    let (header, body) = records.split_first().ok_or("the file is empty")?;
    let fixed = METRIC_COLUMNS.len() + 2;
    if header.len() < 1 + fixed || header[0] != "run" {
        return Err("line 1: not the header of a sweep's runs.csv".into());
    }
    let keys = header[1..header.len() - fixed].to_vec();
    if csv_header(&keys) != *header {
        return Err("line 1: not the header of a sweep's runs.csv".into());
    }
    let mut rows = Vec::with_capacity(body.len());
    for (j, rec) in body.iter().enumerate() {
        let line = j + 2;
        if rec.len() != header.len() {
            return Err(format!("line {line}: {} cells, the header has {}", rec.len(), header.len()));
        }
        let run = rec[0].parse().map_err(|_| format!("line {line}: run `{}` is not an index", rec[0]))?;
        let values = rec[1..=keys.len()].to_vec();
        let m = &rec[1 + keys.len()..1 + keys.len() + METRIC_COLUMNS.len()];
        let (success, error) = (&rec[rec.len() - 2], &rec[rec.len() - 1]);
        let result = if error.is_empty() {
            Ok(RunMetrics::from_cells(m).map_err(|e| format!("line {line}: {e}"))?)
        } else {
            Err(error.clone())
        };
        let row = RunRow { run, values, result };
        if success != &row.success().to_string() {
            return Err(format!("line {line}: success `{success}` disagrees with the metrics"));
        }
        rows.push(row);
    }
    Ok((keys, rows))
}
