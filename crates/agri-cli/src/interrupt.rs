//! Ctrl-C and termination signals (SIGINT, SIGTERM, SIGHUP): the run stops at once with exit
//! code [`EXIT_INTERRUPTED`], and the temporary files of outputs still being written are removed
//! first. Outputs are written to a temporary file and renamed into place
//! ([`crate::common::write_atomic`]), so an interrupted run leaves every output either whole or
//! as it was before, and no stray temporary file beside it.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Exit code of an interrupted run (128 + SIGINT, as shells report it).
pub const EXIT_INTERRUPTED: i32 = 130;

/// Temporary files being written now.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Installs the handler. Without it (if another handler is already installed) a signal ends the
/// process as usual: outputs are still whole or absent, but a temporary file may be left.
pub fn install() {
    let _ = ctrlc::set_handler(|| {
        // The lock is held until the exit, so no output is renamed into place meanwhile with
        // its temporary file already gone; a poisoned lock still holds the list.
        let pending = PENDING.lock().unwrap_or_else(|e| e.into_inner());
        for f in pending.iter() {
            let _ = std::fs::remove_file(f);
        }
        eprintln!("agri-cli: interrupted");
        std::process::exit(EXIT_INTERRUPTED);
    });
}

/// A temporary file registered for removal on a signal while this guard lives.
pub struct Pending(PathBuf);

impl Pending {
    /// Registers `path`.
    pub fn new(path: &Path) -> Pending {
        PENDING.lock().unwrap_or_else(|e| e.into_inner()).push(path.to_path_buf());
        Pending(path.to_path_buf())
    }
}

impl Drop for Pending {
    fn drop(&mut self) {
        let mut pending = PENDING.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(i) = pending.iter().position(|p| *p == self.0) {
            pending.swap_remove(i);
        }
    }
}
