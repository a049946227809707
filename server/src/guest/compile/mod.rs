//! Turning untrusted model source into a wasm module: validate, wrap, compile with `rustc`.
//!
//! - [`validate`]: the syn-based allow-list check that runs before any compile.
//! - [`libs`]: the prebuilt SDK and domain libraries, built once and cached.
//! - [`rustc`]: the bounded child process (cleared environment, limits, process-group kill).
//! - [`diagnostics`]: rustc's diagnostics, kept to the candidate's own lines for the LLM.
//!
//! A candidate that is rejected or fails to compile is data ([`BuildFailure`]), returned as an
//! outcome; [`CompileError`] means the service itself could not compile (a missing toolchain,
//! a broken cache). This module depends only on the SDK, the domain folder and the filesystem.

pub mod diagnostics;
pub mod libs;
pub mod rustc;

use std::collections::HashMap;
use std::path::PathBuf;
use std::process::Command;
use std::sync::Arc;

use parking_lot::Mutex;

use guest_sdk::Export;
use serde::Serialize;
use tokio::sync::OnceCell;

use crate::guest::outcome::Outcome;
use crate::guest::priority;
use crate::guest::setup::{DomainApi, GuestSetup, SandboxLimits};
use libs::{DomainLib, SdkLibs, Toolchain, TARGET};

/// The least time a domain library's one-time build is given, whatever the candidate timeout.
const DOMAIN_LIB_MIN_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(120);
use crate::guest::source::validate::{self, Rejection, RequiredFn};
use rustc::{run_bounded, ProcessLimits};

/// The service could not compile (not the candidate's fault).
#[derive(Debug, Clone, thiserror::Error)]
pub enum CompileError {
    #[error("compiler setup failed: {0}")]
    Setup(String),
    #[error("the domain's api.rs does not compile:\n{0}")]
    DomainApi(String),
}

/// Why a candidate did not become a module: returned to the caller and the LLM as data.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum BuildFailure {
    /// The source broke an allow-list rule before compiling.
    Rejected { rejections: Vec<Rejection> },
    /// rustc reported errors; the diagnostics point at the candidate's own lines.
    CompileError { diagnostics: String },
    /// rustc was stopped by a limit (time, memory, output size).
    CompileLimit { message: String },
}

impl BuildFailure {
    /// The stable outcome name.
    pub fn outcome(&self) -> Outcome {
        match self {
            BuildFailure::Rejected { .. } => Outcome::Rejected,
            BuildFailure::CompileError { .. } => Outcome::CompileError,
            BuildFailure::CompileLimit { .. } => Outcome::CompileLimit,
        }
    }

    /// The text shown to people and the LLM.
    pub fn diagnostics(&self) -> String {
        match self {
            BuildFailure::Rejected { rejections } => rejections
                .iter()
                .map(|r| r.message.clone())
                .collect::<Vec<_>>()
                .join("\n"),
            BuildFailure::CompileError { diagnostics } => diagnostics.clone(),
            BuildFailure::CompileLimit { message } => message.clone(),
        }
    }
}

/// The guest toolchain with its prebuilt libraries, and the bound on concurrent compiles.
pub struct Compiler {
    setup: GuestSetup,
    toolchain: OnceCell<Toolchain>,
    sdk: OnceCell<SdkLibs>,
    domains: Mutex<HashMap<String, Arc<OnceCell<DomainLib>>>>,
    permits: crate::guest::fair::FairSlots,
}

impl Compiler {
    pub fn new(setup: &GuestSetup) -> Compiler {
        Compiler {
            setup: setup.clone(),
            toolchain: OnceCell::new(),
            sdk: OnceCell::new(),
            domains: Mutex::new(HashMap::new()),
            permits: crate::guest::fair::FairSlots::new(setup.limits.max_concurrent_compiles),
        }
    }

    fn limits(&self) -> &SandboxLimits {
        &self.setup.limits
    }

    /// The toolchain (located on first use).
    pub async fn toolchain(&self) -> Result<&Toolchain, CompileError> {
        let project = self.setup.project_dir.clone();
        self.toolchain
            .get_or_try_init(|| async move { blocking(move || Toolchain::locate(&project)).await })
            .await
    }

    /// The prebuilt SDK (built on first use; later runs find cargo's output up to date).
    pub async fn sdk(&self) -> Result<&SdkLibs, CompileError> {
        let toolchain = self.toolchain().await?.clone();
        let project = self.setup.project_dir.clone();
        let target_dir = self.setup.guest_target_dir.clone();
        self.sdk
            .get_or_try_init(|| async move {
                tracing::info!("building the guest SDK for {TARGET} (once per data folder)");
                self.in_slot(move || SdkLibs::build(&toolchain, &project, &target_dir))
                    .await?
            })
            .await
    }

