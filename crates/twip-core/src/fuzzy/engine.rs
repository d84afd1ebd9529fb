//! The two-input Mamdani engine over a rule table `[[usize; N]; N]`.

use core::fmt;

use super::TABLE1;
use super::aggregate::{Aggregate, Defuzzifier, centroid_of};
use super::partition::{Fuzzified, Partition, max_nn, min_nn};
use crate::Real;

/// A rule table entry that names an output set that does not exist.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RuleError {
    /// Row of the offending rule (the `e` set).
    pub e_set: usize,
    /// Column of the offending rule (the `de` set).
    pub de_set: usize,
    /// The output set index found there.
    pub out_set: usize,
    /// The number of sets `N`; valid output indices are `0..N`.
    pub sets: usize,
}

impl fmt::Display for RuleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "rule ({}, {}) concludes output set {}, but there are only {} sets",
            self.e_set, self.de_set, self.out_set, self.sets
        )
    }
}

impl core::error::Error for RuleError {}

/// One rule that was considered for an input: `IF e is e_set AND de is de_set THEN u is out_set`,
/// with its firing strength `min(mu_e, mu_de)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Firing<T> {
    /// The `e` (row) set of the rule.
    pub e_set: usize,
    /// The `de` (column) set of the rule.
    pub de_set: usize,
    /// The output set the rule concludes.
    pub out_set: usize,
    /// The firing strength in `[0, 1]`.
    pub strength: T,
}

/// The four candidate rules of one input pair: each input lies in at most two neighbouring sets,
/// so only these rules can fire (some may have strength 0, e.g. when an input sits on a centre).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Activation<T> {
    /// The candidates in the order `(lo, lo), (lo, hi), (hi, lo), (hi, hi)` of (`e`, `de`) sets.
    pub rules: [Firing<T>; 4],
}

impl<T: Real> Activation<T> {
    /// The rules that fired (strength > 0), in candidate order.
    pub fn fired(&self) -> impl Iterator<Item = &Firing<T>> + '_ {
        self.rules.iter().filter(|f| f.strength > T::zero())
    }

    /// The four candidates sorted by strength, strongest first (ties keep candidate order).
    #[must_use]
    pub fn strongest(&self) -> [Firing<T>; 4] {
        // Strict order: higher strength first, then candidate order, which is lexicographic in
        // (e_set, de_set). A fixed sorting network: no comparison-driven panics, no allocation.
        let before = |x: &Firing<T>, y: &Firing<T>| {
            x.strength > y.strength || (x.strength == y.strength && (x.e_set, x.de_set) < (y.e_set, y.de_set))
        };
        let order = |x: &mut Firing<T>, y: &mut Firing<T>| {
            if before(y, x) {
                core::mem::swap(x, y);
            }
        };
        let mut r = self.rules;
        let [a, b, c, d] = &mut r;
        order(a, b);
        order(c, d);
        order(a, c);
        order(b, d);
        order(b, c);
        r
    }
}

/// A Mamdani fuzzy inference system with two inputs and one output, each partitioned into `N`
/// evenly spaced triangular sets on `[-1, 1]` (see [`Partition`]).
///
/// AND is `min`, implication is `min` (clipping), aggregation is `max`; inputs are
/// [`normalize`](super::normalize)d first (NaN to 0, clamped to `[-1, 1]`), so every method
/// returns a finite value in `[-1, 1]` for any input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mamdani<T, const N: usize> {
    rules: [[usize; N]; N],
    partition: Partition<T, N>,
}

impl<T: Real, const N: usize> Mamdani<T, N> {
    /// An engine with rule table `rules[e_set][de_set] = out_set`; fails if an entry is `>= N`.
    pub fn try_new(rules: [[usize; N]; N]) -> Result<Self, RuleError> {
        for (e_set, row) in rules.iter().enumerate() {
            for (de_set, &out_set) in row.iter().enumerate() {
                if out_set >= N {
                    return Err(RuleError { e_set, de_set, out_set, sets: N });
                }
            }
        }
        Ok(Self { rules, partition: Partition::new() })
    }

