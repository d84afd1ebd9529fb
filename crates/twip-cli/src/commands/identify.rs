//! `twip identify`: the robot's parameters from an experiment log.

use crate::BadInput;
use crate::cli::ForceArgs;
use crate::output::{OutDir, write_atomic};
use crate::plot::Meta;
use crate::plot::identify::{FitSeries, fit, residuals};
use anyhow::{Context, Result};
use clap::Args;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use twip_ident::{ExperimentLog, Identified, Options, identify};

/// Shown after `twip identify --help`.
pub const AFTER_HELP: &str = "\
THE LOG: a CSV with a header; columns by name, any order, extra columns ignored. Required: t [s],
x [m] (wheel travel, r x wheel angle), theta [rad] (the tilt as the robot estimates it, > 0 leaning
toward +x), tau [N m] (the total torque the controller COMMANDED, before any delay; or tau_left and
tau_right). Optional: theta_dot [rad/s] (the gyro: used when present). A fixed rate of 50 to
2000 Hz, at least 5 s, recorded while the robot balances (closed loop is the normal case). twip's
own trajectory.csv is a valid log, and so is the log.csv `twip excite` writes.

WRITES (into --out): identified.json (pi with 95 % intervals, physical parameters, friction, delay,
tilt bias, fit quality, method), identified.toml ([plant], [friction], [sensors] and
[controller.nominal] blocks to paste into a scenario, or to load with `twip simulate SCEN
--set-from identified.toml`), fit.png/.svg (measured vs re-simulated x, theta and the torque) and
residuals.png/.svg.

THE METHOD (docs/IDENTIFY.md): least squares on the regressor of eqs 4.3/4.4 with zero-phase
filtered derivatives, then multi-step output-error minimization (Levenberg-Marquardt over pi,
friction, tilt bias and each window's initial state; the command, delayed, as the input), which is
consistent in closed loop.

EXAMPLES:
  twip excite scenarios/excite-paper.toml --out out/excite
  twip identify out/excite/log.csv --wheel-radius 0.03 --out out/identified
  twip identify robot.csv --wheel-radius 0.065 --total-mass 1.22 --wheel-mass 0.12 \\
      --validate robot-second-run.csv --out out/my-robot";

/// Below this log duration \[s\] the study of docs/IDENTIFY.md saw wrong delays.
const SHORT_LOG: f64 = 20.0;

/// `twip identify`.
#[derive(Debug, Args)]
pub struct IdentifyArgs {
    /// The experiment log (CSV).
    pub log: PathBuf,
    /// Wheel radius in m (measure it: it sets the scale of x).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub wheel_radius: f64,
    /// The robot's total weighed mass (kg): makes wheel_inertia identifiable.
    #[arg(long, value_name = "KG")]
    pub total_mass: Option<f64>,
    /// The weighed mass of both wheels (kg): with --total-mass makes body_mass, com_distance and
    /// body_inertia identifiable (alone: assuming disc wheels).
    #[arg(long, value_name = "KG")]
    pub wheel_mass: Option<f64>,
    /// A second log of the same robot to validate the model on (fit quality only).
    #[arg(long, value_name = "LOG2.csv")]
    pub validate: Option<PathBuf>,
    /// Largest actuation delay tried (samples).
    #[arg(long, value_name = "N", default_value_t = Options::new(1.0).max_delay)]
    pub max_delay: usize,
    /// Length of the output-error windows (s).
    #[arg(long, value_name = "S", default_value_t = Options::new(1.0).window)]
    pub window: f64,
    /// Output directory (default `out/identify-<log file stem>`).
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Output folder policy.
    #[command(flatten)]
    pub force: ForceArgs,
}

fn read_log(path: &Path) -> Result<ExperimentLog> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| BadInput(format!("{}: cannot read the log: {e}", path.display())))?;
    ExperimentLog::parse(&text).map_err(|e| BadInput(format!("{}: {e}", path.display())).into())
}

