//! From the lumped parameters to the physical ones, where the masses the user weighed make them
//! identifiable.
//!
//! The motion depends on `pi` and `r` alone: `pi1 = Mw + Mp + Jw/r²`, `pi2 = Mp l`,
//! `pi3 = Jp + Mp l²`, `pi4 = Mp g l`. Without a mass, no physical parameter follows (`pi4/pi2`
//! is `g`, a check, not information). With the total mass `M = Mw + Mp`: `Jw = r² (pi1 − M)`.
//! With the wheel mass `Mw` as well: `Mp = M − Mw`, `l = pi2/Mp`, `Jp = pi3 − Mp l²`. With the
//! wheel mass alone, the same follow if the wheels are taken to be uniform discs (`Jw = Mw r²/2`):
//! `Mp = pi1 − Mw − Jw/r²`; that assumption is stated in the result.

use serde::Serialize;
use twip_core::Pi;

/// The physical parameters and what could not be identified.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Physical {
    /// `Mw` \[kg\] (as weighed, or `None`).
    pub wheel_mass: Option<f64>,
    /// `Jw` [kg·m²].
    pub wheel_inertia: Option<f64>,
    /// `Mp` \[kg\].
    pub body_mass: Option<f64>,
    /// `Jp` [kg·m²].
    pub body_inertia: Option<f64>,
    /// `l` \[m\].
    pub com_distance: Option<f64>,
    /// `r` \[m\] (given).
    pub wheel_radius: f64,
    /// What was assumed, and what is not identifiable without which measurement.
    pub notes: Vec<String>,
}

impl Physical {
    /// Every parameter, when all of them were identified and are positive (`gravity` given: the
    /// identified `pi4/pi2` reproduces the identified `pi4`).
    #[must_use]
    pub fn to_params(&self, gravity: f64) -> Option<twip_core::Params<f64>> {
        let p = twip_core::Params {
            wheel_mass: self.wheel_mass?,
            wheel_inertia: self.wheel_inertia?,
            body_mass: self.body_mass?,
            body_inertia: self.body_inertia?,
            com_distance: self.com_distance?,
            wheel_radius: self.wheel_radius,
            gravity,
        };
        p.validate().is_ok().then_some(p)
    }
}

/// The physical parameters implied by `pi` on wheels of radius `r`, given the weighed total
/// mass and/or wheel mass.
///
/// ```
/// use twip_core::Params;
/// use twip_ident::physical::physical;
/// let p = Params::<f64>::paper();
/// let ph = physical(&p.pi(), p.wheel_radius, Some(p.wheel_mass + p.body_mass), Some(p.wheel_mass));
/// assert!((ph.com_distance.unwrap() - 0.15).abs() < 1e-12);
/// assert!((ph.body_inertia.unwrap() - 1.34e-2).abs() < 1e-12);
/// assert!((ph.wheel_inertia.unwrap() - 3.42e-5).abs() < 1e-12);
/// ```
#[must_use]
pub fn physical(pi: &Pi<f64>, r: f64, total_mass: Option<f64>, wheel_mass: Option<f64>) -> Physical {
    let [p1, p2, p3, _] = pi.0;
    let mut out = Physical { wheel_radius: r, wheel_mass, ..Physical::default() };
    let body = |out: &mut Physical, mp: f64| {
        let l = p2 / mp;
        out.body_mass = Some(mp);
        out.com_distance = Some(l);
        out.body_inertia = Some(p3 - mp * l * l);
    };
    match (total_mass, wheel_mass) {
        (Some(m), Some(mw)) => {
            out.wheel_inertia = Some(r * r * (p1 - m));
            body(&mut out, m - mw);
        }
        (Some(m), None) => {
            out.wheel_inertia = Some(r * r * (p1 - m));
            out.notes.push(
                "body_mass, com_distance and body_inertia need the wheel mass (--wheel-mass): pi2 = Mp l and pi3 = Jp + Mp l^2 do not separate Mp from l"
                    .into(),
            );
        }
        (None, Some(mw)) => {
            let jw = 0.5 * mw * r * r;
            out.wheel_inertia = Some(jw);
            body(&mut out, p1 - mw - jw / (r * r));
            out.notes.push(
                "no total mass given: the wheels are taken to be uniform discs (wheel_inertia = wheel_mass r^2 / 2); give --total-mass to identify wheel_inertia instead".into(),
            );
        }
        (None, None) => out.notes.push(
            "no physical parameter is identifiable from the motion alone (it depends on pi and r only): give --total-mass for wheel_inertia, and --wheel-mass too for body_mass, com_distance and body_inertia"
                .into(),
        ),
    }
    for (name, v) in [
        ("wheel_inertia", out.wheel_inertia),
        ("body_mass", out.body_mass),
        ("body_inertia", out.body_inertia),
        ("com_distance", out.com_distance),
    ] {
        if let Some(v) = v
            && !(v > 0.0)
        {
            out.notes.push(format!(
                "{name} comes out {v:.4e}, not positive: the weighed masses do not fit the identified pi (check them)"
            ));
        }
    }
    out
}
