//! Typed scenario edits: a dotted key (`plant.body_mass`, `disturbance[0].force`) and a TOML
//! value, applied to the parsed scenario table. `--set KEY=VALUE` is parsed into one; a sweep, a
//! comparison or a region-of-attraction grid builds them from numbers directly, so no scenario
//! text is written or parsed again per run.

use super::error::ScenarioError;
use super::spec::ScenarioSpec;
use serde::Deserialize;

/// One change to a scenario's table.
#[derive(Clone, Debug, PartialEq)]
pub struct Edit {
    /// How the edit is shown (`plant.body_mass=0.7`): in `--set` lists, errors and records.
    pub arg: String,
    /// The key path, one segment per table (`name[i]` selects an entry of an array of tables).
    pub path: Vec<String>,
    /// The new value.
    pub value: toml::Value,
}

impl Edit {
    /// Parses `section.key=value` as `--set` takes it: the value is TOML (`0.5`, `"rk4"`,
    /// `[20, 20]`, `{ kind = "sine", amplitude = 1, omega = 2 }`); anything that is not valid
    /// TOML is taken as a plain string, so `--set controller.kind=fuzzy` needs no quotes.
    pub fn parse(arg: &str) -> Result<Self, String> {
        let (key, value) = arg.split_once('=').ok_or("expected `section.key=value`")?;
        let path = key_path(key)?;
        let value = value.trim();
        let parsed = format!("v = {value}")
            .parse::<toml::Table>()
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(value.to_string()));
        Ok(Self { arg: arg.to_string(), path, value: parsed })
    }

    /// `key = value`, shown as `key=shown`.
    pub fn new(key: &str, shown: &str, value: toml::Value) -> Result<Self, String> {
        Ok(Self { arg: format!("{}={shown}", key.trim()), path: key_path(key)?, value })
    }

    /// `key = v` for a number, shown as `key=` and `v` in its shortest exact form (`{v:?}`, which
    /// reads back as the same TOML float).
    pub fn number(key: &str, v: f64) -> Result<Self, String> {
        Ok(Self {
            arg: format!("{key}={}", crate::study::exact(v)),
            path: key_path(key)?,
            value: toml::Value::Float(v),
        })
    }

    /// The dotted key.
    #[must_use]
    pub fn key(&self) -> String {
        self.path.join(".")
    }
}

/// Splits a dotted key into its segments.
fn key_path(key: &str) -> Result<Vec<String>, String> {
    let key = key.trim();
    if key.is_empty() || key.split('.').any(|p| p.trim().is_empty()) {
        return Err("the key must be a dotted path such as `plant.body_mass`".into());
    }
    Ok(key.split('.').map(|s| s.trim().to_string()).collect())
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

/// Sets `path` to `value` in `table`, creating missing tables on the way.
pub(crate) fn set_path(table: &mut toml::Table, path: &[String], value: toml::Value) -> Result<(), String> {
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

/// The value at `path` in `table`, if any.
pub(crate) fn get_path<'t>(table: &'t toml::Table, path: &[String]) -> Option<&'t toml::Value> {
    let (first, rest) = path.split_first()?;
    let mut v = table.get(first)?;
    for part in rest {
        v = v.as_table()?.get(part)?;
    }
    Some(v)
}

/// Applies `edits` to `base` and deserializes the result. Errors name the edit: a path that
/// cannot be set at once; a value that makes the document invalid by replaying the edits one by
/// one (only on failure) to blame the first that does.
pub(crate) fn spec_with_edits(
    base: &toml::Table,
    origin: &str,
    edits: &[Edit],
) -> Result<(toml::Table, ScenarioSpec), ScenarioError> {
    let bad = |e: &Edit, message: String| ScenarioError {
        from_override: Some(e.arg.clone()),
        ..ScenarioError::at_key(origin, "", message)
    };
    let mut table = base.clone();
    for e in edits {
        set_path(&mut table, &e.path, e.value.clone()).map_err(|m| bad(e, m))?;
    }
    let all = match ScenarioSpec::deserialize(toml::Value::Table(table.clone())) {
        Ok(spec) => return Ok((table, spec)),
        Err(err) => err,
    };
    let mut replay = base.clone();
    for e in edits {
        // Each of these succeeded above on the same table, so it succeeds again.
        set_path(&mut replay, &e.path, e.value.clone()).map_err(|m| bad(e, m))?;
        if let Err(err) = ScenarioSpec::deserialize(toml::Value::Table(replay.clone())) {
            let mut out = bad(e, err.message().to_string());
            out.key = Some(e.key());
            return Err(out);
        }
    }
    Err(ScenarioError::at_key(origin, "", all.message().to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back_as_their_text_would() {
        for v in [0.7, 1e-10, -3.0, 123456.789, 1e300] {
            let typed = Edit::number("plant.body_mass", v).unwrap();
            let parsed = Edit::parse(&typed.arg).unwrap();
            assert_eq!(typed, parsed, "{v}");
        }
    }

    #[test]
    fn keys_are_checked() {
        assert!(Edit::parse("plant..x=1").unwrap_err().contains("dotted path"));
        assert!(Edit::parse("plant.x").unwrap_err().contains("section.key=value"));
        assert_eq!(
            Edit::parse(" controller.kind = fuzzy ").unwrap().value,
            toml::Value::String("fuzzy".into())
        );
    }
}
