//! What the guest side is set up with: where the project's guest sources are and where its
//! caches go ([`GuestSetup`]), the limits on untrusted work ([`SandboxLimits`]), and what it
//! knows of a domain ([`DomainApi`]: the source of its `api.rs`, nothing of `domain.toml`).
//! The edges fill these from their configuration; nothing here reads it.

use std::path::PathBuf;
use std::time::Duration;

/// Limits on compiling and running untrusted model programs.
#[derive(Clone, Debug)]
pub struct SandboxLimits {
    /// Largest accepted source, in bytes.
    pub max_source_bytes: usize,
    /// Compiles allowed to run at once (across all users, granted fairly between them).
    pub max_concurrent_compiles: usize,
    /// Wall-clock limit of one rustc run; the whole process group is killed past it.
    pub compile_timeout: Duration,
    /// Address-space limit of one rustc process.
    pub compile_memory_bytes: u64,
    /// Largest file rustc may write.
    pub compile_file_bytes: u64,
    /// Largest diagnostics text kept from a failed compile.
    pub max_diagnostics_bytes: usize,
    /// Linear-memory cap of one guest instance.
    pub guest_memory_bytes: usize,
    /// Wasm stack cap of one guest call.
    pub guest_stack_bytes: usize,
    /// Fuel (roughly, wasm instructions) of one model-function call.
    pub fuel_per_call: u64,
    /// Wall-clock limit of one model-function call (the epoch deadline).
    pub call_timeout: Duration,
    /// Most choice sequences explored when enumerating one condition exactly.
    pub enumeration_paths: usize,
    /// Workers of the one pool all sandbox work runs on (`guest::pool`): the cores by default.
    pub sandbox_workers: usize,
    /// How long a unit of sandbox work keeps its worker while others wait for one.
    pub sandbox_slice: Duration,
    /// Bytes of distinct outcomes one distribution, coverage check or belief may keep from a
    /// guest; past it the answer is an error that names this budget.
    pub outcome_bytes: usize,
}

impl Default for SandboxLimits {
    fn default() -> Self {
        SandboxLimits {
            max_source_bytes: 256 * 1024,
            max_concurrent_compiles: 2,
            compile_timeout: Duration::from_secs(30),
            compile_memory_bytes: 4 << 30,
            compile_file_bytes: 64 << 20,
            max_diagnostics_bytes: 16 * 1024,
            guest_memory_bytes: 64 << 20,
            guest_stack_bytes: 512 * 1024,
            fuel_per_call: 50_000_000,
            call_timeout: Duration::from_secs(2),
            enumeration_paths: 4096,
            sandbox_workers: crate::guest::pool::SandboxPool::default_workers(),
            sandbox_slice: crate::guest::pool::DEFAULT_SLICE,
            outcome_bytes: 64 << 20,
        }
    }
}

/// Where the guest side finds the project's sources and keeps its caches.
#[derive(Clone, Debug)]
pub struct GuestSetup {
    /// The project folder holding `guest-sdk/`.
    pub project_dir: PathBuf,
    /// Where cargo builds the guest SDK for wasm.
    pub guest_target_dir: PathBuf,
    /// The cache folder: built libraries, compile folders, `artifacts/`.
    pub cache_dir: PathBuf,
    pub limits: SandboxLimits,
}

impl GuestSetup {
    /// The checkout this binary was built from, with its caches under `dir` and the default
    /// limits: for unit tests.
    #[cfg(test)]
    pub fn for_tests(dir: &std::path::Path) -> GuestSetup {
        let project_dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        GuestSetup {
            guest_target_dir: std::env::var_os("POMDP_CODER_GUEST_TARGET")
                .map(PathBuf::from)
                .unwrap_or_else(|| dir.join("cache").join("guest-target")),
            cache_dir: dir.join("cache"),
            project_dir,
            limits: SandboxLimits::default(),
        }
    }
}

/// What the guest side needs of a domain: the source of its `api.rs` (its State, Action and
/// Observation types), which every program of the domain is compiled against. Its library is
/// built once and cached by the source's hash.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DomainApi {
    pub source: String,
}

/// A name beside `path` for a temporary file that no other writer uses, in this process or
/// another (the process, the thread and a counter), so concurrent writers of one file never
/// write into each other's temporary file before renaming it into place.
pub fn unique_temp_name(path: &std::path::Path) -> PathBuf {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let thread = format!("{:?}", std::thread::current().id());
    let thread: String = thread.chars().filter(char::is_ascii_digit).collect();
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(format!(".tmp-{}-{thread}-{n}", std::process::id()));
    path.with_file_name(name)
}
