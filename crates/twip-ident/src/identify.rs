//! The whole identification: options, the pipeline and its result.

use crate::error::IdentError;
use crate::fit::{FitQuality, fit_quality};
use crate::log::ExperimentLog;
use crate::physical::{Physical, physical};
use crate::prepared::{Prepared, cutoff};
use crate::refine::{Problem, Solution, windows};
use crate::regression::least_squares;
use crate::richness::{check_confidence, check_signals};
use crate::unknowns::{N_UNKNOWNS, UNKNOWN_NAMES, Unknowns};
use serde::Serialize;

/// Settings of an identification; [`Options::new`] gives the defaults for a wheel radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Wheel radius \[m\] (measured; it fixes the scale of `x`).
    pub wheel_radius: f64,
    /// The robot's total weighed mass \[kg\], if known.
    pub total_mass: Option<f64>,
    /// The weighed mass of both wheels \[kg\], if known.
    pub wheel_mass: Option<f64>,
    /// Largest actuation delay tried \[samples\].
    pub max_delay: usize,
    /// Length of the output-error windows \[s\].
    pub window: f64,
    /// Width of the Coulomb terms' `tanh` (twip's `friction.smoothing`).
    pub smoothing: f64,
    /// Gravity for the `pi4/pi2` consistency check [m/s²].
    pub gravity: f64,
    /// Most Levenberg–Marquardt iterations per pass.
    pub max_iterations: usize,
}

impl Options {
    /// The defaults: delays up to 10 samples, 0.2 s windows, `smoothing = 0.01`, `g = 9.81`.
    #[must_use]
    pub fn new(wheel_radius: f64) -> Self {
        Self {
            wheel_radius,
            total_mass: None,
            wheel_mass: None,
            max_delay: 10,
            window: 0.2,
            smoothing: 0.01,
            gravity: 9.81,
            max_iterations: 40,
        }
    }

    /// Checks every setting (finite, positive, the wheels lighter than the robot).
    pub fn validate(&self) -> Result<(), IdentError> {
        let positive = |name, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(IdentError::BadOption { name, allowed: "a finite number > 0", value: v })
            }
        };
        positive("wheel_radius", self.wheel_radius)?;
        positive("window", self.window)?;
        positive("smoothing", self.smoothing)?;
        positive("gravity", self.gravity)?;
        if let Some(m) = self.total_mass {
            positive("total_mass", m)?;
        }
        if let Some(m) = self.wheel_mass {
            positive("wheel_mass", m)?;
            if let Some(t) = self.total_mass
                && !(m < t)
            {
                return Err(IdentError::BadOption {
                    name: "wheel_mass",
                    allowed: "less than the total mass",
                    value: m,
                });
            }
        }
        Ok(())
    }
}

/// A value with the half-width of its 95 % confidence interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Estimate {
    /// The estimate.
    pub value: f64,
    /// Half-width of the 95 % interval (1.96 standard errors).
    pub ci95: f64,
}

/// The identified friction, in twip's `[friction]` keys.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FrictionEstimate {
    /// \[N·s/m\].
    pub wheel_viscous: Estimate,
    /// \[N\].
    pub wheel_coulomb: Estimate,
    /// \[N·m·s/rad\].
    pub bearing_viscous: Estimate,
    /// \[N·m\].
    pub bearing_coulomb: Estimate,
    /// The `tanh` width assumed.
    pub smoothing: f64,
}

impl FrictionEstimate {
    /// The four coefficients with their `[friction]` key names.
    #[must_use]
    pub fn entries(&self) -> [(&'static str, Estimate); 4] {
        [
            ("wheel_viscous", self.wheel_viscous),
            ("wheel_coulomb", self.wheel_coulomb),
            ("bearing_viscous", self.bearing_viscous),
            ("bearing_coulomb", self.bearing_coulomb),
        ]
    }
}

/// How the estimate was obtained.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Method {
    /// A sentence.
    pub summary: String,
    /// Zero-phase filter cutoff of the first estimate \[Hz\].
    pub filter_cutoff_hz: f64,
    /// Output-error window \[s\] and its number of samples.
    pub window_s: f64,
    /// Samples per window.
    pub window_samples: usize,
    /// Levenberg–Marquardt iterations (both passes).
    pub iterations: usize,
    /// The equation-error estimate that started the refinement, in the order of `unknowns`.
    pub least_squares: Vec<f64>,
    /// The names of the unknowns.
    pub unknowns: Vec<&'static str>,
    /// Root-mean-square equation error of the least-squares fit for each delay tried \[N·m\].
    pub delay_scan_rms: Vec<f64>,
    /// Noise levels estimated from the log (`x` \[m\], `theta` \[rad\], gyro [rad/s]) and used as
    /// the channels' weights.
    pub noise: [f64; 3],
}

