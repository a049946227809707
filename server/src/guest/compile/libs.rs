//! The prebuilt guest libraries every candidate links against: the SDK and a domain's API.
//!
//! The SDK (with serde, postcard and serde_json) is built once for wasm32 by `cargo`, from this
//! project's own `guest-sdk/` and `Cargo.lock`, offline, into the data folder's cache. A domain
//! library is `api.rs` plus a generated root that implements the SDK's codecs for its types,
//! compiled once per distinct `api.rs` by `rustc`. Candidates then only compile their own code.

use std::path::{Path, PathBuf};
use std::process::Command;

use sha2::{Digest, Sha256};

use super::rustc::{run_bounded, ProcessLimits};
use super::CompileError;

/// The compilation target of every guest.
pub const TARGET: &str = "wasm32-unknown-unknown";

/// The toolchain used for guests: the real `rustc` (not the rustup proxy) and its version.
#[derive(Clone, Debug)]
pub struct Toolchain {
    pub rustc: PathBuf,
    pub cargo: PathBuf,
    pub version: String,
}

impl Toolchain {
    /// Finds the toolchain that `project_dir`'s `rust-toolchain.toml` selects and makes sure it
    /// has the wasm target (asking rustup to add it only when it is missing).
    pub fn locate(project_dir: &Path) -> Result<Toolchain, CompileError> {
        let sysroot = || -> Result<PathBuf, CompileError> {
            let out = command_output(
                Command::new("rustc")
                    .args(["--print", "sysroot"])
                    .current_dir(project_dir),
            )?;
            Ok(PathBuf::from(out.trim()))
        };
        let has_target = |root: &Path| root.join("lib/rustlib").join(TARGET).is_dir();
        let mut root = sysroot()?;
        if !has_target(&root) {
            // Only when the target is missing: rustup does not add it by itself.
            let _ = Command::new("rustup")
                .args(["target", "add", TARGET])
                .current_dir(project_dir)
                .output();
            root = sysroot()?;
        }
        if !has_target(&root) {
            return Err(CompileError::Setup(format!(
                "the Rust toolchain at {} has no {TARGET} target; run `rustup target add {TARGET}`",
                root.display()
            )));
        }
        let bin = root.join("bin");
        let rustc = bin.join("rustc");
        let version = command_output(Command::new(&rustc).arg("-vV"))?;
        Ok(Toolchain {
            rustc,
            cargo: bin.join("cargo"),
            version: version.trim().to_string(),
        })
    }
}

