//! Continuous and discrete algebraic Riccati equations for a single input.
//!
//! **CARE** `AᵀP + PA − P b bᵀ P / r + Q = 0`. The stabilizing solution spans the stable
//! invariant subspace of the Hamiltonian `H = [[A, −G], [−Q, −Aᵀ]]`, `G = b bᵀ / r`: with
//! `W = sign(H)` that subspace is the kernel of `W + I`, so `[W₁₂; W₂₂ + I] P = −[W₁₁ + I; W₂₁]`,
//! an overdetermined 8×4 system solved by QR (Roberts 1971/1980; Byers, "Solving the algebraic
//! Riccati equation with the matrix sign function", Lin. Alg. Appl. 85, 1987; Gardiner & Laub
//! 1986). The sign is computed by Newton's iteration `Z ← (Z/c + c Z⁻¹)/2` with determinant
//! scaling `c = |det Z|^{1/8}` (Byers 1987; Kenney & Laub, "The matrix sign function", IEEE TAC
//! 40(8), 1995), the scaling switched off once the iterates settle. The result is then refined
//! by Newton–Kleinman steps (Kleinman, "On an iterative technique for Riccati equation
//! computations", IEEE TAC 13(1), 1968) in defect-correction form: with `K = bᵀP/r`,
//! `F = A − b K`, solve the Lyapunov equation `Fᵀ X + X F = −R(P)` and set `P ← P + X`, keeping the
//! iterate with the smallest residual.
//!
//! **DARE** `AᵀPA − P − AᵀP b (r + bᵀP b)⁻¹ bᵀP A + Q = 0` by the structure-preserving doubling
//! algorithm SDA-1 (Chu, Fan, Lin & Wang, "Structure-preserving algorithms for periodic
//! discrete-time algebraic Riccati equations", Int. J. Control 77(8), 2004; convergence: Lin &
//! Xu, SIAM J. Matrix Anal. Appl. 28(1), 2006): from `A₀ = A, G₀ = b bᵀ/r, H₀ = Q`,
//! `W = I + GₖHₖ`, `Aₖ₊₁ = Aₖ W⁻¹ Aₖ`, `Gₖ₊₁ = Gₖ + Aₖ W⁻¹ Gₖ Aₖᵀ`, `Hₖ₊₁ = Hₖ + Aₖᵀ Hₖ W⁻¹ Aₖ`,
//! with `Hₖ → P` quadratically. It needs no inverse of `A` (a ZOH model with a pure delay would
//! do). Refined by Hewer's Newton steps (Hewer, IEEE TAC 16(4), 1971): `K = (r + bᵀPb)⁻¹bᵀPA`,
//! `F = A − b K`, solve the Stein equation `Fᵀ X F − X = −R(P)`, `P ← P + X`.
//!
//! **Residuals** are reported twice: `residual` is the absolute Frobenius norm `‖R(P)‖_F`;
//! `relative_residual` divides it by the sum of the Frobenius norms of the terms,
//! `‖Q‖ + 2‖A‖‖P‖ + ‖Pb‖²/r` (CARE) or `‖Q‖ + ‖A‖²‖P‖ + ‖P‖ + ‖AᵀPb‖²/(r + bᵀPb)` (DARE), a
//! normwise backward error that does not depend on the units of the states.

use nalgebra::{SMatrix, Vector4};

use super::check::{TimeDomain, Weight, detectable, single, stabilizable};
use super::eig::eig4;
use super::la::{M4, V4, arr, check_finite, exp, finite, ln, mat, one_norm, solve, sym, vector};
use super::lyap::{lyap, stein};
use super::{DesignError, Mat4, Vec4};

type M8 = SMatrix<f64, 8, 8>;

/// Newton iterations allowed for the matrix sign function (quadratic convergence takes ~10).
const MAX_SIGN_ITER: usize = 100;
/// Doubling steps allowed for the SDA (each squares the closed-loop contraction).
const MAX_SDA_ITER: usize = 100;
/// Newton refinement steps allowed after the sign function / SDA.
const MAX_REFINE: usize = 10;
/// Relative change `‖Zₖ₊₁ − Zₖ‖₁ / ‖Zₖ₊₁‖₁` that ends the sign and doubling iterations.
const ITER_TOL: f64 = 1e-13;
/// Below this relative change an iteration that stops improving is taken as converged
/// (it has reached its rounding floor).
const STAGNATION_TOL: f64 = 1e-8;