/// The log's shape.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LogInfo {
    /// Samples.
    pub samples: usize,
    /// Samples per second.
    pub rate_hz: f64,
    /// Seconds.
    pub duration_s: f64,
    /// Whether a gyro column was used.
    pub gyro: bool,
}

/// Fit quality on the estimation log and, if given, a validation log.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Fits {
    /// On the log the parameters were estimated from.
    pub estimation: FitQuality,
    /// On a second log.
    pub validation: Option<FitQuality>,
}

/// The identified robot.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Identified {
    /// `[pi1, pi2, pi3, pi4]`.
    pub pi: [f64; 4],
    /// Their 95 % half-widths.
    pub pi_ci95: [f64; 4],
    /// `pi4 / pi2`, which must equal `g` for a physical robot [m/s²].
    pub pi4_over_pi2: f64,
    /// `(pi4/pi2) / g − 1`.
    pub gravity_check: f64,
    /// Physical parameters where the weighed masses make them identifiable.
    pub params: Physical,
    /// Friction.
    pub friction: FrictionEstimate,
    /// Actuation delay \[samples\].
    pub delay_samples: usize,
    /// Tilt sensor bias \[rad\] (`theta_meas = theta + bias`).
    pub theta_bias: Estimate,
    /// Fit quality.
    pub fit: Fits,
    /// The method.
    pub method: Method,
    /// The log.
    pub log: LogInfo,
    #[serde(skip)]
    unknowns: Unknowns,
    #[serde(skip)]
    options: Options,
}

