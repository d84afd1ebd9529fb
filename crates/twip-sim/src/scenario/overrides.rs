//! `--set section.key=value` overrides, applied to the parsed TOML before validation.

use super::error::ScenarioError;
use super::locate::line_at;
use super::spec::ScenarioSpec;
use serde::Deserialize;

/// Splits `section.key=value` into the key path and a TOML value. The value is read as TOML
/// (`0.5`, `"rk4"`, `[20, 20]`, `{ kind = "sine", amplitude = 1, omega = 2 }`); anything that is
/// not valid TOML is taken as a plain string, so `--set controller.kind=fuzzy` needs no quotes.
pub fn parse_override(arg: &str) -> Result<(Vec<String>, toml::Value), String> {
    let (key, value) = arg.split_once('=').ok_or("expected `section.key=value`")?;
    let key = key.trim();
    if key.is_empty() || key.split('.').any(|p| p.trim().is_empty()) {
        return Err("the key must be a dotted path such as `plant.body_mass`".into());
    }
    let value = value.trim();
    let parsed = format!("v = {value}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(value.to_string()));
    Ok((key.split('.').map(|s| s.trim().to_string()).collect(), parsed))
}

/// Splits a path segment `name[i]` into `("name", Some(i))`; a plain `name` gives `("name", None)`.
pub fn split_index(segment: &str) -> Result<(&str, Option<usize>), String> {
    match segment.split_once('[') {
        None => Ok((segment, None)),
        Some((name, rest)) => {
            let idx = rest
                .strip_suffix(']')
                .and_then(|i| i.parse::<usize>().ok())
                .ok_or_else(|| format!("`{segment}`: an index is written `name[0]`, `name[1]`, ..."))?;
            Ok((name, Some(idx)))
        }
    }
}

fn set_path(table: &mut toml::Table, path: &[String], value: toml::Value) -> Result<(), String> {
    let Some((last, parents)) = path.split_last() else {
        return Err("empty key".into());
    };
    let mut t = table;
    for p in parents {
        let (name, index) = split_index(p)?;
        let entry = t.entry(name.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = match (entry, index) {
            (toml::Value::Table(tt), None) => tt,
            (toml::Value::Array(items), Some(i)) => {
                let n = items.len();
                match items.get_mut(i) {
                    Some(toml::Value::Table(tt)) => tt,
                    _ => return Err(format!("`{name}` has {n} entries (indices 0..{n}); there is no `{p}`")),
                }
            }
            (_, Some(_)) => return Err(format!("`{name}` is not a list of tables (`[[{name}]]`)")),
            _ => return Err(format!("`{p}` is not a table, so it has no keys to set")),
        };
    }
    if split_index(last)?.1.is_some() {
        return Err(format!("`{last}`: set a key inside the entry, e.g. `{last}.force=1`"));
    }
    t.insert(last.clone(), value);
    Ok(())
}

/// Deserializes the file text (errors carry the file's line), then, if there are overrides,
/// applies them and deserializes again (errors name the `--set` argument).
pub fn parse_with_overrides(
    text: &str,
    origin: &str,
    overrides: &[String],
) -> Result<ScenarioSpec, ScenarioError> {
    let spec: ScenarioSpec = toml::from_str(text).map_err(|e| toml_error(origin, text, &e))?;
    if overrides.is_empty() {
        return Ok(spec);
    }
    let base: toml::Table = toml::from_str(text).map_err(|e| toml_error(origin, text, &e))?;
    let bad = |arg: &String, message: String| ScenarioError {
        from_override: Some(arg.clone()),
        ..ScenarioError::at_key(origin, "", message)
    };
    let mut table = base.clone();
    let mut parsed = Vec::with_capacity(overrides.len());
    for arg in overrides {
        let (path, value) = parse_override(arg).map_err(|m| bad(arg, m))?;
        set_path(&mut table, &path, value.clone()).map_err(|m| bad(arg, m))?;
        parsed.push((arg, path, value));
    }
    // The common case (every override valid) deserializes once; only on failure are the
    // overrides replayed one by one to blame the first that makes the document invalid.
    let all = match ScenarioSpec::deserialize(toml::Value::Table(table)) {
        Ok(spec) => return Ok(spec),
        Err(e) => e,
    };
    let mut table = base;
    for (arg, path, value) in parsed {
        // Each of these succeeded above on the same table, so it succeeds again.
        set_path(&mut table, &path, value).map_err(|m| bad(arg, m))?;
        if let Err(e) = ScenarioSpec::deserialize(toml::Value::Table(table.clone())) {
            let mut err = bad(arg, e.message().to_string());
            err.key = Some(path.join("."));
            return Err(err);
        }
    }
    Err(ScenarioError::at_key(origin, "", all.message().to_string()))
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
