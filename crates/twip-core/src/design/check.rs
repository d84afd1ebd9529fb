//! Controllability, stabilizability and detectability.
//!
//! The rank decisions use the orthogonal controllability staircase (Paige, "Properties of
//! numerical algorithms related to computing controllability", IEEE TAC 26(1), 1981; Van Dooren
//! 1981): an orthonormal basis of the controllable subspace — the smallest `A`-invariant subspace
//! containing the range of `B` — is grown one vector at a time from the columns of `B` and the
//! images `A v` of the vectors already accepted, each orthogonalized twice (CGS2) against the
//! basis, taking the largest remaining candidate first. A candidate is dropped when what is left
//! of it is below [`RANK_TOL`] times the norm of the matrix it came from (`‖B‖_F` or `‖A‖_F`).
//! For a single input this is the Arnoldi process, and the accepted residual ratios are the
//! subdiagonal entries of the controllability Hessenberg form. Unlike the singular values of the
//! Krylov matrix `[B, AB, A²B, A³B]`, whose columns grow like the powers of `A`, these ratios are
//! invariant to that growth.
//!
//! Stabilizability is then decided on the uncontrollable part: in the orthogonal basis
//! `T = [V₁ V₂]` (`V₁` spanning the controllable subspace) `Tᵀ A T = [[A₁₁, A₁₂], [0, A₂₂]]`, and
//! `(A, B)` is stabilizable iff every eigenvalue of `A₂₂` is stable — equivalent to the PBH test
//! `rank [A − λI, B] = n` for all `Re λ ≥ 0` (resp. `|λ| ≥ 1`), without having to compute the
//! eigenvalues of a possibly defective `A` first. Detectability of `(A, Q)` with `Q ⪰ 0` is
//! stabilizability of the dual pair `(Aᵀ, Q^{1/2})`.

use nalgebra::SymmetricEigen;

use super::eig::eig4;
use super::la::{M4, V4, check_finite, hypot, mat, sqrt, sym, vector};
use super::{DesignError, Mat4, Vec4};

/// Relative size below which a new direction of the controllable subspace counts as zero.
pub const RANK_TOL: f64 = 1e-10;

/// Margin, relative to `1 + ‖A‖_F`, by which an eigenvalue must be inside the stability region
/// to count as stable in the stabilizability and detectability tests: about `sqrt(eps)`, the
/// accuracy of a double eigenvalue.
pub const STABILITY_MARGIN: f64 = 1.5e-8;

/// Relative asymmetry `max|Q − Qᵀ| / max|Q|` accepted in a weight matrix.
pub const SYMMETRY_TOL: f64 = 1e-12;

/// Relative negative eigenvalue `λ_min / max|λ|` accepted in a positive semidefinite weight
/// (rounding in a weight built as `Cᵀ C`).
pub const SEMIDEFINITE_TOL: f64 = 1e-12;

/// Which stability region the tests refer to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimeDomain {
    /// `s_dot = A s + B u`: stable means `Re λ < 0`.
    Continuous,
    /// `s[k+1] = A s[k] + B u[k]`: stable means `|λ| < 1`.
    Discrete,
}

/// The result of the controllability staircase for a single-input pair `(A, b)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Controllability {
    /// Dimension of the controllable subspace (4 = controllable).
    pub rank: usize,
    /// The smallest accepted relative residual: `min(‖b‖/‖b‖, ‖h₂₁‖/‖A‖_F, …)`, i.e. how far,
    /// relative to the data, the pair is from losing rank along the staircase. 0 if `b = 0`.
    pub margin: f64,
}

impl Controllability {
    /// Whether all four states are reachable from the input.
    #[must_use]
    pub const fn is_controllable(&self) -> bool {
        self.rank == 4
    }
}

/// The Kalman controllability matrix `[b, A b, A² b, A³ b]` (row-major).
#[must_use]
pub fn ctrb(a: &Mat4, b: &Vec4) -> Mat4 {
    super::la::arr(&krylov(&mat(a), &vector(b)))
}

pub(crate) fn krylov(a: &M4, b: &V4) -> M4 {
    let b1 = a * b;
    let b2 = a * b1;
    let b3 = a * b2;
    M4::from_columns(&[*b, b1, b2, b3])
}

