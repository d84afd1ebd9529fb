//! Linear control design at load time: controllability, zero-order-hold discretization,
//! algebraic Riccati equations, LQR and pole placement, in `f64`, `no_std`, without allocation.
//!
//! Matrices are row-major `[[f64; 4]; 4]` ([`Mat4`]) and vectors `[f64; 4]` ([`Vec4`]), the layout
//! of [`crate::Linearization`]; the state order is `[x, theta, x_dot, theta_dot]` and the single
//! input is the motor torque `tau`. Gains follow `tau = −K (s − s_ref)`. Designs run once, in
//! `f64`; cast the gains to `f32` for firmware ([`LqrDesign::gain_f32`]). Internally the routines
//! use nalgebra's fixed-size matrices (LU, QR, Hessenberg, symmetric eigen) and never allocate.
//!
//! | item | method | source |
//! | --- | --- | --- |
//! | [`controllability`], [`is_stabilizable`], [`is_detectable`] | orthogonal controllability staircase; stabilizability from the eigenvalues of the uncontrollable block (equivalent to the PBH test) | Paige 1981; Van Dooren 1981; Hautus 1969 |
//! | [`zoh`] | `exp([[A, B], [0, 0]] dt)` by scaling and squaring with Padé approximants of degree 3–13 | Van Loan 1978; Higham 2005 |
//! | [`care`] | Newton iteration for the sign of the Hamiltonian with determinant scaling, invariant subspace by least squares, Newton–Kleinman refinement (Lyapunov equations by their 16×16 Kronecker form) | Roberts 1971; Byers 1987; Kenney & Laub 1995; Kleinman 1968 |
//! | [`dare`] | structure-preserving doubling (SDA-1), Hewer's Newton refinement (Stein equations) | Chu, Fan, Lin & Wang 2004; Lin & Xu 2006; Hewer 1971 |
//! | [`lqr`], [`dlqr`] | `K = bᵀP/r`, `K = (r + bᵀPb)⁻¹bᵀPA` | Anderson & Moore, *Optimal Control* |
//! | [`place`] | Ackermann's formula `K = e₄ᵀ C⁻¹ φ(A)` | Ackermann 1972 |
//! | [`eigenvalues`] | balancing, Hessenberg reduction, Francis double-shift QR with exceptional shifts | Wilkinson & Reinsch 1971 (EISPACK `hqr`) |
//!
//! Residuals: [`RiccatiSolution::residual`] is the absolute Frobenius norm of the Riccati
//! residual; [`RiccatiSolution::relative_residual`] divides it by the sum of the norms of the
//! equation's terms (see [`care`] and [`dare`]).
//!
//! Reference values: `tools/reference/design_scipy.py` computes the paper model's `A`, `B`, its
//! ZOH models and its CARE/DARE solutions with SciPy; `tests/design_scipy.rs` checks this module
//! against them.
//!
//! ```
//! use twip_core::design::{dlqr, lqr, zoh};
//! use twip_core::{Model, Params, linearize};
//!
//! let lin = linearize(&Model::try_new(Params::<f64>::paper()).unwrap());
//! let q = [
//!     [10.0, 0.0, 0.0, 0.0],
//!     [0.0, 10.0, 0.0, 0.0],
//!     [0.0, 0.0, 1.0, 0.0],
//!     [0.0, 0.0, 0.0, 0.1],
//! ];
//! let design = lqr(&lin.a, &lin.b, &q, 10.0)?;
//! // The (1,1) entry of the CARE forces |K_x| = sqrt(q_x / r) = 1 (A has a zero first column).
//! assert!((design.k[0] + 1.0).abs() < 1e-9);
//! assert!(design.eigenvalues.iter().all(|&(re, _)| re < 0.0));
//! assert!(design.relative_residual < 1e-12);
//!
//! // The same weights per sample at 100 Hz.
//! let d = zoh(&lin.a, &lin.b, 0.01)?;
//! let digital = dlqr(&d.a, &d.b, &q, 10.0)?;
//! assert!(digital.eigenvalues.iter().all(|&(re, im)| re.hypot(im) < 1.0));
//! # Ok::<(), twip_core::design::DesignError>(())
//! ```

mod check;
mod discretize;
mod eig;
mod error;
mod expm;
mod la;
mod lqr;
mod lyap;
mod place;
mod riccati;

pub use check::{
    Controllability, RANK_TOL, SEMIDEFINITE_TOL, STABILITY_MARGIN, SYMMETRY_TOL, TimeDomain, controllability,
    ctrb, is_detectable, is_stabilizable,
};
pub use discretize::{Discretization, zoh};
pub use eig::eigenvalues;
pub use error::DesignError;
pub use lqr::{LqrDesign, LqrWeights, dlqr, lqr};
pub use place::{DEFAULT_POLES, place};
pub use riccati::{RiccatiSolution, care, dare};

/// A 4×4 matrix, row-major: `m[i][j]` is row `i`, column `j`.
pub type Mat4 = [[f64; 4]; 4];

/// A 4-vector (a column, e.g. the input vector `B`, or a gain row `K`).
pub type Vec4 = [f64; 4];

/// Four eigenvalues as `(re, im)` pairs.
pub type Eigenvalues = [(f64, f64); 4];
