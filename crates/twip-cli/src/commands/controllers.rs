//! `twip controllers [KIND]`: the controller kinds a scenario may name, read from the registry
//! (`twip_sim::kinds`): every kind with its summary, or one kind's keys with their defaults.

use crate::BadInput;
use anyhow::Result;
use clap::Args;
use std::fmt::Write as _;
use twip_sim::kinds::{KindEntry, Registry};

/// `twip controllers`.
#[derive(Debug, Args)]
pub struct ControllersArgs {
    /// A kind to describe (its `[controller]` keys, defaults and meaning).
    pub kind: Option<String>,
}

/// Shown after `twip controllers --help`.
pub const AFTER_HELP: &str = "\
Examples:
  twip controllers                 # every kind, one line each
  twip controllers pid             # the keys of [controller] with kind = \"pid\"
  twip simulate scenarios/fig4.toml --set controller.kind=pid --set controller.kp=2";

/// The list of every kind.
fn list(reg: &Registry) -> String {
    let width = reg.entries().iter().map(|e| e.name.len()).max().unwrap_or(0);
    let mut out =
        String::from("Controller kinds ([controller] kind = ...; `twip controllers KIND` for its keys):\n\n");
    for e in reg.entries() {
        let _ = writeln!(out, "  {:width$}  {}", e.name, e.summary);
    }
    out.push_str("\nThe default is \"adaptive_robust_fuzzy\" (the paper's controller). docs/CONTROLLERS.md compares them.\n");
    let heading = twip_core::control::heading::HEADING_KINDS;
    let hw = heading.iter().map(|k| k.name.len()).max().unwrap_or(0);
    out.push_str(
        "\nHeading laws of the spatial model ([plant] model = \"spatial\"; [controller.heading] kind = ...),\n\
         on the difference of the wheel torques while the kind above drives their sum:\n\n",
    );
    for k in heading {
        let _ = writeln!(out, "  {:hw$}  {}", k.name, k.summary);
    }
    let _ = writeln!(
        out,
        "\nThe default is \"{}\". docs/TURNING.md lists their keys and compares them.",
        twip_sim::scenario::spatial::DEFAULT_HEADING_KIND
    );
    out
}

/// One kind's keys.
fn describe(e: &KindEntry) -> String {
    let mut out = format!("{}: {}\n\n", e.name, e.summary);
    let keys: Vec<_> = e.keys().collect();
    let kw = keys.iter().map(|k| k.key.len()).max().unwrap_or(3).max(3);
    let dw = keys.iter().map(|k| k.default.chars().count()).max().unwrap_or(7).max(7);
    let _ = writeln!(out, "  {:kw$}  {:dw$}  meaning", "key", "default");
    for k in keys {
        let pad = dw - k.default.chars().count();
        let _ = writeln!(out, "  {:kw$}  {}{}  {}", k.key, k.default, " ".repeat(pad), k.doc);
    }
    let mut notes = Vec::new();
    if !e.closed_loop {
        notes.push("open loop: not part of `--controllers all`");
    }
    if e.fully_actuated {
        notes.push("also runs on the fully actuated twin (plant.actuation = \"fully_actuated\")");
    }
    for n in notes {
        let _ = writeln!(out, "\n  note: {n}");
    }
    out
}

/// `twip controllers`.
pub fn run(a: ControllersArgs) -> Result<()> {
    let reg = Registry::builtin();
    match a.kind.as_deref().map(str::trim) {
        None => print!("{}", list(reg)),
        Some(name) => {
            let Some(e) = reg.entry(name) else {
                return Err(BadInput(format!(
                    "unknown controller kind `{name}`; allowed: {}",
                    reg.names().join(", ")
                ))
                .into());
            };
            print!("{}", describe(e));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_is_listed_and_described() {
        let reg = Registry::builtin();
        let all = list(reg);
        for e in reg.entries() {
            assert!(all.contains(e.name));
            let d = describe(e);
            assert!(e.keys().all(|k| d.contains(k.key)), "{}", e.name);
        }
    }
}
