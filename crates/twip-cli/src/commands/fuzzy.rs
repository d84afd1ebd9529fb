//! `twip fuzzy eval` and `twip fuzzy surface`: the Table 1 system in normalized units.

use crate::BadInput;
use crate::cli::{Defuzz, FuzzyCommand, FuzzyEvalArgs, FuzzySurfaceArgs};
use crate::output::{make_folders, write_atomic_with};
use anyhow::{Context, Result};
use std::io::{IsTerminal, Read, Write};
use std::path::Path;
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

/// A header field: a name (starts with a letter or `_`), not a number such as `inf`.
fn is_name(field: &str) -> bool {
    field.starts_with(|c: char| c.is_alphabetic() || c == '_') && field.parse::<f64>().is_err()
}

/// Parses `e_n,de_n` rows. The first line that is not blank or a `#` comment is a header when
/// both its fields are names; every other such line must be two finite numbers (an error names
/// its line), and there must be at least one row.
pub fn parse_inputs(text: &str, origin: &str) -> Result<Vec<(f64, f64)>, BadInput> {
    let mut out = Vec::new();
    let mut first = true;
    for (i, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = l.split(',').map(str::trim).collect();
        let header = first && fields.len() == 2 && fields.iter().all(|f| is_name(f));
        first = false;
        if header {
            continue;
        }
        let parsed = match fields[..] {
            [a, b] => a.parse::<f64>().ok().zip(b.parse::<f64>().ok()),
            _ => None,
        };
        match parsed {
            Some((a, b)) if a.is_finite() && b.is_finite() => out.push((a, b)),
            _ => {
                return Err(BadInput(format!(
                    "{origin}:{}: expected two finite numbers `e_n,de_n` (or, on the first line, a header of two names like `e_n,de_n`), got `{l}`",
                    i + 1
                )));
            }
        }
    }
    if out.is_empty() {
        return Err(BadInput(format!(
            "{origin}: no input rows (expected lines of two numbers `e_n,de_n`, e.g. `0.25,0`)"
        )));
    }
    Ok(out)
}

fn eval(a: FuzzyEvalArgs) -> Result<()> {
    let (text, origin) = match &a.input {
        Some(p) => (
            std::fs::read_to_string(p)
                .map_err(|e| BadInput(format!("{}: cannot read the input: {e}", p.display())))?,
            p.display().to_string(),
        ),
        None => {
            let mut stdin = std::io::stdin();
            if stdin.is_terminal() {
                eprintln!(
                    "reading e_n,de_n lines from standard input; end with Ctrl-D (or pass --input FILE)"
                );
            }
            let mut s = String::new();
            stdin.read_to_string(&mut s).context("reading standard input")?;
            (s, "<stdin>".to_string())
        }
    };
    let rows = parse_inputs(&text, &origin)?;
    let engine = Mamdani::<f64, 5>::table1();
    let m = method(a.defuzz);
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    out.write_all(b"e_n,de_n,u_n\n")?;
    for (e, de) in rows {
        let (e, de) = (normalize(e), normalize(de));
        writeln!(out, "{e:?},{de:?},{:?}", engine.evaluate(e, de, m))?;
    }
    out.flush()?;
    Ok(())
}

/// Writes the control surface on an `n × n` grid over `[-1, 1]²` as CSV `e_n,de_n,u_n`, row by
/// row (the largest grid is 4 million lines).
pub fn write_surface_csv(w: &mut dyn Write, n: usize, d: Defuzzifier) -> std::io::Result<()> {
    let engine = Mamdani::<f64, 5>::table1();
    let at = |i: usize| -1.0 + 2.0 * i as f64 / (n - 1) as f64;
    w.write_all(b"e_n,de_n,u_n\n")?;
    for i in 0..n {
        for j in 0..n {
            let (e, de) = (at(i), at(j));
            writeln!(w, "{e:?},{de:?},{:?}", engine.evaluate(e, de, d))?;
        }
    }
    Ok(())
}

fn surface(a: FuzzySurfaceArgs) -> Result<()> {
    if !(2..=2001).contains(&a.grid) {
        return Err(BadInput(format!("--grid must be between 2 and 2001 (got {})", a.grid)).into());
    }
    if let Some(p) = &a.plot {
        crate::plot::Format::from_path(p).map_err(|e| BadInput(format!("--plot: {e}")))?;
    }
    let d = method(a.defuzz);
    // The table goes to standard output unless it has a file, or --plot asked for a figure only.
    let to_stdout = match a.out.as_deref() {
        Some(p) if p != Path::new("-") => {
            let folders = make_folders(p.parent().unwrap_or(Path::new("")))?;
            write_atomic_with(p, |w| write_surface_csv(w, a.grid, d))?;
            folders.keep();
            false
        }
        Some(_) => true,
        None => a.plot.is_none(),
    };
    if to_stdout {
        write_stdout(a.grid, d)?;
    }
    if let Some(p) = &a.plot {
        let name = format!("{:?}", a.defuzz).to_lowercase();
        let folders = make_folders(p.parent().unwrap_or(Path::new("")))?;
        super::figures::fuzzy_surface(a.grid, d, &name)?.save(p)?;
        folders.keep();
        if !to_stdout {
            println!("figure:       {}", p.display());
        }
    }
    Ok(())
}

fn write_stdout(n: usize, d: Defuzzifier) -> Result<()> {
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    write_surface_csv(&mut out, n, d)?;
    out.flush()?;
    Ok(())
}
