//! `twip_core::design` against closed forms, identities and hand-built degenerate systems.
//! Each test names the source of its expected value.

// Index loops read like the matrix formulas they check.
#![allow(clippy::needless_range_loop)]

use proptest::prelude::*;
use twip_core::design::{
    DesignError, Eigenvalues, Mat4, TimeDomain, Vec4, care, controllability, ctrb, dare, dlqr, eigenvalues,
    is_detectable, is_stabilizable, lqr, place, zoh,
};
use twip_core::{Linearization, Model, Params, linearize};

fn paper() -> Linearization<f64> {
    linearize(&Model::try_new(Params::<f64>::paper()).unwrap())
}

fn diag(d: [f64; 4]) -> Mat4 {
    let mut m = [[0.0; 4]; 4];
    for (i, v) in d.into_iter().enumerate() {
        m[i][i] = v;
    }
    m
}

fn closed_loop(a: &Mat4, b: &Vec4, k: &Vec4) -> Mat4 {
    let mut m = *a;
    for i in 0..4 {
        for j in 0..4 {
            m[i][j] -= b[i] * k[j];
        }
    }
    m
}

fn matmul(x: &Mat4, y: &Mat4) -> Mat4 {
    let mut m = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            m[i][j] = (0..4).map(|k| x[i][k] * y[k][j]).sum();
        }
    }
    m
}

fn sorted(mut e: Eigenvalues) -> Eigenvalues {
    e.sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
    e
}

fn eig_dist(x: &Eigenvalues, y: &Eigenvalues) -> f64 {
    sorted(*x).iter().zip(&sorted(*y)).fold(0.0f64, |m, (a, b)| m.max((a.0 - b.0).hypot(a.1 - b.1)))
}

const Q1: [f64; 4] = [10.0, 10.0, 1.0, 0.1];
const R1: f64 = 10.0;
const Q2: [f64; 4] = [1.0, 100.0, 1.0, 1.0];
const R2: f64 = 1.0;

// ---------------------------------------------------------------- CARE / DARE closed forms

#[test]
fn scalar_care_closed_form() {
    // Source: the scalar CARE 2 a p − b² p² / r + q = 0 has the stabilizing root
    // p = (a + sqrt(a² + b² q / r)) r / b². The other three states are stable and unweighted,
    // so the 4×4 solution is p e₁e₁ᵀ. a = 0, b = 1 is STYLE.md's oracle p = sqrt(q r).
    for (a, b, q, r) in [
        (0.0f64, 1.0f64, 4.0f64, 9.0f64),
        (1.0, 1.0, 1.0, 1.0),
        (7.53, -334.4, 10.0, 10.0),
        (-2.0, 0.5, 3.0, 0.01),
        (50.0, 1e-2, 1e-3, 1e2),
    ] {
        let am = [[a, 0.0, 0.0, 0.0], [0.0, -1.0, 0.0, 0.0], [0.0, 0.0, -2.0, 1.0], [0.0, 0.0, 0.0, -3.0]];
        let mut qm = [[0.0; 4]; 4];
        qm[0][0] = q;
        let want = (a + (a * a + b * b * q / r).sqrt()) * r / (b * b);
        let d = lqr(&am, &[b, 0.0, 0.0, 0.0], &qm, r).unwrap();
        assert!((d.p[0][0] - want).abs() <= 1e-12 * want, "{a} {b} {q} {r}: {} vs {want}", d.p[0][0]);
        assert!(d.p.as_flattened()[1..].iter().all(|x| x.abs() < 1e-12 * want));
        // K = b p / r and the closed-loop pole a − b K = −sqrt(a² + b² q / r).
        assert!((d.k[0] - b * want / r).abs() <= 1e-12 * (b * want / r).abs());
        let pole = -(a * a + b * b * q / r).sqrt();
        assert!(d.eigenvalues.iter().any(|e| (e.0 - pole).abs() < 1e-10 * pole.abs() && e.1 == 0.0));
        assert!(d.relative_residual < 1e-14, "{:e}", d.relative_residual);
    }
    assert_eq!((0.0f64 + (0.0 + 4.0 / 9.0f64).sqrt()) * 9.0, 6.0, "sqrt(QR) = 6 for the first case");
}

