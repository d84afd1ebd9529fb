//! The nonlinear plant (paper eqs 4.3/4.4, docs/CONVENTIONS.md) and the Slotine–Li regressor.
//!
//! ```text
//! | pi1            pi2 cos(theta) | | x_ddot     |   | tau / r + pi2 sin(theta) theta_dot^2 |
//! | pi2 cos(theta) pi3            | | theta_ddot | = | -tau    + pi4 sin(theta)               |
//! ```
//! The motor torque enters through `B = [1/r, -1]^T`; [`Model::accelerations`] also takes any
//! generalized force `[f_x, f_theta]` (disturbances, friction, the fully actuated twin).

use crate::arith::Arith;
use crate::{ParamError, Params, Pi, Real, State, trig};

/// A 2×2 matrix, row-major.
pub type Mat2<T> = [[T; 2]; 2];

/// The validated plant: parameters plus the lumped `pi` they imply.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Model<T> {
    params: Params<T>,
    pi: Pi<T>,
    /// `1 / r`, so the hot path multiplies instead of dividing.
    inv_radius: T,
    /// `pi1 pi3`, the constant part of `det M`.
    pi1_pi3: T,
}

impl<T: Real> Model<T> {
    /// Validates `params` (all finite and > 0) and builds the model.
    pub fn try_new(params: Params<T>) -> Result<Self, ParamError> {
        params.validate()?;
        let pi = params.pi();
        Ok(Self { params, pi, inv_radius: T::one() / params.wheel_radius, pi1_pi3: pi.pi1() * pi.pi3() })
    }

    /// The physical parameters.
    #[must_use]
    pub const fn params(&self) -> &Params<T> {
        &self.params
    }

    /// The lumped parameters `pi`.
    #[must_use]
    pub const fn pi(&self) -> &Pi<T> {
        &self.pi
    }

    /// Input vector `B = [1/r, -1]`: the generalized force produced by a unit motor torque.
    #[must_use]
    pub fn input_vector(&self) -> [T; 2] {
        [T::one() / self.params.wheel_radius, -T::one()]
    }

    /// Mass matrix `M(theta)`.
    #[must_use]
    pub fn mass_matrix(&self, theta: T) -> Mat2<T> {
        let m12 = self.pi.pi2() * trig::cos(theta);
        [[self.pi.pi1(), m12], [m12, self.pi.pi3()]]
    }

    /// Coriolis/centripetal matrix `C(q, q_dot)` such that `C q_dot = [-pi2 sin(theta) theta_dot², 0]`.
    #[must_use]
    pub fn coriolis_matrix(&self, theta: T, theta_dot: T) -> Mat2<T> {
        let z = T::zero();
        [[z, -self.pi.pi2() * trig::sin(theta) * theta_dot], [z, z]]
    }

    /// Gravity vector `G(q) = [0, -pi4 sin(theta)]`.
    #[must_use]
    pub fn gravity_vector(&self, theta: T) -> [T; 2] {
        [T::zero(), -self.pi.pi4() * trig::sin(theta)]
    }

    /// Generalized accelerations `[x_ddot, theta_ddot]` under the generalized force `f`
    /// (`M q_ddot + C q_dot + G = f`).
    #[must_use]
    #[inline(always)]
    pub fn accelerations(&self, s: &State<T>, f: [T; 2]) -> [T; 2] {
        let (sn, cs) = trig::sin_cos(s.theta);
        accelerations_of(&self.lumped(), (sn, cs), sn, s.theta_dot, f, None)
    }

