//! Merging the shards of one sweep: checks that they belong together and that each is present
//! exactly once, then rebuilds `runs.csv` (byte-identical to an unsharded sweep's) and
//! recomputes `summary.json` from the rows.

use super::Shard;
use super::sweep::{RunRow, SweepSettings, SweepSummary, parse_runs_csv, runs_csv, summarize};

/// The two files of one shard directory.
#[derive(Debug, Clone)]
pub struct ShardData {
    /// The directory (names the shard in errors).
    pub dir: String,
    /// Its `summary.json`.
    pub summary_json: String,
    /// Its `runs.csv`.
    pub runs_csv: String,
}

/// The merged sweep.
#[derive(Debug, Clone)]
pub struct Merged {
    /// `runs.csv` of the whole sweep.
    pub runs_csv: String,
    /// `summary.json` of the whole sweep.
    pub summary: SweepSummary,
    /// All rows, ordered by run index.
    pub rows: Vec<RunRow>,
}

/// Shards that cannot be merged.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum MergeError {
    /// No directories given.
    #[error("no shard directories given")]
    NoShards,
    /// A `summary.json` that is not a sweep shard's.
    #[error("{dir}/summary.json: {reason}")]
    BadSummary {
        /// The directory.
        dir: String,
        /// What is wrong.
        reason: String,
    },
    /// A `runs.csv` that cannot be read or does not match its summary.
    #[error("{dir}/runs.csv: {reason}")]
    BadRuns {
        /// The directory.
        dir: String,
        /// What is wrong.
        reason: String,
    },
    /// Two shards of different sweeps.
    #[error(
        "{dir} is not a shard of the same sweep as {first_dir}: its {setting} is {value}, not {first_value}"
    )]
    Mismatch {
        /// The setting that differs (`scenario_hash`, `vary`, `runs`, `seed`, `overrides`,
        /// `twip_version`, `shard count`).
        setting: &'static str,
        /// The first shard's directory.
        first_dir: String,
        /// Its value (JSON).
        first_value: String,
        /// The differing shard's directory.
        dir: String,
        /// Its value (JSON).
        value: String,
    },
    /// A shard given twice.
    #[error("shard {shard} is given twice: {first_dir} and {dir}")]
    Duplicate {
        /// The shard.
        shard: Shard,
        /// Where it was first seen.
        first_dir: String,
        /// Where it was seen again.
        dir: String,
    },
    /// Shards missing.
    #[error("{} missing (each shard 0/{count} to {}/{count} must be given exactly once)",
        list_missing(missing, *count), count - 1)]
    Missing {
        /// The missing shard indices (the first 20 at most).
        missing: Vec<u64>,
        /// The number of shards of the sweep.
        count: u64,
    },
}

/// At most this many missing shards are named in an error.
const MAX_LISTED: usize = 20;

fn list_missing(missing: &[u64], count: u64) -> String {
    let names: Vec<String> = missing.iter().map(|k| format!("{k}/{count}")).collect();
    match names.len() {
        1 => format!("shard {} is", names[0]),
        _ => format!("shards {} are", names.join(", ")),
    }
}

fn json<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_string(v).unwrap_or_default()
}

