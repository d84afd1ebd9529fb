//! The paper's law applied literally: a tested negative result on the real robot, and Spong's
//! theorem holding on the fully actuated twin (docs/PAPER.md).

use std::path::PathBuf;
use twip_sim::{Scenario, run_scenario};

fn load(name: &str, set: &[&str]) -> Scenario {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenarios/{name}.toml"));
    Scenario::from_file(&p, &set.iter().map(|s| s.to_string()).collect::<Vec<_>>()).unwrap()
}

#[test]
fn literal_projection_falls() {
    for g in ["20", "50"] {
        let sc = load("robust-literal", &[&format!("controller.lambda={g}"), &format!("controller.k={g}")]);
        let s = run_scenario(&sc, false).unwrap().summary;
        let t = s.fall_time.expect("the literal law must fall");
        assert!(t < 2.0, "fell only at {t} s");
        eprintln!("literal projection, Lambda = K = {g}: fell at {t:.3} s");
    }
}

#[test]
fn literal_projection_with_a_step_reference_falls_at_once() {
    let s = run_scenario(&load("robust-literal", &["reference.kind=step"]), false).unwrap().summary;
    let t = s.fall_time.expect("must fall");
    assert!(t < 0.1, "fell at {t} s");
    eprintln!("literal projection, step reference: fell at {t:.3} s");
}

#[test]
fn fuzzy_plus_projection_falls() {
    let s = run_scenario(&load("robust-plus-fuzzy", &[]), false).unwrap().summary;
    let t = s.fall_time.expect("the additive combination must fall");
    eprintln!("fuzzy + projection: fell at {t:.3} s");
}

/// On the twin: V's increment over each sample stays below the corrected eq 2.15 bound integrated
/// over the sample (`cp * max(bound at both ends)`), and after the transient the state stays in
/// the ultimate bound of eqs 2.11–2.18 (corrected).
fn twin_obeys_the_theorem(name: &str) {
    let sc = load(name, &[]);
    let run = run_scenario(&sc, true).unwrap();
    assert!(!run.summary.fell);
    assert!(run.summary.settling_time.is_some(), "{name} did not track");
    let tr = run.trajectory.unwrap();
    let col = |n: &str| tr.column(n).unwrap();
    let (t, v, bound, xn) = (col("t"), col("V"), col("V_dot_bound"), col("x_norm"));
    let cp = sc.sim.control_period;
    let mut worst_excess = f64::NEG_INFINITY;
    for k in 1..v.len() {
        let allowed = cp * bound[k - 1].max(bound[k]);
        worst_excess = worst_excess.max((v[k] - v[k - 1]) - allowed);
    }
    assert!(worst_excess <= 0.0, "{name}: V rose {worst_excess:e} above the eq 2.15 bound over one sample");
    let monitor = sc.lyapunov_monitor().expect("a twin scenario");
    let (c, radius) = monitor.ultimate_bound();
    let after = t.iter().position(|&x| x >= 2.0).unwrap();
    let v_max = v[after..].iter().copied().fold(0.0, f64::max);
    let x_max = xn[after..].iter().copied().fold(0.0, f64::max);
    assert!(v_max <= c, "{name}: V = {v_max} after the transient, ultimate level {c}");
    assert!(x_max <= radius, "{name}: |x| = {x_max}, ultimate radius {radius}");
    eprintln!(
        "{name}: worst V increment minus bound {worst_excess:.3e}; after 2 s V <= {v_max:.3e} (level {c:.3e}), |x| <= {x_max:.3e} (radius {radius:.3e}, ball w = {:.3e})",
        monitor.ball_radius()
    );
}

#[test]
fn twin_lambda_20_obeys_the_theorem() {
    twin_obeys_the_theorem("twin-robust-20");
}

#[test]
fn twin_lambda_50_obeys_the_theorem() {
    twin_obeys_the_theorem("twin-robust-50");
}

#[test]
fn twin_lambda_50_at_1_khz_is_beyond_the_sampling_limit() {
    // K lambda_max(M^-1) dt = 50 * 65 * 1e-3 > 2: the sampled PD term diverges.
    let sc = load("twin-robust-50", &["simulation.dt=0.001", "simulation.control_period=0.001"]);
    let s = run_scenario(&sc, false).unwrap().summary;
    assert!(s.fell || s.settling_time.is_none(), "{s:?}");
}

/// The literal projection's closed loop, linearized at the upright (central differences of the
/// plant under the controller), has an unstable real pole. Expected values from
/// `tools/analysis/literal_law_poles.py` (numpy, written independently): +5.4116 rad/s for
/// Λ = K = 20 and +5.2746 for 50.
#[test]
fn literal_projection_has_an_unstable_real_pole() {
    use twip_core::Controller;
    use twip_core::control::literal::{Mode, RobustConfig, RobustController};
    use twip_core::control::spong::RobustGains;
    use twip_core::fuzzy::FuzzyBalance;
    use twip_core::{Model, Params, Setpoint, State};
    for (g, expected) in [(20.0, 5.4116), (50.0, 5.2746)] {
        let cfg = RobustConfig {
            gains: RobustGains::diag(g),
            adapt: None,
            slotine_li: None,
            mode: Mode::Projection,
        };
        let model = Model::try_new(Params::<f64>::paper()).unwrap();
        let f = |s: [f64; 4]| {
            let mut c = RobustController::try_new(cfg, Params::paper(), FuzzyBalance::paper()).unwrap();
            let st = State::from_array(s);
            let tau = c.control(1e-3, &st, &Setpoint::default());
            model.derivative(&st, tau).to_array()
        };
        let h = 1e-7;
        let mut j = [[0.0; 4]; 4];
        for col in 0..4 {
            let mut p = [0.0; 4];
            p[col] = h;
            let mut m = [0.0; 4];
            m[col] = -h;
            let (fp, fm) = (f(p), f(m));
            for row in 0..4 {
                j[row][col] = (fp[row] - fm[row]) / (2.0 * h);
            }
        }
        let eig = twip_core::design::eigenvalues(&j).unwrap();
        let unstable: Vec<_> = eig.iter().filter(|e| e.0 > 0.0).collect();
        assert_eq!(unstable.len(), 1, "{eig:?}");
        assert!(unstable[0].1.abs() < 1e-9 && (unstable[0].0 - expected).abs() < 1e-3, "{eig:?}");
        eprintln!("literal projection, Lambda = K = {g}: unstable pole {:.4} rad/s", unstable[0].0);
    }
}