/// `twip identify`.
pub fn run(a: IdentifyArgs) -> Result<()> {
    let mut o = Options::new(a.wheel_radius);
    o.total_mass = a.total_mass;
    o.wheel_mass = a.wheel_mass;
    o.max_delay = a.max_delay;
    o.window = a.window;
    o.validate().map_err(|e| BadInput(e.to_string()))?;
    let log = read_log(&a.log)?;
    let validation = a.validate.as_deref().map(read_log).transpose()?;
    let dir = a.out.clone().unwrap_or_else(|| {
        let stem = a.log.file_stem().and_then(|s| s.to_str()).unwrap_or("log");
        PathBuf::from("out").join(format!("identify-{stem}"))
    });
    let out = OutDir::prepare(&dir, a.force.force)?;
    eprintln!(
        "identifying from {} ({} samples, {:.0} Hz, {:.1} s)...",
        a.log.display(),
        log.len(),
        log.rate(),
        log.duration()
    );
    if log.duration() < SHORT_LOG {
        eprintln!(
            "note: a log shorter than {SHORT_LOG} s may give a wrong delay with intervals that do not show it (docs/IDENTIFY.md, the study); record longer if you can"
        );
    }
    let start = std::time::Instant::now();
    let mut id = identify(&log, &o).map_err(|e| BadInput(format!("{}: {e}", a.log.display())))?;
    if let (Some(v), Some(path)) = (&validation, &a.validate) {
        id.validate_on(v).map_err(|e| BadInput(format!("{}: {e}", path.display())))?;
    }
    let elapsed = start.elapsed().as_secs_f64();
    let stage = out.path();
    let json = serde_json::to_string_pretty(&id)? + "\n";
    write_atomic(&stage.join("identified.json"), json.as_bytes())?;
    let blocks = toml_blocks(&id, &a);
    write_atomic(&stage.join("identified.toml"), blocks.identified.as_bytes())?;
    write_atomic(&stage.join("belief.toml"), blocks.belief.as_bytes())?;
    let (_, pred) = id.predict(&log).map_err(|e| BadInput(format!("{}: {e}", a.log.display())))?;
    let series = FitSeries {
        t: &log.t,
        x: (&log.x, &pred.x),
        theta: (&log.theta, &pred.theta),
        tau: (&log.tau, &pred.tau_applied),
    };
    let q = &id.fit.estimation;
    let meta = Meta {
        title: format!("Identified from {}", a.log.display()),
        subtitle: format!(
            "pi = [{}], delay {} samples, theta bias {:.4} rad; multi-step ({:.2} s windows) NRMSE x {:.2e}, theta {:.2e}",
            id.pi.iter().map(|v| format!("{v:.4}")).collect::<Vec<_>>().join(", "),
            id.delay_samples,
            id.theta_bias.value,
            q.multi_step_horizon_s,
            q.multi_step.x,
            q.multi_step.theta
        ),
        ..Meta::default()
    };
    let mut shown = Vec::new();
    for (stem, fig) in [("fit", fit(&series, &meta)), ("residuals", residuals(&series, &meta))] {
        for p in fig.save_pair(stage, stem)? {
            shown.push(out.shown(&p));
        }
    }
    out.commit().context("writing the results")?;
    print_result(&id, elapsed);
    println!(
        "wrote {}: identified.json, identified.toml (the identified robot), belief.toml (its [controller.nominal] alone)",
        dir.display()
    );
    for p in shown {
        println!("  {}", p.display());
    }
    Ok(())
}