#[test]
fn scalar_dare_closed_form() {
    // Source: the scalar DARE p = a² p − a² b² p² / (r + b² p) + q reduces to
    // b² p² + (r (1 − a²) − q b²) p − q r = 0, whose positive root is the stabilizing solution.
    for (a, b, q, r) in [
        (1.0f64, 1.0f64, 1.0f64, 1.0f64),
        (1.2, 0.3, 2.0, 0.5),
        (0.5, 2.0, 1.0, 3.0),
        (1.0075, -0.3344, 10.0, 10.0),
    ] {
        let am = [[a, 0.0, 0.0, 0.0], [0.0, 0.5, 0.0, 0.0], [0.0, 0.0, -0.3, 0.2], [0.0, 0.0, 0.0, 0.1]];
        let mut qm = [[0.0; 4]; 4];
        qm[0][0] = q;
        let c = r * (1.0 - a * a) - q * b * b;
        let want = (-c + (c * c + 4.0 * b * b * q * r).sqrt()) / (2.0 * b * b);
        let d = dlqr(&am, &[b, 0.0, 0.0, 0.0], &qm, r).unwrap();
        assert!((d.p[0][0] - want).abs() <= 1e-12 * want, "{a} {b} {q} {r}: {} vs {want}", d.p[0][0]);
        let k = a * b * want / (r + b * b * want);
        assert!((d.k[0] - k).abs() <= 1e-12 * k.abs());
        assert!(d.residual < 1e-9);
    }
}

#[test]
fn position_gain_is_sqrt_q_over_r() {
    // Source: A's first column is zero (x feeds nothing back), so the (1,1) entry of the CARE is
    // q₁₁ − (bᵀP e₁)² / r = 0, i.e. |K_x| = sqrt(q₁₁ / r) exactly, whatever the rest of the model.
    let lin = paper();
    for (q, r) in [(Q1, R1), (Q2, R2), ([3.0, 1.0, 1.0, 1.0], 0.2)] {
        let d = lqr(&lin.a, &lin.b, &diag(q), r).unwrap();
        let want = (q[0] / r).sqrt();
        assert!((d.k[0].abs() - want).abs() < 1e-12 * want, "{:?} vs {want}", d.k);
    }
}

#[test]
fn reproduces_the_prototype_gain() {
    // Source: the issue's prototype, Q = diag(10, 10, 1, 0.1), R = 10 on the paper model,
    // K = [−1, −2.351, −0.8066, −0.3861] for tau = −K (s − s_ref). 4 significant digits.
    let lin = paper();
    let d = lqr(&lin.a, &lin.b, &diag(Q1), R1).unwrap();
    let want = [-1.0, -2.351, -0.8066, -0.3861];
    for (k, w) in d.k.iter().zip(want) {
        assert!(((k - w) / w).abs() < 5e-4, "{:?} vs {want:?}", d.k);
    }
    // A positive lean must produce a positive (catching) torque: tau = −K₂ θ > 0.
    assert!(-d.k[1] > 0.0);
    assert!(d.eigenvalues.iter().all(|e| e.0 < 0.0));
    assert_eq!(d.gain_f32()[1], d.k[1] as f32);
}

#[test]
fn lqr_certificate_is_consistent() {
    // Source: definitions. P is symmetric positive definite (Q > 0 here), K = bᵀP / r, the
    // reported eigenvalues are those of A − bK, and they all lie in the open left half-plane.
    let lin = paper();
    for (q, r) in [(Q1, R1), (Q2, R2)] {
        let d = lqr(&lin.a, &lin.b, &diag(q), r).unwrap();
        for i in 0..4 {
            for j in 0..4 {
                assert_eq!(d.p[i][j], d.p[j][i]);
            }
            let k: f64 = (0..4).map(|j| lin.b[j] * d.p[j][i]).sum::<f64>() / r;
            assert!((k - d.k[i]).abs() <= 1e-12 * d.k[i].abs());
        }
        // Positive definite: all leading minors of P positive (Sylvester), via Cholesky pivots.
        let mut l = d.p;
        for j in 0..4 {
            let s: f64 = (0..j).map(|k| l[j][k] * l[j][k]).sum();
            let piv = l[j][j] - s;
            assert!(piv > 0.0, "P not positive definite");
            l[j][j] = piv.sqrt();
            for i in j + 1..4 {
                let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
                l[i][j] = (l[i][j] - s) / l[j][j];
            }
        }
        let ev = eigenvalues(&closed_loop(&lin.a, &lin.b, &d.k)).unwrap();
        assert!(eig_dist(&ev, &d.eigenvalues) < 1e-12);
        assert!(ev.iter().all(|e| e.0 < 0.0));
    }
}

