//! The service's one typed configuration: where things live and the limits on untrusted work.
//!
//! Every field has a default that works with no configuration on a fresh checkout; the command
//! line and environment variables override them (see `cli`). The one secret, the metrics token,
//! is a [`Secret`], which never prints.

use crate::app::jobs::Caps;
use crate::domain::registry::Registry;
use crate::guest::setup::{GuestSetup, SandboxLimits};
use crate::store::{Store, StoreError};
use std::path::{Path, PathBuf};
use std::time::Duration;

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
    /// Requests per user and route class; more answers 429 with `Retry-After`.
    pub rates: Rates,
    /// Bytes the live sessions kept in memory may hold (an estimate); past it the least
    /// recently used are dropped and restored from the store on their next request.
    pub session_cache_bytes: usize,
    /// Wall-clock time one request's sandbox work may take (waiting for a worker included);
    /// past it the request answers 422 `budget_exceeded` and stores nothing.
    pub request_budget: Duration,
    /// Wall-clock time any request that is not an event stream may take, its body read
    /// included (a backstop behind the budget; a slow client is cut off at it).
    pub request_timeout: Duration,
    /// The same for registering a domain, which builds its library with rustc once.
    pub registration_timeout: Duration,
    /// Time a client has to send a request's headers.
    pub header_read_timeout: Duration,
    /// Connections served at once; more wait in the listener's backlog.
    pub max_connections: usize,
    /// Event streams one user may hold open at once; more answer 429.
    pub max_streams_per_user: usize,
    /// When set, `/metrics` answers only `Authorization: Bearer <this token>`.
    pub metrics_token: Option<Secret>,
}

impl Default for ServiceLimits {
    fn default() -> ServiceLimits {
        ServiceLimits {
            max_body_bytes: 16 << 20,
            caps: Caps::default(),
            rates: Rates::default(),
            session_cache_bytes: DEFAULT_SESSION_CACHE_BYTES,
            request_budget: Duration::from_secs(60),
            request_timeout: Duration::from_secs(120),
            registration_timeout: Duration::from_secs(300),
            header_read_timeout: Duration::from_secs(10),
            max_connections: 1024,
            max_streams_per_user: 16,
            metrics_token: None,
        }
    }
}

/// A sustained rate of requests per second and the burst allowed above it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rate {
    pub per_second: u32,
    pub burst: u32,
}

impl Rate {
    pub const fn new(per_second: u32, burst: u32) -> Rate {
        Rate { per_second, burst }
    }
}

impl std::fmt::Display for Rate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.per_second, self.burst)
    }
}

impl std::str::FromStr for Rate {
    type Err = String;

    /// `N` (bursts of 2N) or `N/BURST`, both positive.
    fn from_str(text: &str) -> Result<Rate, String> {
        let number = |t: &str| {
            t.trim()
                .parse::<u32>()
                .ok()
                .filter(|n| *n > 0)
                .ok_or_else(|| format!("`{text}` is not a rate: write N or N/BURST, both positive"))
        };
        match text.split_once('/') {
            Some((rate, burst)) => Ok(Rate::new(number(rate)?, number(burst)?)),
            None => {
                let rate = number(text)?;
                Ok(Rate::new(rate, rate.saturating_mul(2)))
            }
        }
    }
}

/// The request rates of each route class, per user: one user's requests of a class never use
/// up another user's, nor the same user's of another class.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rates {
    /// `GET`s (reading what is stored; event streams have their own cap).
    pub read: Rate,
    /// Creating, stepping and planning sessions, and the stateless simulation's steps.
    pub sessions: Rate,
    /// Requests that run untrusted code at once: submitting a program, its distribution, the
    /// evidence, registering a domain, recording a dataset.
    pub sandbox: Rate,
    /// Every other write (creating runs and experiments, cancelling, deleting).
    pub write: Rate,
}

impl Default for Rates {
    fn default() -> Rates {
        Rates {
            read: Rate::new(500, 1000),
            sessions: Rate::new(5000, 10000),
            sandbox: Rate::new(20, 40),
            write: Rate::new(100, 200),
        }
    }
}

/// A secret from the configuration: never printed, not even by `Debug`.
#[derive(Clone, PartialEq, Eq)]
pub struct Secret(pub String);

impl std::fmt::Debug for Secret {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Secret(<hidden>)")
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