/// Controllability of the single-input pair `(a, b)` by the orthogonal staircase (see the
/// module docs), with tolerance [`RANK_TOL`].
///
/// # Errors
/// [`DesignError::NonFinite`] for non-finite `a` or `b`.
pub fn controllability(a: &Mat4, b: &Vec4) -> Result<Controllability, DesignError> {
    let (am, bm) = (mat(a), vector(b));
    check_finite(&am, "a")?;
    check_finite(&bm, "b")?;
    let st = staircase(&am, &M4::from_columns(&[bm, V4::zeros(), V4::zeros(), V4::zeros()]));
    Ok(Controllability { rank: st.rank, margin: st.margin })
}

/// Whether every mode of `a` that is unstable or marginal in `domain` can be reached from `b`.
///
/// # Errors
/// [`DesignError::NonFinite`] for non-finite input, [`DesignError::NoConvergence`] if the
/// eigenvalues of the uncontrollable part cannot be computed.
pub fn is_stabilizable(a: &Mat4, b: &Vec4, domain: TimeDomain) -> Result<bool, DesignError> {
    let (am, bm) = (mat(a), vector(b));
    check_finite(&am, "a")?;
    check_finite(&bm, "b")?;
    stabilizable(&am, &single(&bm), domain)
}

/// Whether every mode of `a` that is unstable or marginal in `domain` is seen by the state
/// weight `q` (symmetric positive semidefinite), i.e. `(q^{1/2}, a)` is detectable.
///
/// # Errors
/// [`DesignError::NonFinite`] for non-finite input, [`DesignError::NotSymmetric`] /
/// [`DesignError::NotPositiveSemidefinite`] for a bad `q`, [`DesignError::NoConvergence`] if an
/// eigenvalue computation fails.
pub fn is_detectable(a: &Mat4, q: &Mat4, domain: TimeDomain) -> Result<bool, DesignError> {
    let am = mat(a);
    check_finite(&am, "a")?;
    let w = Weight::new(&mat(q), "q")?;
    detectable(&am, &w, domain)
}

/// `b` as the first column of an otherwise zero input matrix.
pub(crate) fn single(b: &V4) -> M4 {
    M4::from_columns(&[*b, V4::zeros(), V4::zeros(), V4::zeros()])
}

pub(crate) fn stabilizable(a: &M4, inputs: &M4, domain: TimeDomain) -> Result<bool, DesignError> {
    let st = staircase(a, inputs);
    if st.rank == 4 {
        return Ok(true);
    }
    let na = a.norm();
    let margin = STABILITY_MARGIN * (1.0 + na);
    // Keep the uncontrollable block A₂₂ of Tᵀ A T and replace the controllable one by a multiple
    // of the identity that is stable with room to spare: the eigenvalues of the block-diagonal
    // result are those of A₂₂ plus the fill value.
    let fill = match domain {
        TimeDomain::Continuous => -(1.0 + na),
        TimeDomain::Discrete => 0.0,
    };
    let full = st.t.transpose() * a * st.t;
    let r = st.rank;
    let block = M4::from_fn(|i, j| {
        if i >= r && j >= r {
            full.get((i, j)).copied().unwrap_or(0.0)
        } else if i == j {
            fill
        } else {
            0.0
        }
    });
    let ev = eig4(&block, "a")?;
    Ok(ev.iter().all(|&(re, im)| stable(re, im, domain, margin)))
}

pub(crate) fn detectable(a: &M4, q: &Weight, domain: TimeDomain) -> Result<bool, DesignError> {
    stabilizable(&a.transpose(), &q.sqrt, domain)
}

pub(crate) fn stable(re: f64, im: f64, domain: TimeDomain, margin: f64) -> bool {
    match domain {
        TimeDomain::Continuous => re < -margin,
        TimeDomain::Discrete => hypot(re, im) < 1.0 - margin,
    }
}

/// A validated state weight: symmetrized, with its symmetric square root.
pub(crate) struct Weight {
    pub(crate) q: M4,
    pub(crate) sqrt: M4,
}

