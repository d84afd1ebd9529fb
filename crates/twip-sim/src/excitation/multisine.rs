//! A multisine: `count` cosines on the harmonics of `f_min` up to `f_max`, with Schroeder's
//! phases, scaled so that the peak of the sampled sum is the amplitude.
//!
//! The lines are whole multiples `n_i f_min` (`n_0 = 1`, the last `⌊f_max / f_min⌋`, the ones
//! between log- or linearly spaced and rounded to distinct integers), so the signal repeats every
//! `1 / f_min` seconds: a record of whole periods has no leakage. The phases are Schroeder's for a
//! flat spectrum on the lines present, `φ_k = −2π Σ_{n_l < n_k} (n_k − n_l) / count` (Schroeder,
//! "Synthesis of low-peak-factor signals and binary sequences with low autocorrelation", IEEE
//! Trans. Inf. Theory 16(1), 1970, eq. 11 with equal powers): for the default twenty lines
//! from 0.2 to 10 Hz the crest factor (peak / rms) is 2.6, against 6.3 for the lines in phase.
//! The torque added is `amplitude · u(t) / max_k |u(t_k)|` over the samples of the excitation
//! window, `u(t) = Σ_i cos(2π n_i f_min t + φ_i)`, so its peak is exactly `amplitude`.

/// How the lines are spread between `f_min` and `f_max`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spacing {
    /// Equal ratios between neighbouring lines (the default: as many lines per decade at the
    /// slow end, where a balancing robot's dynamics are, as at the fast end).
    Log,
    /// Equal steps.
    Linear,
}

/// `[excitation.multisine]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Multisine {
    /// The peak of the sum \[N·m\].
    pub amplitude: f64,
    /// The lowest line and the spacing of the harmonic grid \[Hz\]: the signal's period is
    /// `1 / f_min`.
    pub f_min: f64,
    /// The highest line is the last harmonic of `f_min` at or below this \[Hz\], which is below
    /// the Nyquist frequency `1 / (2 control_period)`.
    pub f_max: f64,
    /// The number of lines, at most [`Multisine::max_count`].
    pub count: u32,
    /// How the lines are spread.
    pub spacing: Spacing,
}

impl Multisine {
    /// The most lines `f_min .. f_max` holds: the harmonics of `f_min` up to `f_max`.
    #[must_use]
    pub fn max_count(f_min: f64, f_max: f64) -> u32 {
        (f_max / f_min * (1.0 + 1e-12)).floor().clamp(0.0, f64::from(u32::MAX)) as u32
    }

    /// The harmonic numbers `n_i` of the lines, increasing, from 1 to at most
    /// [`max_count`](Self::max_count).
    #[must_use]
    pub fn harmonics(&self) -> Vec<u32> {
        let top = Self::max_count(self.f_min, self.f_max).max(self.count);
        let count = self.count.max(1);
        let mut out: Vec<u32> = Vec::with_capacity(count as usize);
        for i in 0..count {
            let s = if count == 1 { 0.0 } else { f64::from(i) / f64::from(count - 1) };
            let ratio = match self.spacing {
                Spacing::Log => f64::from(top).powf(s),
                Spacing::Linear => 1.0 + s * f64::from(top - 1),
            };
            let lowest = out.last().map_or(1, |n| n + 1);
            let room = top - (count - 1 - i);
            out.push((ratio.round() as u32).max(lowest).min(room));
        }
        out
    }

    /// Line `i`'s frequency \[Hz\] (`i` in `0..count`).
    #[must_use]
    pub fn frequency(&self, i: usize) -> f64 {
        self.harmonics().get(i).map_or(f64::NAN, |&n| f64::from(n) * self.f_min)
    }

    /// Schroeder's phases of the lines `harmonics` \[rad\].
    fn phases(harmonics: &[u32]) -> Vec<f64> {
        let p = 1.0 / harmonics.len().max(1) as f64;
        harmonics
            .iter()
            .map(|&k| {
                let lag: u32 = harmonics.iter().filter(|&&l| l < k).map(|&l| k - l).sum();
                -2.0 * core::f64::consts::PI * f64::from(lag) * p
            })
            .collect()
    }

    /// The torque at `n` samples `period` apart from the start, scaled to the peak `amplitude`.
    #[must_use]
    pub fn samples(&self, n: usize, period: f64) -> Vec<f64> {
        let harmonics = self.harmonics();
        let lines: Vec<(f64, f64)> = harmonics
            .iter()
            .zip(Self::phases(&harmonics))
            .map(|(&h, phi)| (2.0 * core::f64::consts::PI * f64::from(h) * self.f_min, phi))
            .collect();
        let unit = |t: f64| lines.iter().map(|(w, phi)| (w * t + phi).cos()).sum::<f64>();
        let mut v: Vec<f64> = (0..n).map(|k| unit(k as f64 * period)).collect();
        let peak = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if peak > 0.0 {
            let scale = self.amplitude / peak;
            v.iter_mut().for_each(|x| *x *= scale);
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(count: u32, spacing: Spacing) -> Multisine {
        Multisine { amplitude: 0.02, f_min: 0.2, f_max: 10.0, count, spacing }
    }

    #[test]
    fn the_peak_is_the_amplitude_the_lines_are_harmonics_and_the_crest_factor_is_low() {
        for spacing in [Spacing::Log, Spacing::Linear] {
            let m = sine(20, spacing);
            let v = m.samples(20_000, 0.005);
            let peak = v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            assert!((peak - 0.02).abs() < 1e-15, "{spacing:?}: {peak}");
            let h = m.harmonics();
            assert_eq!((h.len(), h[0], h[19]), (20, 1, 50), "{spacing:?}: {h:?}");
            assert!(h.windows(2).all(|w| w[0] < w[1]), "{h:?}");
            assert!((m.frequency(19) - 10.0).abs() < 1e-12);
            // Periodic with period 1 / f_min = 5 s = 1000 samples.
            assert!((0..19_000).all(|k| (v[k] - v[k + 1000]).abs() < 1e-12));
            let rms = (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
            assert!(peak / rms < 2.7, "{spacing:?}: crest factor {}", peak / rms);
        }
        assert_eq!(sine(1, Spacing::Log).harmonics(), [1]);
        // As many lines as there are harmonics: all of them.
        assert_eq!(sine(50, Spacing::Log).harmonics(), (1..=50).collect::<Vec<_>>());
    }
}
