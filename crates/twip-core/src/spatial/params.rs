//! The spatial robot's parameters: the planar [`Params`] plus the track width and the inertias
//! that only turning excites.

use crate::validate::Range;
use crate::{ParamError, Params, Real};

/// Parameters of the two-wheeled robot in the plane, SI units (docs/TURNING.md). `wheel_mass`
/// and `wheel_inertia` of [`planar`](Self::planar) are the total of both wheels (each has half).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialParams<T> {
    /// The planar parameters (masses, pitch inertias, centre of mass, wheel radius, gravity).
    pub planar: Params<T>,
    /// Distance between the wheels' contact points `d` \[m\].
    pub track_width: T,
    /// The body's moment of inertia about its forward axis through its centre of mass [kg·m²].
    pub body_roll_inertia: T,
    /// The body's moment of inertia about its up axis through its centre of mass [kg·m²].
    pub body_yaw_inertia: T,
    /// Both wheels' moment of inertia about a diameter, in total [kg·m²] (thin discs: half of
    /// `wheel_inertia`).
    pub wheel_diametral_inertia: T,
}

/// The names of the fields [`SpatialParams`] adds to [`crate::params::PARAM_NAMES`] (as in
/// scenario files), in declaration order.
pub const SPATIAL_PARAM_NAMES: [&str; 4] =
    ["track_width", "body_roll_inertia", "body_yaw_inertia", "wheel_diametral_inertia"];

impl<T: Real> SpatialParams<T> {
    /// The paper's robot with the spatial defaults of docs/TURNING.md: `d = 0.16 m`, roll
    /// inertia `1.34e-2 kg·m²` (as its pitch inertia), yaw inertia `2.0e-3 kg·m²`, wheels'
    /// diametral inertia `1.71e-5 kg·m²` (`Jw / 2`).
    #[must_use]
    pub fn paper() -> Self {
        Self::with_defaults(Params::paper(), [T::of(0.16), T::of(1.34e-2), T::of(2.0e-3), T::of(1.71e-5)])
    }

    /// `planar` with the four spatial values in the order of [`SPATIAL_PARAM_NAMES`].
    #[must_use]
    pub const fn with_defaults(planar: Params<T>, v: [T; 4]) -> Self {
        let [track_width, body_roll_inertia, body_yaw_inertia, wheel_diametral_inertia] = v;
        Self { planar, track_width, body_roll_inertia, body_yaw_inertia, wheel_diametral_inertia }
    }

    /// The four spatial values in the order of [`SPATIAL_PARAM_NAMES`].
    #[must_use]
    pub const fn spatial_array(&self) -> [T; 4] {
        [self.track_width, self.body_roll_inertia, self.body_yaw_inertia, self.wheel_diametral_inertia]
    }

    /// The field named `name`: one of [`crate::params::PARAM_NAMES`] or [`SPATIAL_PARAM_NAMES`].
    ///
    /// ```
    /// use twip_core::spatial::SpatialParams;
    /// let p = SpatialParams::<f64>::paper();
    /// assert_eq!(p.get("track_width"), Some(0.16));
    /// assert_eq!(p.get("com_distance"), Some(0.15));
    /// ```
    #[must_use]
    pub fn get(&self, name: &str) -> Option<T> {
        let own = SPATIAL_PARAM_NAMES.iter().position(|n| *n == name);
        match own {
            Some(j) => self.spatial_array().get(j).copied(),
            None => self.planar.get(name),
        }
    }

    /// Checks that every field is finite and strictly positive; the error names the first bad one.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.planar.validate()?;
        for (name, v) in SPATIAL_PARAM_NAMES.into_iter().zip(self.spatial_array()) {
            Range::POSITIVE.check(name, v)?;
        }
        Ok(())
    }

    /// The yaw row's lumped parameters ([`YawPi`]).
    #[must_use]
    pub fn yaw_pi(&self) -> YawPi<T> {
        let p = &self.planar;
        let (mw, jw, mp, l, r) = (p.wheel_mass, p.wheel_inertia, p.body_mass, p.com_distance, p.wheel_radius);
        let half = self.track_width * T::of(0.5);
        let a = (mw + jw / (r * r)) * half * half + self.wheel_diametral_inertia + self.body_yaw_inertia;
        let k = mp * l * l + self.body_roll_inertia - self.body_yaw_inertia;
        YawPi([a, k, mp * l])
    }

    /// Converts every field to another float type.
    #[must_use]
    pub fn cast<U: Real>(&self) -> SpatialParams<U> {
        SpatialParams::with_defaults(self.planar.cast(), self.spatial_array().map(|v| U::of(v.to_f64())))
    }
}

/// The yaw row's parameters, in which it is linear (its regressor's coefficients):
/// `[a, k, pi2]` with the yaw inertia `J(theta) = a + k sin²(theta)`.
///
/// - `a = (Mw + Jw / r²) (d/2)² + Jw_d + I_yaw`: the upright robot's yaw inertia (the wheels'
///   travel and spin, their diametral inertia, the body's own);
/// - `k = Mp l² + I_roll - I_yaw`: how much a tilt adds (the body's centre of mass leaves the
///   axis, the body's roll inertia replaces its yaw inertia);
/// - `pi2 = Mp l`, the planar `pi2` (the rolling constraints' term `pi2 sin(theta) x_dot psi_dot`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct YawPi<T>(pub [T; 3]);

impl<T: Real> YawPi<T> {
    /// The upright yaw inertia `a` [kg·m²].
    #[must_use]
    pub fn a(&self) -> T {
        self.0[0]
    }
    /// The tilt coefficient `k` [kg·m²].
    #[must_use]
    pub fn k(&self) -> T {
        self.0[1]
    }
    /// `pi2 = Mp l` [kg·m].
    #[must_use]
    pub fn pi2(&self) -> T {
        self.0[2]
    }
    /// The yaw inertia `J(theta) = a + k sin²(theta)` [kg·m²] for `sin(theta)`.
    #[must_use]
    pub fn inertia(&self, sin_theta: T) -> T {
        self.a() + self.k() * sin_theta * sin_theta
    }
}
