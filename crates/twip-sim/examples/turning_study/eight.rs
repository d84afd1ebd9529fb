//! The figure-eight with ±30 % parameter errors.

use super::{load, number, pct, scenarios_dir, write};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;
use twip_core::params::PARAM_NAMES;
use twip_core::spatial::{SPATIAL_PARAM_NAMES, SpatialParams};
use twip_sim::scenario::Edit;
use twip_sim::study::exact;
use twip_sim::{Scenario, run_scenario};

/// The ten parameters of the spatial model, in the order they are drawn: the core's planar and
/// spatial names without gravity.
static PARAM_KEYS: std::sync::LazyLock<[&str; 10]> = std::sync::LazyLock::new(|| {
    let names: Vec<&str> =
        PARAM_NAMES.iter().chain(&SPATIAL_PARAM_NAMES).copied().filter(|n| *n != "gravity").collect();
    names.try_into().expect("ten parameters")
});
/// The heading laws compared.
pub const HEADING_LAWS: [&str; 3] = ["pd", "lqr", "adaptive_robust"];

/// Run `i`'s draws: ChaCha8 seeded with `seed`, stream `i`, one 53-bit uniform per key, within
/// ±30 % of `own` (as `twip sweep --vary KEY=pct(30)` draws them).
fn draws(own: &[f64; 10], seed: u64, i: u64) -> [f64; 10] {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(i);
    let p = 30.0;
    own.map(|v| {
        let (a, b) = (v * (1.0 - p / 100.0), v * (1.0 + p / 100.0));
        let (low, high) = (a.min(b), a.max(b));
        let u = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        low + (high - low) * u
    })
}

/// One figure-eight run.
struct EightRun {
    set: &'static str,
    heading: &'static str,
    run: u64,
    values: [f64; 10],
    fell: bool,
    lift: Option<f64>,
    min_normal_force: f64,
    rms_cross_track: f64,
    max_cross_track: f64,
    max_theta: f64,
    error: Option<String>,
}

impl EightRun {
    fn meets(&self) -> bool {
        self.error.is_none() && !self.fell && self.rms_cross_track < 0.02 && self.max_theta < 0.2
    }
}

fn eight_run(
    base: &Scenario,
    set: &'static str,
    heading: &'static str,
    run: u64,
    values: [f64; 10],
) -> EightRun {
    let section = if set == "belief" { "controller.nominal" } else { "plant" };
    let edits: Vec<Edit> =
        PARAM_KEYS.iter().zip(values).map(|(k, v)| number(&format!("{section}.{k}"), v)).collect();
    let mut out = EightRun {
        set,
        heading,
        run,
        values,
        fell: false,
        lift: None,
        min_normal_force: f64::NAN,
        rms_cross_track: f64::NAN,
        max_cross_track: f64::NAN,
        max_theta: f64::NAN,
        error: None,
    };
    let r = base
        .edited(&edits)
        .map_err(|e| e.to_string())
        .and_then(|sc| run_scenario(&sc, false).map_err(|e| e.to_string()));
    match r {
        Err(e) => out.error = Some(e),
        Ok(r) => {
            let t = r.summary.turning.expect("a spatial run");
            out.fell = r.summary.fell;
            out.lift = t.wheel_lift.map(|l| l.t);
            out.min_normal_force = t.min_normal_force;
            out.rms_cross_track = t.rms_cross_track.unwrap_or(f64::NAN);
            out.max_cross_track = t.max_abs_cross_track.unwrap_or(f64::NAN);
            out.max_theta = r.summary.max_abs_theta;
        }
    }
    out
}