/// A solution `P` of an algebraic Riccati equation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RiccatiSolution {
    /// The stabilizing solution (symmetric positive semidefinite, row-major).
    pub p: Mat4,
    /// `‖R(P)‖_F`, the absolute Frobenius norm of the equation's residual.
    pub residual: f64,
    /// `‖R(P)‖_F` divided by the sum of the norms of the equation's terms (see module docs).
    pub relative_residual: f64,
    /// Iterations of the main method (sign function or doubling).
    pub iterations: usize,
    /// Newton refinement steps that were accepted.
    pub refinement_steps: usize,
}

/// Checks the common inputs; returns them as matrices with `Q` symmetrized.
pub(crate) fn validate(
    a: &Mat4,
    b: &Vec4,
    q: &Mat4,
    r: f64,
    domain: TimeDomain,
) -> Result<(M4, V4, Weight), DesignError> {
    let (am, bm) = (mat(a), vector(b));
    check_finite(&am, "a")?;
    check_finite(&bm, "b")?;
    if !r.is_finite() {
        return Err(DesignError::NonFinite("r"));
    }
    if r <= 0.0 {
        return Err(DesignError::NonPositive("r"));
    }
    let w = Weight::new(&mat(q), "q")?;
    if !stabilizable(&am, &single(&bm), domain)? {
        return Err(DesignError::NotStabilizable);
    }
    if !detectable(&am, &w, domain)? {
        return Err(DesignError::NotDetectable);
    }
    Ok((am, bm, w))
}

/// Solves the continuous algebraic Riccati equation `AᵀP + PA − P b bᵀ P / r + Q = 0` for its
/// stabilizing solution (matrix sign function of the Hamiltonian, refined by Newton–Kleinman).
///
/// # Errors
/// [`DesignError::NonFinite`], [`DesignError::NonPositive`] (`r <= 0`),
/// [`DesignError::NotSymmetric`] / [`DesignError::NotPositiveSemidefinite`] (`q`),
/// [`DesignError::NotStabilizable`] (`(a, b)`), [`DesignError::NotDetectable`] (`(a, q)`),
/// [`DesignError::NoConvergence`] if the iteration breaks down or the result does not stabilize.
pub fn care(a: &Mat4, b: &Vec4, q: &Mat4, r: f64) -> Result<RiccatiSolution, DesignError> {
    let (a, b, w) = validate(a, b, q, r, TimeDomain::Continuous)?;
    let q = w.q;
    let g = b * b.transpose() / r;

    let mut h = M8::zeros();
    h.fixed_view_mut::<4, 4>(0, 0).copy_from(&a);
    h.fixed_view_mut::<4, 4>(0, 4).copy_from(&(-g));
    h.fixed_view_mut::<4, 4>(4, 0).copy_from(&(-q));
    h.fixed_view_mut::<4, 4>(4, 4).copy_from(&(-a.transpose()));
    let (sign, iterations) = sign_function(&h)?;

    let w11 = sign.fixed_view::<4, 4>(0, 0).into_owned();
    let w12 = sign.fixed_view::<4, 4>(0, 4).into_owned();
    let w21 = sign.fixed_view::<4, 4>(4, 0).into_owned();
    let w22 = sign.fixed_view::<4, 4>(4, 4).into_owned();
    let mut lhs = SMatrix::<f64, 8, 4>::zeros();
    lhs.fixed_view_mut::<4, 4>(0, 0).copy_from(&w12);
    lhs.fixed_view_mut::<4, 4>(4, 0).copy_from(&(w22 + M4::identity()));
    let mut rhs = SMatrix::<f64, 8, 4>::zeros();
    rhs.fixed_view_mut::<4, 4>(0, 0).copy_from(&(-(w11 + M4::identity())));
    rhs.fixed_view_mut::<4, 4>(4, 0).copy_from(&(-w21));
    let qr = lhs.qr();
    let p = qr
        .r()
        .solve_upper_triangular(&(qr.q().transpose() * rhs))
        .filter(finite)
        .ok_or(DesignError::NoConvergence("CARE: sign-function subspace"))?;
    let p = sym(&p);

    let residual = |p: &M4| care_residual(&a, &b, &q, r, p);
    let newton = |p: &M4, res: &M4| {
        let f = a - b * (b.transpose() * p) / r;
        lyap(&f, res).map(|x| sym(&(p + x)))
    };
    let (p, refinement_steps) = refine(p, residual, newton);

    let k = b.transpose() * p / r;
    let closed = a - b * k;
    if !eig4(&closed, "a")?.iter().all(|&(re, _)| re < 0.0) {
        return Err(DesignError::NoConvergence("CARE: solution not stabilizing"));
    }
    let res = care_residual(&a, &b, &q, r, &p).norm();
    let pb = (p * b).norm_squared();
    let scale = q.norm() + 2.0 * a.norm() * p.norm() + pb / r;
    Ok(RiccatiSolution {
        p: arr(&p),
        residual: res,
        relative_residual: if scale > 0.0 { res / scale } else { res },
        iterations,
        refinement_steps,
    })
}

