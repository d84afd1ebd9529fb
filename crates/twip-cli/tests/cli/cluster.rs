//! Sharded sweeps as docs/CLUSTER.md runs them: each shard a separate `twip sweep --shard k/n`
//! process writing its own directory, then `twip merge`. The merged runs.csv must be
//! byte-identical to an unsharded sweep's.

use crate::common::*;
use std::path::Path;

const VARY: [&str; 4] = ["--vary", "plant.body_mass=pct(30)", "--vary", "initial.theta=normal(0,0.02)"];

fn sweep(dir: &Path, extra: &[&str]) -> std::process::Output {
    let sc = root().join("scenarios/study-montecarlo-paper.toml");
    let mut args = vec!["sweep", sc.to_str().unwrap(), "--runs", "7", "--seed", "11"];
    args.extend(VARY);
    args.extend(["--set", "simulation.duration=2"]);
    args.extend(extra);
    twip(dir, &args)
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn three_shards_merged_equal_one_unsharded_sweep() {
    let dir = scratch("cluster");
    let o = sweep(&dir, &["--out", "whole"]);
    assert!(o.status.success(), "{}", stderr(&o));
    for k in 0..3 {
        let shard = format!("{k}/3");
        let out = format!("shards/{k}");
        let o = sweep(&dir, &["--shard", &shard, "--threads", "1", "--out", &out]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    // Shard 1 of 3 holds runs 2 and 3 of 0..7.
    let part = std::fs::read_to_string(dir.join("shards/1/runs.csv")).unwrap();
    let runs: Vec<&str> = part.lines().skip(1).map(|l| l.split(',').next().unwrap()).collect();
    assert_eq!(runs, ["2", "3"]);

    let o = twip(&dir, &["merge", "shards/2", "shards/0", "shards/1", "--out", "merged"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let whole = std::fs::read(dir.join("whole/runs.csv")).unwrap();
    let merged = std::fs::read(dir.join("merged/runs.csv")).unwrap();
    assert_eq!(String::from_utf8_lossy(&merged), String::from_utf8_lossy(&whole));
    assert_eq!(whole.iter().filter(|&&b| b == b'\n').count(), 8);

    // The recomputed summary agrees with the unsharded one except for where it came from.
    let (mut a, mut b) = (json(&dir.join("whole/summary.json")), json(&dir.join("merged/summary.json")));
    assert_eq!(b["merged_from"], serde_json::json!(["shards/0", "shards/1", "shards/2"]));
    assert!(b["shard"].is_null() && a["shard"]["count"] == 1);
    for v in [&mut a, &mut b] {
        let o = v.as_object_mut().unwrap();
        for k in ["command", "shard", "merged_from"] {
            o.remove(k);
        }
    }
    assert_eq!(a, b);
    assert!(files_below(&dir).iter().all(|p| !p.to_string_lossy().ends_with(".tmp")));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn merge_refuses_a_missing_shard_and_foreign_shards() {
    let dir = scratch("merge-bad");
    for (k, seed_args) in [(0, vec![]), (2, vec![]), (1, vec!["--set", "plant.gravity=9.7"])] {
        let shard = format!("{k}/3");
        let out = format!("s{k}");
        let mut extra = vec!["--shard", shard.as_str(), "--out", out.as_str()];
        extra.extend(seed_args);
        let o = sweep(&dir, &extra);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let refused = |args: &[&str], words: &[&str]| {
        let o = twip(&dir, args);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        for w in words {
            assert!(stderr(&o).contains(w), "lacks {w:?}: {}", stderr(&o));
        }
        assert!(!dir.join("merged").exists(), "output written by a refused merge");
    };
    refused(&["merge", "s0", "s2", "--out", "merged"], &["shard 1/3 is missing"]);
    refused(
        &["merge", "s0", "s1", "s2", "--out", "merged"],
        &["s1 is not a shard of the same sweep", "overrides"],
    );
    refused(&["merge", "s0", "s0", "s2", "--out", "merged"], &["shard 0/3 is given twice"]);
    refused(&["merge", "s0", "nowhere", "--out", "merged"], &["nowhere/summary.json"]);
    std::fs::remove_dir_all(&dir).ok();
}
