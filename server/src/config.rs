//! The service's one typed configuration: where things live and the limits on untrusted work.
//!
//! Every field has a default that works with no configuration on a fresh checkout; the command
//! line and environment variables override them (see `cli`). Nothing here is secret.

use std::path::{Path, PathBuf};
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
        }
    }
}

/// Where the service keeps and finds its files, and its limits.
#[derive(Clone, Debug)]
pub struct Config {
    /// The data folder: SQLite database and caches (default `./data`).
    pub data_dir: PathBuf,
    /// The project folder holding `guest-sdk/`, `domains/` and `prompts/`.
    pub project_dir: PathBuf,
    /// Where cargo builds the guest SDK for wasm (default: in the data folder's cache;
    /// `POMDP_CODER_GUEST_TARGET` overrides it, e.g. to share one build between data folders).
    pub guest_target_dir: PathBuf,
    pub limits: SandboxLimits,
    pub service: ServiceLimits,
}

/// What the HTTP service allows each request and each user.
#[derive(Clone, Debug)]
pub struct ServiceLimits {
    /// Largest request body (bytes); larger answers 413.
    pub max_body_bytes: usize,
    /// Open sessions per user; more answers 429.
    pub max_sessions_per_user: usize,
    /// Learning runs queued or running per user; more answers 429.
    pub max_runs_per_user: usize,
    /// Experiments queued or running per user; more answers 429.
    pub max_experiments_per_user: usize,
    /// Requests per second per user, sustained; more answers 429.
    pub rate_per_second: u32,
    /// Requests per user allowed in a burst above the sustained rate.
    pub rate_burst: u32,
    /// Bytes the live sessions kept in memory may hold (an estimate); past it the least
    /// recently used are dropped and restored from the store on their next request.
    pub session_cache_bytes: usize,
}

impl Default for ServiceLimits {
    fn default() -> ServiceLimits {
        ServiceLimits {
            max_body_bytes: 16 << 20,
            max_sessions_per_user: 200,
            max_runs_per_user: 2,
            max_experiments_per_user: 2,
            rate_per_second: 2000,
            rate_burst: 4000,
            session_cache_bytes: crate::sessions::DEFAULT_CACHE_BYTES,
        }
    }
}

impl Config {
    /// The defaults for a data folder: the project folder is the one this binary was built from
    /// (overridable with `POMDP_CODER_HOME`, as the container image does).
    pub fn new(data_dir: impl Into<PathBuf>) -> Config {
        // Absolute, because rustc and cargo run in other folders and are given paths inside it.
        let data_dir = data_dir.into();
        let data_dir = std::path::absolute(&data_dir).unwrap_or(data_dir);
        let guest_target_dir = std::env::var_os("POMDP_CODER_GUEST_TARGET")
            .map(PathBuf::from)
            .unwrap_or_else(|| data_dir.join("cache").join("guest-target"));
        Config {
            guest_target_dir,
            data_dir,
            project_dir: default_project_dir(),
            limits: SandboxLimits::default(),
            service: ServiceLimits::default(),
        }
    }

    pub fn domains_dir(&self) -> PathBuf {
        self.project_dir.join("domains")
    }

    pub fn cache_dir(&self) -> PathBuf {
        self.data_dir.join("cache")
    }
}

fn default_project_dir() -> PathBuf {
    if let Some(home) = std::env::var_os("POMDP_CODER_HOME") {
        return PathBuf::from(home);
    }
    let built_from = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    if built_from.join("guest-sdk").is_dir() {
        return built_from.canonicalize().unwrap_or(built_from);
    }
    PathBuf::from(".")
}