#[test]
fn dlqr_tends_to_lqr_as_dt_shrinks() {
    // Source: with per-sample weights Q dt, R dt, the sampled LQR converges to the continuous
    // one at rate O(dt) (the ZOH model is A + O(dt) per unit time). Error ratio ≈ 10 per decade.
    let lin = paper();
    let c = lqr(&lin.a, &lin.b, &diag(Q1), R1).unwrap();
    let mut errs = Vec::new();
    for dt in [1e-2, 1e-3, 1e-4] {
        let z = zoh(&lin.a, &lin.b, dt).unwrap();
        let qd = diag(Q1.map(|x| x * dt));
        let d = dlqr(&z.a, &z.b, &qd, R1 * dt).unwrap();
        let err = d.k.iter().zip(&c.k).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        errs.push(err);
        assert!(d.residual < 1e-9, "dt {dt}: residual {:e}", d.residual);
    }
    assert!(errs[2] < 1e-2, "{errs:?}");
    assert!(errs[0] / errs[1] > 5.0 && errs[1] / errs[2] > 5.0, "not first order: {errs:?}");
}

// ---------------------------------------------------------------- refused inputs

#[test]
fn unstabilizable_pair_is_refused() {
    // Source: by construction. diag(1, −1, −2, −3) with no input on the unstable mode 1.
    let a = diag([1.0, -1.0, -2.0, -3.0]);
    let b = [0.0, 1.0, 1.0, 1.0];
    let q = diag([1.0; 4]);
    assert!(!is_stabilizable(&a, &b, TimeDomain::Continuous).unwrap());
    assert_eq!(lqr(&a, &b, &q, 1.0), Err(DesignError::NotStabilizable));
    assert_eq!(care(&a, &b, &q, 1.0), Err(DesignError::NotStabilizable));
    assert_eq!(
        place(&a, &b, [(-1.0, 0.0), (-2.0, 0.0), (-3.0, 0.0), (-4.0, 0.0)]),
        Err(DesignError::NotControllable)
    );
    // The same in discrete time: the unreachable multiplier 1.1 is outside the unit circle.
    let ad = diag([1.1, 0.5, 0.2, -0.3]);
    assert_eq!(dlqr(&ad, &b, &q, 1.0), Err(DesignError::NotStabilizable));
    assert_eq!(dare(&ad, &b, &q, 1.0), Err(DesignError::NotStabilizable));
    // A marginal unreachable mode (s = 0: a second, undriven wheel position) is refused too.
    let mut a = paper().a;
    a[0][2] = 0.0; // x no longer integrates x_dot: x is an undriven integrator
    let b = paper().b;
    assert_eq!(controllability(&a, &b).unwrap().rank, 3);
    assert_eq!(lqr(&a, &b, &q, 1.0), Err(DesignError::NotStabilizable));
    // But an unreachable *stable* mode is fine for LQR (not for placement).
    let a = diag([1.0, -1.0, -2.0, -3.0]);
    let b = [1.0, 0.0, 1.0, 1.0];
    let d = lqr(&a, &b, &q, 1.0).unwrap();
    assert!(d.eigenvalues.iter().any(|e| (e.0 + 1.0).abs() < 1e-12));
    assert!(d.eigenvalues.iter().all(|e| e.0 < 0.0));
}

#[test]
fn undetectable_weight_is_refused() {
    // Source: by construction. Weighting only the rates leaves the wheel position x unseen, and
    // x is a marginal (s = 0) mode of the paper model: the LQR would never bring it back.
    let lin = paper();
    let q = diag([0.0, 0.0, 1.0, 1.0]);
    assert!(!is_detectable(&lin.a, &q, TimeDomain::Continuous).unwrap());
    assert_eq!(lqr(&lin.a, &lin.b, &q, 1.0), Err(DesignError::NotDetectable));
    let z = zoh(&lin.a, &lin.b, 0.01).unwrap();
    assert_eq!(dlqr(&z.a, &z.b, &q, 1.0), Err(DesignError::NotDetectable));
    // Weighting x but not theta is detectable: theta's unstable mode shows up in x.
    let q = diag([1.0, 0.0, 0.0, 0.0]);
    assert!(is_detectable(&lin.a, &q, TimeDomain::Continuous).unwrap());
    assert!(lqr(&lin.a, &lin.b, &q, 1.0).is_ok());
}

