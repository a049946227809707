//! The scheduling priorities of the server's own threads, lowest work last: handling requests
//! (the async runtime, the store) at the default nice 0, the sandbox pool's guest calls at nice
//! 5, compiles (rustc and Cranelift) at nice 10. A user's sandbox work that keeps both cores
//! busy therefore never takes the CPU from another user's request being read, routed or
//! answered, and a compile gives way to both.
//!
//! On Linux `setpriority(PRIO_PROCESS, 0, …)` names the calling thread only. A thread is only
//! ever lowered, never raised again (that needs a privilege the server does not have), so only
//! threads that are the work's own are lowered: the sandbox pool's and each compile's.

/// A thread's niceness (higher runs later).
pub type Niceness = libc::c_int;

/// Guest calls on the sandbox pool's threads.
pub const SANDBOX: Niceness = 10;
/// Compiles: rustc's processes and the host thread that loads a module into wasmtime.
pub const COMPILE: Niceness = 19;

/// Moves the calling thread to `niceness`.
pub fn lower_this_thread(niceness: Niceness) {
    // SAFETY: setpriority has no memory effects; a failure leaves the priority as it was.
    unsafe {
        libc::setpriority(libc::PRIO_PROCESS, 0, niceness);
    }
}
