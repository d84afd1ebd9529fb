//! The ranking policy of `twip compare`: which of several runs of one task did best.
//!
//! Runs that did not fall come first; among them those that settled (last entry into
//! `|x - target| < 1 cm`) before those that did not; settled runs by settling time, then by
//! control energy (`∫ τ² dt`); runs that did not settle by final position error, then by control
//! energy; fallen runs last, the longest survivor first.

use crate::metrics::Summary;
use std::cmp::Ordering;

/// The rank order of two summaries: `Less` is better (see the module doc).
#[must_use]
pub fn rank_order(a: &Summary, b: &Summary) -> Ordering {
    let key = |s: &Summary| match (s.fall_time, s.settling_time) {
        // Fallen: last; the later the fall, the better.
        (Some(t), _) => (2, -t, 0.0),
        (None, Some(t)) => (0, t, s.control_energy),
        (None, None) => (1, s.final_position_error, s.control_energy),
    };
    let (ka, kb) = (key(a), key(b));
    ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1)).then(ka.2.total_cmp(&kb.2))
}

/// The indices of `summaries` from best to worst (a stable sort: ties keep their order).
#[must_use]
pub fn ranking<'a>(summaries: impl IntoIterator<Item = &'a Summary>) -> Vec<usize> {
    let all: Vec<&Summary> = summaries.into_iter().collect();
    let mut order: Vec<usize> = (0..all.len()).collect();
    order.sort_by(|&i, &j| rank_order(all[i], all[j]));
    order
}