impl Weight {
    pub(crate) fn new(q: &M4, name: &'static str) -> Result<Self, DesignError> {
        check_finite(q, name)?;
        let scale = q.amax();
        if (q - q.transpose()).amax() > SYMMETRY_TOL * scale {
            return Err(DesignError::NotSymmetric(name));
        }
        let q = sym(q);
        let eig = SymmetricEigen::try_new(q, f64::EPSILON, 1000)
            .ok_or(DesignError::NoConvergence("symmetric eigenvalues of the weight"))?;
        let lmax = eig.eigenvalues.amax();
        if eig.eigenvalues.iter().any(|&l| l < -SEMIDEFINITE_TOL * lmax) {
            return Err(DesignError::NotPositiveSemidefinite(name));
        }
        let roots = eig.eigenvalues.map(|l| sqrt(l.max(0.0)));
        let v = eig.eigenvectors;
        let sqrt = v * M4::from_diagonal(&roots) * v.transpose();
        Ok(Self { q, sqrt })
    }
}

/// Orthogonal basis `t` whose first `rank` columns span the controllable subspace.
pub(crate) struct Staircase {
    pub(crate) t: M4,
    pub(crate) rank: usize,
    pub(crate) margin: f64,
}

/// Removes from `v` its components along `basis` (twice, for orthogonality to working precision).
fn orthogonalize(v: &mut V4, basis: &[V4]) {
    for _ in 0..2 {
        for q in basis {
            let c = q.dot(v);
            *v -= q * c;
        }
    }
}