    /// [`Model::accelerations`] on ground inclined by `slope` = `α` \[rad\] (positive uphill toward
    /// `+x`), `theta` still measured from the vertical and `x` along the incline. Lagrange's
    /// equations with `T = ½ π1 x'² + π2 cos(θ + α) x' θ' + ½ π3 θ'²`,
    /// `V = (Mw + Mp) g x sin α + π4 cos θ`:
    /// ```text
    /// π1 x'' + π2 cos(θ+α) θ'' = f_x + π2 sin(θ+α) θ'² - (Mw + Mp) g sin α
    /// π2 cos(θ+α) x'' + π3 θ'' = f_θ + π4 sin θ
    /// ```
    /// `α = 0` is [`Model::accelerations`] itself (eqs 4.3/4.4, the same operations, bit for bit).
    /// `sin α` is [`num_traits::Float::sin`]: the platform's libm when `num-traits` is built with
    /// its `std` feature (as in every build of the simulator's binaries, tests and examples), the
    /// `libm` crate otherwise.
    #[must_use]
    pub fn accelerations_on_slope(&self, s: &State<T>, f: [T; 2], slope: T) -> [T; 2] {
        if slope == T::zero() {
            return self.accelerations(s, f);
        }
        let p = &self.params;
        let coupling = trig::sin_cos(s.theta + slope);
        let downhill = (p.wheel_mass + p.body_mass) * p.gravity * slope.sin();
        accelerations_of(&self.lumped(), coupling, trig::sin(s.theta), s.theta_dot, f, Some(downhill))
    }

    /// `[pi1, pi2, pi3, pi4, pi1 pi3, 1/r]`, what [`accelerations_of`] and the torque input need.
    #[inline(always)]
    pub(crate) fn lumped(&self) -> [T; 6] {
        let p = &self.pi;
        [p.pi1(), p.pi2(), p.pi3(), p.pi4(), self.pi1_pi3, self.inv_radius]
    }

    /// Generalized force `B tau` of a motor torque.
    #[must_use]
    #[inline(always)]
    pub fn torque_force(&self, tau: T) -> [T; 2] {
        [tau * self.inv_radius, -tau]
    }

    /// Time derivative of the state under motor torque `tau` [N·m] (the underactuated plant).
    #[must_use]
    #[inline(always)]
    pub fn derivative(&self, s: &State<T>, tau: T) -> State<T> {
        self.derivative_generalized(s, self.torque_force(tau))
    }

    /// Time derivative of the state under a generalized force `f = [f_x \[N\], f_theta [N·m]]`.
    #[must_use]
    #[inline(always)]
    pub fn derivative_generalized(&self, s: &State<T>, f: [T; 2]) -> State<T> {
        let [xdd, tdd] = self.accelerations(s, f);
        State::new(s.x_dot, s.theta_dot, xdd, tdd)
    }

    /// Total mechanical energy \[J\]: kinetic `½ q_dotᵀ M q_dot` plus potential `pi4 cos(theta)`
    /// (zero potential at the axle height).
    #[must_use]
    pub fn energy(&self, s: &State<T>) -> T {
        let m = self.mass_matrix(s.theta);
        let half = T::of(0.5);
        let kin = half
            * (m[0][0] * s.x_dot * s.x_dot
                + T::of(2.0) * m[0][1] * s.x_dot * s.theta_dot
                + m[1][1] * s.theta_dot * s.theta_dot);
        kin + self.pi.pi4() * trig::cos(s.theta)
    }

    /// The regressor `Y(q, q_dot, q_dot_r, q_ddot_r)` (2×4) with
    /// `Y pi = M(q) q_ddot_r + C(q, q_dot) q_dot_r + G(q)`; only `theta` and `theta_dot` of `q`, `q_dot`
    /// enter.
    #[must_use]
    pub fn regressor(theta: T, theta_dot: T, q_dot_r: [T; 2], q_ddot_r: [T; 2]) -> [[T; 4]; 2] {
        let (sn, cs) = trig::sin_cos(theta);
        let z = T::zero();
        [
            [q_ddot_r[0], cs * q_ddot_r[1] - sn * theta_dot * q_dot_r[1], z, z],
            [z, cs * q_ddot_r[0], q_ddot_r[1], -sn],
        ]
    }
}

