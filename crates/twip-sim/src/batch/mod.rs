//! The fast paths, in one room: two runs in lock step for sweeps ([`run_scenario_pair`],
//! [`simulate_pair`]) and the bare plant's copy of the model that a lone run uses too.
//!
//! Each gives bit for bit what the plain loop ([`crate::simulate::simulate`]) gives; the point is
//! speed. One run's sample is a chain of dependent floating-point work, so a core left with one
//! chain waits on latencies; two interleaved chains fill those waits (`docs/PERFORMANCE.md`). A
//! pair is sampled together (both measured, both controllers called back to back), and when both
//! control periods are a single RK4 step, both plants take it together: two bare plants as one
//! step over the two-lane vectors of [`twip_core::lanes`], other plants as two scalar steps
//! interleaved stage by stage ([`twip_core::lanes::rk4_step_pair`]). Anything else (other
//! integrators, several steps per period, different steps, a run that has ended) advances each
//! run alone. `tests/lock_step.rs` checks every one of these paths against the lone runs.

mod bare;

pub(crate) use bare::BarePlant;

use crate::scenario::Scenario;
use crate::simulate::{Run, Sample, Setup, SimError, Stepper, setup_of, simulate};
use twip_core::lanes::rk4_step_pair;
use twip_core::{Controller, State};

/// Two independent runs (recording off) advanced in lock step: sample A, sample B, advance A,
/// advance B. Each result is exactly what [`simulate`] returns for that run alone (see the
/// [module](self) for how).
pub fn simulate_pair<C: Controller<f64>>(
    (setup_a, controller_a): (Setup<'_>, &mut C),
    (setup_b, controller_b): (Setup<'_>, &mut C),
) -> (Result<Run, SimError>, Result<Run, SimError>) {
    let mut a = PairedRun { sim: Stepper::new(setup_a, controller_a, false), ended: None };
    let mut b = PairedRun { sim: Stepper::new(setup_b, controller_b, false), ended: None };
    while a.running() || b.running() {
        if a.running() && b.running() {
            // Both controllers back to back, so that their work interleaves too.
            let ((spa, ma), (spb, mb)) = (a.sim.measure(), b.sim.measure());
            let tau_a = a.sim.control(&spa, &ma);
            let tau_b = b.sim.control(&spb, &mb);
            let sampled = a.sim.command(&spa, &ma, tau_a);
            a.settle(sampled);
            let sampled = b.sim.command(&spb, &mb, tau_b);
            b.settle(sampled);
        } else {
            a.sample();
            b.sample();
        }
        match (a.running() && b.running()).then(|| rk4_step_together(&mut a.sim, &mut b.sim)).flatten() {
            Some((ended_a, ended_b)) => {
                a.note(ended_a);
                b.note(ended_b);
            }
            None => {
                a.advance();
                b.advance();
            }
        }
    }
    (a.finish(), b.finish())
}

/// [`run_scenario`](crate::simulate::run_scenario) of two scenarios (recording off), advanced in
/// lock step by [`simulate_pair`]: each result is the one `run_scenario(sc, false)` gives, the
/// two together faster on one core than one after the other (what sweeps use).
pub fn run_scenario_pair(a: &Scenario, b: &Scenario) -> (Result<Run, SimError>, Result<Run, SimError>) {
    match (a.controller.build(), b.controller.build()) {
        (Ok(mut ca), Ok(mut cb)) => simulate_pair((setup_of(a), &mut ca), (setup_of(b), &mut cb)),
        (ca, cb) => (
            ca.map_err(SimError::Config).and_then(|mut c| simulate(setup_of(a), &mut c, false)),
            cb.map_err(SimError::Config).and_then(|mut c| simulate(setup_of(b), &mut c, false)),
        ),
    }
}

/// One run of a pair, and how it ended once it has.
struct PairedRun<'a, 'c, C> {
    sim: Stepper<'a, 'c, C>,
    /// `None` while the run goes on; `Some(Ok)` once its last sample is taken, `Some(Err)` on
    /// failure.
    ended: Option<Result<(), SimError>>,
}

impl<C: Controller<f64>> PairedRun<'_, '_, C> {
    fn running(&self) -> bool {
        self.ended.is_none()
    }

    /// Notes a sample's outcome: the last sample ends the run, an error fails it.
    fn settle(&mut self, sampled: Result<Sample, SimError>) {
        match sampled {
            Ok(Sample::Continue) => {}
            Ok(Sample::Finished | Sample::Fell { .. }) => self.ended = Some(Ok(())),
            Err(e) => self.ended = Some(Err(e)),
        }
    }

    /// Notes the outcome of a control period integrated elsewhere: an error fails the run.
    fn note(&mut self, period: Result<(), SimError>) {
        if let Err(e) = period {
            self.ended = Some(Err(e));
        }
    }

    fn sample(&mut self) {
        if self.running() {
            let sampled = self.sim.sample();
            self.settle(sampled);
        }
    }

    fn advance(&mut self) {
        if self.running() {
            let period = self.sim.advance();
            self.note(period);
        }
    }

    fn finish(self) -> Result<Run, SimError> {
        match self.ended {
            Some(Err(e)) => Err(e),
            _ => Ok(self.sim.finish()),
        }
    }
}

/// Both runs' control periods as one RK4 step each, taken together, when both periods are a
/// single RK4 step of the same `dt` (the events due now applied first, as
/// [`Stepper::advance`] would); `None` (nothing integrated) otherwise.
#[inline]
fn rk4_step_together<C: Controller<f64>>(
    a: &mut Stepper<'_, '_, C>,
    b: &mut Stepper<'_, '_, C>,
) -> Option<(Result<(), SimError>, Result<(), SimError>)> {
    let single_rk4_step = |sim: &mut Stepper<'_, '_, C>| {
        sim.apply_events_due(sim.time());
        sim.is_single_rk4_step()
    };
    if a.dt() != b.dt() || !single_rk4_step(a) || !single_rk4_step(b) {
        return None;
    }
    let dt = a.dt();
    let (sa, sb) = match (a.bare_plant(), b.bare_plant()) {
        // Both bare plants under a torque: one RK4 step of two-lane vectors.
        (Some(pa), Some(pb)) => {
            bare::rk4_step_two((&pa, a.time(), a.state()), (&pb, b.time(), b.state()), dt)
        }
        // Otherwise two scalar steps interleaved stage by stage.
        _ => {
            let fa = |t: f64, x: &State<f64>| a.derivative(t, x);
            let fb = |t: f64, x: &State<f64>| b.derivative(t, x);
            rk4_step_pair((&fa, a.time(), a.state()), (&fb, b.time(), b.state()), dt)
        }
    };
    Some((a.end_single_step(sa), b.end_single_step(sb)))
}
