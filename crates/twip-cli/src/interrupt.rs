//! Ctrl-C (SIGINT) and SIGTERM: remove what is unfinished, end the progress line, say
//! "interrupted" and exit 130 (143 for SIGTERM).
//!
//! Whatever a command is writing registers its cleanup here for as long as it is unfinished (an
//! output folder's staging area, a temporary file, folders created for it). A signal runs every
//! registered cleanup on the signal thread and exits; a commit (moving a finished set into place)
//! holds the registry, so that a signal waits for it instead of tearing a set in half.

use indicatif::ProgressBar;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

/// What to remove if the process is interrupted.
#[derive(Debug, Default, Clone)]
pub struct Cleanup {
    /// Folders to remove with everything in them (a staging area).
    pub trees: Vec<PathBuf>,
    /// Files to remove (temporaries).
    pub files: Vec<PathBuf>,
    /// Folders created for the output, innermost first: removed if empty.
    pub empty_dirs: Vec<PathBuf>,
}

impl Cleanup {
    /// Removes everything it names (errors ignored: this runs on the way out).
    pub fn run(&self) {
        for f in &self.files {
            let _ = std::fs::remove_file(f);
        }
        for t in &self.trees {
            // A worker may be creating a file in the tree while it is removed: try again.
            for _ in 0..5 {
                match std::fs::remove_dir_all(t) {
                    Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                        std::thread::sleep(std::time::Duration::from_millis(20));
                    }
                    _ => break,
                }
            }
        }
        for d in &self.empty_dirs {
            let _ = std::fs::remove_dir(d);
        }
    }
}

static PENDING: Mutex<BTreeMap<u64, Cleanup>> = Mutex::new(BTreeMap::new());
static NEXT: AtomicU64 = AtomicU64::new(0);
static PROGRESS: Mutex<Option<(ProgressBar, String)>> = Mutex::new(None);

fn pending() -> MutexGuard<'static, BTreeMap<u64, Cleanup>> {
    PENDING.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// A registered cleanup; dropping it unregisters (without running it).
#[derive(Debug)]
pub struct Registered(u64);

impl Registered {
    /// Its key in the registry (to remove it while holding [`hold`]).
    #[must_use]
    pub fn id(&self) -> u64 {
        self.0
    }
}

impl Drop for Registered {
    fn drop(&mut self) {
        pending().remove(&self.0);
    }
}

/// Registers `c` to run if a signal arrives before the returned handle is dropped.
pub fn register(c: Cleanup) -> Registered {
    let id = NEXT.fetch_add(1, Ordering::Relaxed);
    pending().insert(id, c);
    Registered(id)
}

/// Holds off the signal handler (it waits) while the guard lives: for moving a finished set of
/// files into place. Do not register or drop a [`Registered`] while holding it.
pub fn hold() -> MutexGuard<'static, BTreeMap<u64, Cleanup>> {
    pending()
}

/// Makes `pb` (counting `unit`) the progress line to end on a signal (`None`: there is none).
pub fn set_progress(pb: Option<(ProgressBar, String)>) {
    *PROGRESS.lock().unwrap_or_else(std::sync::PoisonError::into_inner) = pb;
}

/// Installs the handler for SIGINT and SIGTERM (on a thread of its own).
pub fn install() {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
        return; // without a handler a signal ends the process the default way
    };
    std::thread::spawn(move || {
        if let Some(sig) = signals.forever().next() {
            on_signal(sig);
        }
    });
}

fn on_signal(sig: i32) -> ! {
    let pending = pending();
    let progress = PROGRESS.lock().unwrap_or_else(std::sync::PoisonError::into_inner).take();
    let mut detail = String::new();
    if let Some((pb, unit)) = progress {
        if let Some(len) = pb.length() {
            detail = format!(" after {} of {len} {unit}", pb.position());
        }
        pb.finish_and_clear();
    }
    let unfinished = !pending.is_empty();
    for c in pending.values() {
        c.run();
    }
    let what = if unfinished { "; the unfinished output was removed" } else { "" };
    let mut err = std::io::stderr().lock();
    // On a terminal, a new line first: the `^C` it echoed is left at the end of the current one.
    let newline = if std::io::IsTerminal::is_terminal(&err) { "\n" } else { "" };
    let _ = writeln!(err, "{newline}interrupted{detail}{what}");
    let _ = err.flush();
    std::process::exit(if sig == signal_hook::consts::SIGTERM { 143 } else { 130 });
}
