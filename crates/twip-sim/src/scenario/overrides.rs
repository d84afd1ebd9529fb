//! `--set section.key=value` overrides, applied to the parsed TOML before validation.

pub use super::edit::split_index;
use super::edit::{Edit, spec_with_edits};
use super::error::ScenarioError;
use super::locate::line_at;
use super::spec::ScenarioSpec;

/// Splits `section.key=value` into the key path and a TOML value (see [`Edit::parse`]).
pub fn parse_override(arg: &str) -> Result<(Vec<String>, toml::Value), String> {
    Edit::parse(arg).map(|e| (e.path, e.value))
}

/// Deserializes the file text (errors carry the file's line) and parses it as a table; then, if
/// there are overrides, applies them to the table and deserializes again (errors name the
/// `--set` argument). Returns the parsed table (before the overrides) and the spec.
pub(crate) fn parse_with_edits(
    text: &str,
    origin: &str,
    edits: &[Edit],
) -> Result<(toml::Table, ScenarioSpec), ScenarioError> {
    let spec: ScenarioSpec = toml::from_str(text).map_err(|e| toml_error(origin, text, &e))?;
    let doc: toml::Table = toml::from_str(text).map_err(|e| toml_error(origin, text, &e))?;
    if edits.is_empty() {
        return Ok((doc, spec));
    }
    let (_, spec) = spec_with_edits(&doc, origin, edits)?;
    Ok((doc, spec))
}

/// Parses `--set` arguments into edits (an error names the argument).
pub(crate) fn edits_of(origin: &str, overrides: &[String]) -> Result<Vec<Edit>, ScenarioError> {
    overrides
        .iter()
        .map(|arg| {
            Edit::parse(arg).map_err(|m| ScenarioError {
                from_override: Some(arg.clone()),
                ..ScenarioError::at_key(origin, "", m)
            })
        })
        .collect()
}

/// Turns a TOML error into a scenario error with the line of its span and, where the line is a
/// `key = value` line, the dotted key (its section from the nearest `[header]` above).
pub fn toml_error(origin: &str, text: &str, e: &toml::de::Error) -> ScenarioError {
    let line = e.span().map(|s| line_at(text, s.start));
    let snippet = e
        .span()
        .and_then(|s| text.get(s))
        .map(|s| s.lines().next().unwrap_or("").trim().to_string())
        .filter(|s| !s.is_empty() && s.len() < 80);
    let message = match snippet {
        Some(s) => format!("{} (at `{s}`)", e.message().trim()),
        None => e.message().trim().to_string(),
    };
    let key = line.and_then(|l| key_on_line(text, l)).unwrap_or_default();
    ScenarioError { line, ..ScenarioError::at_key(origin, &key, message) }
}

/// The dotted key assigned on 1-based line `line` (`section.key`), if that line is `key = ...`.
fn key_on_line(text: &str, line: usize) -> Option<String> {
    let lines: Vec<&str> = text.lines().collect();
    let this = lines.get(line.checked_sub(1)?)?.trim();
    let (k, _) = this.split_once('=')?;
    let k = k.trim().trim_matches('"');
    if k.is_empty() || k.starts_with('[') || k.contains(' ') {
        return None;
    }
    let section = lines[..line - 1]
        .iter()
        .rev()
        .map(|l| l.trim())
        .find(|l| l.starts_with('[') && l.ends_with(']'))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
    Some(match section {
        Some(s) if !s.is_empty() => format!("{s}.{k}"),
        _ => k.to_string(),
    })
}