fn command_output(command: &mut Command) -> Result<String, CompileError> {
    let out = command
        .output()
        .map_err(|e| CompileError::Setup(format!("cannot run {command:?}: {e}")))?;
    if !out.status.success() {
        return Err(CompileError::Setup(format!(
            "{command:?} failed: {}",
            String::from_utf8_lossy(&out.stderr)
        )));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// The prebuilt SDK: where its rlibs are, and a fingerprint of their bytes.
#[derive(Clone, Debug)]
pub struct SdkLibs {
    pub guest_sdk: PathBuf,
    pub serde: PathBuf,
    /// Directories holding the SDK's dependencies (wasm rlibs and host proc-macros).
    pub dependency_dirs: Vec<PathBuf>,
    pub fingerprint: String,
}

impl SdkLibs {
    /// Builds (or finds already built) the SDK for wasm32 in cargo's `target_dir`.
    pub fn build(
        toolchain: &Toolchain,
        project_dir: &Path,
        target_dir: &Path,
    ) -> Result<SdkLibs, CompileError> {
        std::fs::create_dir_all(target_dir).map_err(|e| io_setup(target_dir, e))?;
        let mut command = Command::new(&toolchain.cargo);
        command
            .args([
                "build",
                "--release",
                "--offline",
                "--locked",
                "-p",
                "guest-sdk",
            ])
            .args(["--target", TARGET, "--message-format", "json"])
            .arg("--manifest-path")
            .arg(project_dir.join("Cargo.toml"))
            .arg("--target-dir")
            .arg(target_dir);
        // Name the real rustc and put its folder first on PATH, so that neither cargo nor a
        // build script goes through the rustup proxy (which, outside this project's folder,
        // would pick another toolchain and might try to update it).
        let bin = toolchain.rustc.parent().unwrap_or(Path::new("/"));
        let path = format!(
            "{}:{}",
            bin.display(),
            std::env::var("PATH").unwrap_or_default()
        );
        let mut keep = vec![
            ("PATH", path),
            ("RUSTC", toolchain.rustc.display().to_string()),
        ];
        for var in ["HOME", "CARGO_HOME"] {
            if let Ok(value) = std::env::var(var) {
                keep.push((var, value));
            }
        }
        let limits = ProcessLimits {
            timeout: std::time::Duration::from_secs(900),
            memory_bytes: 8 << 30,
            file_bytes: 1 << 30,
            output_bytes: 4 << 20,
        };
        let result = run_bounded(command, project_dir, &keep, limits)
            .map_err(|e| CompileError::Setup(format!("cannot run cargo: {e}")))?;
        if !result.success() {
            return Err(CompileError::Setup(format!(
                "building the guest SDK failed:\n{}",
                result.stderr
            )));
        }
        let mut guest_sdk = None;
        let mut serde = None;
        // Every folder cargo put an artifact in: the layout differs between cargo versions
        // (`deps/` or `build/<package>/<hash>/out/`), the artifacts' own paths do not lie.
        let mut dependency_dirs: Vec<PathBuf> = Vec::new();
        for line in result.stdout.lines() {
            let Ok(message) = serde_json::from_str::<serde_json::Value>(line) else {
                continue;
            };
            if message["reason"] != "compiler-artifact" {
                continue;
            }
            let files: Vec<PathBuf> = message["filenames"]
                .as_array()
                .into_iter()
                .flatten()
                .filter_map(|f| f.as_str())
                .map(PathBuf::from)
                .collect();
            for dir in files.iter().filter_map(|f| f.parent()) {
                if !dependency_dirs.iter().any(|d| d == dir) {
                    dependency_dirs.push(dir.to_path_buf());
                }
            }
            let rlib = files
                .into_iter()
                .find(|f| f.extension().is_some_and(|e| e == "rlib"));
            match message["target"]["name"].as_str() {
                Some("guest_sdk") => guest_sdk = rlib,
                Some("serde") => serde = rlib,
                _ => {}
            }
        }
        let missing = |what: &str| CompileError::Setup(format!("cargo built no {what} rlib"));
        let guest_sdk = guest_sdk.ok_or_else(|| missing("guest_sdk"))?;
        let serde = serde.ok_or_else(|| missing("serde"))?;
        let fingerprint = hash_files(&[&guest_sdk, &serde])?;
        Ok(SdkLibs {
            guest_sdk,
            serde,
            dependency_dirs,
            fingerprint,
        })
    }

    /// The `-L dependency=` flags for rustc.
    pub fn search_flags(&self) -> Vec<String> {
        self.dependency_dirs
            .iter()
            .flat_map(|d| ["-L".to_string(), format!("dependency={}", d.display())])
            .collect()
    }
}

/// A compiled domain library.
#[derive(Clone, Debug)]
pub struct DomainLib {
    pub rlib: PathBuf,
    /// A hash of the API source and the SDK it was built against.
    pub fingerprint: String,
}

/// The generated root of a domain library: the API as a module, its codecs beside it.
fn domain_root() -> &'static str {
    "#![allow(dead_code)]\n#[path = \"api.rs\"]\nmod api;\npub use api::*;\nguest_sdk::domain_codecs!();\n"
}

impl DomainLib {
    /// Compiles `api_source` into a domain library under `cache_dir`, unless already built.
    pub fn build(
        toolchain: &Toolchain,
        sdk: &SdkLibs,
        api_source: &str,
        cache_dir: &Path,
        limits: ProcessLimits,
    ) -> Result<DomainLib, CompileError> {
        let fingerprint = hash_strings(&[api_source, &sdk.fingerprint, &toolchain.version]);
        let dir = cache_dir.join("domains").join(&fingerprint[..16]);
        let rlib = dir.join("libdomain.rlib");
        if rlib.is_file() {
            return Ok(DomainLib { rlib, fingerprint });
        }
        let work = tempfile::Builder::new()
            .prefix("domain-")
            .tempdir_in(cache_dir)
            .map_err(|e| io_setup(cache_dir, e))?;
        let write = |name: &str, text: &str| {
            let path = work.path().join(name);
            std::fs::write(&path, text).map_err(|e| io_setup(&path, e))
        };
        write("api.rs", api_source)?;
        write("lib.rs", domain_root())?;
        let mut command = Command::new(&toolchain.rustc);
        command
            .args([
                "--edition",
                "2021",
                "--crate-type",
                "rlib",
                "--crate-name",
                "domain",
            ])
            .args(["--target", TARGET, "-C", "opt-level=3", "--color", "never"])
            // LLVM on rustc's own thread: a registration's build takes one core at most.
            .args(["-C", "codegen-units=1"])
            .arg("-C")
            .arg(format!("metadata={}", &fingerprint[..16]))
            .args(sdk.search_flags())
            .arg("--extern")
            .arg(format!("guest_sdk={}", sdk.guest_sdk.display()))
            .arg("--extern")
            .arg(format!("serde={}", sdk.serde.display()))
            .arg(format!("--remap-path-prefix={}=", work.path().display()))
            .args(["-o", "libdomain.rlib", "lib.rs"]);
        let result = run_bounded(command, work.path(), &[], limits)
            .map_err(|e| CompileError::Setup(format!("cannot run rustc: {e}")))?;
        if !result.success() {
            let reason = if result.timed_out {
                format!("rustc was stopped after {:?}", limits.timeout)
            } else if let Some(signal) = result.signal {
                format!("rustc was killed by signal {signal}")
            } else {
                result.stderr
            };
            return Err(CompileError::DomainApi(reason));
        }
        std::fs::create_dir_all(&dir).map_err(|e| io_setup(&dir, e))?;
        let tmp = crate::guest::setup::unique_temp_name(&rlib);
        std::fs::copy(work.path().join("libdomain.rlib"), &tmp).map_err(|e| io_setup(&tmp, e))?;
        std::fs::rename(&tmp, &rlib).map_err(|e| io_setup(&rlib, e))?;
        Ok(DomainLib { rlib, fingerprint })
    }
}

fn io_setup(path: &Path, e: std::io::Error) -> CompileError {
    CompileError::Setup(format!("{}: {e}", path.display()))
}

/// A hex SHA-256 of several strings, each length-prefixed so that boundaries count.
pub fn hash_strings(parts: &[&str]) -> String {
    let mut hasher = Sha256::new();
    for part in parts {
        hasher.update((part.len() as u64).to_le_bytes());
        hasher.update(part.as_bytes());
    }
    hex::encode(hasher.finalize())
}

fn hash_files(paths: &[&Path]) -> Result<String, CompileError> {
    let mut hasher = Sha256::new();
    for path in paths {
        let bytes = std::fs::read(path).map_err(|e| io_setup(path, e))?;
        hasher.update((bytes.len() as u64).to_le_bytes());
        hasher.update(&bytes);
    }
    Ok(hex::encode(hasher.finalize()))
}
