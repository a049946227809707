//! The program builder: model source to a loaded sandbox program (`sandbox::Program`), through
//! the artifact cache. (Not the `/v1/programs` resource, which is `http/programs.rs` over the
//! stored submissions of `store/programs.rs`; it builds through this.)
//!
//! `source + kinds` is validated and compiled by `compile`, loaded by `sandbox`, and its compiled
//! module serialized into `data/cache/artifacts/<key>.cwasm`, where the key hashes the source,
//! the kinds, the SDK, the domain API, the toolchain and the engine. Build failures are cached as
//! `<key>.failure.json` so that a repeated bad candidate costs nothing. Only files written here
//! are ever deserialized, and they are written atomically (temporary file, then rename).

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, OnceLock};

use parking_lot::Mutex;
use std::time::{Duration, Instant};

use guest_sdk::{Export, ModelKind};
use prometheus_client::encoding::EncodeLabelSet;
use prometheus_client::metrics::counter::Counter;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::histogram::{exponential_buckets, Histogram};
use serde::Serialize;

use crate::guest::compile::{BuildFailure, CompileError, Compiler};
use crate::guest::pool::SandboxPool;
use crate::guest::sandbox::{Program, RunFailure, Sandbox};
use crate::guest::setup::{DomainApi, GuestSetup};

pub use crate::guest::outcome::Outcome;

/// Why a program could not be built: a build failure, or a module the sandbox refused.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum ProgramFailure {
    Build(BuildFailure),
    Load(RunFailure),
}

impl ProgramFailure {
    pub fn outcome(&self) -> Outcome {
        match self {
            ProgramFailure::Build(b) => b.outcome(),
            ProgramFailure::Load(r) => r.outcome(),
        }
    }

    pub fn diagnostics(&self) -> String {
        match self {
            ProgramFailure::Build(b) => b.diagnostics(),
            ProgramFailure::Load(r) => r.to_string(),
        }
    }
}

/// A built program and how it was obtained.
pub struct Built {
    pub program: Result<Arc<Program>, ProgramFailure>,
    /// Where it came from: `memory`, `disk` or `compiled`.
    pub source: &'static str,
    pub elapsed: Duration,
}

/// Most programs kept loaded in memory (the disk cache keeps the rest).
const MEMORY_CACHE: usize = 64;

/// The builds of this process, counted by outcome and timed (the telemetry edge serves them at
/// `/metrics`).
pub struct BuildMetrics {
    /// Program builds by outcome (cached builds included).
    pub builds: Family<OutcomeLabels, Counter>,
    /// Program build latency (cache hits included).
    pub seconds: Histogram,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct OutcomeLabels {
    pub outcome: String,
}

/// This process's build metrics.
pub fn build_metrics() -> &'static BuildMetrics {
    static METRICS: OnceLock<BuildMetrics> = OnceLock::new();
    METRICS.get_or_init(|| BuildMetrics {
        builds: Family::default(),
        // 100 µs to about 3 minutes.
        seconds: Histogram::new(exponential_buckets(1e-4, 2.0, 21)),
    })
}

/// The compiler, the sandbox and the artifact cache: what every command and route builds a
/// program with.
pub struct ProgramBuilder {
    pub compiler: Compiler,
    pub sandbox: Arc<Sandbox>,
    /// The pool every guest call for a request or a job runs on.
    pub pool: SandboxPool,
    artifacts: PathBuf,
    loaded: Mutex<HashMap<String, Arc<Program>>>,
}

impl ProgramBuilder {
    pub fn new(setup: &GuestSetup) -> anyhow::Result<ProgramBuilder> {
        let artifacts = setup.cache_dir.join("artifacts");
        std::fs::create_dir_all(&artifacts)?;
        Ok(ProgramBuilder {
            compiler: Compiler::new(setup),
            sandbox: Arc::new(Sandbox::new(&setup.limits)?),
            pool: SandboxPool::new(setup.limits.sandbox_workers, setup.limits.sandbox_slice),
            artifacts,
            loaded: Mutex::new(HashMap::new()),
        })
    }

    /// The cache key of `source` compiled for `exports` in `domain`.
    pub async fn key(
        &self,
        domain: &DomainApi,
        source: &str,
        exports: &[Export],
    ) -> Result<String, CompileError> {
        let fingerprint = self.compiler.fingerprint(domain).await?;
        let kinds: Vec<&str> = exports.iter().map(|k| k.name()).collect();
        Ok(crate::guest::compile::libs::hash_strings(&[
            source,
            &kinds.join(","),
            &fingerprint,
            &self.sandbox.fingerprint(),
        ]))
    }

    /// Builds `source` for `kinds`, from the cache when it can.
    pub async fn build(
        &self,
        domain: &DomainApi,
        source: &str,
        kinds: &[ModelKind],
    ) -> Result<Built, CompileError> {
        let exports: Vec<Export> = kinds.iter().map(|&k| Export::Model(k)).collect();
        self.build_exports(domain, source, &exports).await
    }

    /// Builds a domain's demonstrator (`expert.rs`, exporting `expert_func`), as any program.
    pub async fn build_expert(
        &self,
        domain: &DomainApi,
        source: &str,
    ) -> Result<Built, CompileError> {
        self.build_exports(domain, source, &[Export::Expert]).await
    }

