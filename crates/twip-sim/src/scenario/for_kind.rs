//! A scenario run with another controller kind and that kind's defaults (what `twip compare`
//! and `twip roa --controllers` run): the file's `[controller]` table is replaced by
//! `{ kind, nominal }`, so one kind's keys never reach another.

use super::overrides::{edits_of, parse_with_edits, toml_error};
use super::{Scenario, ScenarioError, Source};
use crate::kinds::Registry;
use std::path::{Path, PathBuf};
use std::sync::Arc;

impl Scenario {
    /// The scenario at `path` run with controller `kind`: the file's own kind keeps the file's
    /// `[controller]` table; any other kind runs with its defaults and the file's belief (the
    /// table is replaced by `{ kind, nominal }`, so one kind's keys never reach another; a
    /// spatial scenario's heading law, `[controller.heading]`, goes along to every closed-loop
    /// kind). Of the
    /// `--set` overrides, the `controller.*` ones apply to the kinds whose keys they are (a
    /// comparison checks that each is some listed kind's), the rest to every kind. Everything else
    /// (plant, start, reference, effects, seed) is the file's. This is what `twip compare` and
    /// `twip roa --controllers` run (they split the overrides with [`overrides_for_kinds`]).
    /// The scenario's `text` is the rewritten table, so that it reproduces the run.
    pub fn from_file_for_kind(path: &Path, overrides: &[String], kind: &str) -> Result<Self, ScenarioError> {
        let (text, origin) = super::read_text(path)?;
        Self::load_for_kind(&text, &origin, path.parent(), overrides, kind)
    }

    /// [`from_file_for_kind`](Self::from_file_for_kind) for the built-in default scenario.
    pub fn default_for_kind(overrides: &[String], kind: &str) -> Result<Self, ScenarioError> {
        Self::load_for_kind(super::DEFAULT_SCENARIO, "<built-in default scenario>", None, overrides, kind)
    }

    /// [`from_file_for_kind`](Self::from_file_for_kind) for a scenario given as text (relative
    /// paths resolve as in [`Scenario::from_toml_str`]).
    pub fn from_toml_str_for_kind(
        text: &str,
        origin: &str,
        overrides: &[String],
        kind: &str,
    ) -> Result<Self, ScenarioError> {
        let dir = Path::new(origin).parent().filter(|d| !d.as_os_str().is_empty());
        Self::load_for_kind(text, origin, dir, overrides, kind)
    }

    fn load_for_kind(
        text: &str,
        origin: &str,
        dir: Option<&Path>,
        overrides: &[String],
        kind: &str,
    ) -> Result<Self, ScenarioError> {
        let table: toml::Table = toml::from_str(text).map_err(|e| toml_error(origin, text, &e))?;
        let (_, rewritten) = Self::table_for_kind(table, origin, kind)?;
        let edits = edits_of(origin, overrides)?;
        // Loaded from the rewritten text, so that errors point into the text the run records.
        let (doc, spec) = parse_with_edits(&rewritten, origin, &edits)?;
        let source = Source {
            doc: Arc::new(doc),
            edits,
            dir: dir.map(PathBuf::from),
            registry: Registry::builtin().clone(),
        };
        Self::validated(&rewritten, origin, spec, source)
    }

    /// The scenario text with its `[controller]` table replaced by `{ kind, nominal }` (see
    /// [`from_file_for_kind`](Self::from_file_for_kind)).
    pub fn text_for_kind(text: &str, origin: &str, kind: &str) -> Result<String, ScenarioError> {
        let table: toml::Table = toml::from_str(text).map_err(|e| toml_error(origin, text, &e))?;
        Self::table_for_kind(table, origin, kind).map(|(_, text)| text)
    }

    /// The table with its `[controller]` replaced (unless `kind` is the file's own), and its text.
    pub(crate) fn table_for_kind(
        mut table: toml::Table,
        origin: &str,
        kind: &str,
    ) -> Result<(toml::Table, String), ScenarioError> {
        let own = table
            .get("controller")
            .and_then(|c| c.get("kind"))
            .map_or(Some(crate::kinds::DEFAULT_CONTROLLER), toml::Value::as_str);
        if own == Some(kind) {
            let text = toml::to_string(&table).map_err(|e| {
                ScenarioError::at_key(origin, "controller", format!("cannot rewrite the table: {e}"))
            })?;
            return Ok((table, text));
        }
        // The belief goes along to every kind that takes one (not to open loop).
        let takes_belief =
            Registry::builtin().entry(kind).is_none_or(|e| e.keys().any(|k| k.key == "nominal.*"));
        let nominal =
            table.get("controller").and_then(|c| c.get("nominal")).filter(|_| takes_belief).cloned();
        // `[controller.heading]` is the spatial model's second controller, not a key of the
        // file's kind: it goes along to every closed-loop kind (open loop has no heading law).
        let closed_loop = Registry::builtin().entry(kind).is_none_or(|e| e.closed_loop);
        let heading = table.get("controller").and_then(|c| c.get("heading")).filter(|_| closed_loop).cloned();
        let mut ctl = toml::Table::new();
        ctl.insert("kind".into(), toml::Value::String(kind.to_string()));
        if let Some(n) = nominal {
            ctl.insert("nominal".into(), n);
        }
        if let Some(h) = heading {
            ctl.insert("heading".into(), h);
        }
        table.insert("controller".into(), toml::Value::Table(ctl));
        let text = toml::to_string(&table).map_err(|e| {
            ScenarioError::at_key(origin, "controller", format!("cannot rewrite the table: {e}"))
        })?;
        Ok((table, text))
    }
}

