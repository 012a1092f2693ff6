//! Long native work that Ctrl-C can stop: the work runs on a worker thread with a cancel
//! flag while the calling thread, without the GIL, wakes every [`SIGNAL_POLL`] to run
//! Python's signal handlers.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use pyo3::prelude::*;

/// How often the waiting Python thread looks for a signal (Ctrl-C) while the work runs.
const SIGNAL_POLL: std::time::Duration = std::time::Duration::from_millis(20);

/// Runs `work(cancel)` on a worker thread; on Ctrl-C the flag is set, the worker is waited
/// for (the work must stop soon once it sees the flag) and the `KeyboardInterrupt` raised.
///
/// # Errors
/// The `KeyboardInterrupt` (or another exception of a signal handler).
pub fn run_interruptible<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&Arc<AtomicBool>) -> T + Send,
) -> PyResult<T> {
    let cancel = Arc::new(AtomicBool::new(false));
    std::thread::scope(|scope| {
        let worker = scope.spawn(|| work(&cancel));
        while !worker.is_finished() {
            py.detach(|| std::thread::park_timeout(SIGNAL_POLL));
            if let Err(interrupt) = py.check_signals() {
                cancel.store(true, Ordering::Relaxed);
                let _ = worker.join();
                return Err(interrupt);
            }
        }
        match worker.join() {
            Ok(result) => Ok(result),
            Err(panic) => std::panic::resume_unwind(panic),
        }
    })
}
