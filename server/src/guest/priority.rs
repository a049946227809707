//! The scheduling classes of the server's own threads: handling requests (the async runtime,
//! the store) and short sandbox work in the normal class, long sandbox work and compiles (rustc
//! and Cranelift) in the idle class (`SCHED_IDLE`), which runs only on a core that nothing else
//! wants and is preempted at once when a normal thread wakes. A user's long work that keeps
//! both cores busy therefore never delays another user's request being read, routed, stepped
//! or answered, and compiles give way the same.
//!
//! On Linux both calls name the calling thread only (and what it starts, which inherits them).
//! A thread is only ever demoted, never raised again (that needs a privilege the server does
//! not have), so only threads that are the work's own are demoted: a sandbox unit's and each
//! compile's.

/// A demoted thread's niceness as well as its class, for a kernel without `SCHED_IDLE`.
const DEMOTED_NICENESS: libc::c_int = 19;

/// Moves the calling thread to the idle class, at niceness 19.
pub fn demote_this_thread() {
    let param = libc::sched_param { sched_priority: 0 };
    // SAFETY: setpriority and sched_setscheduler read their arguments and have no other
    // memory effects; a failure leaves the thread as it was.
    unsafe {
        libc::setpriority(libc::PRIO_PROCESS, 0, DEMOTED_NICENESS);
        libc::sched_setscheduler(0, libc::SCHED_IDLE, &param);
    }
}
