//! Zero-phase low-pass filtering and derivatives of sampled signals.
//!
//! A second-order Butterworth section (bilinear transform with the cutoff prewarped) run forward
//! and then backward, as `scipy.signal.filtfilt` does: no phase lag, magnitude `|H(f)|²`. The
//! ends are padded with the signal's odd reflection and the filter starts in its steady state, so
//! the ends do not ring.

/// One biquad `y = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²) u`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
}

impl Biquad {
    /// The second-order Butterworth low-pass with cutoff `fc` at sample rate `fs` (`0 < fc < fs/2`).
    #[must_use]
    pub fn butterworth_low_pass(fc: f64, fs: f64) -> Self {
        let k = (core::f64::consts::PI * fc / fs).tan();
        let s2 = core::f64::consts::SQRT_2;
        let norm = 1.0 / (1.0 + s2 * k + k * k);
        let b0 = k * k * norm;
        Self { b: [b0, 2.0 * b0, b0], a: [2.0 * (k * k - 1.0) * norm, (1.0 - s2 * k + k * k) * norm] }
    }

    /// Filters `u` in place, starting in the steady state of its first value.
    fn run(&self, u: &mut [f64]) {
        let Some(&u0) = u.first() else { return };
        let ([b0, b1, b2], [a1, a2]) = (self.b, self.a);
        let mut z2 = (b2 - a2) * u0;
        let mut z1 = (b1 - a1) * u0 + z2;
        for v in u.iter_mut() {
            let x = *v;
            let y = b0 * x + z1;
            z1 = b1 * x - a1 * y + z2;
            z2 = b2 * x - a2 * y;
            *v = y;
        }
    }
}

/// `u` filtered forward and backward by `f` (zero phase), with `pad` samples of odd reflection at
/// each end (fewer if `u` is shorter).
///
/// ```
/// use twip_ident::filter::{Biquad, zero_phase};
/// // A slow sine passes unchanged and undelayed; a fast one is removed.
/// let f = Biquad::butterworth_low_pass(10.0, 200.0);
/// let u: Vec<f64> = (0..2000).map(|k| (0.05 * k as f64).sin() + 0.3 * (2.5 * k as f64).sin()).collect();
/// let y = zero_phase(&f, &u, 60);
/// for k in 100..1900 {
///     assert!((y[k] - (0.05 * k as f64).sin()).abs() < 2e-3);
/// }
/// ```
#[must_use]
pub fn zero_phase(f: &Biquad, u: &[f64], pad: usize) -> Vec<f64> {
    let n = u.len();
    if n < 2 {
        return u.to_vec();
    }
    let pad = pad.min(n - 1);
    let mut ext = Vec::with_capacity(n + 2 * pad);
    ext.extend((1..=pad).rev().map(|i| 2.0 * u[0] - u[i]));
    ext.extend_from_slice(u);
    ext.extend((1..=pad).map(|i| 2.0 * u[n - 1] - u[n - 1 - i]));
    f.run(&mut ext);
    ext.reverse();
    f.run(&mut ext);
    ext.reverse();
    ext[pad..pad + n].to_vec()
}

/// The first derivative of samples `y` spaced `h` apart: central differences inside,
/// one-sided at the ends.
#[must_use]
pub fn derivative(y: &[f64], h: f64) -> Vec<f64> {
    let n = y.len();
    if n < 2 {
        return vec![0.0; n];
    }
    (0..n)
        .map(|k| match k {
            0 => (y[1] - y[0]) / h,
            k if k == n - 1 => (y[k] - y[k - 1]) / h,
            k => (y[k + 1] - y[k - 1]) / (2.0 * h),
        })
        .collect()
}

/// The second derivative of samples `y` spaced `h` apart (three-point differences; the ends copy
/// their neighbours).
#[must_use]
pub fn second_derivative(y: &[f64], h: f64) -> Vec<f64> {
    let n = y.len();
    if n < 3 {
        return vec![0.0; n];
    }
    let mut d: Vec<f64> = (0..n)
        .map(|k| if k == 0 || k == n - 1 { 0.0 } else { (y[k + 1] - 2.0 * y[k] + y[k - 1]) / (h * h) })
        .collect();
    d[0] = d[1];
    d[n - 1] = d[n - 2];
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steady_state_start_and_unit_dc_gain() {
        let f = Biquad::butterworth_low_pass(5.0, 200.0);
        let y = zero_phase(&f, &[3.0; 500], 50);
        assert!(y.iter().all(|v| (v - 3.0).abs() < 1e-12));
    }

    #[test]
    fn cutoff_is_where_the_zero_phase_gain_is_one_half() {
        // Butterworth: |H(fc)|² = 1/2 per pass, so forward-backward gives 1/2 at fc.
        let (fc, fs) = (10.0, 200.0);
        let f = Biquad::butterworth_low_pass(fc, fs);
        let w = 2.0 * core::f64::consts::PI * fc / fs;
        let u: Vec<f64> = (0..20_000).map(|k| (w * k as f64).sin()).collect();
        let y = zero_phase(&f, &u, 200);
        let amp = y[5000..15_000].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!((amp - 0.5).abs() < 2e-3, "{amp}");
    }

    #[test]
    fn derivatives_of_a_parabola_are_exact_inside() {
        let h = 0.01;
        let y: Vec<f64> = (0..100).map(|k| (k as f64 * h).powi(2)).collect();
        let d = derivative(&y, h);
        let dd = second_derivative(&y, h);
        for k in 1..99 {
            assert!((d[k] - 2.0 * k as f64 * h).abs() < 1e-12);
            assert!((dd[k] - 2.0).abs() < 1e-9);
        }
    }
}
