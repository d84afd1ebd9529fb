//! Times one 25-rule Mamdani evaluation of the paper's Table 1 (normalized inputs, exact
//! centroid) and prints the outputs, for `bench/compare/run.py`, which runs the same rule base on
//! the same inputs in scikit-fuzzy and fuzzylite.
//!
//! ```text
//! cargo run --release --example bench_fuzzy -p twip-core -- INPUTS.txt [REPEATS]
//! ```
//!
//! `INPUTS.txt` has one pair `e_n de_n` per line (in `[-1, 1]`). The program evaluates every pair
//! `REPEATS` times (default 200) in a loop and prints one JSON object: the median time of one
//! evaluation over the repeats, and the outputs `u_n` of the pairs in order (shortest round-trip
//! formatting, exact).

use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;
use twip_core::fuzzy::{Defuzzifier, Mamdani};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: bench_fuzzy INPUTS.txt [REPEATS]");
        return ExitCode::from(2);
    };
    let repeats: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(200).max(1);
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("bench_fuzzy: cannot read {path}: {e}");
            return ExitCode::from(2);
        }
    };
    let mut inputs = Vec::new();
    for (i, line) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let v: Vec<f64> = line.split_whitespace().filter_map(|s| s.parse().ok()).collect();
        if v.len() != 2 {
            eprintln!("bench_fuzzy: {path}:{}: expected two numbers `e_n de_n`", i + 1);
            return ExitCode::from(2);
        }
        inputs.push((v[0], v[1]));
    }
    if inputs.is_empty() {
        eprintln!("bench_fuzzy: {path}: no input pairs");
        return ExitCode::from(2);
    }
    let engine = Mamdani::<f64, 5>::table1();
    let outputs: Vec<f64> =
        inputs.iter().map(|&(e, de)| engine.evaluate(e, de, Defuzzifier::Centroid)).collect();
    let mut per_eval = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        let t0 = Instant::now();
        let mut acc = 0.0;
        for &(e, de) in &inputs {
            acc += engine.evaluate(black_box(e), black_box(de), black_box(Defuzzifier::Centroid));
        }
        black_box(acc);
        per_eval.push(t0.elapsed().as_secs_f64() / inputs.len() as f64);
    }
    per_eval.sort_by(f64::total_cmp);
    let median = per_eval[per_eval.len() / 2];
    let outs: Vec<String> = outputs.iter().map(|u| format!("{u:?}")).collect();
    println!(
        "{{\"engine\":\"twip_core::fuzzy::Mamdani<f64, 5>::table1(), exact centroid\",\"inputs\":{},\"repeats\":{repeats},\"median_s\":{median:e},\"outputs\":[{}]}}",
        inputs.len(),
        outs.join(",")
    );
    ExitCode::SUCCESS
}