#[test]
fn bad_arguments_are_named() {
    let lin = paper();
    let q = diag(Q1);
    assert_eq!(lqr(&lin.a, &lin.b, &q, 0.0), Err(DesignError::NonPositive("r")));
    assert_eq!(lqr(&lin.a, &lin.b, &q, -1.0), Err(DesignError::NonPositive("r")));
    assert_eq!(lqr(&lin.a, &lin.b, &q, f64::NAN), Err(DesignError::NonFinite("r")));
    assert_eq!(dlqr(&lin.a, &lin.b, &q, f64::INFINITY), Err(DesignError::NonFinite("r")));
    let mut a = lin.a;
    a[3][1] = f64::NAN;
    assert_eq!(lqr(&a, &lin.b, &q, 1.0), Err(DesignError::NonFinite("a")));
    let mut b = lin.b;
    b[2] = f64::INFINITY;
    assert_eq!(care(&lin.a, &b, &q, 1.0), Err(DesignError::NonFinite("b")));
    let mut qq = q;
    qq[0][1] = 1.0;
    assert_eq!(lqr(&lin.a, &lin.b, &qq, 1.0), Err(DesignError::NotSymmetric("q")));
    qq[1][0] = 1.0;
    qq[1][1] = 0.05; // [[10, 1], [1, 0.05]] has det < 0
    assert_eq!(lqr(&lin.a, &lin.b, &qq, 1.0), Err(DesignError::NotPositiveSemidefinite("q")));
    assert_eq!(zoh(&lin.a, &lin.b, 0.0), Err(DesignError::NonPositive("dt")));
    assert_eq!(zoh(&lin.a, &lin.b, f64::NAN), Err(DesignError::NonFinite("dt")));
    assert_eq!(
        place(&lin.a, &lin.b, [(-1.0, 1.0), (-1.0, 1.0), (-2.0, 0.0), (-3.0, 0.0)]),
        Err(DesignError::PolesNotConjugate)
    );
    assert_eq!(
        place(&lin.a, &lin.b, [(-1.0, f64::NAN), (-1.0, 1.0), (-2.0, 0.0), (-3.0, 0.0)]),
        Err(DesignError::NonFinite("poles"))
    );
    // Display says what is wrong.
    assert_eq!(DesignError::NonPositive("r").to_string(), "`r` must be greater than 0");
    assert!(DesignError::NotStabilizable.to_string().contains("not stabilizable"));
    assert!(DesignError::NotDetectable.to_string().contains("not detectable"));
    assert!(DesignError::NoConvergence("CARE: matrix sign function").to_string().contains("sign function"));
}

// ---------------------------------------------------------------- controllability

#[test]
fn paper_model_is_controllable() {
    // Source: det [b, Ab, A²b, A³b] = −b₄² (b₃ a₄₁ − b₄ a₃₁)² ≠ 0 for the structure of linearize.rs.
    let lin = paper();
    let c = controllability(&lin.a, &lin.b).unwrap();
    assert_eq!(c.rank, 4);
    assert!(c.margin > 1e-3, "{c:?}");
    let k = ctrb(&lin.a, &lin.b);
    let (a31, a41, b3, b4) = (lin.a[2][1], lin.a[3][1], lin.b[2], lin.b[3]);
    // The Krylov columns are [0,0,b3,b4], [b3,b4,0,0], [0,0,a31 b4,a41 b4], [a31 b4,a41 b4,0,0]:
    // reordering them (c2, c4, c1, c3) is an odd permutation giving block-diagonal form, so
    // det = −(b3 a41 b4 − b4 a31 b4)².
    let det = -(b3 * a41 * b4 - b4 * a31 * b4).powi(2);
    let m = k;
    let det_num = det4(&m);
    assert!((det_num - det).abs() < 1e-12 * det.abs(), "{det_num} vs {det}");
}