    /// The rule table, `rules[e_set][de_set] = out_set`.
    #[must_use]
    pub fn rules(&self) -> &[[usize; N]; N] {
        &self.rules
    }

    /// The partition shared by the inputs and the output.
    #[must_use]
    pub fn partition(&self) -> &Partition<T, N> {
        &self.partition
    }

    #[inline(always)]
    fn rule(&self, e_set: usize, de_set: usize) -> usize {
        // Indices come from `fuzzify` (< N) and entries were validated; 0 is never used.
        self.rules.get(e_set).and_then(|row| row.get(de_set)).copied().unwrap_or(0)
    }

    /// The four candidate rules for the normalized inputs `e_n`, `de_n` with their strengths.
    #[inline]
    #[must_use]
    pub fn activation(&self, e_n: T, de_n: T) -> Activation<T> {
        let fe = self.partition.fuzzify(e_n);
        let fd = self.partition.fuzzify(de_n);
        let ([e0, e1], [d0, d1]) = (fe.mu, fd.mu);
        let (i0, j0) = (fe.lower, fd.lower);
        let fire = |e_set: usize, mu_e: T, de_set: usize, mu_de: T| Firing {
            e_set,
            de_set,
            out_set: self.rule(e_set, de_set),
            strength: min_nn(mu_e, mu_de),
        };
        Activation {
            rules: [
                fire(i0, e0, j0, d0),
                fire(i0, e0, j0 + 1, d1),
                fire(i0 + 1, e1, j0, d0),
                fire(i0 + 1, e1, j0 + 1, d1),
            ],
        }
    }

    /// The firing strength of every rule, `matrix[e_set][de_set] = min(mu_e, mu_de)` (at most
    /// four entries are non-zero).
    #[must_use]
    pub fn activation_matrix(&self, e_n: T, de_n: T) -> [[T; N]; N] {
        let me: [T; N] = self.partition.fuzzify(e_n).to_dense();
        let md: [T; N] = self.partition.fuzzify(de_n).to_dense();
        me.map(|a| md.map(|b| a.min(b)))
    }

    /// Clip height of each output set: the max strength over the rules concluding it.
    #[inline]
    fn heights(&self, e_n: T, de_n: T) -> [T; N] {
        let mut h = [T::zero(); N];
        for f in self.activation(e_n, de_n).rules {
            if let Some(slot) = h.get_mut(f.out_set) {
                *slot = max_nn(*slot, f.strength);
            }
        }
        h
    }

    /// The aggregated output set for the normalized inputs.
    #[must_use]
    pub fn aggregate(&self, e_n: T, de_n: T) -> Aggregate<'_, T, N> {
        Aggregate::new(self.heights(e_n, de_n), &self.partition)
    }

    /// The crisp normalized output `u_n in [-1, 1]` with the exact centroid (the fast path).
    #[inline]
    #[must_use]
    pub fn centroid(&self, e_n: T, de_n: T) -> T {
        centroid_of(&self.heights(e_n, de_n), &self.partition)
    }

    /// The crisp normalized output `u_n in [-1, 1]` with the given defuzzifier.
    #[inline]
    #[must_use]
    pub fn evaluate(&self, e_n: T, de_n: T, method: Defuzzifier) -> T {
        match method {
            Defuzzifier::Centroid => self.centroid(e_n, de_n),
            _ => self.aggregate(e_n, de_n).defuzzify(method),
        }
    }

    /// The sets of one normalized input (exposed for readouts and tests).
    #[must_use]
    pub fn fuzzify(&self, x: T) -> Fuzzified<T> {
        self.partition.fuzzify(x)
    }
}

impl<T: Real> Mamdani<T, 5> {
    /// The engine of the paper's Table 1 ([`TABLE1`], whose entries are all `< 5`).
    #[must_use]
    pub fn table1() -> Self {
        Self { rules: TABLE1, partition: Partition::new() }
    }
}
