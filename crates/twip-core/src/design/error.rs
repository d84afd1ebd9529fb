//! The error type of the design tools.

use core::fmt;

/// Why a design routine refused its input or could not produce a result.
///
/// Payloads name the offending argument (`"a"`, `"b"`, `"q"`, `"r"`, `"dt"`, `"poles"`) or the
/// algorithm that failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum DesignError {
    /// The argument contains NaN or an infinity.
    NonFinite(&'static str),
    /// The argument must be strictly positive.
    NonPositive(&'static str),
    /// The weight matrix is not symmetric.
    NotSymmetric(&'static str),
    /// The weight matrix has a negative eigenvalue.
    NotPositiveSemidefinite(&'static str),
    /// `(A, B)` is not controllable (pole placement needs every mode reachable).
    NotControllable,
    /// `(A, B)` is not stabilizable: an unstable or marginal mode is unreachable from the input.
    NotStabilizable,
    /// `(A, Q)` is not detectable: an unstable or marginal mode is invisible to the state weight.
    NotDetectable,
    /// The requested poles are not closed under complex conjugation.
    PolesNotConjugate,
    /// An iteration did not converge or broke down (singular matrix, non-stabilizing result);
    /// the payload names the algorithm.
    NoConvergence(&'static str),
}

impl fmt::Display for DesignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite(n) => write!(f, "`{n}` must contain only finite numbers"),
            Self::NonPositive(n) => write!(f, "`{n}` must be greater than 0"),
            Self::NotSymmetric(n) => write!(f, "`{n}` must be symmetric"),
            Self::NotPositiveSemidefinite(n) => write!(f, "`{n}` must be positive semidefinite"),
            Self::NotControllable => f.write_str("(A, B) is not controllable"),
            Self::NotStabilizable => f.write_str(
                "(A, B) is not stabilizable: an unstable or marginally stable mode cannot be reached by the input",
            ),
            Self::NotDetectable => f.write_str(
                "(A, Q) is not detectable: an unstable or marginally stable mode is not weighted by Q",
            ),
            Self::PolesNotConjugate => {
                f.write_str("the requested poles must come in complex-conjugate pairs")
            }
            Self::NoConvergence(what) => write!(f, "{what} did not converge"),
        }
    }
}

impl core::error::Error for DesignError {}
