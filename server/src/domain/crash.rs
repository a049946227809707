//! Crash points, for the tests that kill the server in the middle of a multi-step change (a
//! domain's registration or deletion) and check that a restart finds either the old state or
//! the new one. Naming a point in `POMDP_CODER_CRASH_AT` makes the process send itself SIGKILL
//! when it gets there: no destructor, no shutdown handler, nothing flushed, as a power cut or
//! the kernel's OOM killer would. Unset (always, outside such tests), a point does nothing.

/// The variable that names the point to die at.
pub const CRASH_AT: &str = "POMDP_CODER_CRASH_AT";

/// Dies at once (SIGKILL) when `point` is the one `POMDP_CODER_CRASH_AT` names.
pub fn point(point: &str) {
    if std::env::var(CRASH_AT).is_ok_and(|at| at == point) {
        tracing::warn!(point, "dying here, as {CRASH_AT} asks");
        // SAFETY: kill(2) on this process's own id with a signal number; nothing is read or
        // written through a pointer.
        unsafe {
            libc::kill(libc::getpid(), libc::SIGKILL);
        }
    }
}
