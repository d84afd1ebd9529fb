//! Single-input pole placement by Ackermann's formula.

use super::check::staircase;
use super::check::{krylov, single};
use super::la::{M4, V4, abs, check_finite, mat, solve, varr, vector};
use super::{DesignError, Mat4, Vec4};

/// The design default of the pole-placement controllers (kinds `"pole_placement"` and
/// `"feedback_linearization"`): four real closed-loop poles `-5, -5.5, -6, -6.5` [rad/s], as the
/// `(re, im)` pairs [`place`] takes.
pub const DEFAULT_POLES: [(f64, f64); 4] = [(-5.0, 0.0), (-5.5, 0.0), (-6.0, 0.0), (-6.5, 0.0)];

/// Relative tolerance, against the largest pole modulus, for matching conjugate partners.
const CONJ_TOL: f64 = 1e-10;

/// The gain `K` with `eig(A − b K) = poles`, by Ackermann's formula
/// `K = e₄ᵀ C⁻¹ φ(A)`, `C = [b, Ab, A²b, A³b]`, `φ(s) = Π (s − pᵢ)` (Ackermann 1972; Kailath,
/// *Linear Systems*, 1980, §3.2). For a single input the gain is unique, so this is also what
/// any other placement method returns; Ackermann's formula loses accuracy as `C` becomes
/// ill-conditioned, which is not the case for a 4-state plant like the robot's.
///
/// `poles` are `(re, im)`; complex poles must come with their conjugates.
///
/// # Errors
/// [`DesignError::NonFinite`] (`a`, `b`, `poles`), [`DesignError::NotControllable`],
/// [`DesignError::PolesNotConjugate`], [`DesignError::NoConvergence`] if `C` is numerically
/// singular despite passing the controllability test.
pub fn place(a: &Mat4, b: &Vec4, poles: [(f64, f64); 4]) -> Result<Vec4, DesignError> {
    let (am, bm) = (mat(a), vector(b));
    check_finite(&am, "a")?;
    check_finite(&bm, "b")?;
    if poles.iter().any(|(re, im)| !re.is_finite() || !im.is_finite()) {
        return Err(DesignError::NonFinite("poles"));
    }
    if staircase(&am, &single(&bm)).rank < 4 {
        return Err(DesignError::NotControllable);
    }
    let c = characteristic_polynomial(&poles)?;
    // φ(A) by Horner: ((A + c3) A + c2) A + c1) A + c0.
    let id = M4::identity();
    let [c0, c1, c2, c3] = c;
    let phi = (((am + id * c3) * am + id * c2) * am + id * c1) * am + id * c0;
    // K = e4ᵀ C⁻¹ φ(A): solve Cᵀ y = e4, K = yᵀ φ(A).
    let ctrb = krylov(&am, &bm);
    let y = solve(&ctrb.transpose(), &V4::new(0.0, 0.0, 0.0, 1.0))
        .ok_or(DesignError::NoConvergence("pole placement: singular controllability matrix"))?;
    Ok(varr(&(phi.transpose() * y)))
}

/// Coefficients `[c0, c1, c2, c3]` of the monic `s⁴ + c3 s³ + c2 s² + c1 s + c0` with the given
/// roots, built from real linear and quadratic factors so the coefficients are exactly real.
fn characteristic_polynomial(poles: &[(f64, f64); 4]) -> Result<[f64; 4], DesignError> {
    let scale = poles.iter().fold(1.0_f64, |m, (re, im)| m.max(abs(*re)).max(abs(*im)));
    let tol = CONJ_TOL * scale;
    let mut used = [false; 4];
    // Coefficients of the product so far, lowest degree first (degree ≤ 4).
    let mut poly = [1.0, 0.0, 0.0, 0.0, 0.0];
    let mut degree = 0;
    for (i, &(re, im)) in poles.iter().enumerate() {
        if used.get(i).copied().unwrap_or(true) {
            continue;
        }
        if let Some(u) = used.get_mut(i) {
            *u = true;
        }
        let factor: &[f64] = if abs(im) <= tol {
            // (s − re)
            &[-re, 1.0]
        } else {
            // Find the unused partner re − i im.
            let partner = poles.iter().enumerate().position(|(j, &(re2, im2))| {
                !used.get(j).copied().unwrap_or(true) && abs(re2 - re) <= tol && abs(im2 + im) <= tol
            });
            let Some(j) = partner else {
                return Err(DesignError::PolesNotConjugate);
            };
            if let Some(u) = used.get_mut(j) {
                *u = true;
            }
            let (re2, im2) = poles.get(j).copied().unwrap_or((re, -im));
            let (mr, mi) = (0.5 * (re + re2), 0.5 * (im - im2));
            // (s − z)(s − z̄) = s² − 2 re s + |z|²
            &[mr * mr + mi * mi, -2.0 * mr, 1.0]
        };
        let mut next = [0.0; 5];
        for (k, fk) in factor.iter().enumerate() {
            for (d, pd) in poly.iter().enumerate().take(degree + 1) {
                if let Some(slot) = next.get_mut(d + k) {
                    *slot += pd * fk;
                }
            }
        }
        poly = next;
        degree += factor.len() - 1;
    }
    let [c0, c1, c2, c3, _] = poly;
    Ok([c0, c1, c2, c3])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomial_from_roots() {
        let c = characteristic_polynomial(&[(-1.0, 0.0), (-2.0, 0.0), (-1.0, 2.0), (-1.0, -2.0)]).unwrap();
        assert_eq!(c, [10.0, 19.0, 13.0, 5.0]);
        assert_eq!(
            characteristic_polynomial(&[(-1.0, 1.0), (-1.0, 1.0), (-2.0, 0.0), (-3.0, 0.0)]),
            Err(DesignError::PolesNotConjugate)
        );
        assert_eq!(
            characteristic_polynomial(&[(-1.0, 1.0), (-1.1, -1.0), (-2.0, 0.0), (-3.0, 0.0)]),
            Err(DesignError::PolesNotConjugate)
        );
    }

    #[test]
    fn chain_of_integrators_gain_is_the_polynomial() {
        // Controllable canonical form: x'''' = u, so K = [c0, c1, c2, c3].
        let a = [[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 0.0]];
        let k =
            place(&a, &[0.0, 0.0, 0.0, 1.0], [(-1.0, 0.0), (-2.0, 0.0), (-1.0, 2.0), (-1.0, -2.0)]).unwrap();
        assert_eq!(k, [10.0, 19.0, 13.0, 5.0]);
    }
}
