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

use crate::kinds::{Built, SimController};
use crate::scenario::Scenario;
use crate::simulate::{Run, Sample, Setup, SimError, Stepper, run_scenario, setup_of};
use twip_core::State;
use twip_core::lanes::rk4_step_pair;

/// Two independent runs (recording off) advanced in lock step: sample A, sample B, advance A,
/// advance B. Each result is exactly what [`simulate`](crate::simulate::simulate) returns for that run alone (see the
/// [module](self) for how).
pub fn simulate_pair<C: SimController>(
    (setup_a, controller_a): (Setup<'_>, &mut C),
    (setup_b, controller_b): (Setup<'_>, &mut C),
) -> (Result<Run, SimError>, Result<Run, SimError>) {
    let mut a = Stepper::new(setup_a, controller_a, false);
    let mut b = Stepper::new(setup_b, controller_b, false);
    let (mut ended_a, mut ended_b): (Ended, Ended) = (None, None);
    while ended_a.is_none() || ended_b.is_none() {
        if ended_a.is_none() && ended_b.is_none() {
            // Both controllers back to back, so that their work interleaves too.
            let ((spa, ma), (spb, mb)) = (a.measure(), b.measure());
            let tau_a = a.control(&spa, &ma);
            let tau_b = b.control(&spb, &mb);
            for (sim, (sp, m, tau), ended) in
                [(&mut a, (spa, ma, tau_a), &mut ended_a), (&mut b, (spb, mb, tau_b), &mut ended_b)]
            {
                settle(ended, sim.command(&sp, &m, tau));
            }
        } else {
            sample(&mut a, &mut ended_a);
            sample(&mut b, &mut ended_b);
        }
        let both = ended_a.is_none() && ended_b.is_none();
        if let Some((sa, sb)) = if both { rk4_step_together(&mut a, &mut b) } else { None } {
            for (sim, s, ended) in [(&mut a, sa, &mut ended_a), (&mut b, sb, &mut ended_b)] {
                if let Err(e) = sim.end_single_step(s) {
                    *ended = Some(Err(e));
                }
            }
        } else {
            advance(&mut a, &mut ended_a);
            advance(&mut b, &mut ended_b);
        }
    }
    (finish(a, ended_a), finish(b, ended_b))
}

/// [`run_scenario`] of two scenarios (recording off), advanced in
/// lock step by [`simulate_pair`]: each result is the one `run_scenario(sc, false)` gives, the
/// two together faster on one core than one after the other (what sweeps use).
pub fn run_scenario_pair(a: &Scenario, b: &Scenario) -> (Result<Run, SimError>, Result<Run, SimError>) {
    match (a.controller.build(), b.controller.build()) {
        // The lock step is the planar loop's: spatial runs go alone.
        (Ok(Built::Builtin(mut ca)), Ok(Built::Builtin(mut cb)))
            if a.spatial.is_none() && b.spatial.is_none() =>
        {
            simulate_pair((setup_of(a), &mut ca), (setup_of(b), &mut cb))
        }
        // A build error or a custom kind: each alone.
        _ => (run_scenario(a, false), run_scenario(b, false)),
    }
}

/// How a run of a pair ended: `None` while it goes on, `Some(Ok)` once its last sample is taken,
/// `Some(Err)` on failure. (This shape, the two flags beside the two steppers and both runs
/// handled in one loop over the pair, is what the optimizer pairs best: 2,144 million
/// instructions for `bench_scaling sweep 200 1`, against 2,192 million for the same loop written
/// over a struct holding each stepper with its flag, where two of the four RK4 stages' lane
/// divisions came out unpaired.)
type Ended = Option<Result<(), SimError>>;

/// Notes a sample's outcome: the last sample ends the run, an error fails it.
#[inline]
fn settle(ended: &mut Ended, sampled: Result<Sample, SimError>) {
    match sampled {
        Ok(Sample::Continue) => {}
        Ok(Sample::Finished | Sample::Fell { .. }) => *ended = Some(Ok(())),
        Err(e) => *ended = Some(Err(e)),
    }
}

/// A sample of a run that goes on.
#[inline]
fn sample<C: SimController>(sim: &mut Stepper<'_, '_, C>, ended: &mut Ended) {
    if ended.is_none() {
        settle(ended, sim.sample());
    }
}

/// A control period of a run that goes on, advanced alone.
#[inline]
fn advance<C: SimController>(sim: &mut Stepper<'_, '_, C>, ended: &mut Ended) {
    if ended.is_none()
        && let Err(e) = sim.advance()
    {
        *ended = Some(Err(e));
    }
}

/// The run's result.
fn finish<C: SimController>(sim: Stepper<'_, '_, C>, ended: Ended) -> Result<Run, SimError> {
    match ended {
        Some(Err(e)) => Err(e),
        _ => Ok(sim.finish()),
    }
}

/// Both runs' states after their control periods, integrated together, when both periods are
/// a single RK4 step of the same `dt` (the events due now applied first, as
/// [`Stepper::advance`] would); `None` (nothing integrated) otherwise.
#[inline]
fn rk4_step_together<C: SimController>(
    a: &mut Stepper<'_, '_, C>,
    b: &mut Stepper<'_, '_, C>,
) -> Option<(State<f64>, State<f64>)> {
    let single_rk4_step = |sim: &mut Stepper<'_, '_, C>| {
        sim.apply_events_due(sim.time());
        sim.is_single_rk4_step()
    };
    if a.dt() != b.dt() || !single_rk4_step(a) || !single_rk4_step(b) {
        return None;
    }
    let dt = a.dt();
    let (sa, sb) = match (a.bare_torque(), b.bare_torque()) {
        // Both bare plants under a torque: one RK4 step of two-lane vectors.
        (Some(tau_a), Some(tau_b)) => bare::rk4_step_two(
            (a.model(), tau_a, a.time(), a.state()),
            (b.model(), tau_b, b.time(), b.state()),
            dt,
        ),
        // Otherwise two scalar steps interleaved stage by stage.
        _ => {
            let fa = |t: f64, x: &State<f64>| a.derivative(t, x);
            let fb = |t: f64, x: &State<f64>| b.derivative(t, x);
            rk4_step_pair((&fa, a.time(), a.state()), (&fb, b.time(), b.state()), dt)
        }
    };
    Some((sa, sb))
}
