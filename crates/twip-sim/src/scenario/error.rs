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
            message: message.into(),
            io: None,
        }
    }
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