/// Identifies the robot that produced `log`.
pub fn identify(log: &ExperimentLog, options: &Options) -> Result<Identified, IdentError> {
    options.validate()?;
    let mut prep = Prepared::new(log);
    check_signals(&prep)?;
    let r = options.wheel_radius;
    // The first estimate at the default cutoff; where noise makes it unphysical, at lower ones
    // (the noise on a second derivative falls with the cube of the cutoff).
    let mut first_try = None;
    let (scan, best, start) = loop {
        let scan: Vec<f64> = (0..=options.max_delay)
            .map(|d| least_squares(&prep, d, r, options.smoothing).map_or(f64::INFINITY, |f| f.rms))
            .collect();
        let best = (0..scan.len()).min_by(|a, b| scan[*a].total_cmp(&scan[*b])).unwrap_or(0);
        let start = least_squares(&prep, best, r, options.smoothing);
        let start_pi = start.map(|s| s.unknowns.pi());
        first_try.get_or_insert(start_pi);
        match start {
            Some(s) if s.unknowns.pi().is_physical() => break (scan, best, s),
            _ if prep.cutoff > 0.2 * cutoff(log.rate()) => {
                prep = Prepared::with_cutoff(log, 0.5 * prep.cutoff)
            }
            _ => {
                return Err(match first_try.flatten() {
                    None => IdentError::TooLittleExcitation(
                        "the regressor is singular: the log does not move the robot enough".into(),
                    ),
                    Some(pi) => IdentError::FitFailed(format!(
                        "the least-squares estimate pi = {:?} is not a physical robot, even with the filter's cutoff lowered to {:.2} Hz (is the wheel radius right? is tau the commanded torque in N·m? is theta in rad, positive leaning toward +x?)",
                        pi.0, prep.cutoff
                    )),
                });
            }
        }
    };
    let mut start_u = start.unknowns;
    for v in &mut start_u.values[4..8] {
        *v = v.max(0.0);
    }
    let window_samples = ((options.window / log.period).round() as usize).max(8);
    let scales = scales(&prep, r, &start_u);
    let mut weights = prep.noise_weights();
    // The delay: the scan's best and its neighbours, each refined with the same weights on every
    // eighth window (the windows spread over the whole log).
    let mut iterations = 0;
    let mut candidates: Vec<(usize, Solution)> = Vec::new();
    for d in best.saturating_sub(1)..=(best + 1).min(options.max_delay) {
        let problem = problem(&prep, d, options, window_samples, weights).thinned(2 * SUBSET);
        let z = initial_states(&prep, &problem, start_u.theta_bias());
        if let Ok(s) = problem.solve(start_u, z, &scales, false, DELAY_ITERATIONS) {
            iterations += s.iterations;
            candidates.push((d, s));
        }
    }
    let (delay, first) =
        candidates.into_iter().min_by(|a, b| a.1.cost.total_cmp(&b.1.cost)).ok_or_else(|| {
            IdentError::FitFailed("the output-error refinement diverged for every delay".into())
        })?;
    let subset = problem(&prep, delay, options, window_samples, weights).thinned(SUBSET);
    let z = initial_states(&prep, &subset, first.u.theta_bias());
    let z = subset.solve(first.u, z, &scales, true, 3).map_err(IdentError::FitFailed)?.z;
    let first =
        subset.solve(first.u, z, &scales, false, options.max_iterations).map_err(IdentError::FitFailed)?;
    iterations += first.iterations;
    // Then every window, each channel weighted by its own residual level.
    for (w, rms) in weights.iter_mut().zip(first.rms) {
        if *w > 0.0 {
            *w = 1.0 / rms.max(1e-12);
        }
    }
    let problem = problem(&prep, delay, options, window_samples, weights);
    // The windows' initial states first, the unknowns held (a third of the work per iteration).
    let z = initial_states(&prep, &problem, first.u.theta_bias());
    let z = problem.solve(first.u, z, &scales, true, 3).map_err(IdentError::FitFailed)?.z;
    let sol =
        problem.solve(first.u, z, &scales, false, options.max_iterations).map_err(IdentError::FitFailed)?;
    iterations += sol.iterations;
    let ci: Vec<f64> = (0..N_UNKNOWNS).map(|i| 1.96 * sol.covariance[(i, i)].max(0.0).sqrt()).collect();
    check_confidence(&prep, &sol.u, &ci)?;
    let u = sol.u;
    let est = |i: usize| Estimate { value: u.values[i], ci95: ci[i] };
    let pi = u.pi().0;
    let estimation = fit_quality(&problem, &sol.u, &sol.z);
    Ok(Identified {
        pi,
        pi_ci95: [ci[0], ci[1], ci[2], ci[3]],
        pi4_over_pi2: pi[3] / pi[1],
        gravity_check: pi[3] / pi[1] / options.gravity - 1.0,
        params: physical(&u.pi(), r, options.total_mass, options.wheel_mass),
        friction: FrictionEstimate {
            wheel_viscous: est(4),
            wheel_coulomb: est(5),
            bearing_viscous: est(6),
            bearing_coulomb: est(7),
            smoothing: options.smoothing,
        },
        delay_samples: delay,
        theta_bias: est(8),
        fit: Fits { estimation, validation: None },
        method: Method {
            summary: "least squares on the regressor with zero-phase filtered derivatives (delay by the smallest equation error), then multi-step output-error minimization by Levenberg-Marquardt over pi, friction, tilt bias and each window's initial state, the logged command delayed and held as the input, residuals weighted by each channel's noise".into(),
            filter_cutoff_hz: prep.cutoff,
            window_s: window_samples as f64 * log.period,
            window_samples,
            iterations,
            least_squares: start.unknowns.values.to_vec(),
            unknowns: UNKNOWN_NAMES.to_vec(),
            delay_scan_rms: scan,
            noise: prep.noise,
        },
        log: LogInfo { samples: log.len(), rate_hz: log.rate(), duration_s: log.duration(), gyro: log.theta_dot.is_some() },
        unknowns: u,
        options: *options,
    })
}

