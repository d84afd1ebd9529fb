//! Mamdani fuzzy inference and the paper's fuzzy balance controller (paper section 3, Table 1;
//! `docs/CONVENTIONS.md`, "Fuzzy balance controller").
//!
//! # Equations
//!
//! Inputs are the tilt error and its rate, normalized by the scale factors `E`, `DE`; the output is
//! scaled by `U`:
//!
//! ```text
//! e  = theta - theta_ref            e_n  = clamp(e / E,   -1, 1)     (NaN -> 0)
//! de = theta_dot - theta_dot_ref    de_n = clamp(de / DE, -1, 1)     (NaN -> 0)
//! tau = U * u_n,                    u_n  = F(e_n, de_n) in [-1, 1]
//! ```
//!
//! Both inputs and the output use the same [`Partition`] of `[-1, 1]` into `N` triangles
//! centred at `c_i = -1 + i h`, `h = 2 / (N - 1)`, with half-width `h`; the output universe is
//! `[-1, 1]`, so the end triangles are halves. `N = 5` is the paper's NB, NS, Z, PS, PB at
//! `-1, -0.5, 0, 0.5, 1`; [`Mamdani`] works for any `N >= 2` (7 and 9 are tested).
//!
//! Inference is Mamdani max–min: the strength of rule `(i, j)` is `w_ij = min(mu_i(e_n),
//! mu_j(de_n))` (AND = min), its conclusion is the output set clipped at `w_ij`
//! (implication = min), and the aggregate is the pointwise max (aggregation = max):
//!
//! ```text
//! mu(y) = max_k min(h_k, T_k(y)),    h_k = max { w_ij : rule(i, j) = k }
//! F = ∫ y mu(y) dy / ∫ mu(y) dy      over [-1, 1] (centroid)
//! ```
//!
//! Neighbouring triangles overlap only pairwise and sum to 1, so each input lies in at most two
//! sets and at most four rules fire; [`Mamdani::activation`] reports them.
//!
//! # Table 1 (rows `e`, columns `de`)
//!
//! | e \ de | NB | NS | Z  | PS | PB |
//! | ------ | -- | -- | -- | -- | -- |
//! | NB     | NB | NB | NS | NS | Z  |
//! | NS     | NB | NS | NS | Z  | PS |
//! | Z      | NS | NS | Z  | PS | PS |
//! | PS     | NS | Z  | PS | PS | PB |
//! | PB     | Z  | PS | PS | PB | PB |
//!
//! It is [`TABLE1`]; the entry depends on `i + j` only: `ceil((i + j) / 2)` in the lower-right
//! half (`i + j >= 4`) and `floor((i + j) / 2)` in the upper-left one, which [`diagonal_rules`]
//! generalizes to any `N`. With the sign conventions, `tau = +U u_n` is stabilizing.
//!
//! `u_n` rises with `e` and `de` overall (at the rule centres, along the diagonal, and in sign),
//! but max–min inference makes the exact surface dip locally: e.g. raising `e_n` from 0.4325 to
//! 0.75 at `de_n = 0.9325` lowers the centroid by 0.045, because there both rules that conclude
//! PB fire at only 0.5. The largest dip found is 0.0453 (centroid), 0.0594 (bisector), 0.125
//! (mean of maximum); the tests pin these.
//!
//! # Exact defuzzification
//!
//! The aggregate is piecewise linear. Between two neighbouring centres only two clipped
//! triangles are non-zero, a falling edge clipped at `a` and a rising edge clipped at `b`; they
//! cross once at a known point, so each interval splits into at most four linear pieces whose
//! breakpoints (vertices, clip corners, edge intersections) are in closed form, and area and
//! moment of each piece integrate exactly. The centroid, the hot path, sums the same integrals
//! in a shorter closed form: since only neighbours overlap, `∫ max(f, g) = ∫ f + ∫ g -
//! ∫ min(f, g)` interval by interval, and a clipped triangle (area `h (2 - h)`) and the overlap of
//! two neighbours (area `m (1 - m)`, `m = min(a, b, 1/2)`) are both symmetric, so their moments
//! are area times centre. Nothing is sampled. The bisector solves the (at most quadratic) area
//! equation inside its piece, and the mean of maximum takes the exact plateaus. See
//! [`Aggregate`] for the derivation and [`Defuzzifier`] for the definitions. One centroid
//! evaluation takes about 30 ns for `N = 5` (f64, x86-64, release).
//!
//! # Robustness
//!
//! Nothing here allocates or panics. Non-finite inputs are [`normalize`]d first: NaN becomes 0
//! (no torque rather than full torque), `±inf` becomes `±1`. If no rule fired (impossible with
//! this partition, guarded anyway) every defuzzifier returns 0.
//!
//! # Example
//!
//! ```
//! use twip_core::fuzzy::{FuzzyBalance, FuzzyBalanceConfig, Mamdani};
//!
//! // The normalized Table-1 surface: at e_n = de_n = 1 only "PB and PB -> PB" fires, the
//! // aggregate is the right half of PB, whose centroid is 0.5 + (2/3) 0.5 = 5/6.
//! let f = Mamdani::<f64, 5>::table1();
//! assert!((f.centroid(1.0, 1.0) - 5.0 / 6.0).abs() < 1e-12);
//! assert_eq!(f.activation(1.0, 1.0).fired().count(), 1);
//!
//! // The controller: E = 0.5 rad, DE = 2.5 rad/s, U = 1 N·m by default.
//! let ctl = FuzzyBalance::<f64>::try_new(FuzzyBalanceConfig::default()).unwrap();
//! let tau = ctl.torque(0.125, 0.0); // e_n = 0.25
//! assert!((tau - 0.25).abs() < 1e-12);
//! assert_eq!(ctl.torque(f64::NAN, 0.0), 0.0); // NaN is treated as zero error
//! ```