/// The `--set` overrides of each of `kinds` (in order) for a run of several kinds: a
/// `controller.*` override goes to the kinds that have the key (never `controller.kind`), any
/// other to every kind. Errors name an override no listed kind has, and the kinds that do.
pub fn overrides_for_kinds(kinds: &[&str], overrides: &[String]) -> Result<Vec<Vec<String>>, String> {
    let reg = Registry::builtin();
    for arg in overrides {
        let key = arg.split_once('=').map_or(arg.as_str(), |(k, _)| k).trim();
        let Some(k) = key.strip_prefix("controller.") else { continue };
        if k == "kind" {
            return Err(format!("--set {arg}: every listed kind runs; set no kind"));
        }
        if !kinds.iter().any(|kind| override_applies(kind, arg)) {
            let takers: Vec<&str> = reg.entries().iter().filter(|e| e.accepts(k)).map(|e| e.name).collect();
            let also = if takers.is_empty() {
                String::new()
            } else {
                format!(" (kinds that do: {})", takers.join(", "))
            };
            return Err(format!("--set {arg}: none of the listed kinds has the key `controller.{k}`{also}"));
        }
    }
    Ok(kinds
        .iter()
        .map(|kind| overrides.iter().filter(|o| override_applies(kind, o)).cloned().collect())
        .collect())
}

/// Whether the `--set` argument `arg` applies to a run of `kind`: a `controller.*` key only when
/// it is one of the kind's keys (never `controller.kind`: the run's kind is fixed), anything
/// else always.
#[must_use]
pub fn override_applies(kind: &str, arg: &str) -> bool {
    let key = arg.split_once('=').map_or(arg, |(k, _)| k).trim();
    match key.strip_prefix("controller.") {
        None => true,
        Some("kind") => false,
        Some(k) => Registry::builtin().entry(kind).is_none_or(|e| e.accepts(k)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn controller_overrides_go_to_the_kinds_that_have_the_key() {
        let set: Vec<String> =
            ["controller.q=[1,1,1,1]", "plant.body_mass=0.7", "controller.nominal.from=paper"]
                .map(String::from)
                .into();
        let per = overrides_for_kinds(&["lqr", "pid", "open_loop"], &set).unwrap();
        assert_eq!(per[0], set);
        assert_eq!(per[1], [set[1].clone(), set[2].clone()]);
        assert_eq!(per[2], [set[1].clone()]);
        let err = overrides_for_kinds(&["lqr", "pid"], &["controller.scaling=auto".into()]).unwrap_err();
        assert!(err.contains("controller.scaling") && err.contains("adaptive_robust_fuzzy"), "{err}");
        assert!(overrides_for_kinds(&["lqr"], &["controller.kind=pid".into()]).is_err());
        // A single kind's loading stays strict: a key it does not have is an error, not dropped.
        assert!(Scenario::default_for_kind(&["controller.no_such_key=1".into()], "lqr").is_err());
    }

    /// The heading law of a spatial scenario is the same for every kind it is run with (by
    /// `--set controller.kind=K` and by `twip compare`), not only for the file's own kind.
    #[test]
    fn the_heading_law_goes_along_to_other_kinds() {
        let text = "[plant]\nmodel = \"spatial\"\n[controller]\nkind = \"adaptive_robust_fuzzy\"\n\
                    [controller.heading]\nkind = \"pd\"\nomega_n = 4.0\n";
        let heading = |sc: &Scenario| sc.spatial.as_ref().unwrap().heading;
        let own = Scenario::from_toml_str(text, "t.toml", &[]).unwrap();
        assert_eq!(heading(&own).kind, "pd");
        for other in [
            Scenario::from_toml_str(text, "t.toml", &["controller.kind=lqr".into()]).unwrap(),
            Scenario::from_toml_str_for_kind(text, "t.toml", &[], "lqr").unwrap(),
        ] {
            assert_eq!(other.controller.kind(), "lqr");
            assert_eq!(heading(&other), heading(&own));
        }
        // Open loop takes no heading law.
        let open = Scenario::from_toml_str_for_kind(text, "t.toml", &[], "open_loop").unwrap();
        assert_eq!(heading(&open).kind, "none");
    }
}
