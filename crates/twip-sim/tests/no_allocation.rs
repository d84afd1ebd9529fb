//! The hot paths do not allocate. The core's control and integrator steps never touch the heap;
//! a simulation allocates only while it sets up (plant, disturbance draws, the trajectory's rows
//! reserved up front), so its allocation count does not depend on how many samples it runs.
//!
//! Counted with `allocation-counter`, which installs a counting global allocator in this test
//! binary only.

use allocation_counter::measure;
use twip_core::control::cascade::{AdaptiveRobustFuzzy, CascadeConfig};
use twip_core::integrate::rk4_step;
use twip_core::{Controller, Model, Params, Reference, State, Telemetry};
use twip_sim::{Scenario, run_scenario};

#[test]
fn the_cascade_and_rk4_loop_never_allocate() {
    let paper = Params::<f64>::paper();
    let model = Model::try_new(paper).unwrap();
    let reference = Reference::<f64>::paper();
    let mut c = AdaptiveRobustFuzzy::try_new(CascadeConfig::paper(20.0, 20.0), paper).unwrap();
    let mut s = State::<f64>::upright();
    let mut signals = [0.0; 16];
    let info = measure(|| {
        for k in 0..20_000u32 {
            let t = f64::from(k) * 1e-3;
            let tau = c.control(1e-3, &s, &reference.at(t));
            c.signals(&mut signals);
            s = rk4_step(&|_t: f64, x: &State<f64>| model.derivative(x, tau), t, &s, 1e-3);
        }
    });
    assert_eq!(info.count_total, 0, "{info:?}");
    assert!((s.x - 10.0).abs() < 0.01, "the loop did its work: {s:?}");
}

/// Allocations of one run of the shipped scenario `file` with `duration`.
fn allocations(file: &str, duration: f64, record: bool) -> u64 {
    allocations_with(file, duration, record, &[])
}

/// [`allocations`] with more `--set` overrides.
fn allocations_with(file: &str, duration: f64, record: bool, sets: &[&str]) -> u64 {
    let path = format!("{}/../../scenarios/{file}", env!("CARGO_MANIFEST_DIR"));
    let mut overrides = vec![format!("simulation.duration={duration:?}")];
    overrides.extend(sets.iter().map(|s| s.to_string()));
    let sc = Scenario::from_file(std::path::Path::new(&path), &overrides).unwrap();
    let mut fell = false;
    let info = measure(|| {
        let run = run_scenario(&sc, record).unwrap();
        fell = run.summary.fall_time.is_some();
    });
    assert!(!fell, "{file} must stay up for this test");
    info.count_total
}

#[test]
fn a_run_allocates_only_while_setting_up() {
    // Fig. 4 and the effect scenarios whose models keep per-run state (drawn wind, sensor noise,
    // delay lines, the motor, an excitation's table), with and without recording: 2 s and 20 s runs make the same
    // number of allocations, so none is made per sample.
    for file in [
        "fig4.toml",
        "effect-wind.toml",
        "effect-sensors.toml",
        "effect-actuator.toml",
        "effect-payload.toml",
        "excite-paper.toml",
    ] {
        for record in [false, true] {
            let short = allocations(file, 2.0, record);
            let long = allocations(file, 20.0, record);
            eprintln!("{file}, record = {record}: {short} allocations (2 s), {long} (20 s)");
            assert_eq!(short, long, "{file}, record = {record}: {short} vs {long} allocations");
            assert!(short < 100, "{file}, record = {record}: {short} allocations to set up");
        }
    }
}

#[test]
fn a_spatial_run_allocates_only_while_setting_up() {
    // The two-channel loop with a path follower, a spin, the person-sized robot, and the planar
    // sensors with their delay line on the spatial plant: 2 s and 20 s runs make the same number
    // of allocations.
    let cases: [(&str, &[&str]); 4] = [
        ("turn-figure-eight.toml", &[]),
        ("turn-spin.toml", &[]),
        ("turn-segway-circle.toml", &[]),
        ("effect-sensors.toml", &["plant.model=\"spatial\""]),
    ];
    for (file, sets) in cases {
        for record in [false, true] {
            let short = allocations_with(file, 2.0, record, sets);
            let long = allocations_with(file, 20.0, record, sets);
            eprintln!("{file} {sets:?}, record = {record}: {short} allocations (2 s), {long} (20 s)");
            assert_eq!(short, long, "{file}, record = {record}: {short} vs {long} allocations");
            assert!(short < 200, "{file}, record = {record}: {short} allocations to set up");
        }
    }
}
