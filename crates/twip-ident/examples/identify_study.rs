//! How the identification's accuracy depends on the excitation's amplitude and the log's length
//! (issue 15): the experiment of `tests/experiment` (twip's own effects, closed loop, PRBS,
//! multisine and position moves) simulated and identified for each cell of three small studies.
//!
//! ```text
//! cargo run --release -p twip-ident --example identify_study -- [--out study.csv]
//!     [--robot paper --robot hobby] [--seeds 5] [--scales 0.25,0.5,1,2] [--lengths 10,20,40,60,120]
//! ```
//!
//! - `scale`: all three signals scaled together by 0.25, 0.5, 1 and 2, with a 60 s log;
//! - `length`: logs of 10, 20, 40, 60 and 120 s at scale 1;
//! - `signals`: 60 s at scale 1 with the torque signals only (no moves) and the moves only.
//!
//! Each cell is run with `--seeds` seeds (3, 4, …, 7 by default; seed 3 is the tests'): the seed
//! draws the sensor noise and the PRBS. A run that falls (in the simulation or by the log's tilt
//! check) counts as "fell", a log rejected for another reason (too short) as "log rejected", a log
//! `identify` refuses (too little excitation) or fails on as "refused"; every such message is
//! printed under the tables. The tables give, over the seeds identified: the largest true
//! |theta|; the worst |relative error| over pi1..pi4 (mean over the seeds, the largest in
//! parentheses); the widest relative 95 % half-width over pi1..pi4 (mean, largest); the viscous
//! frictions' relative errors (mean, [min, max]); how many delays were right; the mean
//! identification time. The CSV (`--out`) has one row per run (a run shared by two studies, scale
//! 1 and 60 s, appears under both) with every pi's and friction term's error and interval, the
//! delay and the tilt bias. Everything is deterministic but the times. Progress goes to stderr.

#[path = "../tests/experiment/mod.rs"]
mod experiment;

use experiment::{Robot, Variant};
use std::fmt::Write as _;
use std::process::ExitCode;
use std::time::Instant;
use twip_ident::{IdentError, Identified, Options, identify};

/// What one run gave.
enum Outcome {
    /// The run fell (or its log's tilt check found a fall).
    Fell(String),
    /// The log was rejected for another reason (too short).
    Rejected(String),
    /// `identify` refused or failed (largest true |theta|, the message).
    Refused(f64, String),
    /// Identified.
    Ok(Box<Run>),
}

/// An identified run, compared with the truth.
struct Run {
    max_theta: f64,
    /// Relative errors and 95 % half-widths of pi1..pi4.
    pi_err: [f64; 4],
    pi_ci: [f64; 4],
    /// Relative errors and half-widths of wheel_viscous, wheel_coulomb, bearing_viscous,
    /// bearing_coulomb.
    fr_err: [f64; 4],
    fr_ci: [f64; 4],
    delay: usize,
    delay_right: bool,
    bias: f64,
    bias_ci: f64,
    seconds: f64,
}

impl Run {
    fn new(r: &Robot, id: &Identified, max_theta: f64, seconds: f64) -> Self {
        let truth = r.params.pi().0;
        let f = &id.friction;
        let fr = [f.wheel_viscous, f.wheel_coulomb, f.bearing_viscous, f.bearing_coulomb];
        Run {
            max_theta,
            pi_err: std::array::from_fn(|i| id.pi[i] / truth[i] - 1.0),
            pi_ci: std::array::from_fn(|i| id.pi_ci95[i] / truth[i]),
            fr_err: std::array::from_fn(|i| fr[i].value / r.friction[i] - 1.0),
            fr_ci: std::array::from_fn(|i| fr[i].ci95 / r.friction[i]),
            delay: id.delay_samples,
            delay_right: id.delay_samples == r.delay,
            bias: id.theta_bias.value,
            bias_ci: id.theta_bias.ci95,
            seconds,
        }
    }

    fn worst_err(&self) -> f64 {
        self.pi_err.iter().fold(0.0, |m, e| m.max(e.abs()))
    }

    fn widest_ci(&self) -> f64 {
        self.pi_ci.iter().fold(0.0, |m, c| m.max(c.abs()))
    }
}

/// One cell of a study: the signals' factors and the log's length.
#[derive(Clone, Copy)]
struct Cell {
    study: &'static str,
    label: &'static str,
    prbs: f64,
    multisine: f64,
    moves: f64,
    duration: f64,
}

struct Args {
    out: Option<String>,
    robots: Vec<String>,
    seeds: u64,
    scales: Vec<f64>,
    lengths: Vec<f64>,
}