mod aggregate;
mod balance;
mod engine;
mod partition;

pub use aggregate::{Aggregate, Defuzzifier};
pub use balance::{
    FuzzyBalance, FuzzyBalanceConfig, FuzzyBalanceLaw, FuzzyBalanceState, FuzzyEval, FuzzyOutput,
    SIGNAL_NAMES, fields,
};
pub use engine::{Activation, Firing, Mamdani, RuleError};
pub use partition::{Fuzzified, Partition, normalize};

/// Index of the set "Negative Big" in the five-set partition.
pub const NB: usize = 0;
/// Index of the set "Negative Small" in the five-set partition.
pub const NS: usize = 1;
/// Index of the set "Zero" in the five-set partition.
pub const Z: usize = 2;
/// Index of the set "Positive Small" in the five-set partition.
pub const PS: usize = 3;
/// Index of the set "Positive Big" in the five-set partition.
pub const PB: usize = 4;

/// Labels of the five sets, by index.
pub const SET_NAMES: [&str; 5] = ["NB", "NS", "Z", "PS", "PB"];

/// The paper's Table 1: `TABLE1[e_set][de_set]` is the output set.
pub const TABLE1: [[usize; 5]; 5] =
    [[NB, NB, NS, NS, Z], [NB, NS, NS, Z, PS], [NS, NS, Z, PS, PS], [NS, Z, PS, PS, PB], [Z, PS, PS, PB, PB]];

/// A monotone rule table for `N` sets that depends on `i + j` only: `ceil((i + j) / 2)` where
/// `i + j >= N - 1`, `floor((i + j) / 2)` otherwise. For `N = 5` it is [`TABLE1`]; for odd `N`
/// it is odd-symmetric (`out(N-1-i, N-1-j) = N-1-out(i, j)`).
#[must_use]
pub fn diagonal_rules<const N: usize>() -> [[usize; N]; N] {
    let mid = N.saturating_sub(1);
    core::array::from_fn(|i| {
        core::array::from_fn(|j| {
            let s = i + j;
            if s >= mid { s.div_ceil(2) } else { s / 2 }
        })
    })
}
