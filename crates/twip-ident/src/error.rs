//! What can go wrong: a log twip cannot use, or a fit that failed.

use thiserror::Error;

/// A log that cannot be identified from; every variant says where and what is allowed.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum LogError {
    /// The file has no header line.
    #[error("the log is empty: expected a header line naming the columns (t, x, theta, tau)")]
    Empty,
    /// A required column is missing.
    #[error(
        "line 1: no column `{name}` (required: t, x, theta, tau — or tau_left and tau_right; found: {found})"
    )]
    MissingColumn {
        /// The missing column.
        name: &'static str,
        /// The header's columns.
        found: String,
    },
    /// A row with the wrong number of fields.
    #[error("line {line}: {got} fields, the header has {expected}")]
    RaggedRow {
        /// 1-based line number.
        line: usize,
        /// Fields in the header.
        expected: usize,
        /// Fields on this line.
        got: usize,
    },
    /// A field that is not a finite number.
    #[error("line {line}, column `{column}`: `{text}` is not a finite number")]
    BadValue {
        /// 1-based line number.
        line: usize,
        /// The column's name.
        column: String,
        /// The field as written.
        text: String,
    },
    /// Time does not increase.
    #[error("line {line}: time {t} s does not increase (the line before has {previous} s)")]
    TimeNotIncreasing {
        /// 1-based line number.
        line: usize,
        /// The time on this line.
        t: f64,
        /// The time on the line before.
        previous: f64,
    },
    /// The samples are not at a fixed rate.
    #[error(
        "line {line}: the sample interval {dt} s differs from the log's {period} s by more than 5 % (a fixed rate is required)"
    )]
    IrregularRate {
        /// 1-based line number.
        line: usize,
        /// This interval.
        dt: f64,
        /// The median interval.
        period: f64,
    },
    /// The rate is outside what the estimator supports.
    #[error("the sample rate is {rate:.4} Hz; allowed: 50 to 2000 Hz")]
    RateOutOfRange {
        /// Samples per second.
        rate: f64,
    },
    /// Too few samples or too short a duration.
    #[error(
        "the log is too short: {duration:.3} s in {samples} samples; at least {min_duration} s and {min_samples} samples are needed"
    )]
    TooShort {
        /// Its duration.
        duration: f64,
        /// Its number of samples.
        samples: usize,
        /// Minimum duration.
        min_duration: f64,
        /// Minimum number of samples.
        min_samples: usize,
    },
    /// The robot fell (or was never balanced) during the log.
    #[error(
        "line {line}: |theta| = {theta:.3} rad at t = {t} s exceeds {limit} rad: the robot fell; a log must be recorded while the robot balances"
    )]
    Fell {
        /// 1-based line number.
        line: usize,
        /// The time.
        t: f64,
        /// The tilt.
        theta: f64,
        /// The largest tilt accepted.
        limit: f64,
    },
}

/// Why an identification failed.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum IdentError {
    /// The log is unusable.
    #[error(transparent)]
    Log(#[from] LogError),
    /// A setting is out of range.
    #[error("`{name}` must be {allowed} (got {value})")]
    BadOption {
        /// The option.
        name: &'static str,
        /// What is allowed.
        allowed: &'static str,
        /// The value given.
        value: f64,
    },
    /// A signal does not move enough for the parameters to be told apart.
    #[error("too little excitation: {0}")]
    TooLittleExcitation(String),
    /// The estimate is not a physical robot or the fit diverged.
    #[error("the fit failed: {0}")]
    FitFailed(String),
}
