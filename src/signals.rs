//! SIGINT and SIGTERM during a run: the first asks the run to stop after the frame it is in
//! (which is written, with a checkpoint to resume from); a second stops the process at once,
//! leaving the output of the frames finished before it and the last checkpoint.

use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};

static STOP: AtomicBool = AtomicBool::new(false);
static INSTALLED: OnceLock<bool> = OnceLock::new();

/// Installs the handler (once per process); false when another handler owns the signals, in
/// which case a signal ends the run as it would without sphrs's handler.
pub fn install() -> bool {
    *INSTALLED.get_or_init(|| {
        ctrlc::set_handler(|| {
            if STOP.swap(true, Ordering::SeqCst) {
                eprintln!("\nsecond interrupt: stopping now (frames and the last checkpoint stay valid)");
                std::process::exit(crate::failure::Failure::INTERRUPTED.into());
            }
            eprintln!("\ninterrupt: finishing the current frame, then writing a checkpoint (again to stop now)");
        })
        .is_ok()
    })
}

/// Whether a stop was asked for.
pub fn stop_requested() -> bool {
    STOP.load(Ordering::SeqCst)
}