#[test]
fn staircase_rank_agrees_with_svd_of_ctrb() {
    // Source: rank [b, Ab, A²b, A³b] by nalgebra's SVD of the column-normalized Kalman matrix
    // (singular values above 1e-10 σ₁), an independent method, on well-scaled cases.
    let lin = paper();
    let mut undriven = lin.a;
    undriven[0][2] = 0.0;
    let chain = [[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0], [0.0; 4]];
    let two = [[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0], [0.0; 4], [0.0; 4]];
    let cases: [(Mat4, Vec4, usize); 7] = [
        (lin.a, lin.b, 4),
        (undriven, lin.b, 3),
        (chain, [0.0, 0.0, 0.0, 1.0], 4),
        (chain, [0.0, 0.0, 1.0, 0.0], 3),
        (two, [0.0, 0.0, 1.0, -2.0], 2),
        (diag([1.0, -1.0, -2.0, -3.0]), [0.0, 1.0, 1.0, 1.0], 3),
        (diag([1.0, 2.0, 3.0, 4.0]), [1.0, 1.0, 1.0, 1.0], 4),
    ];
    for (a, b, want) in cases {
        let k = ctrb(&a, &b);
        let mut m = nalgebra::Matrix4::from_fn(|i, j| k[i][j]);
        for mut col in m.column_iter_mut() {
            let n = col.norm();
            if n > 0.0 {
                col /= n;
            }
        }
        let sv = m.singular_values();
        let svd_rank = sv.iter().filter(|&&s| s > 1e-10 * sv.max()).count();
        let rank = controllability(&a, &b).unwrap().rank;
        assert_eq!((rank, svd_rank), (want, want), "{a:?} {b:?}: {sv:?}");
    }
}

fn det4(m: &Mat4) -> f64 {
    // Laplace expansion along the first row (exact enough for this check).
    let minor = |c: usize| -> f64 {
        let rows: Vec<[f64; 3]> = (1..4)
            .map(|i| {
                let r: Vec<f64> = (0..4).filter(|&j| j != c).map(|j| m[i][j]).collect();
                [r[0], r[1], r[2]]
            })
            .collect();
        rows[0][0] * (rows[1][1] * rows[2][2] - rows[1][2] * rows[2][1])
            - rows[0][1] * (rows[1][0] * rows[2][2] - rows[1][2] * rows[2][0])
            + rows[0][2] * (rows[1][0] * rows[2][1] - rows[1][1] * rows[2][0])
    };
    (0..4).map(|c| if c % 2 == 0 { 1.0 } else { -1.0 } * m[0][c] * minor(c)).sum()
}

// ---------------------------------------------------------------- ZOH