/// The accelerations of eqs 4.3/4.4, on level ground or on an incline: the one kernel behind
/// [`Model::accelerations`], [`Model::accelerations_on_slope`] and the two runs in lanes of
/// [`crate::lanes::ModelX2`].
///
/// `p` holds the lumped parameters `[pi1, pi2, pi3, pi4, pi1 pi3, _]`, `(sn, cs)` the sine and
/// cosine of the coupling angle `theta + alpha`, `sin_theta` the sine of the tilt (gravity acts on
/// the body through `theta` alone), `f` the generalized force and `downhill` the weight's
/// component down the incline, `(Mw + Mp) g sin alpha`, or `None` on level ground (`alpha = 0`:
/// then `sn` is `sin_theta`).
///
/// On level ground the two solutions share one reciprocal of `det M` (the plain path, its
/// operations unchanged since the reciprocal was introduced); on an incline each divides by
/// `det M`, the operations the slope model has always performed, so that slope runs keep their
/// results bit for bit (the two ways of rounding differ by about an ulp).
#[inline(always)]
pub(crate) fn accelerations_of<L: Arith>(
    p: &[L; 6],
    (sn, cs): (L, L),
    sin_theta: L,
    theta_dot: L,
    f: [L; 2],
    downhill: Option<L>,
) -> [L; 2] {
    let [p1, p2, p3, p4, pi1_pi3, _] = *p;
    let m12 = p2 * cs;
    let rhs0 = f[0] + p2 * sn * theta_dot * theta_dot;
    let rhs1 = f[1] + p4 * sin_theta;
    // det = pi1 pi3 - pi2² cos² >= pi1 pi3 - pi2² > 0 for physical parameters.
    let det = pi1_pi3 - m12 * m12;
    match downhill {
        None => {
            // One division: the two solutions share the reciprocal (Cramer's rule).
            let inv_det = L::splat(1.0) / det;
            [(p3 * rhs0 - m12 * rhs1) * inv_det, (p1 * rhs1 - m12 * rhs0) * inv_det]
        }
        Some(w) => {
            let rhs0 = rhs0 - w;
            [(p3 * rhs0 - m12 * rhs1) / det, (p1 * rhs1 - m12 * rhs0) / det]
        }
    }
}

