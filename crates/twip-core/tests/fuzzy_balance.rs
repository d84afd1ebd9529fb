//! The Table-1 balance controller: scaling, validation, NaN handling and the Controller impl.

use twip_core::fuzzy::{Defuzzifier, FuzzyBalance, FuzzyBalanceConfig, Mamdani, SIGNAL_NAMES};
use twip_core::{Controller, ParamError, Range, Setpoint, State, Telemetry};

#[test]
fn default_config_is_the_documented_one() {
    let c = FuzzyBalanceConfig::<f64>::default();
    assert_eq!((c.e_scale, c.de_scale, c.u_scale), (0.5, 2.5, 1.0));
    assert_eq!(c.defuzzifier, Defuzzifier::Centroid);
    assert_eq!(FuzzyBalance::<f64>::paper().config(), &c);
    assert_eq!(FuzzyBalance::try_new(c), Ok(FuzzyBalance::<f64>::paper()));
}

#[test]
fn validation_names_the_field() {
    let ok = FuzzyBalanceConfig::<f64>::default();
    let positive = |field| ParamError::OutOfRange { field, range: Range::POSITIVE };
    let bad: [(FuzzyBalanceConfig<f64>, ParamError); 6] = [
        (FuzzyBalanceConfig { e_scale: f64::NAN, ..ok }, ParamError::NonFinite("e_scale")),
        (FuzzyBalanceConfig { e_scale: 0.0, ..ok }, positive("e_scale")),
        (FuzzyBalanceConfig { de_scale: f64::INFINITY, ..ok }, ParamError::NonFinite("de_scale")),
        (FuzzyBalanceConfig { de_scale: -2.5, ..ok }, positive("de_scale")),
        (FuzzyBalanceConfig { u_scale: -0.0, ..ok }, positive("u_scale")),
        (FuzzyBalanceConfig { u_scale: f64::NEG_INFINITY, ..ok }, ParamError::NonFinite("u_scale")),
    ];
    for (cfg, want) in bad {
        assert_eq!(FuzzyBalance::try_new(cfg).unwrap_err(), want);
        assert_eq!(cfg.validate().unwrap_err().field(), want.field());
    }
}

#[test]
fn torque_is_u_times_the_normalized_surface() {
    let cfg = FuzzyBalanceConfig::<f64> { e_scale: 0.5, de_scale: 2.0, u_scale: 2.0, ..Default::default() };
    let c = FuzzyBalance::try_new(cfg).unwrap();
    // e = 0.375 -> e_n = 0.75, de = 0.6 -> de_n = 0.3: F = 47/84 (fuzzy_surface.rs).
    assert!((c.torque(0.375, 0.6) - 2.0 * 47.0 / 84.0).abs() < 1e-12);
    assert_eq!(c.normalize(0.375, 0.6), (0.75, 0.3));
    // Saturation: beyond the scale the input is clamped, F(1, 1) = 5/6.
    assert!((c.torque(10.0, 1e9) - 2.0 * 5.0 / 6.0).abs() < 1e-12);
    assert_eq!(c.torque(f64::INFINITY, f64::INFINITY), c.torque(0.5, 2.0));
    // Tracking form.
    assert_eq!(c.torque_tracking(0.5, 0.25, 0.125, -0.35), c.torque(0.375, 0.25 + 0.35));
    // The evaluation record matches.
    let ev = c.evaluate(0.375, 0.6);
    assert_eq!((ev.e_n, ev.de_n, ev.tau), (0.75, 0.3, c.torque(0.375, 0.6)));
    assert_eq!(ev.u_n * 2.0, ev.tau);
}

#[test]
fn nan_is_treated_as_zero_error() {
    let c = FuzzyBalance::<f64>::paper();
    assert_eq!(c.torque(f64::NAN, 0.75), c.torque(0.0, 0.75));
    assert_eq!(c.torque(0.1, f64::NAN), c.torque(0.1, 0.0));
    assert_eq!(c.torque(f64::NAN, f64::NAN), 0.0);
    let c32 = FuzzyBalance::<f32>::paper();
    assert_eq!(c32.torque(f32::NAN, f32::NAN), 0.0);
    assert!(c32.torque(f32::MAX, f32::MIN).is_finite());
}

#[test]
fn defuzzifier_choice_is_used() {
    let mk = |d| {
        FuzzyBalance::<f64>::try_new(FuzzyBalanceConfig { defuzzifier: d, ..Default::default() }).unwrap()
    };
    // e_n = 0.75, de_n = 0.3: centroid 47/84, bisector 0.5625, mom 0.625 (fuzzy_surface.rs).
    let (e, de) = (0.375, 0.75);
    assert!((mk(Defuzzifier::Centroid).torque(e, de) - 47.0 / 84.0).abs() < 1e-12);
    assert!((mk(Defuzzifier::Bisector).torque(e, de) - 0.5625).abs() < 1e-12);
    assert!((mk(Defuzzifier::MeanOfMaximum).torque(e, de) - 0.625).abs() < 1e-12);
}

#[test]
fn controller_balances_about_upright_and_reports_signals() {
    let mut c = FuzzyBalance::<f64>::paper();
    let far = Setpoint { x: 10.0, x_dot: 1.0, x_ddot: 0.5 };
    // theta = 0.375 rad (e_n 0.75), theta_dot = 0.75 rad/s (de_n 0.3); x is ignored.
    let s = State::new(3.0, 0.375, -1.0, 0.75);
    let tau = c.control(0.01, &s, &far);
    assert!((tau - 47.0 / 84.0).abs() < 1e-12);
    // The position setpoint does not matter; leaning toward +x gives tau > 0 (stabilizing).
    assert_eq!(c.control(0.01, &s, &Setpoint::default()), tau);
    assert!(tau > 0.0);
    assert_eq!(c.theta_ref(), 0.0);
    assert_eq!(c.signal_names(), &SIGNAL_NAMES);
    let mut out = [f64::NAN; 7];
    c.signals(&mut out);
    // e_n .75 -> PS .5, PB .5; de_n .3 -> Z .4, PS .6: strengths .5, .5, .4, .4.
    let want = [0.75, 0.3, 47.0 / 84.0, 0.5, 0.5, 0.4, 0.4];
    for (name, (g, w)) in SIGNAL_NAMES.iter().zip(out.iter().zip(want)) {
        assert!((g - w).abs() < 1e-12, "{name}: {g} vs {w}");
    }
    assert_eq!(c.last().tau, tau);
    // A short buffer gets the first signals only.
    let mut short = [0.0; 2];
    c.signals(&mut short);
    assert_eq!(short, [0.75, 0.3]);
    c.reset();
    c.signals(&mut out);
    assert_eq!(out, [0.0; 7]);
}

#[test]
fn table1_engine_is_shared() {
    let c = FuzzyBalance::<f32>::paper();
    assert_eq!(c.engine(), &Mamdani::<f32, 5>::table1());
    assert!((c.torque(0.25, 1.25) - 0.5).abs() < 1e-6); // F(0.5, 0.5) = 0.5
}
