//! The service's one typed configuration: where things live and the limits on untrusted work.
//!
//! Every field has a default that works with no configuration on a fresh checkout; the command
//! line and environment variables override them (see `cli`). Nothing here is secret.

use crate::app::jobs::Caps;
use crate::domain::registry::Registry;
use crate::guest::setup::{GuestSetup, SandboxLimits};
use crate::store::{Store, StoreError};
use std::path::{Path, PathBuf};

/// What the live sessions kept in memory may hold, by default: 256 MiB.
pub const DEFAULT_SESSION_CACHE_BYTES: usize = 256 << 20;

/// Where the service keeps and finds its files, and its limits.
#[derive(Clone, Debug)]
pub struct Config {
    /// The data folder: SQLite database and caches (default `./data`).
    pub data_dir: PathBuf,
    /// A PostgreSQL database (`postgres://user:password@host:port/name`) to keep everything in
    /// instead of the data folder's SQLite file, for several processes on several machines
    /// (`--database`, `POMDP_CODER_DATABASE_URL`); the caches stay in the data folder.
    pub database_url: Option<String>,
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
    /// Open sessions, learning runs and experiments going per user; more answers 429.
    pub caps: Caps,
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
            caps: Caps::default(),
            rate_per_second: 2000,
            rate_burst: 4000,
            session_cache_bytes: DEFAULT_SESSION_CACHE_BYTES,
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
        let database_url = std::env::var("POMDP_CODER_DATABASE_URL")
            .ok()
            .filter(|url| !url.is_empty());
        Config {
            guest_target_dir,
            data_dir,
            database_url,
            project_dir: default_project_dir(),
            limits: SandboxLimits::default(),
            service: ServiceLimits::default(),
        }
    }

    /// Opens the store this configuration names: the PostgreSQL database when one is set,
    /// else the data folder's SQLite file (created with the folder when missing).
    pub async fn open_store(&self) -> Result<Store, StoreError> {
        match &self.database_url {
            Some(url) => Store::open_postgres(url).await,
            None => Store::open(&self.data_dir).await,
        }
    }

    /// Whether the store exists already (a PostgreSQL database is assumed to; a data folder's
    /// SQLite file is made by the first command that writes).
    pub fn store_exists(&self) -> bool {
        self.database_url.is_some() || self.data_dir.join(crate::store::DATABASE_FILE).is_file()
    }

    pub fn domains_dir(&self) -> PathBuf {
        self.project_dir.join("domains")
    }

    pub fn cache_dir(&self) -> PathBuf {
        self.data_dir.join("cache")
    }

    /// The registry of this data folder: the project's built-in domains and the users' own
    /// under `DATA/domains/`.
    pub fn registry(&self) -> Registry {
        Registry::new(self.domains_dir(), self.data_dir.join("domains"))
    }

    /// What the guest side is built with: the project's sources, the caches, the limits.
    pub fn guest(&self) -> GuestSetup {
        GuestSetup {
            project_dir: self.project_dir.clone(),
            guest_target_dir: self.guest_target_dir.clone(),
            cache_dir: self.cache_dir(),
            limits: self.limits.clone(),
        }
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