impl Identified {
    /// The nine unknowns as estimated.
    #[must_use]
    pub fn unknowns(&self) -> &Unknowns {
        &self.unknowns
    }

    /// Fit quality of this model on another log (its windows' initial states fitted, nothing
    /// else); also records it as the validation fit.
    pub fn validate_on(&mut self, log: &ExperimentLog) -> Result<FitQuality, IdentError> {
        let (q, _) = self.predict(log)?;
        self.fit.validation = Some(q.clone());
        Ok(q)
    }

    /// The multi-step prediction of `log` by this model: the fit quality and, per sample, the
    /// predicted `x`, measured-frame `theta` (bias added) and the torque acting (NaN outside the
    /// windows).
    pub fn predict(&self, log: &ExperimentLog) -> Result<(FitQuality, Prediction), IdentError> {
        let prep = Prepared::new(log);
        let o = &self.options;
        let window_samples = self.method.window_samples;
        let problem = problem(&prep, self.delay_samples, o, window_samples, prep.noise_weights());
        let z = initial_states(&prep, &problem, self.unknowns.theta_bias());
        let scales = [1.0; N_UNKNOWNS];
        let sol = problem
            .solve(self.unknowns, z, &scales, true, o.max_iterations)
            .map_err(IdentError::FitFailed)?;
        let q = fit_quality(&problem, &self.unknowns, &sol.z);
        let n = log.len();
        let mut pred = Prediction {
            x: vec![f64::NAN; n],
            theta: vec![f64::NAN; n],
            tau_applied: problem.applied.clone(),
        };
        for (k, s) in problem.trajectory(&self.unknowns, &sol.z).unwrap_or_default() {
            pred.x[k] = s.x;
            pred.theta[k] = s.theta + self.unknowns.theta_bias();
        }
        Ok((q, pred))
    }
}

/// A model's multi-step prediction of a log, per sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Prediction {
    /// Predicted wheel travel \[m\].
    pub x: Vec<f64>,
    /// Predicted tilt as the sensor would read it \[rad\].
    pub theta: Vec<f64>,
    /// The torque acting on the plant (the command, delayed) \[N·m\].
    pub tau_applied: Vec<f64>,
}

/// The share of windows the delay and the first pass use: every `SUBSET`-th.
const SUBSET: usize = 4;
/// Iterations spent on each candidate delay.
const DELAY_ITERATIONS: usize = 5;

fn problem<'a>(
    prep: &'a Prepared<'a>,
    delay: usize,
    o: &Options,
    window: usize,
    weights: [f64; 3],
) -> Problem<'a> {
    let n = prep.log.len();
    Problem {
        prep,
        applied: prep.applied(delay),
        r: o.wheel_radius,
        smoothing: o.smoothing,
        substeps: ((prep.h / 0.0025 - 1e-9).ceil() as usize).max(1),
        weights,
        windows: windows(o.max_delay.max(delay) + 1, n, window),
    }
}

fn initial_states(prep: &Prepared, problem: &Problem, bias: f64) -> Vec<twip_core::State<f64>> {
    problem.windows.iter().map(|w| prep.state(w.start, bias)).collect()
}

/// Typical magnitudes of the unknowns, for finite-difference steps when an estimate is near 0.
fn scales(prep: &Prepared, r: f64, u: &Unknowns) -> [f64; N_UNKNOWNS] {
    let rms = |v: &[f64]| (v.iter().map(|a| a * a).sum::<f64>() / v.len().max(1) as f64).sqrt();
    let tau = rms(&prep.log.tau).max(1e-9);
    let v = rms(&prep.x[1]).max(1e-6);
    let w = prep.x[1].iter().zip(&prep.theta[1]).map(|(a, b)| (a / r - b).powi(2)).sum::<f64>();
    let w = (w / prep.x[1].len().max(1) as f64).sqrt().max(1e-6);
    let mut s = [tau / (r * v), tau / r, tau / w, tau, tau / (r * v), tau / r, tau / w, tau, 1e-3];
    for (a, b) in s.iter_mut().zip(u.values).take(4) {
        *a = b.abs();
    }
    s
}
