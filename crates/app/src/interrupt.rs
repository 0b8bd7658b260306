//! Ctrl-C, SIGTERM and SIGHUP: a run that is sliding finishes its step, writes a checkpoint
//! and stops, saying how to resume ([`crate::checkpoint`]); in a phase that keeps no
//! checkpoint (mesh, indentation, the steady-state solve), or at a second signal, the process
//! exits at once with code 130. A sweep starts no new scene once interrupted.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);
/// Runs of this process that are sliding, and so can stop at their next step boundary.
static SLIDING: AtomicUsize = AtomicUsize::new(0);

/// The exit code of an interrupted process (128 + SIGINT).
pub const EXIT_CODE: u8 = 130;

/// Installs the handler (once, from `main`; a library user that installs none just never
/// sees a request).
pub fn install() {
    let installed = ctrlc::set_handler(|| {
        if REQUESTED.swap(true, Ordering::SeqCst) || SLIDING.load(Ordering::SeqCst) == 0 {
            eprintln!("interrupted: stopping now (nothing to checkpoint)");
            std::process::exit(i32::from(EXIT_CODE));
        }
        eprintln!("interrupted: finishing the current sliding step and writing a checkpoint (interrupt again to stop at once)");
    });
    if let Err(e) = installed {
        tracing::warn!("no interrupt handler ({e}): Ctrl-C will stop runs without a checkpoint");
    }
}

/// Whether an interrupt was requested.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}

/// Asks runs to stop at their next step boundary, as a signal would (tests).
pub fn request() {
    REQUESTED.store(true, Ordering::SeqCst);
}

/// Marks a run as sliding while the guard lives.
pub struct Sliding;

impl Sliding {
    /// Counts this run as sliding.
    pub fn begin() -> Self {
        SLIDING.fetch_add(1, Ordering::SeqCst);
        Self
    }
}

impl Drop for Sliding {
    fn drop(&mut self) {
        SLIDING.fetch_sub(1, Ordering::SeqCst);
    }
}
