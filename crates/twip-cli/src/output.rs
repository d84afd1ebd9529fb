//! Writing results. A command that writes a folder of results (`simulate`, `compare`, `sweep`,
//! `merge`, `roa`, the default run) checks the folder before any work ([`OutDir::prepare`]),
//! writes every file into a staging folder inside it, and moves the finished set into place in
//! one step ([`OutDir::commit`]), replacing what an earlier twip run left there and nothing
//! else. A failed or interrupted run leaves the folder as it was (and removes it if it created
//! it). Single files (`animate`, `report`, `fuzzy surface`) go to a temporary name first and are
//! renamed into place.

use crate::BadInput;
use crate::interrupt::{self, Cleanup, Registered};
use anyhow::{Context, Result};
use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Standard base64 (RFC 4648, with padding): images inlined into the report and the SVGs.
#[must_use]
pub fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let b = [c[0], *c.get(1).unwrap_or(&0), *c.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        s.push(A[(n >> 18) as usize & 63] as char);
        s.push(A[(n >> 12) as usize & 63] as char);
        s.push(if c.len() > 1 { A[(n >> 6) as usize & 63] as char } else { '=' });
        s.push(if c.len() > 2 { A[n as usize & 63] as char } else { '=' });
    }
    s
}

/// The temporary name of `path` while it is written: `.NAME.PID.tmp` beside it.
fn temporary(path: &Path) -> PathBuf {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    dir.join(format!(".{name}.{}.tmp", std::process::id()))
}