/// `Y pi` for a 2×4 regressor and a parameter vector.
#[must_use]
pub fn regressor_times<T: Real>(y: &[[T; 4]; 2], pi: &Pi<T>) -> [T; 2] {
    let mut out = [T::zero(); 2];
    for (o, row) in out.iter_mut().zip(y) {
        *o = row.iter().zip(pi.0.iter()).fold(T::zero(), |a, (&yi, &p)| a + yi * p);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn model() -> Model<f64> {
        Model::try_new(Params::paper()).unwrap()
    }

    #[test]
    fn sign_conventions() {
        // docs/CONVENTIONS.md: tau > 0 gives theta_ddot < 0 and x_ddot > 0.
        let d = model().derivative(&State::upright(), 0.1);
        assert!(d.x_dot > 0.0 && d.theta_dot < 0.0);
        // Gravity tips a forward-leaning body further forward.
        let d = model().derivative(&State::new(0.0, 0.1, 0.0, 0.0), 0.0);
        assert!(d.theta_dot > 0.0);
    }

    #[test]
    fn accelerations_solve_the_equations_of_motion() {
        // Substituting the accelerations back into eqs 4.3/4.4 must give zero residual.
        let m = model();
        let p = m.pi();
        let s = State::new(0.3, 0.7, -0.4, 1.3);
        let tau = 0.07;
        let [xdd, tdd] = m.accelerations(&s, m.torque_force(tau));
        let r = 0.03;
        let e1 = p.pi1() * xdd + p.pi2() * s.theta.cos() * tdd
            - p.pi2() * s.theta.sin() * s.theta_dot.powi(2)
            - tau / r;
        let e2 = p.pi3() * tdd + p.pi2() * xdd * s.theta.cos() - p.pi4() * s.theta.sin() + tau;
        assert!(e1.abs() < 1e-12 && e2.abs() < 1e-12, "{e1} {e2}");
    }

    /// The slope model as the simulator's plant computed it before it moved into this kernel
    /// (`twip-sim/src/plant.rs`, `Plant::accelerations_on_slope`), operation for operation.
    fn accelerations_on_slope_before(m: &Model<f64>, s: &State<f64>, f: [f64; 2], a: f64) -> [f64; 2] {
        let (p, pi) = (m.params(), m.pi());
        let (sa, ca) = trig::sin_cos(s.theta + a);
        let m12 = pi.pi2() * ca;
        let rhs0 = f[0] + pi.pi2() * sa * s.theta_dot * s.theta_dot
            - (p.wheel_mass + p.body_mass) * p.gravity * num_traits::Float::sin(a);
        let rhs1 = f[1] + pi.pi4() * trig::sin(s.theta);
        let det = pi.pi1() * pi.pi3() - m12 * m12;
        [(pi.pi3() * rhs0 - m12 * rhs1) / det, (pi.pi1() * rhs1 - m12 * rhs0) / det]
    }

    #[test]
    fn one_kernel_gives_level_ground_and_slopes_bit_for_bit() {
        let m = model();
        let bits = |a: [f64; 2]| a.map(f64::to_bits);
        for (i, theta) in [-2.0, -0.7, -0.1, -0.0, 0.0, 1e-9, 0.05, 0.3, 0.9, 1.6].into_iter().enumerate() {
            let s = State::new(0.1 * i as f64, theta, 0.4 - 0.1 * i as f64, 1.7 - 0.3 * i as f64);
            for f in [[0.0, 0.0], [0.3, -0.01], [-2.0, 0.05]] {
                let level = m.accelerations(&s, f);
                assert_eq!(bits(m.accelerations_on_slope(&s, f, 0.0)), bits(level));
                assert_eq!(bits(m.accelerations_on_slope(&s, f, -0.0)), bits(level));
                for a in [0.0524, -0.0524, 0.3, -0.9] {
                    assert_eq!(
                        bits(m.accelerations_on_slope(&s, f, a)),
                        bits(accelerations_on_slope_before(&m, &s, f, a)),
                        "theta {theta}, f {f:?}, slope {a}"
                    );
                }
            }
        }
    }

    #[test]
    fn invalid_params_rejected() {
        let mut p = Params::<f64>::paper();
        p.wheel_radius = 0.0;
        assert_eq!(
            Model::try_new(p).unwrap_err(),
            ParamError::OutOfRange { field: "wheel_radius", range: crate::validate::Range::POSITIVE }
        );
    }

    proptest! {
        #[test]
        fn regressor_identity(theta in -3.2f64..3.2, td in -10.0f64..10.0, xd in -10.0f64..10.0,
                              qr0 in -5.0f64..5.0, qr1 in -5.0f64..5.0, a0 in -50.0f64..50.0, a1 in -50.0f64..50.0) {
            // Y pi == M q_ddot_r + C q_dot_r + G, computed from the matrices independently.
            let m = model();
            let y = Model::regressor(theta, td, [qr0, qr1], [a0, a1]);
            let lhs = regressor_times(&y, m.pi());
            let mm = m.mass_matrix(theta);
            let c = m.coriolis_matrix(theta, td);
            let g = m.gravity_vector(theta);
            let _ = xd;
            for i in 0..2 {
                let rhs = mm[i][0] * a0 + mm[i][1] * a1 + c[i][0] * qr0 + c[i][1] * qr1 + g[i];
                prop_assert!((lhs[i] - rhs).abs() <= 1e-12 * (1.0 + rhs.abs()));
            }
        }

        #[test]
        fn regressor_identity_f32(theta in -3.2f32..3.2, td in -10.0f32..10.0, a0 in -50.0f32..50.0, a1 in -50.0f32..50.0) {
            let m = Model::try_new(Params::<f32>::paper()).unwrap();
            let y = Model::regressor(theta, td, [td, td], [a0, a1]);
            let lhs = regressor_times(&y, m.pi());
            let mm = m.mass_matrix(theta);
            let c = m.coriolis_matrix(theta, td);
            let g = m.gravity_vector(theta);
            for i in 0..2 {
                let rhs = mm[i][0] * a0 + mm[i][1] * a1 + c[i][0] * td + c[i][1] * td + g[i];
                prop_assert!((lhs[i] - rhs).abs() <= 1e-4 * (1.0 + rhs.abs()));
            }
        }
    }
}
