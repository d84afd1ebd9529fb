//! Eigenvalues of a general real 4×4 matrix.
//!
//! Parlett–Reinsch balancing (nalgebra's `balance_parlett_reinsch`), Householder reduction to upper
//! Hessenberg form (nalgebra's `Hessenberg`), then the Francis implicit double-shift QR iteration
//! with exceptional shifts (EISPACK `hqr`, Wilkinson & Reinsch, *Handbook for Automatic
//! Computation* vol. II, 1971; the formulation of Press et al., *Numerical Recipes*, §11.6).
//! nalgebra's own `Schur` has no exceptional shifts and does not converge on, e.g., the cyclic
//! matrix with eigenvalues `e^{±iπ/4}, e^{±3iπ/4}`, hence this routine.

use nalgebra::linalg::Hessenberg;
use nalgebra::linalg::balancing::balance_parlett_reinsch;

use super::la::{M4, abs, copysign, log2, round, sqrt};
use super::{DesignError, Eigenvalues, Mat4};

/// QR sweeps allowed per eigenvalue before giving up (LAPACK allows 30 per eigenvalue with
/// exceptional shifts every 10; we are generous, the matrices are 4×4).
const MAX_SWEEPS: usize = 100;

/// Eigenvalues of the real 4×4 matrix `m` (row-major) as `(re, im)` pairs.
///
/// Sorted by ascending real part, then ascending imaginary part; complex eigenvalues come out as
/// exact conjugate pairs.
///
/// # Errors
/// [`DesignError::NonFinite`] for NaN or infinite entries, [`DesignError::NoConvergence`] if the
/// QR iteration does not converge (not observed; bounded by 100 sweeps per eigenvalue).
pub fn eigenvalues(m: &Mat4) -> Result<Eigenvalues, DesignError> {
    eig4(&super::la::mat(m), "m")
}

/// Eigenvalues of `m`; `name` is reported if `m` is not finite.
pub(crate) fn eig4(m: &M4, name: &'static str) -> Result<Eigenvalues, DesignError> {
    super::la::check_finite(m, name)?;
    // Scale by a power of two (exact) so the largest entry is about 1: nalgebra's balancing
    // squares column norms and would loop forever on the infinity that entries above ~1e154
    // produce; the eigenvalues scale back exactly.
    let amax = m.amax();
    let scale = if amax > 0.0 { powi2(-(round(log2(amax)) as i32)) } else { 1.0 };
    let mut b = m * scale;
    let _ = balance_parlett_reinsch(&mut b);
    let mut h = Hess(Hessenberg::new(b).h());
    // Hessenberg::h() already zeroes below the subdiagonal; make sure nothing else is read.
    for j in 1..=4 {
        for i in (j + 2)..=4 {
            h.set(i, j, 0.0);
        }
    }
    let mut ev = hqr(&mut h).ok_or(DesignError::NoConvergence("eigenvalue QR iteration"))?;
    for e in &mut ev {
        *e = (e.0 / scale, e.1 / scale);
    }
    ev.sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
    Ok(ev)
}

/// `2^e` for the exponents a finite `f64` can produce (|e| ≤ 1075), exactly.
fn powi2(e: i32) -> f64 {
    let (mut f, step) = if e >= 0 { (1.0, 2.0) } else { (1.0, 0.5) };
    for _ in 0..e.unsigned_abs().min(1100) {
        f *= step;
    }
    f
}

/// An upper Hessenberg matrix addressed 1-based as in the EISPACK/Numerical Recipes listing, so
/// the translation stays checkable line by line. Out-of-range reads give 0 and writes are
/// ignored, which never happens for the index ranges below but keeps the code panic-free.
struct Hess(M4);

impl Hess {
    fn at(&self, i: usize, j: usize) -> f64 {
        match (i.checked_sub(1), j.checked_sub(1)) {
            (Some(i), Some(j)) => self.0.get((i, j)).copied().unwrap_or(0.0),
            _ => 0.0,
        }
    }

    fn set(&mut self, i: usize, j: usize, v: f64) {
        if let (Some(i), Some(j)) = (i.checked_sub(1), j.checked_sub(1))
            && let Some(x) = self.0.get_mut((i, j))
        {
            *x = v;
        }
    }

    fn add(&mut self, i: usize, j: usize, v: f64) {
        let x = self.at(i, j);
        self.set(i, j, x + v);
    }
}

