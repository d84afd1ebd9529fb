//! Range checks for settings: one description of an allowed interval ([`Range`]), one named
//! setting with its range ([`Field`]), one check that names the field in its error.
//!
//! Every validated configuration of the core (`Params`, the controllers' `*Config`) checks its
//! fields with these, and each controller module exposes its fields' ranges as `Field` constants
//! (e.g. [`crate::control::pid::fields::KP`]) so that an application can check a value, or say
//! what is allowed, before it builds a configuration.
//!
//! ```
//! use twip_core::validate::{Field, Range};
//! use twip_core::ParamError;
//!
//! const THETA_MAX: Field = Field::new("theta_max", Range::TILT);
//! assert_eq!(THETA_MAX.check(0.4_f32), Ok(0.4));
//! let e = THETA_MAX.check(2.0_f64).unwrap_err();
//! assert_eq!(e, ParamError::OutOfRange { field: "theta_max", range: Range::TILT });
//! assert_eq!(e.to_string(), "`theta_max` must be in (0, pi/2)");
//! assert_eq!(Range::TILT.to_string(), "in (0, pi/2)");
//! assert_eq!(Range::POSITIVE.check("kp", f64::NAN), Err(ParamError::NonFinite("kp")));
//! ```

use crate::{ParamError, Real};
use core::fmt;

/// One end of a [`Range`]: a value, whether the value itself is allowed, and how messages name it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limit {
    /// The limit.
    pub value: f64,
    /// `true` if `value` itself is allowed (a closed end), `false` for an open end.
    pub inclusive: bool,
    /// How messages write the limit (`"pi/2"`); `None` writes the number.
    pub name: Option<&'static str>,
}

impl Limit {
    /// A closed end: `value` itself is allowed.
    #[must_use]
    pub const fn inclusive(value: f64) -> Self {
        Self { value, inclusive: true, name: None }
    }

    /// An open end: values up to but not including `value`.
    #[must_use]
    pub const fn exclusive(value: f64) -> Self {
        Self { value, inclusive: false, name: None }
    }

    /// The same limit, written as `name` in messages.
    #[must_use]
    pub const fn named(self, name: &'static str) -> Self {
        Self { name: Some(name), ..self }
    }
}

impl fmt::Display for Limit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.name {
            Some(n) => f.write_str(n),
            None => write!(f, "{}", self.value),
        }
    }
}

/// An interval of finite numbers, each end open, closed or absent. NaN and infinities are never
/// in a range.
///
/// Comparisons are made in the checked value's own float type, against the limit rounded to it
/// (so an `f32` `θ_max` is compared with `π/2` rounded to `f32`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// The lower end; `None` for no lower limit.
    pub lo: Option<Limit>,
    /// The upper end; `None` for no upper limit.
    pub hi: Option<Limit>,
}

impl Range {
    /// Any finite number.
    pub const FINITE: Self = Self { lo: None, hi: None };
    /// Greater than 0.
    pub const POSITIVE: Self = Self::greater_than(0.0);
    /// 0 or greater.
    pub const NONNEGATIVE: Self = Self::at_least(0.0);
    /// A tilt limit: in (0, π/2) \[rad\] (a lean short of lying flat).
    pub const TILT: Self = Self {
        lo: Some(Limit::exclusive(0.0)),
        hi: Some(Limit::exclusive(core::f64::consts::FRAC_PI_2).named("pi/2")),
    };

    /// `(lo, hi)`: both ends open.
    #[must_use]
    pub const fn open(lo: f64, hi: f64) -> Self {
        Self { lo: Some(Limit::exclusive(lo)), hi: Some(Limit::exclusive(hi)) }
    }

    /// `[lo, hi]`: both ends closed.
    #[must_use]
    pub const fn closed(lo: f64, hi: f64) -> Self {
        Self { lo: Some(Limit::inclusive(lo)), hi: Some(Limit::inclusive(hi)) }
    }

    /// Greater than `lo`.
    #[must_use]
    pub const fn greater_than(lo: f64) -> Self {
        Self { lo: Some(Limit::exclusive(lo)), hi: None }
    }

    /// `lo` or greater.
    #[must_use]
    pub const fn at_least(lo: f64) -> Self {
        Self { lo: Some(Limit::inclusive(lo)), hi: None }
    }

    /// Whether `v` is finite and inside the range.
    #[must_use]
    pub fn contains<T: Real>(&self, v: T) -> bool {
        let above = |l: &Limit| if l.inclusive { v >= T::of(l.value) } else { v > T::of(l.value) };
        let below = |l: &Limit| if l.inclusive { v <= T::of(l.value) } else { v < T::of(l.value) };
        v.is_finite() && self.lo.as_ref().is_none_or(above) && self.hi.as_ref().is_none_or(below)
    }

