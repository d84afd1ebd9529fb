//! Studies over many runs: seeded Monte Carlo sweeps that shard across machines, and regions of
//! attraction.
//!
//! # Monte Carlo sweeps ([`sweep`])
//!
//! A sweep runs one scenario `N` times, each time with the `--vary KEY=DIST` keys drawn afresh
//! ([`dist`]). Run `i` draws its values from stream `i` of a ChaCha8 generator keyed by the sweep
//! seed (`ChaCha8Rng::seed_from_u64(seed)` then `set_stream(i)`), and its scenario gets
//! `noise_stream = i`, so every run is a pure function of `(scenario, overrides, vary, seed, i)`:
//! the results do not depend on the thread count or on how the runs are split into shards.
//! (Random effects of the scenario — wind, sensor noise — draw from the scenario's own `seed` key
//! on that stream, not from the sweep seed; vary it with `--set seed=K`.)
//!
//! A shard `k/n` (0-based `k`, `0 <= k < n`, see [`Shard`]) runs the contiguous block of run
//! indices `[k·N/n, (k+1)·N/n)`. Each shard writes a `runs.csv` and a `summary.json`;
//! [`merge`] checks that the shards belong to one sweep and that each is present exactly once,
//! and rebuilds the `runs.csv` an unsharded sweep would have written, byte for byte.
//!
//! A run is a **success** when it did not fall and it settled (its `settling_time` is present:
//! it ended inside the ±1 cm band around the target, see [`crate::metrics`]). A run whose
//! scenario does not validate, or whose simulation fails, is a failure row carrying the error
//! text; it never aborts the sweep. [`stats`] gives the success rate a 95 % Wilson score
//! interval, and percentiles of every metric over the successful runs.
//!
//! # Regions of attraction ([`roa`])
//!
//! A grid over the initial tilt and tilt rate, for one or several controller kinds; each cell is
//! one run, classified as recovered or not (the definition is in [`roa`]).

pub mod compare;
pub mod csv;
pub mod dist;
pub mod merge;
pub mod roa;
pub mod runs;
pub mod stats;
pub mod sweep;

pub use compare::{rank_order, ranking};
pub use dist::{Dist, VarySpec};
pub use merge::{MergeError, ShardData, merge_shards};
pub use roa::{Axis, Outcome, Roa, RoaCell, RoaError, RoaSpec, RoaSummary};
pub use stats::{MetricStats, percentile, wilson_interval};
pub use sweep::{RunMetrics, RunRow, Sweep, SweepError, SweepSettings, SweepSpec, SweepSummary, run_sweep};

use std::fmt;
use std::str::FromStr;

/// The twip version written into study outputs (the workspace version).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// A command-line argument of a study that could not be parsed: names the argument and says
/// what is allowed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ArgError {
    /// A `--vary KEY=DIST` argument.
    #[error(
        "--vary `{arg}`: {reason}; expected KEY=DIST with DIST one of uniform(a,b), normal(mu,sigma), pct(p), list(v1,v2,..)"
    )]
    Vary {
        /// The argument as given.
        arg: String,
        /// What is wrong.
        reason: String,
    },
    /// A `--shard k/n` argument.
    #[error("--shard `{arg}`: {reason}; expected k/n with n >= 1 and 0 <= k < n (k is 0-based)")]
    Shard {
        /// The argument as given.
        arg: String,
        /// What is wrong.
        reason: String,
    },
    /// A grid axis `a:b:n`.
    #[error("`{arg}`: {reason}; expected a:b:n (n >= 1 evenly spaced points from a to b)")]
    Axis {
        /// The argument as given.
        arg: String,
        /// What is wrong.
        reason: String,
    },
}

/// One part `k/n` of a sweep: `k` is 0-based (`0 <= k < n`), matching the task indices of
/// Slurm job arrays and Kubernetes Indexed Jobs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Shard {
    /// This shard's index, `0..count`.
    pub index: u64,
    /// Number of shards.
    pub count: u64,
}

impl Shard {
    /// The whole sweep in one shard (`0/1`).
    pub const WHOLE: Self = Self { index: 0, count: 1 };