    /// The compiled library of `domain`'s API (built on first use).
    pub async fn domain_lib(&self, domain: &DomainApi) -> Result<DomainLib, CompileError> {
        let toolchain = self.toolchain().await?.clone();
        let sdk = self.sdk().await?.clone();
        let cell = {
            let mut domains = self.domains.lock();
            domains
                .entry(libs::hash_strings(&[&domain.source]))
                .or_default()
                .clone()
        };
        let api = domain.source.clone();
        let cache = self.setup.cache_dir.clone();
        // A domain library is built once and then shared, so a short per-candidate
        // timeout (a setting meant for LLM code) must not fail it.
        let mut limits = self.process_limits();
        limits.timeout = limits.timeout.max(DOMAIN_LIB_MIN_TIMEOUT);
        let source_limits = validate::Limits {
            max_bytes: self.limits().max_source_bytes,
        };
        cell.get_or_try_init(|| async move {
            self.in_slot(move || {
                // A domain's API is untrusted source too (users register their own).
                if let Err(rejections) = validate::validate_domain_api(&api, &source_limits) {
                    let messages: Vec<String> = rejections.into_iter().map(|r| r.message).collect();
                    return Err(CompileError::DomainApi(messages.join("\n")));
                }
                DomainLib::build(&toolchain, &sdk, &api, &cache, limits)
            })
            .await?
        })
        .await
        .cloned()
    }

    fn process_limits(&self) -> ProcessLimits {
        let limits = self.limits();
        ProcessLimits {
            timeout: limits.compile_timeout,
            memory_bytes: limits.compile_memory_bytes,
            file_bytes: limits.compile_file_bytes,
            output_bytes: 4 * limits.max_diagnostics_bytes + (256 << 10),
        }
    }

    /// A fingerprint of everything but the source that a compiled program depends on.
    pub async fn fingerprint(&self, domain: &DomainApi) -> Result<String, CompileError> {
        let toolchain = self.toolchain().await?;
        let lib = self.domain_lib(domain).await?;
        Ok(libs::hash_strings(&[&toolchain.version, &lib.fingerprint]))
    }

    /// Validates `source` and compiles it, exporting `exports` (model kinds or the domain's
    /// demonstrator), into wasm bytes.
    pub async fn compile(
        &self,
        domain: &DomainApi,
        source: &str,
        exports: &[Export],
    ) -> Result<Result<Vec<u8>, BuildFailure>, CompileError> {
        let required: Vec<RequiredFn> = exports
            .iter()
            .map(|k| RequiredFn {
                name: k.function_name().to_string(),
                arity: k.arity(),
                signature: k.signature().to_string(),
            })
            .collect();
        let limits = validate::Limits {
            max_bytes: self.limits().max_source_bytes,
        };
        // Validation of hostile input can take a moment: keep it off the async executor.
        let text = source.to_string();
        let verdict = blocking(move || Ok(validate::validate(&text, &required, &limits))).await?;
        if let Err(rejections) = verdict {
            return Ok(Err(BuildFailure::Rejected { rejections }));
        }
        let toolchain = self.toolchain().await?.clone();
        let sdk = self.sdk().await?.clone();
        let lib = self.domain_lib(domain).await?;
        let job = CompileJob {
            source: source.to_string(),
            exports: exports.to_vec(),
            rustc: toolchain.rustc.clone(),
            sdk,
            lib,
            limits: self.process_limits(),
            max_diagnostics: self.limits().max_diagnostics_bytes,
            work_root: self.setup.cache_dir.clone().join("compiles"),
        };
        self.in_slot(move || job.run()).await?
    }

    /// Runs `f` (a rustc or cargo run, a module's compile by Cranelift) on a thread of its own
    /// at the compiles' low priority (nice 10, as rustc's processes), in one of the compile
    /// slots, taken in the current task's user's fair turn. The slot moves into that thread and
    /// is given back when `f` returns, after the process it ran has exited: a caller that goes
    /// away does not free it early.
    pub async fn in_slot<T: Send + 'static>(
        &self,
        f: impl FnOnce() -> T + Send + 'static,
    ) -> Result<T, CompileError> {
        let slot = self.permits.acquire().await;
        let (done, out) = tokio::sync::oneshot::channel();
        let span = tracing::Span::current();
        std::thread::Builder::new()
            .name("compile".into())
            .spawn(move || {
                priority::demote_this_thread();
                let _ = done.send(span.in_scope(f));
                drop(slot);
            })
            .map_err(|e| CompileError::Setup(format!("could not start a compile thread: {e}")))?;
        out.await
            .map_err(|_| CompileError::Setup("the compile thread failed".into()))
    }
}

async fn blocking<T: Send + 'static>(
    f: impl FnOnce() -> Result<T, CompileError> + Send + 'static,
) -> Result<T, CompileError> {
    let span = tracing::Span::current();
    tokio::task::spawn_blocking(move || span.in_scope(f))
        .await
        .map_err(|e| CompileError::Setup(format!("compile task failed: {e}")))?
}

/// One rustc run of one candidate.
struct CompileJob {
    source: String,
    exports: Vec<Export>,
    rustc: PathBuf,
    sdk: SdkLibs,
    lib: DomainLib,
    limits: ProcessLimits,
    max_diagnostics: usize,
    work_root: PathBuf,
}

