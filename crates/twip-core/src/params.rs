//! Physical parameters of the robot and the lumped parameter vector `pi`.

use crate::validate::Range;
use crate::{ParamError, Real};

/// Physical parameters of a two-wheeled inverted pendulum (paper appendix), SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params<T> {
    /// Mass of the wheels `Mw` \[kg\].
    pub wheel_mass: T,
    /// Moment of inertia of the wheels about the axle `Jw` [kg·m²].
    pub wheel_inertia: T,
    /// Mass of the body (pole) `Mp` \[kg\].
    pub body_mass: T,
    /// Moment of inertia of the body about its centre of mass `Jp` [kg·m²].
    pub body_inertia: T,
    /// Distance from the axle to the body's centre of mass `l` \[m\].
    pub com_distance: T,
    /// Wheel radius `r` \[m\].
    pub wheel_radius: T,
    /// Gravitational acceleration `g` [m/s²].
    pub gravity: T,
}

/// The field names of [`Params`], in declaration order (as used in scenario files).
pub const PARAM_NAMES: [&str; 7] =
    ["wheel_mass", "wheel_inertia", "body_mass", "body_inertia", "com_distance", "wheel_radius", "gravity"];

impl<T: Real> Params<T> {
    /// The paper's robot (appendix): `Mw = 0.076 kg, Jw = 3.42e-5 kg·m², Mp = 0.6 kg,
    /// Jp = 1.34e-2 kg·m², g = 9.81 m/s², r = 0.03 m, l = 0.15 m`.
    #[must_use]
    pub fn paper() -> Self {
        Self {
            wheel_mass: T::of(0.076),
            wheel_inertia: T::of(3.42e-5),
            body_mass: T::of(0.6),
            body_inertia: T::of(1.34e-2),
            com_distance: T::of(0.15),
            wheel_radius: T::of(0.03),
            gravity: T::of(9.81),
        }
    }

    /// The values as an array in the order of [`PARAM_NAMES`].
    #[must_use]
    pub const fn to_array(&self) -> [T; 7] {
        [
            self.wheel_mass,
            self.wheel_inertia,
            self.body_mass,
            self.body_inertia,
            self.com_distance,
            self.wheel_radius,
            self.gravity,
        ]
    }

    /// The parameters from an array in the order of [`PARAM_NAMES`] (the inverse of
    /// [`to_array`](Self::to_array)).
    #[must_use]
    pub const fn from_array(v: [T; 7]) -> Self {
        let [wheel_mass, wheel_inertia, body_mass, body_inertia, com_distance, wheel_radius, gravity] = v;
        Self { wheel_mass, wheel_inertia, body_mass, body_inertia, com_distance, wheel_radius, gravity }
    }

    /// The field named `name` (one of [`PARAM_NAMES`]).
    ///
    /// ```
    /// use twip_core::Params;
    /// assert_eq!(Params::<f64>::paper().get("com_distance"), Some(0.15));
    /// assert_eq!(Params::<f64>::paper().get("mass"), None);
    /// ```
    #[must_use]
    pub fn get(&self, name: &str) -> Option<T> {
        let v = self.to_array();
        PARAM_NAMES.iter().position(|n| *n == name).and_then(|j| v.get(j).copied())
    }

    /// Sets the field named `name` (one of [`PARAM_NAMES`]); `false` if there is no such field.
    pub fn set(&mut self, name: &str, value: T) -> bool {
        let mut v = self.to_array();
        match PARAM_NAMES.iter().position(|n| *n == name).and_then(|j| v.get_mut(j)) {
            Some(slot) => {
                *slot = value;
                *self = Self::from_array(v);
                true
            }
            None => false,
        }
    }

    /// Checks that every field is finite and strictly positive ([`Range::POSITIVE`]); the error
    /// names the first bad field.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, v) in PARAM_NAMES.into_iter().zip(self.to_array()) {
            Range::POSITIVE.check(name, v)?;
        }
        Ok(())
    }

    /// The lumped parameters `pi = [pi1, pi2, pi3, pi4]` of docs/CONVENTIONS.md.
    #[must_use]
    pub fn pi(&self) -> Pi<T> {
        let (mw, jw, mp, jp, l, r, g) = (
            self.wheel_mass,
            self.wheel_inertia,
            self.body_mass,
            self.body_inertia,
            self.com_distance,
            self.wheel_radius,
            self.gravity,
        );
        Pi([mw + mp + jw / (r * r), mp * l, jp + mp * l * l, mp * g * l])
    }

    /// Converts every field to another float type.
    #[must_use]
    pub fn cast<U: Real>(&self) -> Params<U> {
        let c = |v: T| U::of(v.to_f64());
        Params {
            wheel_mass: c(self.wheel_mass),
            wheel_inertia: c(self.wheel_inertia),
            body_mass: c(self.body_mass),
            body_inertia: c(self.body_inertia),
            com_distance: c(self.com_distance),
            wheel_radius: c(self.wheel_radius),
            gravity: c(self.gravity),
        }
    }
}

