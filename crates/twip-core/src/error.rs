//! Dependency-free error types of the core.

use core::fmt;

/// A physical parameter that failed validation; the payload names the field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ParamError {
    /// The field is NaN or infinite.
    NonFinite(&'static str),
    /// The field must be strictly positive.
    NonPositive(&'static str),
    /// The field must be zero or positive.
    Negative(&'static str),
}

impl ParamError {
    /// `Ok` when every named value is finite and strictly positive; otherwise the first failure.
    pub fn require_positive<T: crate::Real>(named: &[(&'static str, T)]) -> Result<(), Self> {
        for &(n, v) in named {
            if !v.is_finite() {
                return Err(Self::NonFinite(n));
            }
            if v <= T::zero() {
                return Err(Self::NonPositive(n));
            }
        }
        Ok(())
    }

    /// `Ok` when every named value is finite and zero or positive; otherwise the first failure.
    pub fn require_nonnegative<T: crate::Real>(named: &[(&'static str, T)]) -> Result<(), Self> {
        for &(n, v) in named {
            if !v.is_finite() {
                return Err(Self::NonFinite(n));
            }
            if v < T::zero() {
                return Err(Self::Negative(n));
            }
        }
        Ok(())
    }

    /// The name of the offending field.
    #[must_use]
    pub const fn field(&self) -> &'static str {
        match self {
            Self::NonFinite(f) | Self::NonPositive(f) | Self::Negative(f) => f,
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite(n) => write!(f, "`{n}` must be a finite number"),
            Self::NonPositive(n) => write!(f, "`{n}` must be greater than 0"),
            Self::Negative(n) => write!(f, "`{n}` must be 0 or greater"),
        }
    }
}

impl core::error::Error for ParamError {}
