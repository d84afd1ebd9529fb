//! Runs advanced in lock step (`run_scenario_pair`, what sweeps use) give exactly the results
//! of the same runs alone (`run_scenario`): the pairing is for speed only. Checked on pairs that
//! take every path of the lock-step loop: two bare plants (RK4 steps interleaved), a run that
//! falls or ends while the other goes on, effects and events (each run advanced on its own),
//! other integrators and sample rates, an open-loop run, and the fully actuated twin. And the
//! bare plant's fast paths (a copy of the model alone, two models in lanes in a pair) give what
//! the plant's general derivative gives.

use std::path::Path;
use twip_sim::simulate::run_scenario_pair;
use twip_sim::{Scenario, run_scenario};

fn load(file: &str, overrides: &[&str]) -> Scenario {
    let path = format!("{}/../../scenarios/{file}", env!("CARGO_MANIFEST_DIR"));
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Scenario::from_file(Path::new(&path), &overrides).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// Asserts that the pair's results equal the lone runs', both ways round.
fn same_as_alone(a: &Scenario, b: &Scenario) {
    let alone = (run_scenario(a, false), run_scenario(b, false));
    assert_eq!(run_scenario_pair(a, b), alone, "{} + {}", a.name, b.name);
    assert_eq!(run_scenario_pair(b, a), (alone.1, alone.0), "{} + {}", b.name, a.name);
}

#[test]
fn two_bare_robots_in_lock_step_match_their_lone_runs() {
    let a = load("fig4.toml", &["simulation.duration=6.0"]);
    let b =
        load("fig4.toml", &["simulation.duration=6.0", "plant.body_mass=0.72", "plant.com_distance=0.12"]);
    same_as_alone(&a, &b);
}

#[test]
fn a_run_that_falls_or_ends_first_leaves_the_other_unchanged() {
    let fig4 = load("fig4.toml", &["simulation.duration=3.0"]);
    let falls = load("robust-literal.toml", &[]);
    assert!(run_scenario(&falls, false).unwrap().summary.fall_time.is_some());
    same_as_alone(&fig4, &falls);
    same_as_alone(&fig4, &load("fig4.toml", &["simulation.duration=1.0"]));
}

#[test]
fn effects_integrators_rates_and_open_loop_in_lock_step_match_their_lone_runs() {
    let fig4 = load("fig4.toml", &["simulation.duration=2.0"]);
    for (file, overrides) in [
        ("effect-wind.toml", &["simulation.duration=2.0"][..]),
        ("effect-sensors.toml", &["simulation.duration=2.0"]),
        ("effect-payload.toml", &["simulation.duration=6.0"]),
        ("effect-actuator.toml", &["simulation.duration=2.0"]),
        ("fig4.toml", &["simulation.duration=2.0", "simulation.integrator=\"dopri5\""]),
        ("fig4.toml", &["simulation.duration=2.0", "simulation.integrator=\"euler\""]),
        ("fig4.toml", &["simulation.duration=2.0", "simulation.dt=0.0005"]),
        ("fig4.toml", &["simulation.duration=2.0", "simulation.control_period=0.004"]),
        ("open-loop-sine.toml", &[]),
        ("twin-robust-20.toml", &["simulation.duration=2.0"]),
    ] {
        same_as_alone(&fig4, &load(file, overrides));
    }
}

#[test]
fn the_bare_plant_fast_paths_give_what_the_general_plant_gives() {
    // A friction of zero leaves the physics as it is but makes the plant not bare: every stage
    // then goes through `Plant::derivative` with its effects, the plain path.
    let bare = load("fig4.toml", &["simulation.duration=3.0"]);
    let general = load(
        "fig4.toml",
        &[
            "simulation.duration=3.0",
            "friction.wheel_viscous=0.0",
            "friction.wheel_coulomb=0.0",
            "friction.bearing_viscous=0.0",
            "friction.bearing_coulomb=0.0",
        ],
    );
    assert!(!general.plant().is_bare() && bare.plant().is_bare());
    let plain = run_scenario(&general, true).unwrap();
    assert_eq!(run_scenario(&bare, true).unwrap(), plain, "a lone run on the model's copy");
    let plain = run_scenario(&general, false);
    let (lanes, _) = run_scenario_pair(&bare, &bare);
    assert_eq!(lanes, plain, "a pair in lanes");
    same_as_alone(&bare, &general);
}
