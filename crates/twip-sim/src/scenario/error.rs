//! Scenario errors that name the file, the line, the key and what is allowed.

use std::fmt;

/// A scenario that could not be read or is invalid. Displayed as
/// `FILE:LINE: KEY: message` (the line where known; `--set KEY=VALUE` when the value came from the
/// command line).
#[derive(Debug)]
pub struct ScenarioError {
    /// Where the text came from (a path, or `<built-in ...>`).
    pub origin: String,
    /// 1-based line of the offending key or value, where known.
    pub line: Option<usize>,
    /// Dotted key path (e.g. `plant.body_mass`), where known.
    pub key: Option<String>,
    /// The `--set` argument the bad value came from, if any.
    pub from_override: Option<String>,
    /// What is wrong and what is allowed.
    pub message: String,
    /// An underlying I/O error, if that was the cause.
    pub io: Option<std::io::Error>,
}

impl ScenarioError {
    /// An error about the value at `key`.
    #[must_use]
    pub fn at_key(origin: &str, key: &str, message: impl Into<String>) -> Self {
        Self {
            origin: origin.to_string(),
            line: None,
            key: (!key.is_empty()).then(|| key.to_string()),
            from_override: None,
            message: plain_words(&message.into()),
            io: None,
        }
    }
}

/// Says serde's and toml's type names in the words of a scenario file: `expected f64` becomes
/// `expected a number`, a sequence an array, a map a table, an untagged enum the forms it
/// accepts. Every scenario error's message passes through here ([`ScenarioError::at_key`]), so
/// the wording is the same wherever the value was checked (file, `--set`, a controller kind).
#[must_use]
pub fn plain_words(message: &str) -> String {
    const WHOLE: &str = "a whole number";
    const COUNT: &str = "a whole number (0 or more)";
    const TYPES: [(&str, &str); 16] = [
        ("f64", "a number"),
        ("f32", "a number"),
        ("u8", COUNT),
        ("u16", COUNT),
        ("u32", COUNT),
        ("u64", COUNT),
        ("u128", COUNT),
        ("usize", COUNT),
        ("i8", WHOLE),
        ("i16", WHOLE),
        ("i32", WHOLE),
        ("i64", WHOLE),
        ("i128", WHOLE),
        ("isize", WHOLE),
        ("a sequence", "an array"),
        ("a map", "a table"),
    ];
    let mut out = message.to_string();
    if let Some(at) = out.find("data did not match any variant of untagged enum ") {
        let rest = &out[at + "data did not match any variant of untagged enum ".len()..];
        let name_len = rest.find(|c: char| !c.is_alphanumeric() && c != '_').unwrap_or(rest.len());
        let forms = match &rest[..name_len] {
            "GainSpec" => "expected a number or an array of two numbers `[a, b]`",
            _ => "not one of the forms this key accepts",
        };
        out = format!("{}{forms}{}", &out[..at], &rest[name_len..]);
    }
    for (from, to) in TYPES {
        out = replace_word(&out, &format!("expected {from}"), &format!("expected {to}"));
    }
    for (from, to) in
        [("invalid type: sequence", "invalid type: an array"), ("invalid type: map", "invalid type: a table")]
    {
        out = replace_word(&out, from, to);
    }
    // `expected struct PlantSpec`: the Rust name goes.
    while let Some(at) = out.find("expected struct ") {
        let rest = &out[at + "expected struct ".len()..];
        let n = rest.find(|c: char| !c.is_alphanumeric() && c != '_').unwrap_or(rest.len());
        out = format!("{}expected a table{}", &out[..at], &rest[n..]);
    }
    out
}

/// `text` with each `from` that ends at a word boundary replaced by `to`.
fn replace_word(text: &str, from: &str, to: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find(from) {
        let after = &rest[at + from.len()..];
        out.push_str(&rest[..at]);
        let boundary = !after.starts_with(|c: char| c.is_alphanumeric() || c == '_');
        out.push_str(if boundary { to } else { from });
        rest = after;
    }
    out.push_str(rest);
    out
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.origin)?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
        }
        f.write_str(": ")?;
        if let Some(o) = &self.from_override {
            write!(f, "--set {o}: ")?;
        }
        if let Some(k) = &self.key {
            write!(f, "`{k}`: ")?;
        }
        f.write_str(&self.message)
    }
}

impl std::error::Error for ScenarioError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.io.as_ref().map(|e| e as _)
    }
}

#[cfg(test)]
mod tests {
    use super::plain_words;

    #[test]
    fn rust_type_names_become_scenario_words() {
        let cases = [
            (
                "invalid type: string \"long\", expected f64",
                "invalid type: string \"long\", expected a number",
            ),
            ("invalid type: sequence, expected f64", "invalid type: an array, expected a number"),
            ("invalid type: map, expected f64", "invalid type: a table, expected a number"),
            (
                "invalid value: integer `-1`, expected u64",
                "invalid value: integer `-1`, expected a whole number (0 or more)",
            ),
            (
                "invalid type: floating point `1.5`, expected i64",
                "invalid type: floating point `1.5`, expected a whole number",
            ),
            (
                "invalid type: integer `3`, expected a sequence",
                "invalid type: integer `3`, expected an array",
            ),
            (
                "invalid type: string \"x\", expected struct PlantSpec",
                "invalid type: string \"x\", expected a table",
            ),
            (
                "data did not match any variant of untagged enum GainSpec (controller kind \"robust\")",
                "expected a number or an array of two numbers `[a, b]` (controller kind \"robust\")",
            ),
            (
                "data did not match any variant of untagged enum Other",
                "not one of the forms this key accepts",
            ),
            // Words that merely start like a type name are left alone.
            ("expected f64x2 lanes", "expected f64x2 lanes"),
            ("must be greater than 0 (got -1)", "must be greater than 0 (got -1)"),
        ];
        for (from, to) in cases {
            assert_eq!(plain_words(from), to, "{from}");
        }
    }
}