fn print_result(id: &Identified, elapsed: f64) {
    println!("identified in {elapsed:.2} s ({} iterations)", id.method.iterations);
    for (i, (v, c)) in id.pi.iter().zip(id.pi_ci95).enumerate() {
        println!("  pi{} = {v:.6} ± {c:.2e} ({:.2} %)", i + 1, 100.0 * c / v.abs());
    }
    println!("  pi4/pi2 = {:.4} m/s² ({:+.2} % from g)", id.pi4_over_pi2, 100.0 * id.gravity_check);
    let f = &id.friction;
    for (n, e) in f.entries() {
        println!("  {n} = {:.4e} ± {:.1e}", e.value, e.ci95);
    }
    println!(
        "  delay = {} samples, theta_bias = {:.5} ± {:.1e} rad",
        id.delay_samples, id.theta_bias.value, id.theta_bias.ci95
    );
    let q = &id.fit.estimation;
    println!(
        "  fit (NRMSE): multi-step x {:.2e}, theta {:.2e}; one-step x {:.2e}, theta {:.2e}",
        q.multi_step.x, q.multi_step.theta, q.one_step.x, q.one_step.theta
    );
    if let Some(v) = &id.fit.validation {
        println!(
            "  validation (NRMSE): multi-step x {:.2e}, theta {:.2e}; one-step x {:.2e}, theta {:.2e}",
            v.multi_step.x, v.multi_step.theta, v.one_step.x, v.one_step.theta
        );
    }
    for n in &id.params.notes {
        println!("  note: {n}");
    }
}

/// `identified.toml` (the identified robot: `[plant]`, `[friction]`, `[sensors]` and the same
/// parameters as `[controller.nominal]`) and `belief.toml` (`[controller.nominal]` alone, for a
/// controller on the real robot).
struct Blocks {
    identified: String,
    belief: String,
}

/// The blocks to paste into a scenario.
fn toml_blocks(id: &Identified, a: &IdentifyArgs) -> Blocks {
    let pi = twip_core::Pi(id.pi);
    let identified = id.params.to_params(id.pi4_over_pi2);
    let physical = identified.is_some();
    let params =
        identified.or_else(|| pi.equivalent_params(a.wheel_radius)).unwrap_or_else(twip_core::Params::paper);
    let mut s = String::new();
    let _ = writeln!(s, "# Identified by `{}` from {}", crate::output::command_line(), a.log.display());
    let _ = writeln!(
        s,
        "# pi = [{}] (95 % ± [{}])",
        id.pi.iter().map(|v| format!("{v:.6}")).collect::<Vec<_>>().join(", "),
        id.pi_ci95.iter().map(|v| format!("{v:.1e}")).collect::<Vec<_>>().join(", ")
    );
    if !physical {
        let _ = writeln!(
            s,
            "# The masses were not all given, so these are AN equivalent robot: the same pi and r, hence the\n# same motion and the same controllers; the individual masses and inertias are not the robot's.\n# gravity = pi4/pi2."
        );
    }
    let section = |name: &str, with_gravity: bool| {
        let mut b = format!("\n[{name}]\n");
        for (key, v) in twip_core::params::PARAM_NAMES.iter().zip(params.to_array()) {
            if *key != "gravity" || with_gravity {
                let _ = writeln!(b, "{key} = {v:?}");
            }
        }
        b
    };
    let header = s.clone();
    s.push_str(&section("plant", true));
    s.push_str(&section("controller.nominal", false));
    let f = &id.friction;
    let _ = writeln!(s, "\n[friction]");
    for (n, e) in f.entries() {
        let _ = writeln!(s, "{n} = {:?}   # ± {:.1e} (95 %)", e.value.max(0.0), e.ci95);
    }
    let _ = writeln!(s, "smoothing = {:?}", f.smoothing);
    let _ = writeln!(s, "\n[sensors]");
    let _ = writeln!(s, "delay = {}   # control samples, measurement to actuation", id.delay_samples);
    let _ = writeln!(s, "bias = {{ theta = {:?} }}   # rad, the tilt estimate's offset", id.theta_bias.value);
    let belief = header
        + "# The controller's belief alone: `twip simulate ROBOT.toml --set-from belief.toml`.\n"
        + &section("controller.nominal", false);
    Blocks { identified: s, belief }
}
