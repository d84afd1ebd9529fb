//! Finds the line of a dotted key in TOML text (for errors found after deserialization).

use toml::de::{DeTable, DeValue};

/// 1-based line of the value at `key` (e.g. `plant.body_mass`), or of its nearest existing parent.
pub fn line_of(text: &str, key: &str) -> Option<usize> {
    let root = DeTable::parse(text).ok()?;
    let mut table = root.get_ref();
    let mut found = None;
    for part in key.split('.') {
        let (name, index) = super::overrides::split_index(part).ok()?;
        let Some((_, v)) = table.iter().find(|(k, _)| k.get_ref().as_ref() == name) else { break };
        found = Some(v.span().start);
        let v = match (v.get_ref(), index) {
            (DeValue::Array(items), Some(i)) => {
                let item = items.get(i)?;
                found = Some(item.span().start);
                item
            }
            _ => v,
        };
        match v.get_ref() {
            DeValue::Table(t) => table = t,
            _ => break,
        }
    }
    let pos = found?;
    Some(text[..pos.min(text.len())].bytes().filter(|&b| b == b'\n').count() + 1)
}

/// 1-based line of a byte offset.
pub fn line_at(text: &str, pos: usize) -> usize {
    text.as_bytes()[..pos.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1
}