    /// The run indices of this shard out of `runs`: the contiguous block
    /// `[index·runs/count, (index+1)·runs/count)`.
    #[must_use]
    pub fn range(&self, runs: u64) -> std::ops::Range<u64> {
        let at = |k: u64| (u128::from(k) * u128::from(runs) / u128::from(self.count.max(1))) as u64;
        at(self.index)..at(self.index + 1)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = ArgError;

    fn from_str(s: &str) -> Result<Self, ArgError> {
        let bad = |reason: &str| ArgError::Shard { arg: s.to_string(), reason: reason.to_string() };
        let (k, n) = s.split_once('/').ok_or_else(|| bad("no `/`"))?;
        let k: u64 = k.trim().parse().map_err(|_| bad("k is not a non-negative integer"))?;
        let n: u64 = n.trim().parse().map_err(|_| bad("n is not a non-negative integer"))?;
        if n == 0 {
            return Err(bad("n must be at least 1"));
        }
        if k >= n {
            return Err(bad(&format!("k = {k} is out of range: shards are numbered 0 to {}", n - 1)));
        }
        Ok(Self { index: k, count: n })
    }
}

/// 64-bit FNV-1a hash of `bytes`, written `fnv1a64:<16 hex digits>` (identifies a scenario text
/// in study outputs; not a cryptographic hash).
#[must_use]
pub fn fnv1a64(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("fnv1a64:{h:016x}")
}

/// Formats a value for a `--set` override and a CSV cell: the shortest text that reads back as
/// exactly this `f64` (`{:?}`, so `1.0` stays a TOML float).
#[must_use]
pub fn exact(v: f64) -> String {
    format!("{v:?}")
}

/// The text of a scenario error for a failure row: like its `Display` but without the file name,
/// so that rows do not depend on where each shard found the scenario file.
pub(crate) fn scenario_error_text(e: &crate::ScenarioError) -> String {
    let mut out = String::new();
    if let Some(l) = e.line {
        out.push_str(&format!("line {l}: "));
    }
    if let Some(o) = &e.from_override {
        out.push_str(&format!("--set {o}: "));
    }
    if let Some(k) = &e.key {
        out.push_str(&format!("`{k}`: "));
    }
    out.push_str(&e.message);
    csv::one_line(&out)
}

/// Builds a local thread pool of `threads` workers (0: one per core).
pub(crate) fn pool(threads: usize) -> Result<rayon::ThreadPool, rayon::ThreadPoolBuildError> {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build()
}

/// Runs `f`, turning a panic into an error text so that one run never aborts a study.
pub(crate) fn guarded<T>(f: impl FnOnce() -> Result<T, String>) -> Result<T, String> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or_else(|p| {
        let msg = p
            .downcast_ref::<&str>()
            .map(|s| (*s).to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        Err(format!("the run panicked: {msg}"))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_the_reference_vectors() {
        // From the FNV reference test suite.
        assert_eq!(fnv1a64(b""), "fnv1a64:cbf29ce484222325");
        assert_eq!(fnv1a64(b"a"), "fnv1a64:af63dc4c8601ec8c");
        assert_eq!(fnv1a64(b"foobar"), "fnv1a64:85944171f73967e8");
    }

    #[test]
    fn shards_parse_zero_based_and_reject_out_of_range() {
        assert_eq!("2/3".parse::<Shard>(), Ok(Shard { index: 2, count: 3 }));
        assert_eq!("0/1".parse::<Shard>(), Ok(Shard::WHOLE));
        for bad in ["3/3", "4/3", "0/0", "1", "-1/3", "a/3", "1/b", ""] {
            let e = bad.parse::<Shard>().unwrap_err();
            assert!(e.to_string().contains(&format!("--shard `{bad}`")), "{e}");
        }
        assert!("3/3".parse::<Shard>().unwrap_err().to_string().contains("0 to 2"));
    }

    #[test]
    fn shard_ranges_partition_the_runs() {
        for runs in [0, 1, 7, 10, 1000] {
            for n in 1..=7 {
                let mut next = 0;
                for k in 0..n {
                    let r = Shard { index: k, count: n }.range(runs);
                    assert_eq!(r.start, next);
                    next = r.end;
                }
                assert_eq!(next, runs);
            }
        }
    }

    #[test]
    fn exact_formatting_reads_back() {
        for v in [1.0, 0.1, 1e-10, 123456.789, -0.0, 1e300] {
            let s = exact(v);
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), v.to_bits());
            let t: toml::Table = format!("v = {s}").parse().unwrap();
            assert_eq!(t["v"].as_float(), Some(v), "{s} is not a TOML float");
        }
    }
}
