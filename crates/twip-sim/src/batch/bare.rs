//! The bare plant's fast path: a copy of the true model under the held torque.

use crate::plant::{Command, Plant};
use crate::signal::TorqueSignal;
use twip_core::integrate::{System, rk4_step};
use twip_core::lanes::{F64x2, ModelX2};
use twip_core::{Model, State};

/// A bare plant (no friction, disturbance, slope or motor) under a held motor torque, closed
/// loop: its derivative is exactly [`Model::derivative`] of a copy of the true model, the same
/// operations [`Plant::derivative`] performs for it, without the plant's checks and branches at
/// every stage (a lone fig4 run is about 12 % faster this way, measured with `bench_scaling pair`).
/// Two such plants step as one RK4 step in lanes ([`rk4_step_two`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct BarePlant {
    model: Model<f64>,
    tau: f64,
}

impl BarePlant {
    /// The fast path for `plant` under `command`, when it applies ([`BarePlant::torque`]).
    #[inline]
    pub(crate) fn of(plant: &Plant, open_loop: Option<&TorqueSignal>, command: Command) -> Option<Self> {
        Self::torque(plant, open_loop, command).map(|tau| Self { model: plant.model, tau })
    }

    /// The held motor torque when the fast path applies to `plant` under `command`: a bare
    /// plant, closed loop (no open-loop signal) and a motor torque.
    #[inline]
    pub(crate) fn torque(plant: &Plant, open_loop: Option<&TorqueSignal>, command: Command) -> Option<f64> {
        match (plant.is_bare(), open_loop, command) {
            (true, None, Command::Torque(tau)) => Some(tau),
            _ => None,
        }
    }
}

impl System<f64> for BarePlant {
    #[inline(always)]
    fn derivative(&self, _t: f64, s: &State<f64>) -> State<f64> {
        self.model.derivative(s, self.tau)
    }
}

/// One RK4 step of `h` of two bare plants, each a true model under a held torque, from
/// `(ta, sa)` and `(tb, sb)`, as one step over [`F64x2`] lanes: each result is bit for bit the
/// [`rk4_step`] of its [`BarePlant`] (the models read in place).
#[inline]
pub(crate) fn rk4_step_two(
    (model_a, tau_a, ta, sa): (&Model<f64>, f64, f64, &State<f64>),
    (model_b, tau_b, tb, sb): (&Model<f64>, f64, f64, &State<f64>),
    h: f64,
) -> (State<f64>, State<f64>) {
    let models = ModelX2::new(model_a, model_b);
    let tau = F64x2::new(tau_a, tau_b);
    let s = rk4_step(&models.under(tau), F64x2::new(ta, tb), &ModelX2::join(sa, sb), F64x2::new(h, h));
    ModelX2::split(&s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use twip_core::Params;

    #[test]
    fn only_a_bare_closed_loop_torque_takes_the_fast_path() {
        let plant = Plant::new(Model::try_new(Params::paper()).unwrap());
        assert!(BarePlant::of(&plant, None, Command::Torque(0.1)).is_some());
        assert!(BarePlant::of(&plant, None, Command::Generalized([0.1, 0.0])).is_none());
        let mut sloped = plant.clone();
        sloped.slope = 0.05;
        assert!(BarePlant::of(&sloped, None, Command::Torque(0.1)).is_none());
        let s = State::new(0.1, 0.2, -0.3, 0.4);
        let bare = BarePlant::of(&plant, None, Command::Torque(0.1)).unwrap();
        assert_eq!(bare.derivative(0.5, &s), plant.derivative(0.5, &s, Command::Torque(0.1)));
    }
}