    /// `Ok(v)` if `v` is in the range; otherwise [`ParamError::NonFinite`] (NaN, ±∞) or
    /// [`ParamError::OutOfRange`], naming `field`.
    pub fn check<T: Real>(&self, field: &'static str, v: T) -> Result<T, ParamError> {
        if !v.is_finite() {
            Err(ParamError::NonFinite(field))
        } else if self.contains(v) {
            Ok(v)
        } else {
            Err(ParamError::OutOfRange { field, range: *self })
        }
    }
}

/// The allowed values as a phrase that completes "must be ...": `greater than 0`, `0 or greater`,
/// `in (0, pi/2)`, `a finite number`.
impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.lo, &self.hi) {
            (None, None) => f.write_str("a finite number"),
            (Some(lo), None) if lo.inclusive => write!(f, "{lo} or greater"),
            (Some(lo), None) => write!(f, "greater than {lo}"),
            (None, Some(hi)) if hi.inclusive => write!(f, "{hi} or less"),
            (None, Some(hi)) => write!(f, "less than {hi}"),
            (Some(lo), Some(hi)) => {
                let open = if lo.inclusive { '[' } else { '(' };
                let close = if hi.inclusive { ']' } else { ')' };
                write!(f, "in {open}{lo}, {hi}{close}")
            }
        }
    }
}

/// A named setting and its allowed [`Range`]; the name is the one errors and scenario files use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Field {
    /// The setting's name (`"theta_max"`).
    pub name: &'static str,
    /// Its allowed values.
    pub range: Range,
}

impl Field {
    /// The setting `name` with allowed values `range`.
    #[must_use]
    pub const fn new(name: &'static str, range: Range) -> Self {
        Self { name, range }
    }

    /// `Ok(v)` if `v` is allowed; otherwise the error naming this field ([`Range::check`]).
    pub fn check<T: Real>(&self, v: T) -> Result<T, ParamError> {
        self.range.check(self.name, v)
    }

    /// `Ok` if every entry of `values` is allowed; otherwise the error for the first that is not.
    pub fn check_all<T: Real>(&self, values: &[T]) -> Result<(), ParamError> {
        values.iter().try_for_each(|&v| self.check(v).map(|_| ()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_their_ends() {
        assert!(Range::POSITIVE.contains(1e-300) && !Range::POSITIVE.contains(0.0));
        assert!(Range::NONNEGATIVE.contains(0.0) && !Range::NONNEGATIVE.contains(-0.1));
        assert!(Range::NONNEGATIVE.contains(-0.0_f32));
        assert!(!Range::FINITE.contains(f64::INFINITY) && Range::FINITE.contains(-1e300));
        assert!(Range::closed(0.0, 1.0).contains(1.0) && !Range::open(0.0, 1.0).contains(1.0));
        // π/2 rounded to f32 is above π/2: the f32 limit itself is still excluded.
        assert!(!Range::TILT.contains(core::f32::consts::FRAC_PI_2));
        assert!(!Range::TILT.contains(core::f64::consts::FRAC_PI_2));
        assert!(Range::TILT.contains(1.5_f32) && Range::TILT.contains(1e-30_f64));
        assert_eq!(Range::TILT.check("theta_m", f32::NAN), Err(ParamError::NonFinite("theta_m")));
    }

    #[test]
    fn messages_complete_must_be() {
        extern crate std;
        use std::string::ToString;
        assert_eq!(Range::POSITIVE.to_string(), "greater than 0");
        assert_eq!(Range::NONNEGATIVE.to_string(), "0 or greater");
        assert_eq!(Range::FINITE.to_string(), "a finite number");
        assert_eq!(Range::closed(0.5, 2.0).to_string(), "in [0.5, 2]");
        let r = Range { lo: None, hi: Some(Limit::exclusive(3.0).named("pi")) };
        assert_eq!(r.to_string(), "less than pi");
        let r = Range { lo: Some(Limit::inclusive(0.3).named("rho0")), hi: None };
        assert_eq!(
            Field::new("rho_max", r).check(0.2).unwrap_err().to_string(),
            "`rho_max` must be rho0 or greater"
        );
        assert_eq!(
            Field::new("k", Range::FINITE).check_all(&[1.0, f64::NAN]),
            Err(ParamError::NonFinite("k"))
        );
    }
}
