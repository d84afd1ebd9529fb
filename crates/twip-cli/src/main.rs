//! The `twip` command-line tool. See `twip --help`.

mod cli;
mod commands;
mod output;
mod plot;

use std::process::ExitCode;

/// An error caused by the user's input (a scenario, a flag, a file): exit code 2.
#[derive(Debug)]
pub struct BadInput(pub String);

impl std::fmt::Display for BadInput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

fn main() -> ExitCode {
    let args = cli::parse();
    match commands::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let bad = e.chain().any(|c| c.is::<BadInput>() || c.is::<twip_sim::ScenarioError>());
            eprintln!("error: {e}");
            for cause in e.chain().skip(1) {
                eprintln!("  caused by: {cause}");
            }
            if bad { ExitCode::from(2) } else { ExitCode::from(1) }
        }
    }
}
