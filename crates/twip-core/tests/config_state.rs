//! Every controller is a configuration plus a state: `reset()` returns it to exactly the value
//! `try_new` built (so a reset run repeats the first bit for bit), and its settings and states are
//! `Copy` values. In `f32` and `f64`.

use core::fmt::Debug;
use twip_core::control::cascade::{AdaptiveRobustFuzzy, CascadeConfig, CascadeState};
use twip_core::control::feedback_linearization::{
    FeedbackLinearization, FeedbackLinearizationConfig, FeedbackLinearizationState,
};
use twip_core::control::literal::{Mode, RobustConfig, RobustController, RobustState};
use twip_core::control::lqr::{StateFeedback, StateFeedbackConfig, StateFeedbackState};
use twip_core::control::pd_fuzzy::{PdFuzzy, PdFuzzyConfig, PdFuzzyState};
use twip_core::control::pid::{AntiWindup, CascadePid, PidConfig, PidState};
use twip_core::control::spong::{AdaptiveBound, RobustGains};
use twip_core::control::takagi_sugeno::{
    TakagiSugeno, TakagiSugenoConfig, TakagiSugenoDesign, TakagiSugenoState,
};
use twip_core::design::{DEFAULT_POLES, LqrWeights};
use twip_core::fuzzy::{FuzzyBalance, FuzzyBalanceConfig, FuzzyBalanceState};
use twip_core::{Controller, Model, Params, Real, Reference, Setpoint, State, Telemetry, linearize};

/// Runs `fresh` over a stretch of the Fig. 4 move with tilts and rates that exercise every branch
/// in reach, resets it, and runs it again.
fn reset_is_the_initial_value<T, C>(fresh: C)
where
    T: Real,
    C: Controller<T> + Telemetry<T> + Clone + PartialEq + Debug,
{
    let reference = Reference::<f64>::paper();
    let inputs: Vec<(State<T>, Setpoint<T>)> = (0..400)
        .map(|k| {
            let t = 0.02 * f64::from(k);
            let sp = reference.at(t);
            let a = f64::from(k) * 0.37;
            let s = State::new(sp.x + 0.1 * a.sin(), 0.25 * (1.3 * a).sin(), sp.x_dot, 2.0 * a.cos());
            (s.cast(), Setpoint { x: T::of(sp.x), x_dot: T::of(sp.x_dot), x_ddot: T::of(sp.x_ddot) })
        })
        .collect();
    let dt = T::of(1e-3);
    let mut c = fresh.clone();
    let n = c.signal_names().len();
    let run = |c: &mut C| -> Vec<T> {
        let mut row = vec![T::zero(); n];
        inputs
            .iter()
            .flat_map(|(s, sp)| {
                let tau = c.control(dt, s, sp);
                c.signals(&mut row);
                std::iter::once(tau).chain(std::iter::once(c.theta_ref())).chain(row.clone())
            })
            .collect()
    };
    let first = run(&mut c);
    assert!(first.iter().all(|v| v.is_finite()));
    assert_ne!(c, fresh, "the samples changed the state");
    c.reset();
    assert_eq!(c, fresh, "reset is the value try_new built");
    let mut zero = vec![T::zero(); n];
    c.signals(&mut zero);
    let mut fresh_signals = vec![T::zero(); n];
    fresh.signals(&mut fresh_signals);
    assert_eq!(zero, fresh_signals);
    assert_eq!(run(&mut c), first, "a reset run repeats the first");
}

fn every_controller<T: Real>() {
    let nominal = Params::<T>::paper();
    let design = Model::try_new(Params::<f64>::paper()).unwrap();
    reset_is_the_initial_value(
        AdaptiveRobustFuzzy::try_new(CascadeConfig::paper(T::of(20.0), T::of(20.0)), nominal).unwrap(),
    );
    let mut slotine = CascadeConfig::paper(T::of(20.0), T::of(20.0));
    (slotine.adapt, slotine.parameter_adaptation) = (None, Some(T::one()));
    reset_is_the_initial_value(AdaptiveRobustFuzzy::try_new(slotine, nominal).unwrap());
    for mode in [Mode::Projection, Mode::PlusFuzzy, Mode::FullyActuated] {
        let config = RobustConfig {
            gains: RobustGains::diag(T::of(20.0)),
            adapt: Some(AdaptiveBound::paper()),
            slotine_li: Some([T::of(0.1); 4]),
            mode,
        };
        reset_is_the_initial_value(
            RobustController::try_new(config, nominal, FuzzyBalance::paper()).unwrap(),
        );
    }
    reset_is_the_initial_value(FuzzyBalance::<T>::paper());
    let k = LqrWeights::default().lqr(&linearize(&design)).unwrap().k;
    reset_is_the_initial_value(StateFeedback::try_new(StateFeedbackConfig::<T>::from_f64(k)).unwrap());
    let mut pid = PidConfig::<T>::paper();
    reset_is_the_initial_value(CascadePid::try_new(pid).unwrap());
    (pid.tau_max, pid.anti_windup) = (Some(T::of(0.05)), AntiWindup::back_calculation());
    reset_is_the_initial_value(CascadePid::try_new(pid).unwrap());
    reset_is_the_initial_value(PdFuzzy::try_new(PdFuzzyConfig::<T>::paper()).unwrap());
    let fl = FeedbackLinearizationConfig::<T>::place(&design, DEFAULT_POLES).unwrap();
    reset_is_the_initial_value(FeedbackLinearization::try_new(fl, nominal).unwrap());
    let ts = TakagiSugenoDesign::default().config::<T>(&design).unwrap();
    reset_is_the_initial_value(TakagiSugeno::try_new(ts).unwrap());
}

#[test]
fn reset_restores_the_built_value_f64() {
    every_controller::<f64>();
}

#[test]
fn reset_restores_the_built_value_f32() {
    every_controller::<f32>();
}

#[test]
fn settings_and_states_are_copy() {
    fn copy<C: Copy>() {}
    copy::<CascadeConfig<f32>>();
    copy::<CascadeState<f32>>();
    copy::<RobustConfig<f32>>();
    copy::<RobustState<f32>>();
    copy::<FuzzyBalanceConfig<f32>>();
    copy::<FuzzyBalanceState<f32>>();
    copy::<StateFeedbackConfig<f32>>();
    copy::<StateFeedbackState<f32>>();
    copy::<PidConfig<f32>>();
    copy::<PidState<f32>>();
    copy::<PdFuzzyConfig<f32>>();
    copy::<PdFuzzyState<f32>>();
    copy::<FeedbackLinearizationConfig<f32>>();
    copy::<FeedbackLinearizationState<f32>>();
    copy::<TakagiSugenoConfig<f32>>();
    copy::<TakagiSugenoState<f32>>();
    // The state a controller starts in is the documented initial one.
    let c = AdaptiveRobustFuzzy::try_new(CascadeConfig::paper(20.0, 20.0), Params::paper()).unwrap();
    assert_eq!(c.state(), &CascadeState::initial(c.config(), &Params::paper().pi()));
    assert_eq!(c.state().rho_hat, 0.3);
    assert_eq!(TakagiSugenoState::<f64>::default().weights, [0.0, 1.0, 0.0]);
}
