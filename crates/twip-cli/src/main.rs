//! The `twip` command-line tool. See `twip --help`.

mod cli;
mod commands;
mod interrupt;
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

/// `twip ... | head` closes the pipe early; `println!` then panics on the broken pipe. Treat that
/// as the reader having seen enough: exit quietly, like a Unix tool killed by SIGPIPE would.
fn quiet_on_broken_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let msg = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if msg.contains("failed printing to stdout") && msg.contains("Broken pipe") {
            std::process::exit(141);
        }
        default(info);
    }));
}

fn main() -> ExitCode {
    quiet_on_broken_pipe();
    interrupt::install();
    let args = cli::parse();
    match commands::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let broken_pipe = e.chain().any(|c| {
                c.downcast_ref::<std::io::Error>()
                    .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            });
            if broken_pipe {
                return ExitCode::from(141);
            }
            let bad = e.chain().any(|c| c.is::<BadInput>() || c.is::<twip_sim::ScenarioError>());
            // A cause whose text the message already says (an OS error quoted in it) is not
            // repeated.
            let mut said = e.to_string();
            eprintln!("error: {said}");
            for cause in e.chain().skip(1) {
                let text = cause.to_string();
                if !said.contains(&text) {
                    eprintln!("  caused by: {text}");
                    said.push_str(&text);
                }
            }
            if bad { ExitCode::from(2) } else { ExitCode::from(1) }
        }
    }
}