/// Solves the discrete algebraic Riccati equation
/// `AᵀPA − P − AᵀP b (r + bᵀP b)⁻¹ bᵀP A + Q = 0` for its stabilizing solution (structure-preserving
/// doubling, refined by Hewer's Newton steps).
///
/// # Errors
/// As [`care`], with stabilizability and detectability in the discrete sense (`|λ| < 1`).
pub fn dare(a: &Mat4, b: &Vec4, q: &Mat4, r: f64) -> Result<RiccatiSolution, DesignError> {
    let (a, b, w) = validate(a, b, q, r, TimeDomain::Discrete)?;
    let q = w.q;
    let id = M4::identity();

    let (mut ak, mut gk, mut hk) = (a, b * b.transpose() / r, q);
    let mut iterations = 0;
    let mut prev = f64::INFINITY;
    loop {
        if iterations == MAX_SDA_ITER {
            return Err(DesignError::NoConvergence("DARE: doubling iteration"));
        }
        iterations += 1;
        let wk = id + gk * hk;
        let x1 = solve(&wk, &ak).ok_or(DesignError::NoConvergence("DARE: doubling iteration"))?;
        let x2 = solve(&wk, &gk).ok_or(DesignError::NoConvergence("DARE: doubling iteration"))?;
        let h_next = sym(&(hk + ak.transpose() * hk * x1));
        gk = sym(&(gk + ak * x2 * ak.transpose()));
        ak *= x1;
        let size = one_norm(&h_next);
        let delta = if size > 0.0 { one_norm(&(h_next - hk)) / size } else { 0.0 };
        hk = h_next;
        if !finite(&hk) {
            return Err(DesignError::NoConvergence("DARE: doubling iteration"));
        }
        if delta <= ITER_TOL || (delta < STAGNATION_TOL && delta >= prev) {
            break;
        }
        prev = delta;
    }

    let residual = |p: &M4| dare_residual(&a, &b, &q, r, p);
    let newton = |p: &M4, res: &M4| {
        let s = r + (b.transpose() * p * b).x;
        if s <= 0.0 {
            return None;
        }
        let f = a - b * (b.transpose() * p * a) / s;
        stein(&f, res).map(|x| sym(&(p + x)))
    };
    let (p, refinement_steps) = refine(hk, residual, newton);

    let s = r + (b.transpose() * p * b).x;
    if s <= 0.0 {
        return Err(DesignError::NoConvergence("DARE: solution not stabilizing"));
    }
    let k = b.transpose() * p * a / s;
    let closed = a - b * k;
    if !eig4(&closed, "a")?.iter().all(|&(re, im)| super::la::hypot(re, im) < 1.0) {
        return Err(DesignError::NoConvergence("DARE: solution not stabilizing"));
    }
    let res = dare_residual(&a, &b, &q, r, &p).norm();
    let apb = (a.transpose() * p * b).norm_squared();
    let scale = q.norm() + a.norm() * a.norm() * p.norm() + p.norm() + apb / s;
    Ok(RiccatiSolution {
        p: arr(&p),
        residual: res,
        relative_residual: if scale > 0.0 { res / scale } else { res },
        iterations,
        refinement_steps,
    })
}

