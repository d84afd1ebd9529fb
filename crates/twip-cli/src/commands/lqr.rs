//! `twip lqr`: an LQR design on the controller's belief of the plant.

use crate::BadInput;
use clap::Args;
use serde_json::json;
use std::path::PathBuf;
use twip_core::design::{LqrWeights, dlqr, zoh};
use twip_core::{Model, Params, linearize};
use twip_sim::Scenario;

/// `twip lqr`.
#[derive(Debug, Args)]
pub struct LqrArgs {
    /// The scenario whose controller belief (`[controller.nominal]`) to design on (default: the
    /// built-in scenario, whose belief is the paper's robot).
    pub scenario: Option<PathBuf>,
    /// Diagonal of the state weight Q for [x, theta, x_dot, theta_dot] (four numbers ≥ 0).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_name = "Q1,Q2,Q3,Q4")]
    pub q: Option<Vec<f64>>,
    /// Input weight r (> 0).
    #[arg(long, allow_negative_numbers = true, default_value_t = LqrWeights::default().r)]
    pub r: f64,
    /// Design the discrete LQR on the zero-order-hold model with this sample period (seconds)
    /// (cost summed per sample, not scaled by the period).
    #[arg(long, allow_negative_numbers = true, value_name = "DT")]
    pub dt: Option<f64>,
    /// Print JSON `{"K", "P", "closed_loop_eigenvalues", "residual", ...}` instead of text.
    #[arg(long)]
    pub json: bool,
    /// Scenario overrides.
    #[command(flatten)]
    pub scenario_args: crate::cli::ScenarioArgs,
}

/// Help text after the options.
pub const AFTER_HELP: &str = "\
The design is for the law tau = -K (s - s_ref), s = [x, theta, x_dot, theta_dot],
s_ref = [x_d, 0, x_dot_d, 0], on the linearization at the upright of the controller's belief:
the scenario's [controller.nominal] (whatever its controller kind), which defaults to the
paper's robot. [plant] is never used: the controller does not know it. --set applies after the
scenario's other [controller] keys are dropped, so --set controller.nominal.<key>=... works.

Continuous: minimizes the integral of s'Qs + r tau^2 (CARE). With --dt: minimizes the sum over
samples of s_k'Qs_k + r tau_k^2 on the exact zero-order-hold model (DARE); closed-loop
eigenvalues are then multipliers per sample. Exit code 2 for bad weights or an unstabilizable pair.

Examples:
  twip lqr --q 10,10,1,0.1 --r 10 --json
  twip lqr scenarios/fig4.toml --q 10,10,1,0.1 --r 10 --dt 0.01
  twip lqr --set controller.nominal.body_mass=0.78 --set controller.nominal.com_distance=0.195
";

/// `twip lqr`.
pub fn run(a: LqrArgs) -> anyhow::Result<()> {
    // The belief as kind "lqr" would see it: the file's [controller.nominal], other controller
    // keys dropped (they belong to the file's own kind).
    let set = &a.scenario_args.overrides()?;
    let sc = match &a.scenario {
        Some(p) => {
            // The file as written must be valid (errors carry its lines); --set is for kind "lqr".
            Scenario::from_file(p, &[])?;
            Scenario::from_file_for_kind(p, set, "lqr")?
        }
        None => Scenario::default_for_kind(set, "lqr")?,
    };
    let nominal = sc.controller.nominal().copied().unwrap_or_else(Params::paper);
    let qd: [f64; 4] = match &a.q {
        None => LqrWeights::default().q,
        Some(v) => <[f64; 4]>::try_from(v.as_slice())
            .map_err(|_| BadInput(format!("--q must list 4 numbers (the diagonal of Q), got {}", v.len())))?,
    };
    let weights = LqrWeights { q: qd, r: a.r };
    let model = Model::try_new(nominal).map_err(|e| BadInput(format!("controller.nominal: {e}")))?;
    let lin = linearize(&model);
    let design = match a.dt {
        None => weights.lqr(&lin),
        Some(dt) => {
            let d = zoh(&lin.a, &lin.b, dt).map_err(|e| BadInput(format!("--dt: {e}")))?;
            dlqr(&d.a, &d.b, &weights.q_matrix(), a.r)
        }
    }
    .map_err(|e| BadInput(format!("no LQR design for Q = diag({qd:?}), r = {}: {e}", a.r)))?;
    let eig: Vec<[f64; 2]> = design.eigenvalues.iter().map(|&(re, im)| [re, im]).collect();
    if a.json {
        println!(
            "{}",
            json!({
                "K": design.k,
                "P": design.p,
                "closed_loop_eigenvalues": eig,
                "residual": design.residual,
                "relative_residual": design.relative_residual,
                "q": qd,
                "r": a.r,
                "dt": a.dt,
            })
        );
    } else {
        let kind = match a.dt {
            None => "continuous LQR".to_string(),
            Some(dt) => format!("discrete LQR, zero-order hold, dt = {dt} s"),
        };
        println!("{kind}: Q = diag({qd:?}), r = {}; law tau = -K (s - s_ref)", a.r);
        let row = |v: &[f64]| v.iter().map(|x| format!("{x:>12.6}")).collect::<Vec<_>>().join(" ");
        println!("K = [{}]", row(&design.k));
        println!("P =");
        for r in &design.p {
            println!("  [{}]", row(r));
        }
        let unit = if a.dt.is_some() { " (per sample)" } else { " [rad/s]" };
        println!(
            "closed-loop eigenvalues{unit}: {}",
            eig.iter().map(|[r, i]| format!("{r:.6}{i:+.6}i")).collect::<Vec<_>>().join(", ")
        );
        println!("Riccati residual: {:.3e} (relative {:.3e})", design.residual, design.relative_residual);
    }
    Ok(())
}
