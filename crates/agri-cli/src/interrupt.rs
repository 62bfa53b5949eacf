//! Ctrl-C and termination signals (SIGINT, SIGTERM, SIGHUP): the run stops at once with exit
//! code [`EXIT_INTERRUPTED`], and the temporary files of outputs still being written are removed
//! first. Outputs are written to a temporary file and renamed into place
//! ([`crate::common::write_atomic`]), so an interrupted run leaves every output either whole or
//! as it was before, and no stray temporary file beside it.
//!
//! One lock orders the two: `write_atomic` creates and registers its temporary file under the
//! lock, and renames it and unregisters it under the lock; the handler takes the lock, removes
//! what is registered and exits without letting it go. So a temporary file is either renamed
//! into place whole or removed, never both, and none is created unregistered.

use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard};

/// Exit code of an interrupted run (128 + SIGINT, as shells report Ctrl-C; SIGTERM and SIGHUP
/// exit with it too).
pub const EXIT_INTERRUPTED: i32 = 130;

/// Temporary files being written now.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// The registry of temporary files, locked (a poisoned lock still holds the list).
pub fn lock() -> MutexGuard<'static, Vec<PathBuf>> {
    PENDING.lock().unwrap_or_else(|e| e.into_inner())
}

/// Installs the handler. Without it (if another handler is already installed) a signal ends the
/// process as usual: outputs are still whole or absent, but a temporary file may be left.
pub fn install() {
    let _ = ctrlc::set_handler(|| {
        let pending = lock();
        for f in pending.iter() {
            let _ = std::fs::remove_file(f);
        }
        eprintln!("agri-cli: interrupted");
        // Exits holding the lock: no writer renames or creates a file after this point.
        std::process::exit(EXIT_INTERRUPTED);
    });
}