/// `AᵀP + PA − P b bᵀ P / r + Q`, symmetrized.
pub(crate) fn care_residual(a: &M4, b: &V4, q: &M4, r: f64, p: &M4) -> M4 {
    let pb = p * b;
    sym(&(a.transpose() * p + p * a - pb * pb.transpose() / r + q))
}

/// `AᵀPA − P − AᵀPb (r + bᵀPb)⁻¹ bᵀPA + Q`, symmetrized.
pub(crate) fn dare_residual(a: &M4, b: &V4, q: &M4, r: f64, p: &M4) -> M4 {
    let s = r + (b.transpose() * p * b).x;
    let apb: Vector4<f64> = a.transpose() * p * b;
    let base = a.transpose() * p * a - p + q;
    if s > 0.0 { sym(&(base - apb * apb.transpose() / s)) } else { M4::from_element(f64::INFINITY) }
}

/// Newton refinement in defect-correction form: repeat `P ← step(P, R(P))` while the residual
/// at least halves, keeping the best iterate; returns it with the number of accepted steps.
fn refine(mut p: M4, residual: impl Fn(&M4) -> M4, step: impl Fn(&M4, &M4) -> Option<M4>) -> (M4, usize) {
    let mut res = residual(&p);
    let mut norm = res.norm();
    let mut steps = 0;
    for _ in 0..MAX_REFINE {
        if norm == 0.0 || !norm.is_finite() {
            break;
        }
        let Some(next) = step(&p, &res).filter(finite) else {
            break;
        };
        let next_res = residual(&next);
        let next_norm = next_res.norm();
        if !(next_norm < norm) {
            break;
        }
        let halved = next_norm <= 0.5 * norm;
        (p, res, norm) = (next, next_res, next_norm);
        steps += 1;
        if !halved {
            break;
        }
    }
    (p, steps)
}

/// `sign(h)` by the scaled Newton iteration; returns it with the iteration count.
fn sign_function(h: &M8) -> Result<(M8, usize), DesignError> {
    const FAIL: DesignError = DesignError::NoConvergence("CARE: matrix sign function");
    let mut z = *h;
    let mut scaling = true;
    let mut prev = f64::INFINITY;
    for it in 1..=MAX_SIGN_ITER {
        let lu = z.lu();
        let inv = lu.try_inverse().filter(finite).ok_or(FAIL)?;
        let c = if scaling {
            // |det Z|^{1/8} from the LU diagonal, in logarithms to avoid overflow.
            let u = lu.u();
            let log_det: f64 = u.diagonal().iter().map(|d| ln(super::la::abs(*d))).sum();
            let c = exp(log_det / 8.0);
            if c.is_finite() && c > 0.0 { c } else { 1.0 }
        } else {
            1.0
        };
        let next = (z / c + inv * c) * 0.5;
        if !finite(&next) {
            return Err(FAIL);
        }
        let size = one_norm(&next);
        let delta = if size > 0.0 { one_norm(&(next - z)) / size } else { 0.0 };
        z = next;
        if delta < 1e-2 {
            // Near convergence the scaling only perturbs the quadratic phase.
            scaling = false;
        }
        if delta <= ITER_TOL || (delta < STAGNATION_TOL && delta >= prev) {
            return Ok((z, it));
        }
        prev = delta;
    }
    Err(FAIL)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_care_closed_form() {
        // One state carried by s1 (others decoupled and stable): p = (a + sqrt(a² + b² q / r)) r / b².
        for (aa, bb, qq, rr) in [(1.0, 1.0, 1.0, 1.0), (2.5, 0.3, 4.0, 0.1), (-1.0, 2.0, 1.0, 3.0)] {
            let a =
                [[aa, 0.0, 0.0, 0.0], [0.0, -1.0, 0.0, 0.0], [0.0, 0.0, -2.0, 0.0], [0.0, 0.0, 0.0, -3.0]];
            let b = [bb, 0.0, 0.0, 0.0];
            let mut q = [[0.0; 4]; 4];
            q[0][0] = qq;
            let sol = care(&a, &b, &q, rr).unwrap();
            let want: f64 = (aa + (aa * aa + bb * bb * qq / rr).sqrt()) * rr / (bb * bb);
            assert!((sol.p[0][0] - want).abs() < 1e-12 * want, "{} vs {want}", sol.p[0][0]);
            assert!(sol.p[1][1].abs() < 1e-14);
        }
    }
}
