//! `--set-from FILE.toml`: a TOML file's keys as `--set` overrides.

use crate::BadInput;
use anyhow::Result;
use std::path::Path;

/// Every leaf key of the TOML file at `path` as `section.key=value` (tables flattened, lists of
/// tables indexed `name[i]`), in the file's order.
pub fn overrides(path: &Path) -> Result<Vec<String>> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| BadInput(format!("{}: cannot read the --set-from file: {e}", path.display())))?;
    let table: toml::Table =
        text.parse().map_err(|e| BadInput(format!("{}: not a valid TOML file: {e}", path.display())))?;
    let mut out = Vec::new();
    flatten("", &toml::Value::Table(table), &mut out);
    Ok(out)
}

fn flatten(prefix: &str, v: &toml::Value, out: &mut Vec<String>) {
    let key = |k: &str| if prefix.is_empty() { k.to_string() } else { format!("{prefix}.{k}") };
    match v {
        toml::Value::Table(t) => {
            for (k, v) in t {
                flatten(&key(k), v, out);
            }
        }
        toml::Value::Array(items) if !items.is_empty() && items.iter().all(toml::Value::is_table) => {
            for (i, item) in items.iter().enumerate() {
                flatten(&format!("{prefix}[{i}]"), item, out);
            }
        }
        other => out.push(format!("{prefix}={other}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flattens_sections_inline_tables_and_lists_of_tables() {
        let t: toml::Table =
            "[plant]\nbody_mass = 0.6\n[sensors]\nbias = { theta = 0.003 }\n[[disturbance]]\nforce = 1.0\n"
                .parse()
                .unwrap();
        let mut out = Vec::new();
        flatten("", &toml::Value::Table(t), &mut out);
        assert_eq!(out, ["disturbance[0].force=1.0", "plant.body_mass=0.6", "sensors.bias.theta=0.003"]);
    }
}