fn parse_list(flag: &str, v: &str) -> Result<Vec<f64>, String> {
    v.split(',')
        .map(|s| match s.trim().parse::<f64>() {
            Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
            _ => Err(format!("{flag}: `{s}` is not a number > 0")),
        })
        .collect()
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        out: None,
        robots: Vec::new(),
        seeds: 5,
        scales: vec![0.25, 0.5, 1.0, 2.0],
        lengths: vec![10.0, 20.0, 40.0, 60.0, 120.0],
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        if flag == "-h" || flag == "--help" {
            return Err(String::new());
        }
        let v = it.next().ok_or_else(|| format!("{flag} needs a value"))?;
        match flag.as_str() {
            "--out" => a.out = Some(v),
            "--robot" => a.robots.push(v),
            "--seeds" => {
                a.seeds = v
                    .parse()
                    .ok()
                    .filter(|n| *n > 0)
                    .ok_or(format!("--seeds: `{v}` is not a whole number > 0"))?
            }
            "--scales" => a.scales = parse_list("--scales", &v)?,
            "--lengths" => a.lengths = parse_list("--lengths", &v)?,
            _ => return Err(format!("unknown option `{flag}`")),
        }
    }
    if a.robots.is_empty() {
        a.robots = vec!["paper".into(), "hobby".into()];
    }
    Ok(a)
}

/// The cells of the three studies.
fn cells(a: &Args) -> Vec<Cell> {
    let all = |study, s, duration| Cell { study, label: "all", prbs: s, multisine: s, moves: s, duration };
    let mut v: Vec<Cell> = a.scales.iter().map(|&s| all("scale", s, 60.0)).collect();
    v.extend(a.lengths.iter().map(|&d| all("length", 1.0, d)));
    v.push(Cell {
        study: "signals",
        label: "torque only",
        prbs: 1.0,
        multisine: 1.0,
        moves: 0.0,
        duration: 60.0,
    });
    v.push(Cell {
        study: "signals",
        label: "moves only",
        prbs: 0.0,
        multisine: 0.0,
        moves: 1.0,
        duration: 60.0,
    });
    v
}

fn run_one(r: &Robot, c: &Cell, seed: u64) -> Outcome {
    let v = Variant { prbs: c.prbs, multisine: c.multisine, moves: c.moves, seed };
    let (log, max_theta) = match experiment::try_log(r, c.duration, v) {
        Ok(l) => l,
        Err(experiment::NoLog::Fell(e)) => return Outcome::Fell(e),
        Err(experiment::NoLog::Rejected(e)) => return Outcome::Rejected(e),
    };
    let start = Instant::now();
    match identify(&log, &Options::new(r.params.wheel_radius)) {
        Ok(id) => Outcome::Ok(Box::new(Run::new(r, &id, max_theta, start.elapsed().as_secs_f64()))),
        Err(e @ IdentError::TooLittleExcitation(_)) => Outcome::Refused(max_theta, e.to_string()),
        Err(e) => Outcome::Refused(max_theta, format!("(not a refusal) {e}")),
    }
}

/// The same runs are shared by cells with the same signals and length (scale 1, 60 s).
type Key = (u64, u64, u64, u64, u64);

fn key(c: &Cell, seed: u64) -> Key {
    (c.prbs.to_bits(), c.multisine.to_bits(), c.moves.to_bits(), c.duration.to_bits(), seed)
}

fn pct(x: f64) -> String {
    let p = 100.0 * x;
    if p.abs() >= 10.0 {
        format!("{p:.1}")
    } else if p.abs() >= 1.0 {
        format!("{p:.2}")
    } else {
        format!("{p:.3}")
    }
}