/// The name rustc sees for the candidate's file (and so the one its diagnostics use).
pub const CANDIDATE_FILE: &str = "candidate.rs";

/// A candidate's crate root: its lines unchanged, then the export glue after them, so that
/// rustc's line numbers are the candidate's own.
pub fn crate_root(source: &str, exports: &[Export]) -> String {
    let exports: Vec<String> = exports
        .iter()
        .map(|k| format!("{} => {}", k.name(), k.function_name()))
        .collect();
    format!(
        "{}\n\n// ---- generated export glue ----\n\
         #[allow(unused_imports)]\nuse domain::*;\n\
         #[allow(unused_imports)]\nuse guest_sdk::Rng;\n\
         guest_sdk::export_program!(domain::__Domain; {});\n",
        source,
        exports.join(", ")
    )
}

/// rustc's arguments for a candidate crate: `candidate.rs` in the current folder compiled to
/// `program.wasm` against the prebuilt SDK, with `externs` (name, rlib) for its other crates.
pub fn rustc_args(sdk: &SdkLibs, externs: &[(&str, &std::path::Path)]) -> Vec<String> {
    let mut args: Vec<String> = [
        "--edition",
        "2021",
        "--crate-type",
        "cdylib",
        "--crate-name",
        "program",
        "--target",
        TARGET,
        "-C",
        "opt-level=2",
        // One codegen unit: LLVM on rustc's own thread, so a compile takes at most one core
        // (sixteen units ran on a thread each, and a small crate gains nothing from them).
        "-C",
        "codegen-units=1",
        "-C",
        "debuginfo=0",
        "-C",
        "strip=debuginfo",
        "--cap-lints",
        "allow",
        "--error-format",
        "json",
        "--color",
        "never",
    ]
    .map(String::from)
    .to_vec();
    args.extend(sdk.search_flags());
    args.push("--extern".into());
    args.push(format!("guest_sdk={}", sdk.guest_sdk.display()));
    for (name, rlib) in externs {
        args.push("--extern".into());
        args.push(format!("{name}={}", rlib.display()));
    }
    args
}

impl CompileJob {
    fn run(self) -> Result<Result<Vec<u8>, BuildFailure>, CompileError> {
        std::fs::create_dir_all(&self.work_root)
            .map_err(|e| CompileError::Setup(format!("{}: {e}", self.work_root.display())))?;
        let work = tempfile::Builder::new()
            .prefix("candidate-")
            .tempdir_in(&self.work_root)
            .map_err(|e| CompileError::Setup(format!("cannot make a compile folder: {e}")))?;
        std::fs::write(
            work.path().join(CANDIDATE_FILE),
            crate_root(&self.source, &self.exports),
        )
        .map_err(|e| CompileError::Setup(format!("cannot write the candidate: {e}")))?;
        let mut command = Command::new(&self.rustc);
        command
            .args(rustc_args(&self.sdk, &[("domain", &self.lib.rlib)]))
            .arg(format!("--remap-path-prefix={}=", work.path().display()))
            .args(["-o", "program.wasm", CANDIDATE_FILE]);
        let result = run_bounded(command, work.path(), &[], self.limits)
            .map_err(|e| CompileError::Setup(format!("cannot run rustc: {e}")))?;
        if let Some(message) = limit_message(&result, &self.limits) {
            return Ok(Err(BuildFailure::CompileLimit { message }));
        }
        if !result.success() {
            let candidate_lines = self.source.lines().count();
            let diagnostics = diagnostics::render(
                &result.stderr,
                candidate_lines,
                &self.exports,
                self.max_diagnostics,
            );
            return Ok(Err(BuildFailure::CompileError { diagnostics }));
        }
        let wasm = std::fs::read(work.path().join("program.wasm"))
            .map_err(|e| CompileError::Setup(format!("rustc wrote no module: {e}")))?;
        Ok(Ok(wasm))
    }
}

/// Says which limit stopped rustc, if one did.
fn limit_message(result: &rustc::ProcessResult, limits: &ProcessLimits) -> Option<String> {
    if result.timed_out {
        return Some(format!(
            "the compile ran past the time limit of {} s and was stopped",
            limits.timeout.as_secs()
        ));
    }
    match result.signal {
        Some(libc::SIGXFSZ) => Some(format!(
            "the compile wrote more than {} MiB (the output size limit) and was stopped",
            limits.file_bytes >> 20
        )),
        Some(libc::SIGXCPU) => Some("the compile used up its CPU-time limit".to_string()),
        Some(signal) => Some(format!(
            "rustc was stopped by signal {signal} (its memory limit is {} MiB)",
            limits.memory_bytes >> 20
        )),
        None if result.stderr.contains("memory allocation of")
            || result.stderr.contains("failed to allocate") =>
        {
            Some(format!(
                "the compile ran out of its memory limit of {} MiB",
                limits.memory_bytes >> 20
            ))
        }
        None => None,
    }
}
