//! Lyapunov and Stein equations of size 4 through their 16×16 Kronecker form.
//!
//! With column-major `vec`, `vec(Fᵀ X) = (I ⊗ Fᵀ) vec X`, `vec(X F) = (Fᵀ ⊗ I) vec X` and
//! `vec(Fᵀ X F) = (Fᵀ ⊗ Fᵀ) vec X`. The 16×16 systems are solved by fully pivoted LU; they are
//! nonsingular exactly when `λᵢ + λⱼ ≠ 0` (resp. `λᵢ λⱼ ≠ 1`) for all eigenvalues of `F`, which
//! holds for the stabilizing closed loops the Newton refinements use. 16×16 is small enough that
//! this beats Bartels–Stewart (which needs an ordered real Schur form) in code size.

use nalgebra::SMatrix;

use super::la::{M4, solve, sym};

type K16 = SMatrix<f64, 16, 16>;
type V16 = SMatrix<f64, 16, 1>;

/// `X` with `Fᵀ X + X F + C = 0` (symmetric `C` gives symmetric `X`); `None` if singular.
pub(crate) fn lyap(f: &M4, c: &M4) -> Option<M4> {
    // Row (i, j) ↔ X[i][j] at i + 4 j; column (k, l) likewise.
    let k = K16::from_fn(|row, col| {
        let (i, j, kk, l) = (row % 4, row / 4, col % 4, col / 4);
        let mut v = 0.0;
        if j == l {
            v += f.get((kk, i)).copied().unwrap_or(0.0);
        }
        if i == kk {
            v += f.get((l, j)).copied().unwrap_or(0.0);
        }
        v
    });
    solve_vec(&k, c)
}

/// `X` with `Fᵀ X F − X + C = 0`; `None` if singular.
pub(crate) fn stein(f: &M4, c: &M4) -> Option<M4> {
    let k = K16::from_fn(|row, col| {
        let (i, j, kk, l) = (row % 4, row / 4, col % 4, col / 4);
        let v = f.get((l, j)).copied().unwrap_or(0.0) * f.get((kk, i)).copied().unwrap_or(0.0);
        if row == col { v - 1.0 } else { v }
    });
    solve_vec(&k, c)
}

fn solve_vec(k: &K16, c: &M4) -> Option<M4> {
    let rhs = -V16::from_column_slice(c.as_slice());
    let x = solve(k, &rhs)?;
    Some(sym(&M4::from_column_slice(x.as_slice())))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f() -> M4 {
        M4::new(
            -1.0, 2.0, 0.0, 0.5, //
            0.0, -3.0, 1.0, 0.0, //
            0.3, 0.0, -2.0, 1.0, //
            0.0, -1.0, 0.0, -0.5,
        )
    }

    #[test]
    fn lyapunov_residual() {
        let c = M4::new(2.0, 0.1, 0.0, 0.3, 0.1, 1.0, 0.2, 0.0, 0.0, 0.2, 3.0, 0.1, 0.3, 0.0, 0.1, 1.0);
        let x = lyap(&f(), &c).unwrap();
        let res = f().transpose() * x + x * f() + c;
        assert!(res.amax() < 1e-13, "{res}");
    }

    #[test]
    fn stein_residual() {
        let fd = f() * 0.3;
        let c = M4::identity();
        let x = stein(&fd, &c).unwrap();
        let res = fd.transpose() * x * fd - x + c;
        assert!(res.amax() < 1e-13, "{res}");
        // Scalar check on a diagonal F: x = c / (1 - f^2).
        let x = stein(&(M4::identity() * 0.5), &c).unwrap();
        assert!((x[(2, 2)] - 1.0 / 0.75).abs() < 1e-15);
    }
}