/// Lumped parameter vector `pi`:
/// `pi1 = Mw + Mp + Jw/r²` \[kg\], `pi2 = Mp l` [kg·m], `pi3 = Jp + Mp l²` [kg·m²], `pi4 = Mp g l` [N·m].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pi<T>(pub [T; 4]);

impl<T: Real> Pi<T> {
    /// `pi1 = Mw + Mp + Jw/r²` \[kg\].
    #[must_use]
    pub const fn pi1(&self) -> T {
        self.0[0]
    }
    /// `pi2 = Mp l` [kg·m].
    #[must_use]
    pub const fn pi2(&self) -> T {
        self.0[1]
    }
    /// `pi3 = Jp + Mp l²` [kg·m²].
    #[must_use]
    pub const fn pi3(&self) -> T {
        self.0[2]
    }
    /// `pi4 = Mp g l` [N·m].
    #[must_use]
    pub const fn pi4(&self) -> T {
        self.0[3]
    }

    /// `true` when `pi` can belong to a robot: every entry finite and > 0 and
    /// `pi1 pi3 > pi2²` (the mass matrix positive definite at every tilt).
    #[must_use]
    pub fn is_physical(&self) -> bool {
        let [p1, p2, p3, _] = self.0;
        self.0.iter().all(|v| v.is_finite() && *v > T::zero()) && p1 * p3 > p2 * p2
    }

    /// A robot with exactly these lumped parameters on wheels of radius `wheel_radius` (`None`
    /// when `pi` is not [physical](Self::is_physical) or the radius is not finite and > 0).
    ///
    /// The plant's motion depends on `pi` and `r` alone, so every robot with the same `pi` and
    /// `r` moves alike; this one is the representative the identification and its re-simulation
    /// use: `g = pi4 / pi2`, `l = c pi3 / pi2` with `c = (1 + pi2² / (pi1 pi3)) / 2` (so that
    /// `Jp = (1 - c) pi3 > 0` and `Mp = pi2 / l < pi1`), and the rest of `pi1` split evenly
    /// between wheel mass and `Jw / r²`.
    ///
    /// ```
    /// use twip_core::Params;
    /// let pi = Params::<f64>::paper().pi();
    /// let same = pi.equivalent_params(0.03).unwrap().pi();
    /// for (a, b) in pi.0.iter().zip(same.0) {
    ///     assert!((a - b).abs() <= 1e-15 * a.abs());
    /// }
    /// ```
    #[must_use]
    pub fn equivalent_params(&self, wheel_radius: T) -> Option<Params<T>> {
        if !(self.is_physical() && wheel_radius.is_finite() && wheel_radius > T::zero()) {
            return None;
        }
        let [p1, p2, p3, p4] = self.0;
        let half = T::of(0.5);
        let c = half * (T::one() + p2 * p2 / (p1 * p3));
        let l = c * p3 / p2;
        let mp = p2 / l;
        let rest = p1 - mp;
        let p = Params {
            wheel_mass: half * rest,
            wheel_inertia: half * rest * wheel_radius * wheel_radius,
            body_mass: mp,
            body_inertia: p3 - mp * l * l,
            com_distance: l,
            wheel_radius,
            gravity: p4 / p2,
        };
        p.validate().is_ok().then_some(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_pi_values() {
        // Hand computation from the appendix values.
        let pi = Params::<f64>::paper().pi();
        assert!((pi.pi1() - (0.076 + 0.6 + 3.42e-5 / 9e-4)).abs() < 1e-15);
        assert!((pi.pi2() - 0.09).abs() < 1e-15);
        assert!((pi.pi3() - (1.34e-2 + 0.6 * 0.0225)).abs() < 1e-15);
        assert!((pi.pi4() - 0.6 * 9.81 * 0.15).abs() < 1e-15);
    }

    #[test]
    fn validation_names_the_field() {
        let mut p = Params::<f64>::paper();
        p.body_mass = -1.0;
        let positive = |field| Err(ParamError::OutOfRange { field, range: Range::POSITIVE });
        assert_eq!(p.validate(), positive("body_mass"));
        p.body_mass = 0.6;
        p.com_distance = f64::NAN;
        assert_eq!(p.validate(), Err(ParamError::NonFinite("com_distance")));
        p.com_distance = 0.15;
        p.gravity = 0.0;
        assert_eq!(p.validate(), positive("gravity"));
        p.gravity = f64::INFINITY;
        assert_eq!(p.validate().unwrap_err().field(), "gravity");
        assert!(Params::<f32>::paper().validate().is_ok());
    }
}
