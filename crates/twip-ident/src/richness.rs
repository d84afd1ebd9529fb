//! Is the log rich enough (persistently exciting) to tell the parameters apart? Checked twice:
//! the signals before the fit, the confidence intervals after it; each failure names the signal
//! and by how much it falls short. (The excitation itself is designed by `twip excite`:
//! `twip_sim::excitation`.)

use crate::error::IdentError;
use crate::prepared::{Prepared, rms_about_mean as rms_spread};
use crate::unknowns::Unknowns;

/// The widest 95 % interval accepted on any lumped parameter, relative to its value.
pub const MAX_RELATIVE_CI: f64 = 0.10;

/// What each lumped parameter is learnt from, for the error message.
const PI_SIGNALS: [&str; 4] = [
    "the wheel's acceleration (x_ddot: vary the torque faster or more, e.g. a larger PRBS)",
    "the coupling of wheel and body (x_ddot together with theta_ddot: a larger torque excitation)",
    "the tilt's acceleration (theta_ddot: a larger or faster torque excitation)",
    "the tilt itself (theta: let the robot lean more, e.g. position moves or a larger excitation)",
];

/// Before the fit: the command and the tilt must move, the tilt clearly above its noise.
pub(crate) fn check_signals(prep: &Prepared) -> Result<(), IdentError> {
    let tau = rms_spread(&prep.log.tau);
    let tau_max = prep.log.tau.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if !(tau > 1e-9 * tau_max) || tau == 0.0 {
        return Err(IdentError::TooLittleExcitation(
            "tau is constant: the commanded torque must vary (closed loop with an excitation: see `twip excite`)".into(),
        ));
    }
    let theta = rms_spread(&prep.theta[0]);
    let noise = prep.noise[1];
    if !(theta > 3.0 * noise) || !(theta > 1e-5) {
        return Err(IdentError::TooLittleExcitation(format!(
            "the tilt barely moves: its RMS variation is {theta:.3e} rad against a noise of {noise:.3e} rad; it needs at least 3 times the noise (and 1e-5 rad): {:.1}x more",
            (3.0 * noise).max(1e-5) / theta.max(1e-300)
        )));
    }
    let x = rms_spread(&prep.x[1]);
    if !(x > 1e-6) {
        return Err(IdentError::TooLittleExcitation(format!(
            "the wheels barely move: the RMS of x_dot is {x:.3e} m/s (needs > 1e-6 m/s)"
        )));
    }
    Ok(())
}

/// After the fit: every lumped parameter known to within [`MAX_RELATIVE_CI`] (95 %).
pub(crate) fn check_confidence(prep: &Prepared, u: &Unknowns, ci95: &[f64]) -> Result<(), IdentError> {
    let pi = u.pi().0;
    let worst = (0..4)
        .map(|i| (i, ci95[i] / pi[i].abs().max(1e-300)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0, 0.0));
    let (i, rel) = worst;
    if rel > MAX_RELATIVE_CI || !rel.is_finite() {
        // The interval shrinks with the excitation's amplitude and the square root of the length.
        let factor = rel / MAX_RELATIVE_CI;
        return Err(IdentError::TooLittleExcitation(format!(
            "pi{} is known only to ±{:.0} % (95 %), at most ±{:.0} % is usable; it is learnt from {}: about {:.1}x more amplitude, or {:.0}x the log's length ({:.0} s now), is needed",
            i + 1,
            100.0 * rel,
            100.0 * MAX_RELATIVE_CI,
            PI_SIGNALS[i],
            factor,
            factor * factor,
            prep.log.duration()
        )));
    }
    Ok(())
}
