//! Running `rustc` (and, once, `cargo`) as a bounded child process.
//!
//! Every run gets a cleared environment (so no secret can reach `env!` or a build script), its own
//! process group (so a timeout kills everything it started), and CPU, address-space, file-size
//! and core-dump limits. Output is captured and cut to a size cap.

use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use wait_timeout::ChildExt;

/// Resource limits of one child process.
#[derive(Clone, Copy, Debug)]
pub struct ProcessLimits {
    pub timeout: Duration,
    pub memory_bytes: u64,
    pub file_bytes: u64,
    pub output_bytes: usize,
}

/// How a bounded child process ended.
#[derive(Debug)]
pub struct ProcessResult {
    /// `Some(code)` when it exited by itself.
    pub exit_code: Option<i32>,
    /// It was killed for running past the timeout.
    pub timed_out: bool,
    /// The signal that ended it, if any (e.g. SIGXFSZ past the file-size limit).
    pub signal: Option<i32>,
    pub stdout: String,
    pub stderr: String,
    pub elapsed: Duration,
}

impl ProcessResult {
    pub fn success(&self) -> bool {
        self.exit_code == Some(0)
    }
}

/// Runs `command` in `dir` with `limits`. `keep_env` names the only variables passed through.
pub fn run_bounded(
    mut command: Command,
    dir: &Path,
    keep_env: &[(&str, String)],
    limits: ProcessLimits,
) -> std::io::Result<ProcessResult> {
    command
        .current_dir(dir)
        .env_clear()
        .envs(keep_env.iter().map(|(k, v)| (*k, v.as_str())))
        .env("TMPDIR", dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let cpu_seconds = limits.timeout.as_secs() + 2;
    let (memory, file) = (limits.memory_bytes, limits.file_bytes);
    // SAFETY: the closure runs in the forked child before exec and only makes async-signal-safe
    // system calls (setsid, setpriority, sched_setscheduler, setrlimit) on values computed
    // before the fork.
    unsafe {
        use std::os::unix::process::CommandExt;
        command.pre_exec(move || {
            if libc::setsid() < 0 {
                return Err(std::io::Error::last_os_error());
            }
            // Below the server's own threads, so a compile never slows a session's step.
            crate::guest::priority::demote_this_thread();
            set_limit(libc::RLIMIT_CPU, cpu_seconds)?;
            set_limit(libc::RLIMIT_AS, memory)?;
            set_limit(libc::RLIMIT_FSIZE, file)?;
            set_limit(libc::RLIMIT_CORE, 0)?;
            Ok(())
        });
    }
    let start = Instant::now();
    let mut child = command.spawn()?;
    let pid = child.id() as i32;
    // Drain both pipes on threads so a chatty child cannot block on a full pipe.
    let cap = limits.output_bytes;
    let out = child.stdout.take().map(|s| drain(s, cap));
    let err = child.stderr.take().map(|s| drain(s, cap));
    let status = match child.wait_timeout(limits.timeout)? {
        Some(status) => Some(status),
        None => {
            // SAFETY: killpg on the group this child leads; it cannot reach other processes.
            unsafe {
                libc::killpg(pid, libc::SIGKILL);
            }
            child.wait()?;
            None
        }
    };
    let stdout = out.map(join).unwrap_or_default();
    let stderr = err.map(join).unwrap_or_default();
    use std::os::unix::process::ExitStatusExt;
    Ok(ProcessResult {
        exit_code: status.and_then(|s| s.code()),
        timed_out: status.is_none(),
        signal: status.and_then(|s| s.signal()),
        stdout,
        stderr,
        elapsed: start.elapsed(),
    })
}

fn set_limit(resource: libc::__rlimit_resource_t, value: u64) -> std::io::Result<()> {
    let limit = libc::rlimit {
        rlim_cur: value,
        rlim_max: value,
    };
    // SAFETY: setrlimit reads the struct we pass.
    if unsafe { libc::setrlimit(resource, &limit) } < 0 {
        return Err(std::io::Error::last_os_error());
    }
    Ok(())
}

fn drain(mut stream: impl Read + Send + 'static, cap: usize) -> std::thread::JoinHandle<String> {
    std::thread::spawn(move || {
        let mut kept = Vec::new();
        let mut buf = [0u8; 8192];
        let mut dropped = 0usize;
        while let Ok(n) = stream.read(&mut buf) {
            if n == 0 {
                break;
            }
            let room = cap.saturating_sub(kept.len());
            kept.extend_from_slice(&buf[..n.min(room)]);
            dropped += n.saturating_sub(room);
        }
        let mut text = String::from_utf8_lossy(&kept).into_owned();
        if dropped > 0 {
            text.push_str(&format!("\n[... {dropped} more bytes cut]\n"));
        }
        text
    })
}

fn join(handle: std::thread::JoinHandle<String>) -> String {
    handle.join().unwrap_or_default()
}
