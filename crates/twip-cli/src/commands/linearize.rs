//! `twip linearize`: the plant's linearization at the upright.

use super::load;
use crate::BadInput;
use crate::cli::LinearizeArgs;
use anyhow::Result;
use serde_json::json;
use twip_core::{Model, linearize};

/// `twip linearize`.
pub fn run(a: LinearizeArgs) -> Result<()> {
    let sc = load(a.scenario.as_deref(), &a.scenario_args.overrides()?)?;
    let model = Model::try_new(sc.params).map_err(|e| BadInput(e.to_string()))?;
    let lin = linearize(&model);
    let eig: Vec<[f64; 2]> = lin.eigenvalues().iter().map(|&(re, im)| [re, im]).collect();
    if a.json {
        println!("{}", json!({ "A": lin.a, "B": lin.b, "eigenvalues": eig }));
    } else {
        println!("Linearization at the upright (state [x, theta, x_dot, theta_dot], input tau [N·m]):");
        println!("A =");
        for row in &lin.a {
            println!("  [{}]", row.iter().map(|v| format!("{v:>12.6}")).collect::<Vec<_>>().join(" "));
        }
        println!("B = [{}]", lin.b.iter().map(|v| format!("{v:.6}")).collect::<Vec<_>>().join(", "));
        println!(
            "eigenvalues: {}",
            eig.iter().map(|[r, i]| format!("{r:.6}{i:+.6}i")).collect::<Vec<_>>().join(", ")
        );
    }
    Ok(())
}
