//! Long computations run without the GIL and stay interruptible.
//!
//! [`detached`] runs the work on a scoped worker thread while the calling thread, with the
//! GIL released, wakes every [`POLL`] to re-attach briefly and ask Python whether a signal
//! arrived (`PyErr_CheckSignals`, which only the main thread can answer; elsewhere it is a
//! no-op and the work simply runs to the end). On Ctrl-C the shared [`Cancel`] flag is
//! raised: a sweep checks it before each point and skips the rest, a single solve (tens of
//! milliseconds to a second) finishes first. Then the `KeyboardInterrupt` is raised in
//! Python and the partial result is dropped.

use std::panic::AssertUnwindSafe;
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

use pyo3::prelude::*;

/// How often the waiting thread checks for signals.
const POLL: Duration = Duration::from_millis(50);

/// Raised when the user interrupts; sweeps check it before every point.
pub use smartdust::sweep::Cancel;

/// Runs `work` without the GIL; `Err` is the pending Python exception (`KeyboardInterrupt`,
/// or whatever a signal handler raised) when a signal interrupted it.
pub fn detached<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce(&Cancel) -> T + Send,
{
    let cancel = Cancel::default();
    let (out, signal) = py.detach(|| {
        std::thread::scope(|s| {
            let (tx, rx) = mpsc::channel();
            let cancel = &cancel;
            s.spawn(move || {
                let r = std::panic::catch_unwind(AssertUnwindSafe(|| work(cancel)));
                // The receiver waits until this arrives; it cannot be gone.
                let _ = tx.send(r);
            });
            let mut signal: Option<PyErr> = None;
            loop {
                match rx.recv_timeout(POLL) {
                    Ok(r) => break (r, signal),
                    Err(RecvTimeoutError::Timeout) => {
                        if signal.is_none() {
                            if let Err(e) = Python::attach(|py| py.check_signals()) {
                                cancel.set();
                                signal = Some(e);
                            }
                        }
                    }
                    // The worker sends before it ends, so this is only reached if the
                    // send itself failed; the scope re-raises any panic.
                    Err(RecvTimeoutError::Disconnected) => {
                        break (
                            Err(Box::new("smartdust worker ended without a result")
                                as Box<dyn std::any::Any + Send>),
                            signal,
                        )
                    }
                }
            }
        })
    });
    match (out, signal) {
        (_, Some(e)) => Err(e),
        (Ok(v), None) => Ok(v),
        (Err(panic), None) => std::panic::resume_unwind(panic),
    }
}