/// Eigenvalues of the upper Hessenberg `h` (destroyed), unsorted; `None` if a block needs more
/// than [`MAX_SWEEPS`] sweeps.
#[allow(clippy::many_single_char_names)] // the names of the published algorithm
fn hqr(h: &mut Hess) -> Option<Eigenvalues> {
    const N: usize = 4;
    let mut out = [(0.0, 0.0); N];
    let mut put = |i: usize, re: f64, im: f64| {
        if let Some(slot) = i.checked_sub(1).and_then(|i| out.get_mut(i)) {
            *slot = (re, im);
        }
    };

    let mut anorm = 0.0;
    for i in 1..=N {
        for j in i.saturating_sub(1).max(1)..=N {
            anorm += abs(h.at(i, j));
        }
    }

    let mut nn = N;
    // Accumulated exceptional shift.
    let mut t = 0.0;
    while nn >= 1 {
        let mut its = 0;
        loop {
            // Look for a single small subdiagonal element.
            let mut l = 1;
            for ll in (2..=nn).rev() {
                let mut s = abs(h.at(ll - 1, ll - 1)) + abs(h.at(ll, ll));
                if s == 0.0 {
                    s = anorm;
                }
                if abs(h.at(ll, ll - 1)) + s == s {
                    h.set(ll, ll - 1, 0.0);
                    l = ll;
                    break;
                }
            }
            let mut x = h.at(nn, nn);
            if l == nn {
                // One root found.
                put(nn, x + t, 0.0);
                nn -= 1;
                break;
            }
            let mut y = h.at(nn - 1, nn - 1);
            let mut w = h.at(nn, nn - 1) * h.at(nn - 1, nn);
            if l + 1 == nn {
                // Two roots found.
                let p = 0.5 * (y - x);
                let q = p * p + w;
                let z = sqrt(abs(q));
                x += t;
                if q >= 0.0 {
                    let z = p + copysign(z, p);
                    let second = if z == 0.0 { x + z } else { x - w / z };
                    put(nn - 1, x + z, 0.0);
                    put(nn, second, 0.0);
                } else {
                    put(nn - 1, x + p, z);
                    put(nn, x + p, -z);
                }
                nn -= 2;
                break;
            }
            if its == MAX_SWEEPS {
                return None;
            }
            if its > 0 && its % 10 == 0 {
                // Exceptional shift, to break cycles such as that of a cyclic permutation.
                t += x;
                for i in 1..=nn {
                    h.add(i, i, -x);
                }
                let s = abs(h.at(nn, nn - 1)) + abs(h.at(nn - 1, nn - 2));
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            its += 1;

            // Form the shift and look for two consecutive small subdiagonal elements.
            let mut m = nn - 2;
            let (mut p, mut q, mut r);
            loop {
                let z = h.at(m, m);
                let r0 = x - z;
                let s0 = y - z;
                let sub = h.at(m + 1, m);
                p = if sub == 0.0 { 0.0 } else { (r0 * s0 - w) / sub } + h.at(m, m + 1);
                q = h.at(m + 1, m + 1) - z - r0 - s0;
                r = h.at(m + 2, m + 1);
                let s = abs(p) + abs(q) + abs(r);
                if s != 0.0 {
                    p /= s;
                    q /= s;
                    r /= s;
                }
                if m == l {
                    break;
                }
                let u = abs(h.at(m, m - 1)) * (abs(q) + abs(r));
                let v = abs(p) * (abs(h.at(m - 1, m - 1)) + abs(z) + abs(h.at(m + 1, m + 1)));
                if u + v == v {
                    break;
                }
                m -= 1;
            }
            for i in (m + 2)..=nn {
                h.set(i, i - 2, 0.0);
                if i != m + 2 {
                    h.set(i, i - 3, 0.0);
                }
            }

            // Double QR step on rows l..nn and columns m..nn.
            let mut xk = 0.0;
            for k in m..nn {
                if k != m {
                    p = h.at(k, k - 1);
                    q = h.at(k + 1, k - 1);
                    r = if k + 1 != nn { h.at(k + 2, k - 1) } else { 0.0 };
                    xk = abs(p) + abs(q) + abs(r);
                    if xk != 0.0 {
                        p /= xk;
                        q /= xk;
                        r /= xk;
                    }
                }
                let s = copysign(sqrt(p * p + q * q + r * r), p);
                if s != 0.0 {
                    if k == m {
                        if l != m {
                            let v = h.at(k, k - 1);
                            h.set(k, k - 1, -v);
                        }
                    } else {
                        h.set(k, k - 1, -s * xk);
                    }
                    p += s;
                    let (hx, hy, hz) = (p / s, q / s, r / s);
                    q /= p;
                    r /= p;
                    for j in k..=nn {
                        let mut pp = h.at(k, j) + q * h.at(k + 1, j);
                        if k + 1 != nn {
                            pp += r * h.at(k + 2, j);
                            h.add(k + 2, j, -pp * hz);
                        }
                        h.add(k + 1, j, -pp * hy);
                        h.add(k, j, -pp * hx);
                    }
                    for i in l..=nn.min(k + 3) {
                        let mut pp = hx * h.at(i, k) + hy * h.at(i, k + 1);
                        if k + 1 != nn {
                            pp += hz * h.at(i, k + 2);
                            h.add(i, k + 2, -pp * r);
                        }
                        h.add(i, k + 1, -pp * q);
                        h.add(i, k, -pp);
                    }
                }
            }
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(ev: &Eigenvalues, want: &Eigenvalues, tol: f64) {
        let mut w = *want;
        w.sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
        for (a, b) in ev.iter().zip(&w) {
            assert!((a.0 - b.0).abs() <= tol && (a.1 - b.1).abs() <= tol, "{ev:?} vs {w:?}");
        }
    }

    #[test]
    fn cyclic_matrix_needs_exceptional_shift() {
        // x -> shift with a sign flip: characteristic polynomial s^4 + 1, roots e^{i pi (2k+1)/4}.
        let m = [[0.0, 0.0, 0.0, -1.0], [1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];
        let h = core::f64::consts::FRAC_1_SQRT_2;
        close(&eigenvalues(&m).unwrap(), &[(-h, -h), (-h, h), (h, -h), (h, h)], 1e-14);
        // Plain cyclic permutation: roots of s^4 - 1.
        let m = [[0.0, 0.0, 0.0, 1.0], [1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];
        close(&eigenvalues(&m).unwrap(), &[(-1.0, 0.0), (0.0, -1.0), (0.0, 1.0), (1.0, 0.0)], 1e-14);
    }

    #[test]
    fn triangular_and_nilpotent() {
        // Upper triangular: the diagonal, exactly.
        let m = [[3.0, 1.0, 2.0, 4.0], [0.0, -1.0, 5.0, 6.0], [0.0, 0.0, 2.0, 7.0], [0.0, 0.0, 0.0, 0.5]];
        close(&eigenvalues(&m).unwrap(), &[(3.0, 0.0), (-1.0, 0.0), (2.0, 0.0), (0.5, 0.0)], 1e-14);
        // Jordan block of size 4 at 0 (the chain of integrators).
        let m = [[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 0.0]];
        close(&eigenvalues(&m).unwrap(), &[(0.0, 0.0); 4], 0.0);
        assert_eq!(eigenvalues(&[[0.0; 4]; 4]).unwrap(), [(0.0, 0.0); 4]);
    }

    #[test]
    fn companion_matrix_of_known_polynomial() {
        // (s+1)(s+2)(s^2+2s+5) = s^4 + 5s^3 + 13s^2 + 19s + 10: roots -1, -2, -1±2i.
        let m =
            [[-5.0, -13.0, -19.0, -10.0], [1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];
        close(&eigenvalues(&m).unwrap(), &[(-1.0, 0.0), (-2.0, 0.0), (-1.0, 2.0), (-1.0, -2.0)], 1e-12);
    }

    #[test]
    fn extreme_scales() {
        // Same spectrum at 1e±200: scaling by powers of two is exact, so the results scale exactly
        // (and balancing does not meet an overflowing norm).
        let base =
            [[-5.0, -13.0, -19.0, -10.0], [1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];
        let ev = eigenvalues(&base).unwrap();
        for f in [1e-200, 1e200] {
            let m = base.map(|row| row.map(|x| x * f));
            let e = eigenvalues(&m).unwrap();
            // Match each eigenvalue to its nearest partner (the real parts of −1 and −1 ± 2i tie,
            // so the sorted orders may differ).
            for x in &e {
                let d = ev.iter().map(|y| (x.0 / f - y.0).hypot(x.1 / f - y.1)).fold(f64::MAX, f64::min);
                assert!(d < 1e-12, "{e:?}");
            }
        }
    }

    #[test]
    fn rejects_non_finite() {
        let mut m = [[0.0; 4]; 4];
        m[2][1] = f64::NAN;
        assert_eq!(eigenvalues(&m), Err(DesignError::NonFinite("m")));
    }
}