#[test]
fn zoh_double_integrators_closed_form() {
    // Source: x'' = u exactly: Ad = [[I, dt I], [0, I]], Bd = [dt²/2 b_v, dt b_v].
    let a = [[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]];
    let b = [0.0, 0.0, 1.0, -2.0];
    for dt in [1e-4, 1e-3, 0.01, 0.1, 1.0, 10.0] {
        let z = zoh(&a, &b, dt).unwrap();
        let want_a = [[1.0, 0.0, dt, 0.0], [0.0, 1.0, 0.0, dt], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
        let want_b = [dt * dt / 2.0, -dt * dt, dt, -2.0 * dt];
        for i in 0..4 {
            for j in 0..4 {
                assert!((z.a[i][j] - want_a[i][j]).abs() <= 1e-15 * (1.0 + dt), "dt {dt}");
            }
            assert!((z.b[i] - want_b[i]).abs() <= 4e-16 * (1.0 + dt * dt), "dt {dt}: {:?}", z.b);
        }
        assert_eq!(z.dt, dt);
    }
}

#[test]
fn zoh_paper_model_closed_form() {
    // Source: for the structure of linearize.rs (θ'' = w² θ + b₄ τ, x'' = a₃₁ θ + b₃ τ) the
    // exponential is explicit in cosh/sinh(w dt); cosh − 1 = 2 sinh²(w dt / 2) avoids cancellation.
    let lin = paper();
    let (a31, w2, b3, b4) = (lin.a[2][1], lin.a[3][1], lin.b[2], lin.b[3]);
    let w = w2.sqrt();
    for dt in [0.001, 0.01, 0.1, 0.5] {
        let (ch, sh) = ((w * dt).cosh(), (w * dt).sinh());
        let chm1 = 2.0 * (w * dt / 2.0).sinh().powi(2);
        let shmt = sh / w - dt; // ∫₀^dt (cosh(w t) − 1) dt
        let want_a = [
            [1.0, a31 * chm1 / w2, dt, a31 * shmt / w2],
            [0.0, ch, 0.0, sh / w],
            [0.0, a31 * sh / w, 1.0, a31 * chm1 / w2],
            [0.0, w * sh, 0.0, ch],
        ];
        let want_b = [
            b3 * dt * dt / 2.0 + a31 * b4 * (chm1 / w2 - dt * dt / 2.0) / w2,
            b4 * chm1 / w2,
            b3 * dt + a31 * b4 * shmt / w2,
            b4 * sh / w,
        ];
        let z = zoh(&lin.a, &lin.b, dt).unwrap();
        let sa = want_a.as_flattened().iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let sb = want_b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for i in 0..4 {
            for j in 0..4 {
                // Normwise, growing with ‖A dt‖₁ ≈ 64 dt (the squarings; SciPy's expm is off by
                // 3e-13 at dt = 0.5).
                let e = (z.a[i][j] - want_a[i][j]).abs() / sa;
                assert!(e <= 1e-14 * (1.0 + 64.0 * dt), "dt {dt} A[{i}][{j}]: {e:e}");
            }
            let e = (z.b[i] - want_b[i]).abs() / sb;
            assert!(e <= 1e-14 * (1.0 + 64.0 * dt), "dt {dt} B[{i}]: {e:e}");
        }
    }
}

#[test]
fn zoh_paper_model_matches_taylor_series() {
    // Source: Ad = Σ (A dt)^k / k!, Bd = Σ A^k dt^(k+1) / (k+1)! · b, summed to 30 terms
    // (‖A dt‖ ≤ 0.6 here, so the tail is far below rounding).
    let lin = paper();
    for dt in [0.001, 0.01] {
        let mut term = diag([1.0; 4]); // (A dt)^k / k!
        let mut ad = term;
        let mut sum_b = diag([dt; 4]); // Σ A^k dt^(k+1)/(k+1)!
        let mut adt = lin.a;
        for row in &mut adt {
            for x in row.iter_mut() {
                *x *= dt;
            }
        }
        for k in 1..30 {
            term = matmul(&term, &adt);
            for i in 0..4 {
                for j in 0..4 {
                    term[i][j] /= k as f64;
                    ad[i][j] += term[i][j];
                    sum_b[i][j] += term[i][j] * dt / (k as f64 + 1.0);
                }
            }
        }
        let bd: Vec4 = std::array::from_fn(|i| (0..4).map(|j| sum_b[i][j] * lin.b[j]).sum());
        let z = zoh(&lin.a, &lin.b, dt).unwrap();
        for i in 0..4 {
            for j in 0..4 {
                assert!((z.a[i][j] - ad[i][j]).abs() <= 1e-15 * 2.0, "dt {dt} A[{i}][{j}]");
            }
            assert!((z.b[i] - bd[i]).abs() <= 1e-15 * 4.0, "dt {dt} B[{i}]: {} vs {}", z.b[i], bd[i]);
        }
    }
}

// ---------------------------------------------------------------- pole placement

#[test]
fn place_reproduces_requested_poles() {
    // Source: the definition of placement: eig(A − bK) = poles. For a single input K is unique,
    // so also checked against the continuous LQR's own closed-loop poles: placing those poles
    // must return the LQR gain.
    let lin = paper();
    let sets: [[(f64, f64); 4]; 5] = [
        [(-1.0, 0.0), (-2.0, 0.0), (-3.0, 0.0), (-4.0, 0.0)],
        [(-2.0, 1.0), (-2.0, -1.0), (-5.0, 3.0), (-5.0, -3.0)],
        [(-8.0, 2.0), (-3.0, 0.0), (-8.0, -2.0), (-3.5, 0.0)],
        [(-0.5, 0.0), (-7.53, 0.0), (-10.0, 0.0), (-20.0, 0.0)],
        [(-1.0, 0.0), (-1.0, 0.0), (-1.0, 0.0), (-6.0, 0.0)],
    ];
    for poles in sets {
        let k = place(&lin.a, &lin.b, poles).unwrap();
        let ev = eigenvalues(&closed_loop(&lin.a, &lin.b, &k)).unwrap();
        let multiple = poles.iter().filter(|p| **p == (-1.0, 0.0)).count() == 3;
        // A triple pole is only determined to ~ eps^(1/3) by the matrix entries.
        let tol = if multiple { 1e-4 } else { 1e-8 };
        let e = eig_dist(&ev, &poles);
        assert!(e < tol, "{poles:?}: {ev:?} ({e:e})");
    }
    let d = lqr(&lin.a, &lin.b, &diag(Q2), R2).unwrap();
    let k = place(&lin.a, &lin.b, d.eigenvalues).unwrap();
    for (x, y) in k.iter().zip(&d.k) {
        assert!((x - y).abs() < 1e-9 * y.abs().max(1.0), "{k:?} vs {:?}", d.k);
    }
}

// ---------------------------------------------------------------- properties

fn arb_system() -> impl Strategy<Value = (Mat4, Vec4, Mat4, f64)> {
    (
        prop::array::uniform4(prop::array::uniform4(-3.0f64..3.0)),
        prop::array::uniform4(-2.0f64..2.0),
        prop::array::uniform4(prop::array::uniform4(-1.0f64..1.0)),
        0.1f64..10.0,
    )
        .prop_map(|(a, b, c, r)| {
            // Q = CᵀC / 4 + 0.01 I is positive definite, so (A, Q) is always detectable.
            let mut q = [[0.0; 4]; 4];
            for i in 0..4 {
                for j in 0..4 {
                    q[i][j] = (0..4).map(|k| c[k][i] * c[k][j]).sum::<f64>() / 4.0;
                }
                q[i][i] += 0.01;
            }
            (a, b, q, r)
        })
}

proptest! {
    // A fixed seed keeps CI deterministic; no regression files are written into tests/.
    #![proptest_config(ProptestConfig {
        cases: 128,
        rng_seed: prop::test_runner::RngSeed::Fixed(0x7319),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn lqr_and_dlqr_on_random_systems((a, b, q, r) in arb_system()) {
        // Source: the defining properties (small backward error, stabilizing), on generic systems
        // away from uncontrollability (staircase margin > 1e-2). Bounds from a sweep of 19 419
        // such systems: worst relative residual 2.9e-14 (CARE) and 1.7e-12 (DARE, where ‖P‖
        // reached 1e7). Nearer to uncontrollability the residual grows with the conditioning
        // (7e-10 at margin 1.2e-3 with ‖P‖ = 4e10, where SciPy's solve_discrete_are gave 1.7e-6).
        let ctrl = controllability(&a, &b).unwrap();
        prop_assume!(ctrl.margin > 1e-2);
        let d = lqr(&a, &b, &q, r).unwrap();
        prop_assert!(d.relative_residual < 1e-12, "{:e}", d.relative_residual);
        prop_assert!(d.eigenvalues.iter().all(|e| e.0 < 0.0));
        let z = zoh(&a, &b, 0.05).unwrap();
        let dd = dlqr(&z.a, &z.b, &q, r).unwrap();
        prop_assert!(dd.relative_residual < 1e-10, "{:e}", dd.relative_residual);
        prop_assert!(dd.eigenvalues.iter().all(|e| e.0.hypot(e.1) < 1.0));
    }

    #[test]
    fn place_on_random_systems(
        (a, b, _, _) in arb_system(),
        re in prop::array::uniform4(-5.0f64..-0.5),
        im in 0.0f64..3.0,
    ) {
        // Source: the definition of placement, on generic well-controllable systems.
        let ctrl = controllability(&a, &b).unwrap();
        prop_assume!(ctrl.margin > 1e-2);
        let poles = [(re[0], im), (re[0], -im), (re[2], 0.0), (re[3], 0.0)];
        let k = place(&a, &b, poles).unwrap();
        let ev = eigenvalues(&closed_loop(&a, &b, &k)).unwrap();
        prop_assert!(eig_dist(&ev, &poles) < 1e-6, "{:?} vs {:?}", ev, poles);
    }
}