/// The controllability staircase of `(a, inputs)`; unused input columns are zero.
pub(crate) fn staircase(a: &M4, inputs: &M4) -> Staircase {
    let na = a.norm();
    let nb = inputs.norm();
    let mut basis = [V4::zeros(); 4];
    let mut rank = 0;
    let mut margin = f64::INFINITY;
    // Pending candidates with the norm they are judged against: the input columns, then one
    // `A v` per accepted vector (at most 4 + 4 ever).
    let mut cands: [Option<(V4, f64)>; 8] = [None; 8];
    for (slot, col) in cands.iter_mut().zip(inputs.column_iter()) {
        *slot = Some((col.into_owned(), nb));
    }
    while rank < 4 {
        let done = basis.get(..rank).unwrap_or(&[]);
        let mut best: Option<(usize, f64)> = None;
        for (idx, c) in cands.iter_mut().enumerate() {
            if let Some((v, scale)) = c {
                orthogonalize(v, done);
                let ratio = if *scale > 0.0 { v.norm() / *scale } else { 0.0 };
                if best.is_none_or(|(_, r)| ratio > r) {
                    best = Some((idx, ratio));
                }
            }
        }
        let Some((idx, ratio)) = best else { break };
        if ratio <= RANK_TOL {
            break;
        }
        let Some((v, _)) = cands.get_mut(idx).and_then(Option::take) else {
            break;
        };
        let q = v / v.norm();
        if let Some(slot) = basis.get_mut(rank) {
            *slot = q;
        }
        rank += 1;
        margin = margin.min(ratio);
        if let Some(slot) = cands.iter_mut().find(|c| c.is_none()) {
            *slot = Some((a * q, na));
        }
    }
    // Complete with the coordinate vectors that are least in the span so far.
    let mut full = rank;
    while full < 4 {
        let done = basis.get(..full).unwrap_or(&[]);
        let mut best = (V4::zeros(), 0.0);
        for k in 0..4 {
            let mut e = V4::zeros();
            if let Some(x) = e.get_mut(k) {
                *x = 1.0;
            }
            orthogonalize(&mut e, done);
            let n = e.norm();
            if n > best.1 {
                best = (e, n);
            }
        }
        if let Some(slot) = basis.get_mut(full) {
            *slot = best.0 / best.1;
        }
        full += 1;
    }
    Staircase { t: M4::from_columns(&basis), rank, margin: if rank == 0 { 0.0 } else { margin } }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOUBLE_INTEGRATORS: Mat4 =
        [[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]];

    #[test]
    fn chain_of_integrators_is_controllable() {
        let a = [[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 0.0]];
        let c = controllability(&a, &[0.0, 0.0, 0.0, 1.0]).unwrap();
        assert_eq!(c.rank, 4);
        // Every staircase residual is exactly 1/‖A‖_F = 1/sqrt(3).
        assert!((c.margin - 1.0 / 3f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn two_decoupled_double_integrators_one_input() {
        // Only the first double integrator is driven: rank 2, marginal (s = 0) modes left over.
        let b = [0.0, 0.0, 1.0, 0.0];
        assert_eq!(controllability(&DOUBLE_INTEGRATORS, &b).unwrap().rank, 2);
        assert!(!is_stabilizable(&DOUBLE_INTEGRATORS, &b, TimeDomain::Continuous).unwrap());
        // Driving both is still rank 2: with one input the two identical chains cannot be told
        // apart.
        let b = [0.0, 0.0, 1.0, 1.0];
        assert_eq!(controllability(&DOUBLE_INTEGRATORS, &b).unwrap().rank, 2);
        assert_eq!(controllability(&DOUBLE_INTEGRATORS, &[0.0; 4]).unwrap().rank, 0);
    }

    #[test]
    fn uncontrollable_stable_mode_is_stabilizable() {
        // diag(1, -2, -3, -4) with the input on modes 1, 3, 4: rank 3, the missing mode is stable.
        let a = [[1.0, 0.0, 0.0, 0.0], [0.0, -2.0, 0.0, 0.0], [0.0, 0.0, -3.0, 0.0], [0.0, 0.0, 0.0, -4.0]];
        let b = [1.0, 0.0, 1.0, 1.0];
        assert_eq!(controllability(&a, &b).unwrap().rank, 3);
        assert!(is_stabilizable(&a, &b, TimeDomain::Continuous).unwrap());
        // In discrete time -2 is outside the unit circle.
        assert!(!is_stabilizable(&a, &b, TimeDomain::Discrete).unwrap());
        // And without the input on the unstable mode 1 it is not stabilizable at all.
        let b = [0.0, 1.0, 1.0, 1.0];
        assert!(!is_stabilizable(&a, &b, TimeDomain::Continuous).unwrap());
    }

    #[test]
    fn detectability_through_the_weight() {
        // Q weights only the first position: the second double integrator is invisible and
        // marginal (s = 0), so (A, Q) is not detectable; weighting both positions fixes it.
        let mut q = [[0.0; 4]; 4];
        q[0][0] = 1.0;
        assert!(!is_detectable(&DOUBLE_INTEGRATORS, &q, TimeDomain::Continuous).unwrap());
        q[1][1] = 1.0;
        assert!(is_detectable(&DOUBLE_INTEGRATORS, &q, TimeDomain::Continuous).unwrap());
        // A rank-one weight on x + theta misses x - theta, which is marginal.
        let mut q = [[0.0; 4]; 4];
        q[0][0] = 0.5;
        q[0][1] = 0.5;
        q[1][0] = 0.5;
        q[1][1] = 0.5;
        assert!(!is_detectable(&DOUBLE_INTEGRATORS, &q, TimeDomain::Continuous).unwrap());
        let bad = [[0.0, 1.0, 0.0, 0.0], [0.0; 4], [0.0; 4], [0.0; 4]];
        assert_eq!(
            is_detectable(&DOUBLE_INTEGRATORS, &bad, TimeDomain::Continuous),
            Err(DesignError::NotSymmetric("q"))
        );
        let neg = [[1.0, 0.0, 0.0, 0.0], [0.0, -1e-3, 0.0, 0.0], [0.0; 4], [0.0; 4]];
        assert_eq!(
            is_detectable(&DOUBLE_INTEGRATORS, &neg, TimeDomain::Continuous),
            Err(DesignError::NotPositiveSemidefinite("q"))
        );
    }

    #[test]
    fn ctrb_columns() {
        let a = DOUBLE_INTEGRATORS;
        let c = ctrb(&a, &[0.0, 0.0, 1.0, 2.0]);
        // [b, A b, 0, 0] with A b = [1, 2, 0, 0].
        assert_eq!(c[0], [0.0, 1.0, 0.0, 0.0]);
        assert_eq!(c[1], [0.0, 2.0, 0.0, 0.0]);
        assert_eq!(c[2], [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(c[3], [2.0, 0.0, 0.0, 0.0]);
    }
}