/// Merges the shards of one sweep; `command` is recorded in the merged summary.
pub fn merge_shards(shards: &[ShardData], command: &str) -> Result<Merged, MergeError> {
    let first = shards.first().ok_or(MergeError::NoShards)?;
    let mut parsed = Vec::with_capacity(shards.len());
    for s in shards {
        let summary: SweepSummary = serde_json::from_str(&s.summary_json).map_err(|e| {
            MergeError::BadSummary { dir: s.dir.clone(), reason: format!("not a sweep summary: {e}") }
        })?;
        let Some(shard) = summary.shard else {
            return Err(MergeError::BadSummary {
                dir: s.dir.clone(),
                reason: "is a merged summary, not one shard's (merge the shard directories themselves)"
                    .into(),
            });
        };
        parsed.push((s, summary.settings, shard));
    }
    let (_, base, base_shard) = &parsed[0];
    for (s, settings, shard) in &parsed[1..] {
        let fields: [(&'static str, String, String); 7] = [
            ("twip_version", json(&base.twip_version), json(&settings.twip_version)),
            ("scenario_hash", json(&base.scenario_hash), json(&settings.scenario_hash)),
            ("runs", json(&base.runs), json(&settings.runs)),
            ("seed", json(&base.seed), json(&settings.seed)),
            ("vary", json(&base.vary), json(&settings.vary)),
            ("overrides", json(&base.overrides), json(&settings.overrides)),
            ("shard count", json(&base_shard.count), json(&shard.count)),
        ];
        if let Some((setting, a, b)) = fields.into_iter().find(|(_, a, b)| a != b) {
            return Err(MergeError::Mismatch {
                setting,
                first_dir: first.dir.clone(),
                first_value: a,
                dir: s.dir.clone(),
                value: b,
            });
        }
    }
    let count = base_shard.count;
    let mut by_index = std::collections::BTreeMap::new();
    for (j, (s, _, shard)) in parsed.iter().enumerate() {
        if shard.index >= shard.count {
            return Err(MergeError::BadSummary {
                dir: s.dir.clone(),
                reason: format!("shard {shard} is out of range"),
            });
        }
        if let Some(prev) = by_index.insert(shard.index, j) {
            return Err(MergeError::Duplicate {
                shard: *shard,
                first_dir: parsed[prev].0.dir.clone(),
                dir: s.dir.clone(),
            });
        }
    }
    if by_index.len() as u64 != count {
        // Name the first few missing shards (a huge shard count would otherwise list millions).
        let missing = (0..count).filter(|k| !by_index.contains_key(k)).take(MAX_LISTED).collect();
        return Err(MergeError::Missing { missing, count });
    }
    let keys: Vec<String> = base
        .vary
        .iter()
        .map(|v| v.split_once('=').map_or(v.as_str(), |(k, _)| k).trim().to_string())
        .collect();
    // A capacity hint only: `runs` comes from a file, so a huge value must not allocate up front.
    let mut rows = Vec::with_capacity(usize::try_from(base.runs).unwrap_or(0).min(1 << 20));
    let mut dirs = Vec::with_capacity(parsed.len());
    for j in by_index.values() {
        let (s, _, shard) = &parsed[*j];
        let bad = |reason: String| MergeError::BadRuns { dir: s.dir.clone(), reason };
        let (k, r) = parse_runs_csv(&s.runs_csv).map_err(bad)?;
        if k != keys {
            return Err(bad(format!("its value columns {k:?} are not the varied keys {keys:?}")));
        }
        let expect = shard.range(base.runs);
        if !r.iter().map(|row| row.run).eq(expect.clone()) {
            return Err(bad(format!(
                "shard {shard} must hold runs {} to {} in order, one row each",
                expect.start,
                expect.end.saturating_sub(1)
            )));
        }
        rows.extend(r);
        dirs.push(s.dir.clone());
    }
    let settings: SweepSettings = base.clone();
    let mut summary = summarize(&settings, command, None, 0..settings.runs, &rows);
    summary.merged_from = dirs;
    Ok(Merged { runs_csv: runs_csv(&keys, &rows), summary, rows })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::sweep::{Sweep, SweepSpec};

    fn shard_dir(k: u64, n: u64, seed: u64) -> ShardData {
        shard(k, n, seed).0
    }

    fn shard(k: u64, n: u64, seed: u64) -> (ShardData, SweepSummary) {
        let spec = SweepSpec {
            text: "[simulation]\nduration = 0.2\n".into(),
            origin: "t.toml".into(),
            overrides: vec![],
            vary: vec!["plant.body_mass=pct(20)".parse().unwrap()],
            runs: 5,
            seed,
            shard: Shard { index: k, count: n },
        };
        let s = Sweep::new(spec).unwrap();
        let rows = s.run(1, &|_, _| {}).unwrap();
        let summary = s.summary("c", &rows);
        let data = ShardData {
            dir: format!("shards/{k}"),
            summary_json: serde_json::to_string(&summary).unwrap(),
            runs_csv: s.runs_csv(&rows),
        };
        (data, summary)
    }

    #[test]
    fn merged_shards_equal_the_unsharded_sweep() {
        let (whole, mut one) = shard(0, 1, 3);
        let parts = [shard_dir(2, 3, 3), shard_dir(0, 3, 3), shard_dir(1, 3, 3)];
        let m = merge_shards(&parts, "merge").unwrap();
        assert_eq!(m.runs_csv, whole.runs_csv);
        assert_eq!(m.summary.merged_from, ["shards/0", "shards/1", "shards/2"]);
        one.command = "merge".into();
        one.shard = None;
        one.merged_from = m.summary.merged_from.clone();
        assert_eq!(m.summary, one);
        // An unsharded output is a complete sweep of one shard.
        assert_eq!(merge_shards(std::slice::from_ref(&whole), "m").unwrap().runs_csv, whole.runs_csv);
    }

    #[test]
    fn merge_refuses_missing_duplicate_and_foreign_shards() {
        let e = merge_shards(&[shard_dir(0, 3, 3), shard_dir(2, 3, 3)], "m").unwrap_err();
        assert_eq!(e, MergeError::Missing { missing: vec![1], count: 3 });
        assert!(e.to_string().starts_with("shard 1/3 is missing"), "{e}");
        let e = merge_shards(&[shard_dir(0, 2, 3), shard_dir(0, 2, 3)], "m").unwrap_err();
        assert!(
            matches!(e, MergeError::Duplicate { .. }) && e.to_string().contains("shard 0/2 is given twice")
        );
        let e = merge_shards(&[shard_dir(0, 2, 3), shard_dir(1, 2, 4)], "m").unwrap_err();
        assert!(matches!(e, MergeError::Mismatch { setting: "seed", .. }), "{e}");
        assert!(e.to_string().contains("its seed is 4, not 3"), "{e}");
        let e = merge_shards(&[shard_dir(0, 2, 3), shard_dir(1, 3, 3)], "m").unwrap_err();
        assert!(matches!(e, MergeError::Mismatch { setting: "shard count", .. }), "{e}");
        let mut cut = shard_dir(1, 2, 3);
        cut.runs_csv = cut.runs_csv.lines().take(2).map(|l| format!("{l}\n")).collect();
        let e = merge_shards(&[shard_dir(0, 2, 3), cut], "m").unwrap_err();
        assert!(e.to_string().starts_with("shards/1/runs.csv: shard 1/2 must hold runs 2 to 4"), "{e}");
        assert_eq!(merge_shards(&[], "m").unwrap_err(), MergeError::NoShards);
    }
}
