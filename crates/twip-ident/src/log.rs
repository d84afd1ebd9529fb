//! The experiment log: a CSV with a header, columns by name (`t`, `x`, `theta`, `tau` required;
//! `theta_dot`, `x_dot`, `tau_left`/`tau_right` optional), any order, extra columns ignored.
//!
//! twip's own `trajectory.csv` is a valid log, and so is what a robot's firmware streams.

use crate::error::LogError;

/// Lowest and highest sample rate accepted \[Hz\].
pub const RATE_RANGE: (f64, f64) = (50.0, 2000.0);
/// Shortest log accepted \[s\].
pub const MIN_DURATION: f64 = 5.0;
/// Fewest samples accepted.
pub const MIN_SAMPLES: usize = 500;
/// A tilt beyond this \[rad\] means the robot fell while the log was recorded.
pub const FALL_TILT: f64 = 0.7;
/// How far one sample interval may differ from the median (relative).
pub const RATE_JITTER: f64 = 0.05;

/// A validated log at a fixed rate.
#[derive(Clone, Debug, PartialEq)]
pub struct ExperimentLog {
    /// Sample times \[s\].
    pub t: Vec<f64>,
    /// Wheel travel \[m\].
    pub x: Vec<f64>,
    /// The body tilt as the robot estimates it \[rad\].
    pub theta: Vec<f64>,
    /// The total torque the controller commanded \[N·m\].
    pub tau: Vec<f64>,
    /// The gyro's tilt rate \[rad/s\], when logged.
    pub theta_dot: Option<Vec<f64>>,
    /// The wheel speed \[m/s\], when logged (not used by the estimator: a differenced encoder lags).
    pub x_dot: Option<Vec<f64>>,
    /// The sample period \[s\] (the median interval).
    pub period: f64,
}

impl ExperimentLog {
    /// Parses and validates CSV text.
    ///
    /// ```
    /// use twip_ident::ExperimentLog;
    /// let mut csv = String::from("t,theta,x,tau,other\n");
    /// for k in 0..1000 {
    ///     let t = k as f64 * 0.01;
    ///     csv += &format!("{t},{},{},{},7\n", 0.01 * t.sin(), 0.1 * t, 0.001 * (3.0 * t).cos());
    /// }
    /// let log = ExperimentLog::parse(&csv).unwrap();
    /// assert_eq!(log.len(), 1000);
    /// assert!((log.rate() - 100.0).abs() < 1e-6);
    /// assert!(ExperimentLog::parse("t,x,tau\n0,0,0\n").is_err()); // no theta
    /// ```
    pub fn parse(text: &str) -> Result<Self, LogError> {
        let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().ok_or(LogError::Empty)?;
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let find = |n: &str| names.iter().position(|c| *c == n);
        let found = || names.join(", ");
        let need = |n: &'static str| find(n).ok_or(LogError::MissingColumn { name: n, found: found() });
        let (it, ix, ith) = (need("t")?, need("x")?, need("theta")?);
        let tau_col = match (find("tau"), find("tau_left"), find("tau_right")) {
            (Some(i), _, _) => TauColumn::Total(i),
            (None, Some(l), Some(r)) => TauColumn::Pair(l, r),
            _ => return Err(LogError::MissingColumn { name: "tau", found: found() }),
        };
        let (ithd, ixd) = (find("theta_dot"), find("x_dot"));
        let mut cols = Columns::default();
        let mut fields = Vec::with_capacity(names.len());
        for (i, line) in lines {
            let line_no = i + 1;
            fields.clear();
            fields.extend(line.split(',').map(str::trim));
            if fields.len() != names.len() {
                return Err(LogError::RaggedRow { line: line_no, expected: names.len(), got: fields.len() });
            }
            let num = |j: usize| -> Result<f64, LogError> {
                fields[j].parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| LogError::BadValue {
                    line: line_no,
                    column: names[j].to_string(),
                    text: fields[j].to_string(),
                })
            };
            cols.t.push(num(it)?);
            cols.x.push(num(ix)?);
            cols.theta.push(num(ith)?);
            cols.tau.push(match tau_col {
                TauColumn::Total(j) => num(j)?,
                TauColumn::Pair(l, r) => num(l)? + num(r)?,
            });
            if let Some(j) = ithd {
                cols.theta_dot.push(num(j)?);
            }
            if let Some(j) = ixd {
                cols.x_dot.push(num(j)?);
            }
            cols.lines.push(line_no);
        }
        cols.has_theta_dot = ithd.is_some();
        cols.has_x_dot = ixd.is_some();
        cols.into_log()
    }

    /// A log from columns already in memory (line numbers in errors count the header as line 1).
    pub fn from_columns(
        t: Vec<f64>,
        x: Vec<f64>,
        theta: Vec<f64>,
        tau: Vec<f64>,
        theta_dot: Option<Vec<f64>>,
    ) -> Result<Self, LogError> {
        let n = t.len();
        for (name, v) in [("x", &x), ("theta", &theta), ("tau", &tau)]
            .into_iter()
            .chain(theta_dot.as_ref().map(|v| ("theta_dot", v)))
        {
            if v.len() != n {
                let line = 2 + v.len().min(n);
                return Err(LogError::BadValue { line, column: name.to_string(), text: "(missing)".into() });
            }
        }
        let cols = Columns {
            lines: (2..n + 2).collect(),
            t,
            x,
            theta,
            tau,
            has_theta_dot: theta_dot.is_some(),
            theta_dot: theta_dot.unwrap_or_default(),
            has_x_dot: false,
            x_dot: Vec::new(),
        };
        for (k, v) in cols.t.iter().zip(&cols.x).zip(&cols.theta).zip(&cols.tau).enumerate() {
            let (((t, x), th), tau) = v;
            for (name, val) in [("t", t), ("x", x), ("theta", th), ("tau", tau)] {
                if !val.is_finite() {
                    return Err(LogError::BadValue {
                        line: k + 2,
                        column: name.into(),
                        text: val.to_string(),
                    });
                }
            }
        }
        cols.into_log()
    }

    /// Number of samples.
    #[must_use]
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// `true` when there is no sample (never, for a validated log).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Samples per second.
    #[must_use]
    pub fn rate(&self) -> f64 {
        1.0 / self.period
    }

    /// From the first to the last sample \[s\].
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.t.last().copied().unwrap_or(0.0) - self.t.first().copied().unwrap_or(0.0)
    }
}

