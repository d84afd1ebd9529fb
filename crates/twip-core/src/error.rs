//! Dependency-free error types of the core.

use crate::validate::Range;
use core::fmt;

/// A parameter or setting that failed validation; every variant names the field.
///
/// Produced by the range checks of [`crate::validate`]: `Params::validate`, the controllers'
/// `*Config::validate` and their `try_new`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum ParamError {
    /// The field is NaN or infinite.
    NonFinite(&'static str),
    /// The field is finite but outside its allowed range.
    OutOfRange {
        /// The offending field.
        field: &'static str,
        /// The values it may take.
        range: Range,
    },
}

impl ParamError {
    /// The name of the offending field.
    #[must_use]
    pub const fn field(&self) -> &'static str {
        match self {
            Self::NonFinite(f) | Self::OutOfRange { field: f, .. } => f,
        }
    }

    /// The range the field must lie in ([`Range::FINITE`] for a non-finite value, which every
    /// range excludes).
    #[must_use]
    pub const fn range(&self) -> Range {
        match self {
            Self::NonFinite(_) => Range::FINITE,
            Self::OutOfRange { range, .. } => *range,
        }
    }
}

/// "`` `field` must be `` *range*", e.g. `` `kp` must be greater than 0 ``,
/// `` `theta_max` must be in (0, pi/2) ``, `` `k` must be a finite number ``.
impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite(n) => write!(f, "`{n}` must be a finite number"),
            Self::OutOfRange { field, range } => write!(f, "`{field}` must be {range}"),
        }
    }
}

impl core::error::Error for ParamError {}
