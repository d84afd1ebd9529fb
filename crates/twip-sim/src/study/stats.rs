//! Statistics of a study: the Wilson score interval of a success rate and order statistics.

use serde::{Deserialize, Serialize};

/// The standard normal quantile of 0.975 (a two-sided 95 % interval).
pub const Z_95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval `[low, high]` of a binomial proportion with `successes` out of
/// `trials`, for the normal quantile `z` (use [`Z_95`] for 95 %):
///
/// `(p + z²/2n ± z·sqrt(p(1-p)/n + z²/4n²)) / (1 + z²/n)`, `p = successes/trials`.
///
/// Unlike the normal ("Wald") interval it stays inside `[0, 1]` and is not degenerate at 0 or
/// `n` successes. `None` for zero trials.
#[must_use]
pub fn wilson_interval(successes: u64, trials: u64, z: f64) -> Option<[f64; 2]> {
    if trials == 0 || successes > trials {
        return None;
    }
    let n = trials as f64;
    let p = successes as f64 / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let center = (p + z2 / (2.0 * n)) / denom;
    let half = z / denom * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    Some([(center - half).max(0.0), (center + half).min(1.0)])
}

/// The `q`-quantile (`0 <= q <= 1`) of ascending `sorted` values by linear interpolation between
/// order statistics (Hyndman and Fan's type 7, the default of R and NumPy): with `h = (n-1)q`,
/// `x[⌊h⌋] + (h - ⌊h⌋)(x[⌊h⌋+1] - x[⌊h⌋])`. `None` for no values.
#[must_use]
pub fn percentile(sorted: &[f64], q: f64) -> Option<f64> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let h = (n - 1) as f64 * q.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    Some(sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo]))
}

/// Order statistics and mean of one metric over a set of runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricStats {
    /// Number of values.
    pub n: u64,
    /// Smallest value.
    pub min: f64,
    /// 5th percentile.
    pub p5: f64,
    /// 25th percentile.
    pub p25: f64,
    /// Median.
    pub p50: f64,
    /// 75th percentile.
    pub p75: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Largest value.
    pub max: f64,
    /// Arithmetic mean (summed in the order given, so it is reproducible).
    pub mean: f64,
}

impl MetricStats {
    /// The statistics of `values` (any order; non-finite values are ignored). `None` if empty.
    #[must_use]
    pub fn of(values: &[f64]) -> Option<Self> {
        let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
        let mean = finite.iter().sum::<f64>() / finite.len() as f64;
        let mut sorted = finite;
        sorted.sort_by(f64::total_cmp);
        let q = |p: f64| percentile(&sorted, p);
        Some(Self {
            n: sorted.len() as u64,
            min: *sorted.first()?,
            p5: q(0.05)?,
            p25: q(0.25)?,
            p50: q(0.5)?,
            p75: q(0.75)?,
            p95: q(0.95)?,
            max: *sorted.last()?,
            mean,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn wilson_eight_of_ten() {
        let [lo, hi] = wilson_interval(8, 10, Z_95).unwrap();
        assert!(close(lo, 0.4902, 5e-5) && close(hi, 0.9433, 5e-5), "[{lo}, {hi}]");
    }

    #[test]
    fn wilson_closed_forms_at_the_ends() {
        let z2 = Z_95 * Z_95;
        for n in [1u64, 10, 1000] {
            let nf = n as f64;
            // 0 successes: [0, z²/(n + z²)]; n successes: [n/(n + z²), 1].
            let [lo, hi] = wilson_interval(0, n, Z_95).unwrap();
            assert!(close(lo, 0.0, 1e-15) && close(hi, z2 / (nf + z2), 1e-14), "{n}: {hi}");
            let [lo, hi] = wilson_interval(n, n, Z_95).unwrap();
            assert!(close(lo, nf / (nf + z2), 1e-14) && close(hi, 1.0, 1e-14), "{n}: {lo}");
        }
        // Symmetry: the interval of k failures mirrors that of k successes.
        let [a, b] = wilson_interval(3, 17, Z_95).unwrap();
        let [c, d] = wilson_interval(14, 17, Z_95).unwrap();
        assert!(close(a, 1.0 - d, 1e-15) && close(b, 1.0 - c, 1e-15));
        // Half of 100 000: close to the normal interval 0.5 ± z·0.5/sqrt(n).
        let [lo, hi] = wilson_interval(50_000, 100_000, Z_95).unwrap();
        assert!(close(hi - 0.5, Z_95 * 0.5 / 100_000f64.sqrt(), 1e-7));
        assert!(close(0.5 - lo, hi - 0.5, 1e-15));
        assert_eq!(wilson_interval(0, 0, Z_95), None);
    }

    #[test]
    fn percentiles_interpolate_between_order_statistics() {
        let five = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(percentile(&five, 0.25), Some(2.0));
        assert_eq!(percentile(&five, 0.5), Some(3.0));
        assert_eq!(percentile(&five, 0.0), Some(1.0));
        assert_eq!(percentile(&five, 1.0), Some(5.0));
        // n = 4: h = 3q, so p5 = 1 + 0.15, p25 = 1.75, p50 = 2.5, p95 = 3 + 0.85.
        let four = [1.0, 2.0, 3.0, 4.0];
        assert!(close(percentile(&four, 0.05).unwrap(), 1.15, 1e-12));
        assert!(close(percentile(&four, 0.25).unwrap(), 1.75, 1e-12));
        assert!(close(percentile(&four, 0.5).unwrap(), 2.5, 1e-12));
        assert!(close(percentile(&four, 0.95).unwrap(), 3.85, 1e-12));
        assert_eq!(percentile(&[7.0], 0.3), Some(7.0));
        assert_eq!(percentile(&[], 0.3), None);
    }

    #[test]
    fn metric_stats_of_an_unsorted_sample() {
        // 0..=100 shuffled: the q-quantile is exactly 100q.
        let values: Vec<f64> = (0..=100).map(|i| f64::from((i * 37) % 101)).collect();
        let s = MetricStats::of(&values).unwrap();
        assert_eq!((s.n, s.min, s.max), (101, 0.0, 100.0));
        assert_eq!((s.p5, s.p25, s.p50, s.p75, s.p95), (5.0, 25.0, 50.0, 75.0, 95.0));
        assert!(close(s.mean, 50.0, 1e-12));
        assert_eq!(MetricStats::of(&[]), None);
        assert_eq!(MetricStats::of(&[f64::NAN]), None);
    }
}