enum TauColumn {
    Total(usize),
    Pair(usize, usize),
}

#[derive(Default)]
struct Columns {
    lines: Vec<usize>,
    t: Vec<f64>,
    x: Vec<f64>,
    theta: Vec<f64>,
    tau: Vec<f64>,
    theta_dot: Vec<f64>,
    x_dot: Vec<f64>,
    has_theta_dot: bool,
    has_x_dot: bool,
}

impl Columns {
    fn into_log(self) -> Result<ExperimentLog, LogError> {
        let n = self.t.len();
        let line = |k: usize| self.lines.get(k).copied().unwrap_or(k + 2);
        for k in 1..n {
            if !(self.t[k] > self.t[k - 1]) {
                return Err(LogError::TimeNotIncreasing {
                    line: line(k),
                    t: self.t[k],
                    previous: self.t[k - 1],
                });
            }
        }
        let duration = if n > 0 { self.t[n - 1] - self.t[0] } else { 0.0 };
        if n < MIN_SAMPLES || duration < MIN_DURATION {
            return Err(LogError::TooShort {
                duration,
                samples: n,
                min_duration: MIN_DURATION,
                min_samples: MIN_SAMPLES,
            });
        }
        let mut dts: Vec<f64> = self.t.windows(2).map(|w| w[1] - w[0]).collect();
        dts.sort_by(f64::total_cmp);
        let period = dts[dts.len() / 2];
        let rate = 1.0 / period;
        if !(RATE_RANGE.0 * (1.0 - 1e-9)..=RATE_RANGE.1 * (1.0 + 1e-9)).contains(&rate) {
            return Err(LogError::RateOutOfRange { rate });
        }
        for k in 1..n {
            let dt = self.t[k] - self.t[k - 1];
            if (dt - period).abs() > RATE_JITTER * period {
                return Err(LogError::IrregularRate { line: line(k), dt, period });
            }
        }
        if let Some(k) = self.theta.iter().position(|th| th.abs() > FALL_TILT) {
            return Err(LogError::Fell {
                line: line(k),
                t: self.t[k],
                theta: self.theta[k],
                limit: FALL_TILT,
            });
        }
        Ok(ExperimentLog {
            theta_dot: self.has_theta_dot.then_some(self.theta_dot),
            x_dot: self.has_x_dot.then_some(self.x_dot),
            t: self.t,
            x: self.x,
            theta: self.theta,
            tau: self.tau,
            period,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn csv(rows: usize, dt: f64, theta: impl Fn(f64) -> f64) -> String {
        let mut s = String::from("t,x,theta,tau\n");
        for k in 0..rows {
            let t = k as f64 * dt;
            s += &format!("{t},{},{},{}\n", 0.1 * t, theta(t), 0.01 * t.sin());
        }
        s
    }

    #[test]
    fn errors_name_the_line_and_what_is_allowed() {
        let e = ExperimentLog::parse("t,x,theta\n0,0,0\n").unwrap_err();
        assert!(e.to_string().contains("no column `tau`"), "{e}");
        let e = ExperimentLog::parse("t,x,theta,tau\n0,0,0,0\n0.01,0,nan,0\n").unwrap_err();
        assert_eq!(e, LogError::BadValue { line: 3, column: "theta".into(), text: "nan".into() });
        let e = ExperimentLog::parse("t,x,theta,tau\n0,0,0,0\n0.01,0,0\n").unwrap_err();
        assert_eq!(e, LogError::RaggedRow { line: 3, expected: 4, got: 3 });
        let e = ExperimentLog::parse(&csv(100, 0.01, |_| 0.0)).unwrap_err();
        assert!(matches!(e, LogError::TooShort { samples: 100, .. }), "{e}");
        let e = ExperimentLog::parse(&csv(2000, 0.1, |_| 0.0)).unwrap_err();
        assert!(matches!(e, LogError::RateOutOfRange { .. }), "{e}");
        let e = ExperimentLog::parse(&csv(2000, 0.005, |t| if t > 6.0 { 0.9 } else { 0.0 })).unwrap_err();
        assert!(matches!(e, LogError::Fell { line: 1203, .. }), "{e}");
        let mut s = csv(2000, 0.005, |_| 0.0);
        s = s.replacen("\n0.01,", "\n0.0101,", 1).replacen("\n0.015,", "\n0.0099,", 1);
        assert!(matches!(ExperimentLog::parse(&s).unwrap_err(), LogError::TimeNotIncreasing { line: 5, .. }));
    }

    #[test]
    fn torque_pair_sums_and_optional_columns_are_kept() {
        let mut s = String::from("theta_dot,t,x,theta,tau_left,tau_right\n");
        for k in 0..1200 {
            let t = k as f64 * 0.005;
            s += &format!("0.5,{t},0,0.01,0.25,0.5\n");
        }
        let log = ExperimentLog::parse(&s).unwrap();
        assert!(log.tau.iter().all(|v| (*v - 0.75).abs() < 1e-15));
        assert_eq!(log.theta_dot.as_ref().map(Vec::len), Some(1200));
        assert!(log.x_dot.is_none());
    }
}
