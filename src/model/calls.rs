//! A count of model calls made on the current thread: every bridge solve (blocked,
//! shorted, steady motion), every closed-loop integration, every conversion or validation
//! of a design. The window's draw functions must make none (a test counts them on the UI
//! thread over frames of an unchanged design); the workers' calls count on their own
//! threads.

use std::cell::Cell;

thread_local! {
    static CALLS: Cell<u64> = const { Cell::new(0) };
}

/// Counts one model call on this thread.
pub(crate) fn count() {
    CALLS.with(|c| c.set(c.get().wrapping_add(1)));
}

/// Model calls made on this thread so far.
#[must_use]
pub fn on_this_thread() -> u64 {
    CALLS.with(Cell::get)
}
