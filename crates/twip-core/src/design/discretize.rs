//! Zero-order-hold discretization.

use nalgebra::SMatrix;

use super::expm::expm;
use super::la::{arr, check_finite, mat, varr, vector};
use super::{DesignError, Mat4, Vec4};

/// The exact sampled-data model `s[k+1] = a s[k] + b tau[k]` of `s_dot = A s + B tau` when `tau`
/// is held constant over each period `dt` (zero-order hold).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Discretization {
    /// `Ad = exp(A dt)` (row-major, state order `[x, theta, x_dot, theta_dot]`).
    pub a: Mat4,
    /// `Bd = ∫₀^dt exp(A t) dt B` (response to one period of constant torque [N·m]).
    pub b: Vec4,
    /// The sample period \[s\].
    pub dt: f64,
}

/// Zero-order-hold discretization of `(a, b)` with period `dt` \[s\]:
/// `exp([[A, B], [0, 0]] dt) = [[Ad, Bd], [0, 1]]` (Van Loan 1978), the exponential computed by
/// scaling and squaring with a Padé approximant (Higham 2005).
///
/// # Errors
/// [`DesignError::NonFinite`] for non-finite `a`, `b` or `dt`, [`DesignError::NonPositive`] for
/// `dt <= 0`, [`DesignError::NoConvergence`] if the exponential overflows.
pub fn zoh(a: &Mat4, b: &Vec4, dt: f64) -> Result<Discretization, DesignError> {
    let (am, bm) = (mat(a), vector(b));
    check_finite(&am, "a")?;
    check_finite(&bm, "b")?;
    if !dt.is_finite() {
        return Err(DesignError::NonFinite("dt"));
    }
    if dt <= 0.0 {
        return Err(DesignError::NonPositive("dt"));
    }
    let mut m = SMatrix::<f64, 5, 5>::zeros();
    m.fixed_view_mut::<4, 4>(0, 0).copy_from(&(am * dt));
    m.fixed_view_mut::<4, 1>(0, 4).copy_from(&(bm * dt));
    let e = expm(&m).ok_or(DesignError::NoConvergence("matrix exponential"))?;
    Ok(Discretization {
        a: arr(&e.fixed_view::<4, 4>(0, 0).into_owned()),
        b: varr(&e.fixed_view::<4, 1>(0, 4).into_owned()),
        dt,
    })
}
