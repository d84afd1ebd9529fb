//! `twip fuzzy eval` and `twip fuzzy surface`: the Table 1 system in normalized units.

use crate::BadInput;
use crate::cli::{Defuzz, FuzzyCommand, FuzzyEvalArgs, FuzzySurfaceArgs};
use crate::output::write_atomic;
use anyhow::{Context, Result};
use std::io::{Read, Write};
use twip_core::fuzzy::{Defuzzifier, Mamdani, normalize};

/// Dispatches `twip fuzzy ...`.
pub fn run(cmd: FuzzyCommand) -> Result<()> {
    match cmd {
        FuzzyCommand::Eval(a) => eval(a),
        FuzzyCommand::Surface(a) => surface(a),
    }
}

fn method(d: Defuzz) -> Defuzzifier {
    match d {
        Defuzz::Centroid => Defuzzifier::Centroid,
        Defuzz::Bisector => Defuzzifier::Bisector,
        Defuzz::Mom => Defuzzifier::MeanOfMaximum,
    }
}

/// Parses `e_n,de_n` rows (an optional header line, blank lines and `#` comments skipped).
pub fn parse_inputs(text: &str, origin: &str) -> Result<Vec<(f64, f64)>, BadInput> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let mut it = l.split(',').map(str::trim);
        let parsed = match (it.next(), it.next(), it.next()) {
            (Some(a), Some(b), None) => a.parse::<f64>().ok().zip(b.parse::<f64>().ok()),
            _ => None,
        };
        match parsed {
            Some((a, b)) if a.is_finite() && b.is_finite() => out.push((a, b)),
            None if out.is_empty() && i == 0 => {} // header
            _ => {
                return Err(BadInput(format!(
                    "{origin}:{}: expected two finite numbers `e_n,de_n`, got `{l}`",
                    i + 1
                )));
            }
        }
    }
    Ok(out)
}

fn eval(a: FuzzyEvalArgs) -> Result<()> {
    let (text, origin) = match &a.input {
        Some(p) => (
            std::fs::read_to_string(p).map_err(|e| BadInput(format!("cannot read {}: {e}", p.display())))?,
            p.display().to_string(),
        ),
        None => {
            let mut s = String::new();
            std::io::stdin().read_to_string(&mut s).context("reading standard input")?;
            (s, "<stdin>".to_string())
        }
    };
    let rows = parse_inputs(&text, &origin)?;
    let engine = Mamdani::<f64, 5>::table1();
    let m = method(a.defuzz);
    let mut out = String::from("e_n,de_n,u_n\n");
    for (e, de) in rows {
        let (e, de) = (normalize(e), normalize(de));
        out.push_str(&format!("{e:?},{de:?},{:?}\n", engine.evaluate(e, de, m)));
    }
    std::io::stdout().lock().write_all(out.as_bytes())?;
    Ok(())
}

/// The control surface on an `n × n` grid over `[-1, 1]²`, as CSV `e_n,de_n,u_n`.
pub fn surface_csv(n: usize, d: Defuzzifier) -> String {
    let engine = Mamdani::<f64, 5>::table1();
    let at = |i: usize| -1.0 + 2.0 * i as f64 / (n - 1) as f64;
    let mut out = String::from("e_n,de_n,u_n\n");
    for i in 0..n {
        for j in 0..n {
            let (e, de) = (at(i), at(j));
            out.push_str(&format!("{e:?},{de:?},{:?}\n", engine.evaluate(e, de, d)));
        }
    }
    out
}

fn surface(a: FuzzySurfaceArgs) -> Result<()> {
    if !(2..=2001).contains(&a.grid) {
        return Err(BadInput(format!("--grid must be between 2 and 2001 (got {})", a.grid)).into());
    }
    if let Some(p) = &a.plot {
        crate::plot::Format::from_path(p).map_err(|e| BadInput(format!("--plot: {e}")))?;
    }
    let csv = surface_csv(a.grid, method(a.defuzz));
    match &a.out {
        Some(p) => write_atomic(p, csv.as_bytes())?,
        None => std::io::stdout().lock().write_all(csv.as_bytes())?,
    }
    if let Some(p) = &a.plot {
        let name = format!("{:?}", a.defuzz).to_lowercase();
        super::figures::fuzzy_surface(a.grid, method(a.defuzz), &name)?.save(p)?;
    }
    Ok(())
}