/// Writes `path` atomically through `write` (a buffered temporary file in the same folder,
/// then a rename); the temporary is removed on error and on a signal. A `path` that exists and is
/// not a regular file (`/dev/null`, `/dev/stdout`, a FIFO) is written in place: renaming onto it
/// would replace the device with a file (as root, for every program on the machine).
pub fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    if fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
        let f = fs::OpenOptions::new()
            .write(true)
            .open(path)
            .with_context(|| format!("cannot open {}", path.display()))?;
        let mut w = BufWriter::new(f);
        write(&mut w).and_then(|()| w.flush()).with_context(|| format!("cannot write {}", path.display()))?;
        return Ok(());
    }
    let tmp = temporary(path);
    let _registered = interrupt::register(Cleanup { files: vec![tmp.clone()], ..Cleanup::default() });
    let result = (|| -> Result<()> {
        let f = fs::File::create(&tmp).with_context(|| format!("cannot create {}", tmp.display()))?;
        let mut w = BufWriter::with_capacity(1 << 16, f);
        write(&mut w).with_context(|| format!("cannot write {}", tmp.display()))?;
        let f = w
            .into_inner()
            .map_err(|e| e.into_error())
            .with_context(|| format!("cannot write {}", tmp.display()))?;
        f.sync_all().ok();
        fs::rename(&tmp, path).with_context(|| format!("cannot move {} into place", path.display()))?;
        Ok(())
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// Writes `bytes` to `path` atomically (temporary file in the same folder, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

#[cfg(test)]
mod device_tests {
    /// `--out /dev/null` writes into the device, and leaves it a device.
    #[cfg(unix)]
    #[test]
    fn writing_to_a_device_keeps_the_device() {
        use std::os::unix::fs::FileTypeExt;
        let null = std::path::Path::new("/dev/null");
        super::write_atomic(null, b"discarded").unwrap();
        assert!(std::fs::metadata(null).unwrap().file_type().is_char_device());
    }
}

/// Creates a folder (and its parents) inside a staging folder.
pub fn ensure_dir(dir: &Path) -> Result<()> {
    fs::create_dir_all(dir).with_context(|| format!("cannot create the folder {}", dir.display()))
}

/// The command line that produced an output, for provenance in summaries.
#[must_use]
pub fn command_line() -> String {
    std::env::args().collect::<Vec<_>>().join(" ")
}

/// Creates the missing folders on the way to `path` (an empty path or `-` needs none) and
/// registers them; [`NewFolders::keep`] keeps them, dropping removes them again (if empty).
pub fn make_folders(path: &Path) -> Result<NewFolders> {
    let mut missing = Vec::new();
    let mut at = Some(path);
    while let Some(p) = at.filter(|p| !p.as_os_str().is_empty()) {
        if fs::symlink_metadata(p).is_ok() {
            break;
        }
        missing.push(p.to_path_buf());
        at = p.parent();
    }
    let registered = (!missing.is_empty())
        .then(|| interrupt::register(Cleanup { empty_dirs: missing.clone(), ..Cleanup::default() }));
    let folders = NewFolders { dirs: missing, keep: false, _registered: registered };
    if let Some(outer) = folders.dirs.first() {
        fs::create_dir_all(outer)
            .map_err(|e| BadInput(format!("{}: cannot create the folder: {e}", outer.display())))?;
    }
    Ok(folders)
}

/// Folders created by [`make_folders`], innermost first.
#[derive(Debug)]
pub struct NewFolders {
    dirs: Vec<PathBuf>,
    keep: bool,
    _registered: Option<Registered>,
}

impl NewFolders {
    /// Keeps the folders (the output they were made for is in place).
    pub fn keep(mut self) {
        self.keep = true;
    }
}

impl Drop for NewFolders {
    fn drop(&mut self) {
        if !self.keep {
            for d in &self.dirs {
                let _ = fs::remove_dir(d);
            }
        }
    }
}

/// Writes one output file: creates its folder if missing, writes it atomically; on failure the
/// folders it created are removed again.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    let folders = make_folders(path.parent().unwrap_or(Path::new("")))?;
    write_atomic(path, bytes)?;
    folders.keep();
    Ok(())
}

/// The names of the files twip writes into an output folder (the folder's own files, which a new
/// run replaces).
const OWN_FILES: [&str; 25] = [
    "trajectory.csv",
    "identified.json",
    "belief.toml",
    "identified.toml",
    "fit.png",
    "fit.svg",
    "residuals.png",
    "residuals.svg",
    "log.csv",
    "excitation.csv",
    "excitation.txt",
    "summary.json",
    "scenario.toml",
    "response.png",
    "response.svg",
    "internals.png",
    "internals.svg",
    "robot.gif",
    "report.html",
    "runs.csv",
    "roa.csv",
    "comparison.csv",
    "comparison.json",
    "comparison.png",
    "comparison.svg",
];

/// Prefixes of figure files twip writes (`hist-settling_time.png`, `roa-lqr.svg`, ...).
const OWN_FIGURE_PREFIXES: [&str; 3] = ["hist-", "ecdf-", "roa-"];

const STAGING: &str = ".twip-staging-";
const REPLACED: &str = ".twip-old-";

/// What an entry of an existing output folder is to twip.
#[derive(Debug, PartialEq)]
enum Entry {
    /// Written by twip (or a leftover of an interrupted twip): replaced by a new run.
    Own,
    /// Not twip's: left alone, and the folder is refused without `--force`.
    Foreign,
    /// Has a name twip writes but the wrong type (a folder called `summary.json`).
    Conflict(&'static str),
    /// The staging folder of another twip process that is still running.
    Busy(u32),
}

fn own_file_name(name: &str) -> bool {
    OWN_FILES.contains(&name)
        || (OWN_FIGURE_PREFIXES.iter().any(|p| name.starts_with(p))
            && (name.ends_with(".png") || name.ends_with(".svg")))
        || (name.starts_with('.') && name.ends_with(".tmp"))
}

/// Whether process `pid` is running (where that can be told; else assumed running).
fn alive(pid: u32) -> bool {
    let proc = Path::new("/proc");
    !proc.is_dir() || proc.join(pid.to_string()).exists()
}

/// Whether the `scenario.toml` at `path` is a run's copy (it starts with the line twip writes).
fn written_scenario(path: &Path) -> bool {
    use std::io::Read;
    let mut head = [0u8; 32];
    let n = fs::File::open(path).and_then(|mut f| f.read(&mut head)).unwrap_or(0);
    head[..n].starts_with(SCENARIO_COPY.as_bytes())
}

/// The first words of the `scenario.toml` twip writes into a run folder.
pub const SCENARIO_COPY: &str = "# Scenario of this run";

fn classify(path: &Path, name: &str) -> Entry {
    let is_dir = path.is_dir();
    for prefix in [STAGING, REPLACED] {
        if let Some(pid) = name.strip_prefix(prefix).and_then(|p| p.parse::<u32>().ok()) {
            return match (is_dir, pid == std::process::id() || !alive(pid)) {
                (true, true) => Entry::Own,
                (true, false) => Entry::Busy(pid),
                (false, _) => Entry::Foreign,
            };
        }
    }
    if name == "scenario.toml" && !is_dir && !written_scenario(path) {
        // Most likely the user's own scenario, which the run's copy would overwrite.
        return Entry::Conflict(
            "is a scenario twip did not write, where twip writes the run's copy of its scenario",
        );
    }
    if own_file_name(name) {
        return if is_dir { Entry::Conflict("is a folder where twip writes a file") } else { Entry::Own };
    }
    if twip_sim::scenario::closed_loop_kinds().contains(&name) {
        // A per-controller folder of `twip compare`: twip's if everything in it is.
        if !is_dir {
            return Entry::Conflict("is a file where `twip compare` writes a folder");
        }
        let all_own = fs::read_dir(path).is_ok_and(|rd| {
            rd.flatten().all(|e| {
                let n = e.file_name();
                e.path().is_file() && n.to_str().is_some_and(own_file_name)
            })
        });
        return if all_own { Entry::Own } else { Entry::Foreign };
    }
    Entry::Foreign
}

/// A results folder being written: check it with [`prepare`](Self::prepare) before the work,
/// write into [`path`](Self::path), move the set into place with [`commit`](Self::commit).
#[derive(Debug)]
pub struct OutDir {
    dest: PathBuf,
    stage: PathBuf,
    created: Vec<PathBuf>,
    registered: Option<Registered>,
    done: bool,
}

impl OutDir {
    /// Checks `dest` before any work: it must be a folder or not exist yet (it is created, and
    /// removed again if the run does not finish); what it holds must be twip's own results unless
    /// `force` (then other files stay beside the new results); nothing in it may be in the way of
    /// a file twip writes. Creates the staging folder (so a folder that cannot be written to is
    /// found now, not after the runs).
    pub fn prepare(dest: &Path, force: bool) -> Result<Self> {
        let shown = dest.display();
        if dest.as_os_str().is_empty() {
            return Err(BadInput("the output folder is an empty path".into()).into());
        }
        let mut created = Vec::new();
        match fs::metadata(dest) {
            Ok(m) if !m.is_dir() => {
                return Err(BadInput(format!(
                    "{shown}: the output folder is a file; choose a folder (new or empty) with --out"
                ))
                .into());
            }
            Ok(_) => Self::check_existing(dest, force)?,
            Err(_) => {
                let mut at = Some(dest);
                while let Some(p) =
                    at.filter(|p| !p.as_os_str().is_empty() && fs::symlink_metadata(p).is_err())
                {
                    created.push(p.to_path_buf());
                    at = p.parent();
                }
            }
        }
        let stage = dest.join(format!("{STAGING}{}", std::process::id()));
        let registered = interrupt::register(Cleanup {
            trees: vec![stage.clone()],
            empty_dirs: created.clone(),
            ..Cleanup::default()
        });
        let out =
            Self { dest: dest.to_path_buf(), stage, created, registered: Some(registered), done: false };
        if let Some(outer) = out.created.last() {
            fs::create_dir_all(dest).map_err(|e| {
                BadInput(format!(
                    "{shown}: cannot create the output folder ({} could not be made: {e})",
                    outer.display()
                ))
            })?;
        }
        fs::create_dir(&out.stage)
            .map_err(|e| BadInput(format!("{shown}: cannot write into the output folder: {e}")))?;
        Ok(out)
    }

    fn check_existing(dest: &Path, force: bool) -> Result<()> {
        let shown = dest.display();
        let rd = fs::read_dir(dest)
            .map_err(|e| BadInput(format!("{shown}: cannot read the output folder: {e}")))?;
        let mut foreign = Vec::new();
        for e in rd.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            match classify(&e.path(), &name) {
                Entry::Own => {}
                Entry::Foreign => foreign.push(name),
                Entry::Conflict(why) => {
                    return Err(BadInput(format!(
                        "{}: {why}; move it away or choose another folder with --out",
                        e.path().display()
                    ))
                    .into());
                }
                Entry::Busy(pid) => {
                    return Err(BadInput(format!(
                        "{shown}: another twip (process {pid}) is writing into this folder; wait for it or choose another folder with --out"
                    ))
                    .into());
                }
            }
        }
        if !foreign.is_empty() && !force {
            foreign.sort();
            let n = foreign.len();
            let mut list: Vec<String> = foreign.into_iter().take(3).map(|f| format!("`{f}`")).collect();
            if n > 3 {
                list.push(format!("and {} more", n - 3));
            }
            return Err(BadInput(format!(
                "{shown}: the output folder holds files twip did not write ({}); choose a new or empty folder with --out, or add --force to write beside them (twip then replaces only its own files)",
                list.join(", ")
            ))
            .into());
        }
        Ok(())
    }

    /// Where to write the files (the staging folder).
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.stage
    }

    /// Where a file written under [`path`](Self::path) will be after the commit.
    #[must_use]
    pub fn shown(&self, p: &Path) -> PathBuf {
        p.strip_prefix(&self.stage).map_or_else(|_| p.to_path_buf(), |rest| self.dest.join(rest))
    }

    /// Moves the finished set into place: twip's earlier files in the folder are set aside, the
    /// new ones moved in, the old ones deleted; if a move fails, everything is put back as it was.
    /// A signal waits for this to finish.
    pub fn commit(mut self) -> Result<()> {
        let mut pending = interrupt::hold();
        let result = self.swap();
        if result.is_ok() {
            self.done = true;
            if let Some(r) = &self.registered {
                pending.remove(&r.id());
            }
        }
        drop(pending);
        result
    }

    fn swap(&self) -> Result<()> {
        let backup = self.dest.join(format!("{REPLACED}{}", std::process::id()));
        fs::create_dir(&backup)
            .with_context(|| format!("{}: cannot write into the output folder", self.dest.display()))?;
        let (mut old, mut new) = (Vec::new(), Vec::new());
        let moved = (|| -> Result<()> {
            for e in fs::read_dir(&self.dest)?.flatten() {
                let name = e.file_name();
                if e.path() == self.stage || e.path() == backup {
                    continue;
                }
                if classify(&e.path(), &name.to_string_lossy()) == Entry::Own {
                    fs::rename(e.path(), backup.join(&name))
                        .with_context(|| format!("cannot move the earlier {} aside", e.path().display()))?;
                    old.push(name);
                }
            }
            for e in fs::read_dir(&self.stage)?.flatten() {
                let name = e.file_name();
                let to = self.dest.join(&name);
                fs::rename(e.path(), &to)
                    .with_context(|| format!("cannot move {} into place", to.display()))?;
                new.push(name);
            }
            Ok(())
        })();
        if moved.is_err() {
            for n in new.iter().rev() {
                let _ = fs::rename(self.dest.join(n), self.stage.join(n));
            }
            for n in old.iter().rev() {
                let _ = fs::rename(backup.join(n), self.dest.join(n));
            }
        }
        let _ = fs::remove_dir_all(&backup);
        if moved.is_ok() {
            let _ = fs::remove_dir(&self.stage);
        }
        moved
    }
}

