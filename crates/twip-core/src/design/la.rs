//! Small fixed-size helpers shared by the design routines: conversions between the public
//! row-major arrays and nalgebra matrices, norms, and `no_std` float functions.

use nalgebra::{Const, DimMin, Matrix4, SMatrix, Vector4};

use super::{DesignError, Mat4, Vec4};

pub(crate) type M4 = Matrix4<f64>;
pub(crate) type V4 = Vector4<f64>;

/// Row-major array to matrix.
pub(crate) fn mat(a: &Mat4) -> M4 {
    // `From<[[T; R]; C]>` reads the inner arrays as columns, hence the transpose.
    M4::from(*a).transpose()
}

pub(crate) fn vector(b: &Vec4) -> V4 {
    V4::from(*b)
}

/// Matrix to row-major array.
pub(crate) fn arr(m: &M4) -> Mat4 {
    m.transpose().into()
}

pub(crate) fn varr(v: &V4) -> Vec4 {
    (*v).into()
}

pub(crate) fn sym(m: &M4) -> M4 {
    (m + m.transpose()) * 0.5
}

/// Induced 1-norm (largest absolute column sum).
pub(crate) fn one_norm<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> f64 {
    m.column_iter().map(|c| c.iter().map(|x| abs(*x)).sum::<f64>()).fold(0.0, f64::max)
}

pub(crate) fn finite<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> bool {
    m.iter().all(|x| x.is_finite())
}

pub(crate) fn check_finite<const R: usize, const C: usize>(
    m: &SMatrix<f64, R, C>,
    name: &'static str,
) -> Result<(), DesignError> {
    if finite(m) { Ok(()) } else { Err(DesignError::NonFinite(name)) }
}

/// Solves `m x = rhs` with a fully pivoted LU factorization; `None` if `m` is singular or the
/// result is not finite.
pub(crate) fn solve<const N: usize, const C: usize>(
    m: &SMatrix<f64, N, N>,
    rhs: &SMatrix<f64, N, C>,
) -> Option<SMatrix<f64, N, C>>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let x: SMatrix<f64, N, C> = m.full_piv_lu().solve::<Const<N>, Const<C>, _>(rhs)?;
    finite(&x).then_some(x)
}

// `no_std` float functions (libm through num-traits).
pub(crate) fn abs(x: f64) -> f64 {
    num_traits::Float::abs(x)
}
pub(crate) fn sqrt(x: f64) -> f64 {
    num_traits::Float::sqrt(x)
}
pub(crate) fn hypot(x: f64, y: f64) -> f64 {
    num_traits::Float::hypot(x, y)
}
pub(crate) fn ln(x: f64) -> f64 {
    num_traits::Float::ln(x)
}
pub(crate) fn exp(x: f64) -> f64 {
    num_traits::Float::exp(x)
}
pub(crate) fn log2(x: f64) -> f64 {
    num_traits::Float::log2(x)
}
pub(crate) fn ceil(x: f64) -> f64 {
    num_traits::Float::ceil(x)
}
pub(crate) fn round(x: f64) -> f64 {
    num_traits::Float::round(x)
}
/// `|a|` with the sign of `b` (Fortran `SIGN`).
pub(crate) fn copysign(a: f64, b: f64) -> f64 {
    if b >= 0.0 { abs(a) } else { -abs(a) }
}