pub(super) fn figure_eight(dir: &Path, runs: u64, seed: u64) {
    let path = scenarios_dir().join("turn-figure-eight.toml");
    let sets: [(&'static str, &[&str]); 2] =
        [("belief", &[]), ("plant", &["controller.nominal.from=\"paper\""])];
    let mut jobs = Vec::new();
    for (set, extra) in sets {
        for heading in HEADING_LAWS {
            let mut o: Vec<String> = extra.iter().map(|s| (*s).to_string()).collect();
            o.push(format!("controller.heading.kind=\"{heading}\""));
            let base = load(&path, &o);
            let spatial = base.spatial.as_ref().expect("a spatial scenario");
            let of = if set == "belief" { spatial.belief } else { spatial.params };
            let own = PARAM_KEYS.map(|k| of.get(k).expect("a parameter"));
            assert!(of == SpatialParams::paper(), "{set}: the unperturbed robot is the paper's");
            for i in 0..runs {
                jobs.push((set, heading, base.clone(), i, draws(&own, seed, i)));
            }
        }
    }
    let results: Vec<EightRun> =
        jobs.par_iter().map(|(set, heading, base, i, v)| eight_run(base, set, heading, *i, *v)).collect();
    let mut csv = String::from("set,heading,run,");
    for k in *PARAM_KEYS {
        let _ = write!(csv, "{k},");
    }
    csv.push_str(
        "meets,fell,wheel_lift_t,min_normal_force,rms_cross_track,max_abs_cross_track,max_abs_theta,error\n",
    );
    for r in &results {
        let _ = write!(csv, "{},{},{},", r.set, r.heading, r.run);
        for v in r.values {
            let _ = write!(csv, "{},", exact(v));
        }
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{}",
            r.meets(),
            r.fell,
            r.lift.map(exact).unwrap_or_default(),
            exact(r.min_normal_force),
            exact(r.rms_cross_track),
            exact(r.max_cross_track),
            exact(r.max_theta),
            r.error.as_deref().unwrap_or("").replace([',', '\n'], ";")
        );
    }
    write(dir, "figure_eight.csv", &csv);
    println!(
        "## Figure-eight (1 m lobes, 0.5 m/s) with ±30 % parameter errors ({runs} runs each, seed {seed})\n"
    );
    println!(
        "| ±30 % on | heading law | meets the criterion | fell | wheel lift | RMS cross-track [mm] p50 / p95 / max | max \\|θ\\| [rad] p50 / p95 / max | errors |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    let mut summary = String::from(
        "set,heading,runs,meets,fell,wheel_lift,errors,rms_cross_track_p50,rms_cross_track_p95,rms_cross_track_max,max_abs_theta_p50,max_abs_theta_p95,max_abs_theta_max\n",
    );
    let mut failures = Vec::new();
    for (set, _) in sets {
        for heading in HEADING_LAWS {
            let mine: Vec<&EightRun> =
                results.iter().filter(|r| r.set == set && r.heading == heading).collect();
            let n = mine.len();
            let meets = mine.iter().filter(|r| r.meets()).count();
            let fell = mine.iter().filter(|r| r.fell).count();
            let lift = mine.iter().filter(|r| r.lift.is_some()).count();
            let errors = mine.iter().filter(|r| r.error.is_some()).count();
            let sorted = |f: fn(&EightRun) -> f64| {
                let mut v: Vec<f64> = mine.iter().map(|r| f(r)).filter(|v| v.is_finite()).collect();
                v.sort_by(f64::total_cmp);
                v
            };
            let ct = sorted(|r| r.rms_cross_track);
            let th = sorted(|r| r.max_theta);
            let what =
                if set == "belief" { "belief (`controller.nominal.*`)" } else { "true robot (`plant.*`)" };
            println!(
                "| {what} | `{heading}` | {meets}/{n} | {fell} | {lift} | {:.2} / {:.2} / {:.2} | {:.4} / {:.4} / {:.4} | {errors} |",
                1e3 * pct(&ct, 0.5),
                1e3 * pct(&ct, 0.95),
                1e3 * pct(&ct, 1.0),
                pct(&th, 0.5),
                pct(&th, 0.95),
                pct(&th, 1.0),
            );
            let _ = writeln!(
                summary,
                "{set},{heading},{n},{meets},{fell},{lift},{errors},{},{},{},{},{},{}",
                exact(pct(&ct, 0.5)),
                exact(pct(&ct, 0.95)),
                exact(pct(&ct, 1.0)),
                exact(pct(&th, 0.5)),
                exact(pct(&th, 0.95)),
                exact(pct(&th, 1.0)),
            );
            failures.extend(mine.into_iter().filter(|r| !r.meets() || r.lift.is_some()));
        }
    }
    write(dir, "figure_eight_summary.csv", &summary);
    if failures.is_empty() {
        println!(
            "\nEvery run meets RMS cross-track < 0.02 m and max |θ| < 0.2 rad without a fall or a wheel lift."
        );
    } else {
        println!("\nRuns that miss the criterion (or lift a wheel):\n");
        for r in failures {
            println!(
                "- {} / {} run {}: fell {}, RMS cross-track {:.4} m, max |θ| {:.4} rad, wheel lift {:?}, error {:?}; values {:?}",
                r.set, r.heading, r.run, r.fell, r.rms_cross_track, r.max_theta, r.lift, r.error, r.values
            );
        }
    }
}