    /// Builds `source` exporting `exports`, from the cache when it can.
    pub async fn build_exports(
        &self,
        domain: &DomainApi,
        source: &str,
        exports: &[Export],
    ) -> Result<Built, CompileError> {
        let result = self.build_uncounted(domain, source, exports).await;
        let outcome = match &result {
            Ok(Built {
                program: Ok(_),
                source,
                ..
            }) => format!("ok_{source}"),
            Ok(Built {
                program: Err(f), ..
            }) => f.outcome().to_string(),
            Err(_) => "service_error".to_string(),
        };
        let metrics = build_metrics();
        metrics
            .builds
            .get_or_create(&OutcomeLabels { outcome })
            .inc();
        if let Ok(built) = &result {
            metrics.seconds.observe(built.elapsed.as_secs_f64());
        }
        result
    }

    async fn build_uncounted(
        &self,
        domain: &DomainApi,
        source: &str,
        exports: &[Export],
    ) -> Result<Built, CompileError> {
        let start = Instant::now();
        let key = self.key(domain, source, exports).await?;
        if let Some(program) = self.loaded.lock().get(&key) {
            return Ok(Built {
                program: Ok(program.clone()),
                source: "memory",
                elapsed: start.elapsed(),
            });
        }
        let (module_path, failure_path) = (
            self.artifacts.join(format!("{key}.cwasm")),
            self.artifacts.join(format!("{key}.failure.json")),
        );
        let (sandbox, path) = (self.sandbox.clone(), module_path.clone());
        let cached = tokio::task::spawn_blocking(move || {
            let bytes = std::fs::read(&path).ok()?;
            // SAFETY: only this module writes `.cwasm` files, from `Program::serialize`.
            unsafe { sandbox.deserialize(&bytes) }.ok()
        })
        .await
        .ok()
        .flatten();
        if let Some(program) = cached {
            return Ok(self.keep(key, program, "disk", start));
        }
        if let Ok(text) = std::fs::read_to_string(&failure_path) {
            if let Ok(failure) = serde_json::from_str::<CachedFailure>(&text) {
                return Ok(Built {
                    program: Err(failure.into()),
                    source: "disk",
                    elapsed: start.elapsed(),
                });
            }
        }
        let wasm = match self.compiler.compile(domain, source, exports).await? {
            Ok(wasm) => wasm,
            Err(failure) => {
                // Compile errors are deterministic; rejections are cheap and limits may be load.
                if matches!(failure, BuildFailure::CompileError { .. }) {
                    write_atomic(&failure_path, &CachedFailure::from(&failure).to_json());
                }
                return Ok(Built {
                    program: Err(ProgramFailure::Build(failure)),
                    source: "compiled",
                    elapsed: start.elapsed(),
                });
            }
        };
        // Cranelift's compile of the module is as heavy as rustc's: it takes a compile slot.
        let sandbox = self.sandbox.clone();
        let loaded = self
            .compiler
            .in_slot(move || {
                let program = sandbox.load(&wasm)?;
                let bytes = program.serialize().ok();
                Ok::<_, RunFailure>((program, bytes))
            })
            .await?;
        let program = match loaded {
            Ok((program, bytes)) => {
                if let Some(bytes) = bytes {
                    write_atomic(&module_path, &bytes);
                }
                program
            }
            Err(failure) => {
                return Ok(Built {
                    program: Err(ProgramFailure::Load(failure)),
                    source: "compiled",
                    elapsed: start.elapsed(),
                })
            }
        };
        Ok(self.keep(key, program, "compiled", start))
    }

    fn keep(&self, key: String, program: Program, source: &'static str, start: Instant) -> Built {
        let program = Arc::new(program);
        let mut loaded = self.loaded.lock();
        if loaded.len() >= MEMORY_CACHE {
            loaded.clear();
        }
        loaded.insert(key, program.clone());
        Built {
            program: Ok(program),
            source,
            elapsed: start.elapsed(),
        }
    }

    /// The domain's codec program: no model functions, only the JSON/wire conversions and the
    /// empty state. Every program carries these; this one has no candidate code in it.
    pub async fn codec(&self, domain: &DomainApi) -> Result<Arc<Program>, CompileError> {
        let built = self.build(domain, "", &[]).await?;
        built.program.map_err(|f| {
            CompileError::DomainApi(format!("the codec program failed: {}", f.diagnostics()))
        })
    }

    /// Drops every program kept in memory (the disk cache stays).
    pub fn forget_loaded(&self) {
        self.loaded.lock().clear();
    }
}

/// A build failure as cached on disk.
#[derive(serde::Serialize, serde::Deserialize)]
struct CachedFailure {
    diagnostics: String,
}

impl CachedFailure {
    fn to_json(&self) -> Vec<u8> {
        serde_json::to_vec(self).unwrap_or_default()
    }
}

impl From<&BuildFailure> for CachedFailure {
    fn from(f: &BuildFailure) -> Self {
        CachedFailure {
            diagnostics: f.diagnostics(),
        }
    }
}

impl From<CachedFailure> for ProgramFailure {
    fn from(c: CachedFailure) -> Self {
        ProgramFailure::Build(BuildFailure::CompileError {
            diagnostics: c.diagnostics,
        })
    }
}

fn write_atomic(path: &std::path::Path, bytes: &[u8]) {
    let tmp = crate::guest::setup::unique_temp_name(path);
    if std::fs::write(&tmp, bytes).is_ok() && std::fs::rename(&tmp, path).is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
}