fn spct(x: f64) -> String {
    let s = pct(x);
    if s.starts_with('-') { s } else { format!("+{s}") }
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

fn csv_quote(s: &str) -> String {
    format!("\"{}\"", s.replace('"', "\"\""))
}

const CSV_HEADER: &str = "robot,study,signals,prbs_scale,multisine_scale,moves_scale,duration_s,seed,status,max_abs_theta_rad,\
pi1_err,pi2_err,pi3_err,pi4_err,pi1_ci95_rel,pi2_ci95_rel,pi3_ci95_rel,pi4_ci95_rel,worst_pi_err,widest_pi_ci95_rel,\
wheel_viscous_err,wheel_coulomb_err,bearing_viscous_err,bearing_coulomb_err,\
wheel_viscous_ci95_rel,wheel_coulomb_ci95_rel,bearing_viscous_ci95_rel,bearing_coulomb_ci95_rel,\
delay,delay_true,theta_bias,theta_bias_ci95,identify_s,message";

fn csv_row(r: &Robot, c: &Cell, seed: u64, o: &Outcome) -> String {
    let mut s = format!(
        "{},{},{},{},{},{},{},{seed}",
        r.name, c.study, c.label, c.prbs, c.multisine, c.moves, c.duration
    );
    let blanks = 23;
    match o {
        Outcome::Fell(m) | Outcome::Rejected(m) => {
            let status = if matches!(o, Outcome::Fell(_)) { "fell" } else { "rejected" };
            let _ = write!(s, ",{status},{},{}", ",".repeat(blanks), csv_quote(m));
        }
        Outcome::Refused(th, m) => {
            let _ = write!(s, ",refused,{th:.6}{},{}", ",".repeat(blanks), csv_quote(m));
        }
        Outcome::Ok(run) => {
            let _ = write!(s, ",ok,{:.6}", run.max_theta);
            for x in run.pi_err.iter().chain(&run.pi_ci) {
                let _ = write!(s, ",{x:.4e}");
            }
            let _ = write!(s, ",{:.4e},{:.4e}", run.worst_err(), run.widest_ci());
            for x in run.fr_err.iter().chain(&run.fr_ci) {
                let _ = write!(s, ",{x:.4}");
            }
            let _ = write!(
                s,
                ",{},{},{:.6},{:.2e},{:.2},",
                run.delay, r.delay, run.bias, run.bias_ci, run.seconds
            );
        }
    }
    s
}

/// The Markdown row of a cell over its seeds; the refusals' messages go to `notes`.
fn table_row(r: &Robot, c: &Cell, seeds: &[u64], outcomes: &[&Outcome], notes: &mut Vec<String>) -> String {
    let runs: Vec<&Run> = outcomes
        .iter()
        .filter_map(|o| match o {
            Outcome::Ok(r) => Some(r.as_ref()),
            _ => None,
        })
        .collect();
    let n = outcomes.len();
    let fell = outcomes.iter().filter(|o| matches!(o, Outcome::Fell(_))).count();
    let rejected = outcomes.iter().filter(|o| matches!(o, Outcome::Rejected(_))).count();
    let refused = outcomes.iter().filter(|o| matches!(o, Outcome::Refused(..))).count();
    let max_theta = outcomes
        .iter()
        .filter_map(|o| match o {
            Outcome::Ok(r) => Some(r.max_theta),
            Outcome::Refused(t, _) => Some(*t),
            Outcome::Fell(_) | Outcome::Rejected(_) => None,
        })
        .fold(f64::NAN, f64::max);
    let signals = match c.study {
        "signals" => c.label.to_string(),
        _ => format!("×{}", c.prbs),
    };
    let mut row = format!("| {} | {signals} | {} |", r.name, c.duration);
    if max_theta.is_nan() {
        row.push_str(" – |");
    } else {
        let _ = write!(row, " {max_theta:.3} |");
    }
    if runs.is_empty() {
        row.push_str(" – | – | – | – | – | – |");
    } else {
        let stat = |f: &dyn Fn(&Run) -> f64| {
            let v: Vec<f64> = runs.iter().map(|r| f(r)).collect();
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (mean(&v), lo, hi)
        };
        let (e, _, e_hi) = stat(&|r| r.worst_err());
        let (w, _, w_hi) = stat(&|r| r.widest_ci());
        let (wv, wv_lo, wv_hi) = stat(&|r| r.fr_err[0]);
        let (bv, bv_lo, bv_hi) = stat(&|r| r.fr_err[2]);
        let (t, _, _) = stat(&|r| r.seconds);
        let delays = runs.iter().filter(|r| r.delay_right).count();
        let _ = write!(
            row,
            " {} ({}) | {} ({}) | {} [{}, {}] | {} [{}, {}] | {delays}/{} | {t:.2} |",
            pct(e),
            pct(e_hi),
            pct(w),
            pct(w_hi),
            spct(wv),
            spct(wv_lo),
            spct(wv_hi),
            spct(bv),
            spct(bv_lo),
            spct(bv_hi),
            runs.len()
        );
    }
    let mut status = Vec::new();
    if !runs.is_empty() {
        status.push(format!("ok {}/{n}", runs.len()));
    }
    if fell > 0 {
        status.push(format!("fell {fell}/{n}"));
    }
    if rejected > 0 {
        status.push(format!("log rejected {rejected}/{n}"));
    }
    if refused > 0 {
        status.push(format!("refused {refused}/{n}"));
    }
    for (seed, o) in seeds.iter().zip(outcomes) {
        if let Outcome::Refused(_, m) | Outcome::Fell(m) | Outcome::Rejected(m) = o {
            notes.push(format!("{} {signals} {} s seed {seed}: {m}", r.name, c.duration));
        }
    }
    let _ = write!(row, " {} |", status.join(", "));
    row
}

const TABLE_HEADER: &str = "| robot | excitation | log s | max abs theta rad | worst pi error % (max) | widest pi 95 % half-width % (max) | wheel_viscous error % [min, max] | bearing_viscous error % [min, max] | delay right | identify s | status |\n|---|---|---|---|---|---|---|---|---|---|---|";

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            if !e.is_empty() {
                eprintln!("error: {e}");
            }
            eprintln!(
                "usage: cargo run --release -p twip-ident --example identify_study -- [--out FILE] [--robot NAME]... [--seeds N] [--scales A,B,..] [--lengths S,T,..]"
            );
            return if e.is_empty() { ExitCode::SUCCESS } else { ExitCode::FAILURE };
        }
    };
    let all = experiment::robots();
    let mut robots = Vec::new();
    for name in &args.robots {
        match all.iter().find(|r| r.name == name) {
            Some(r) => robots.push(r),
            None => {
                eprintln!("error: no robot `{name}` (paper, segway, hobby)");
                return ExitCode::FAILURE;
            }
        }
    }
    let cells = cells(&args);
    let seeds: Vec<u64> = (3..3 + args.seeds).collect();
    let started = Instant::now();
    let mut csv = vec![CSV_HEADER.to_string()];
    let mut notes = Vec::new();
    let mut tables: Vec<(&str, Vec<String>)> = Vec::new();
    for r in &robots {
        let mut done: Vec<(Key, Outcome)> = Vec::new();
        for c in &cells {
            for &seed in &seeds {
                if done.iter().any(|(k, _)| *k == key(c, seed)) {
                    continue;
                }
                eprint!(
                    "[{:6.1} s] {} {} {} {} s seed {seed}: ",
                    started.elapsed().as_secs_f64(),
                    r.name,
                    c.study,
                    if c.study == "signals" { c.label.to_string() } else { format!("×{}", c.prbs) },
                    c.duration
                );
                let o = run_one(r, c, seed);
                match &o {
                    Outcome::Fell(m) => eprintln!("fell: {m}"),
                    Outcome::Rejected(m) => eprintln!("rejected: {m}"),
                    Outcome::Refused(_, m) => eprintln!("refused: {m}"),
                    Outcome::Ok(run) => eprintln!(
                        "worst pi error {} %, widest 95 % {} %, {:.2} s",
                        pct(run.worst_err()),
                        pct(run.widest_ci()),
                        run.seconds
                    ),
                }
                done.push((key(c, seed), o));
            }
        }
        for c in &cells {
            let outcomes: Vec<&Outcome> =
                seeds.iter().map(|&s| &done.iter().find(|(k, _)| *k == key(c, s)).expect("run").1).collect();
            for (&seed, o) in seeds.iter().zip(&outcomes) {
                csv.push(csv_row(r, c, seed, o));
            }
            let row = table_row(r, c, &seeds, &outcomes, &mut notes);
            match tables.iter_mut().find(|(s, _)| *s == c.study) {
                Some((_, rows)) => rows.push(row),
                None => tables.push((c.study, vec![row])),
            }
        }
    }
    let titles = [
        ("scale", "Excitation amplitude (PRBS, multisine and moves scaled together; 60 s logs)"),
        ("length", "Log length (excitation as designed)"),
        ("signals", "Which signals (60 s, as designed)"),
    ];
    println!(
        "Identification accuracy against excitation and log length: {} seeds per cell ({}); errors and 95 % half-widths relative to the truth; mean over the seeds identified (largest, or [min, max]).\n",
        seeds.len(),
        seeds.iter().map(u64::to_string).collect::<Vec<_>>().join(", ")
    );
    for (study, rows) in &tables {
        let title = titles.iter().find(|(s, _)| s == study).map_or(*study, |t| t.1);
        println!("### {title}\n\n{TABLE_HEADER}");
        for row in rows {
            println!("{row}");
        }
        println!();
    }
    if !notes.is_empty() {
        println!("Refused, fell or rejected:\n");
        for n in &notes {
            println!("- {n}");
        }
    }
    eprintln!("done in {:.1} s", started.elapsed().as_secs_f64());
    if let Some(path) = &args.out {
        let text = csv.join("\n") + "\n";
        if let Err(e) = std::fs::write(path, text) {
            eprintln!("error: cannot write {path}: {e}");
            return ExitCode::FAILURE;
        }
        eprintln!("wrote {path} ({} rows)", csv.len() - 1);
    }
    ExitCode::SUCCESS
}