impl Drop for OutDir {
    fn drop(&mut self) {
        if !self.done {
            Cleanup {
                trees: vec![self.stage.clone()],
                empty_dirs: self.created.clone(),
                ..Cleanup::default()
            }
            .run();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("twip-output-{}-{tag}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_new_folder_appears_whole_or_not_at_all() {
        let root = scratch("new");
        let dest = root.join("a/b");
        let out = OutDir::prepare(&dest, false).unwrap();
        write_atomic(&out.path().join("summary.json"), b"{}").unwrap();
        drop(out); // not committed: an error or an interrupt
        assert!(!root.join("a").exists());
        let out = OutDir::prepare(&dest, false).unwrap();
        write_atomic(&out.path().join("summary.json"), b"{}").unwrap();
        assert_eq!(out.shown(&out.path().join("summary.json")), dest.join("summary.json"));
        out.commit().unwrap();
        assert_eq!(names(&dest), ["summary.json"]);
        fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn a_new_run_replaces_twips_files_and_keeps_foreign_ones_only_with_force() {
        let root = scratch("old");
        for f in ["robot.gif", "report.html", "hist-x.png", ".summary.json.1.tmp"] {
            fs::write(root.join(f), "old").unwrap();
        }
        fs::create_dir(root.join("lqr")).unwrap();
        fs::write(root.join("lqr/summary.json"), "old").unwrap();
        let out = OutDir::prepare(&root, false).unwrap();
        write_atomic(&out.path().join("summary.json"), b"new").unwrap();
        out.commit().unwrap();
        assert_eq!(names(&root), ["summary.json"]);

        fs::write(root.join("notes.txt"), "mine").unwrap();
        let e = OutDir::prepare(&root, false).unwrap_err().to_string();
        assert!(e.contains("`notes.txt`") && e.contains("--force"), "{e}");
        let out = OutDir::prepare(&root, true).unwrap();
        write_atomic(&out.path().join("runs.csv"), b"new").unwrap();
        out.commit().unwrap();
        assert_eq!(names(&root), ["notes.txt", "runs.csv"]);
        fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn a_scenario_twip_did_not_write_is_never_replaced() {
        let root = scratch("scenario");
        fs::write(root.join("scenario.toml"), "[plant]\nbody_mass = 0.7\n").unwrap();
        for force in [false, true] {
            let e = OutDir::prepare(&root, force).unwrap_err().to_string();
            assert!(e.contains("scenario.toml") && e.contains("did not write"), "{e}");
        }
        fs::write(root.join("scenario.toml"), format!("{SCENARIO_COPY}, from x.toml.\n")).unwrap();
        OutDir::prepare(&root, false).unwrap();
        fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn a_folder_in_the_way_of_a_file_is_refused_even_with_force() {
        let root = scratch("conflict");
        fs::create_dir(root.join("summary.json")).unwrap();
        let e = OutDir::prepare(&root, true).unwrap_err().to_string();
        assert!(e.contains("summary.json") && e.contains("is a folder"), "{e}");
        assert_eq!(names(&root), ["summary.json"]);
        fs::remove_dir_all(&root).unwrap();
    }
}
