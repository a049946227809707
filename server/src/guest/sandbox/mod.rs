//! The wasmtime sandbox that runs model programs.
//!
//! One [`Sandbox`] per process owns the `Engine` (fuel and epoch interruption on, a wasm stack
//! cap) and a ticker thread that advances the epoch, so that a call past its wall-clock deadline
//! traps. [`Sandbox::load`] turns wasm bytes into a [`Program`] after checking its imports against
//! the SDK's and its exports against the ABI. Each job on a program gets a fresh
//! [`GuestInstance`] (its own `Store` with fuel, a deadline and a memory cap), so one program's
//! state never reaches another call's. Every guest failure is a [`RunFailure`], never a panic of
//! the host.

mod draws;
mod instance;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use guest_sdk::abi;
use serde::Serialize;
use wasmtime::{Engine, ExternType, InstancePre, Linker, Module, ValType};

use crate::guest::outcome::Outcome;
use crate::guest::setup::SandboxLimits;
pub use draws::{HostState, HostWords};
pub use instance::{ConditionRunner, GuestInstance};

/// How often the epoch advances while the sandbox pool runs work: the granularity of the
/// pool's checkpoints inside a long call (how long a newcomer waits for a worker) and of call
/// deadlines (a tick costs a call to `instance::on_epoch`, tens of ns).
const EPOCH_TICK: Duration = Duration::from_micros(250);
/// How often it advances otherwise (the command line's calls, an idle server): each wakeup of
/// the ticker costs the CPU a little, and only deadlines need the ticks then.
const IDLE_TICK: Duration = Duration::from_millis(10);

/// Why a guest call did not produce an output: recorded on the candidate as its outcome.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, thiserror::Error)]
#[serde(tag = "kind", content = "message", rename_all = "snake_case")]
pub enum RunFailure {
    #[error("the program ran out of fuel (its instruction budget per call)")]
    OutOfFuel(String),
    #[error("the program ran past its time limit per call")]
    TimedOut(String),
    #[error("the program panicked: {0}")]
    Panicked(String),
    #[error("the program trapped: {0}")]
    Trapped(String),
    #[error("the program ran out of memory: {0}")]
    OutOfMemory(String),
    #[error("the program returned a bad output: {0}")]
    BadOutput(String),
    /// The input (a condition, or JSON to convert) did not decode as the domain's types.
    #[error("bad input: {0}")]
    BadInput(String),
    /// The module does not fit the ABI (unexpected imports or missing exports).
    #[error("the module does not fit the sandbox ABI: {0}")]
    BadModule(String),
    /// The program does not define the operation asked for.
    #[error("{0}")]
    Unsupported(String),
    /// The call was not made: the work it belongs to was stopped (its budget ran out, its
    /// caller went away; see `guest::pool`). Never a program's outcome: the pool discards what
    /// interrupted work returns.
    #[error("interrupted: {0}")]
    Interrupted(String),
}

impl RunFailure {
    /// The stable outcome name.
    pub fn outcome(&self) -> Outcome {
        match self {
            RunFailure::OutOfFuel(_) => Outcome::OutOfFuel,
            RunFailure::TimedOut(_) => Outcome::TimedOut,
            RunFailure::Panicked(_) => Outcome::Panicked,
            RunFailure::Trapped(_) => Outcome::Trapped,
            RunFailure::OutOfMemory(_) => Outcome::OutOfMemory,
            RunFailure::BadOutput(_) => Outcome::BadOutput,
            RunFailure::BadInput(_) => Outcome::BadInput,
            RunFailure::BadModule(_) => Outcome::BadModule,
            RunFailure::Unsupported(_) => Outcome::Unsupported,
            RunFailure::Interrupted(_) => Outcome::Interrupted,
        }
    }
}

/// What the engine, the instances and their limits share.
pub(crate) struct Shared {
    engine: Engine,
    limits: SandboxLimits,
}

/// The per-process engine, linker and epoch ticker.
pub struct Sandbox {
    shared: Arc<Shared>,
    linker: Linker<HostState>,
    stop_ticker: Arc<AtomicBool>,
}

impl Drop for Sandbox {
    fn drop(&mut self) {
        self.stop_ticker.store(true, Ordering::Relaxed);
    }
}

/// A loaded, verified program, ready to instantiate.
#[derive(Clone)]
pub struct Program {
    shared: Arc<Shared>,
    module: Module,
    pre: InstancePre<HostState>,
}

impl Sandbox {
    /// The limits its guests run under.
    pub fn limits(&self) -> &SandboxLimits {
        &self.shared.limits
    }

    pub fn new(limits: &SandboxLimits) -> anyhow::Result<Sandbox> {
        let mut config = wasmtime::Config::new();
        config
            .consume_fuel(true)
            .epoch_interruption(true)
            .max_wasm_stack(limits.guest_stack_bytes)
            // A module compiles on its compile slot's one thread, at the compiles' priority,
            // not on a pool of threads at the sandbox work's.
            .parallel_compilation(false)
            .cranelift_opt_level(wasmtime::OptLevel::Speed);
        let engine = Engine::new(&config).map_err(|e| anyhow::anyhow!("{e}"))?;
        let linker = draws::linker(&engine).map_err(|e| anyhow::anyhow!("{e}"))?;
        let stop_ticker = Arc::new(AtomicBool::new(false));
        let (ticker_engine, stop) = (engine.clone(), stop_ticker.clone());
        std::thread::Builder::new()
            .name("epoch-ticker".into())
            .spawn(move || {
                while !stop.load(Ordering::Relaxed) {
                    let busy = crate::guest::pool::busy();
                    std::thread::sleep(if busy { EPOCH_TICK } else { IDLE_TICK });
                    ticker_engine.increment_epoch();
                }
            })?;
        Ok(Sandbox {
            shared: Arc::new(Shared {
                engine,
                limits: limits.clone(),
            }),
            linker,
            stop_ticker,
        })
    }

    /// A fingerprint of the engine: wasmtime's version and the settings compiled code depends on.
    pub fn fingerprint(&self) -> String {
        format!(
            "wasmtime-{} fuel epoch stack={}",
            wasmtime_version(),
            self.shared.limits.guest_stack_bytes
        )
    }

    /// Verifies and compiles wasm bytes (from our own rustc run).
    pub fn load(&self, wasm: &[u8]) -> Result<Program, RunFailure> {
        let module = Module::new(&self.shared.engine, wasm)
            .map_err(|e| RunFailure::BadModule(format!("{e}")))?;
        self.program(module)
    }

    /// Loads a module serialized by [`Program::serialize`].
    ///
    /// # Safety
    /// `bytes` must have been written by `Program::serialize` of this build (the artifact cache
    /// only ever deserializes files it wrote itself).
    pub unsafe fn deserialize(&self, bytes: &[u8]) -> Result<Program, RunFailure> {
        // SAFETY: guaranteed by the caller; wasmtime also checks the engine's compatibility.
        let module = unsafe { Module::deserialize(&self.shared.engine, bytes) }
            .map_err(|e| RunFailure::BadModule(format!("{e}")))?;
        self.program(module)
    }

    fn program(&self, module: Module) -> Result<Program, RunFailure> {
        check_imports(&module)?;
        check_exports(&module)?;
        let pre = self
            .linker
            .instantiate_pre(&module)
            .map_err(|e| RunFailure::BadModule(format!("{e}")))?;
        Ok(Program {
            shared: self.shared.clone(),
            module,
            pre,
        })
    }
}

impl Program {
    /// The compiled module's bytes, for the artifact cache.
    pub fn serialize(&self) -> Result<Vec<u8>, RunFailure> {
        self.module
            .serialize()
            .map_err(|e| RunFailure::BadModule(format!("cannot serialize: {e}")))
    }

    /// A fresh instance with its own store, draws seeded by `seed`.
    pub fn instantiate(&self, seed: u64) -> Result<GuestInstance, RunFailure> {
        GuestInstance::new(self.clone(), seed)
    }
}

fn wasmtime_version() -> &'static str {
    // The workspace pins wasmtime 48.x; the exact version is part of the artifact key through
    // the serialized module's own header as well.
    "48"
}

fn val_name(v: &ValType) -> &'static str {
    match v {
        ValType::I32 => "i32",
        ValType::I64 => "i64",
        ValType::F32 => "f32",
        ValType::F64 => "f64",
        _ => "other",
    }
}

fn check_imports(module: &Module) -> Result<(), RunFailure> {
    for import in module.imports() {
        let name = format!("{}::{}", import.module(), import.name());
        let expected = abi::IMPORTS
            .iter()
            .find(|(n, _, _)| import.module() == abi::IMPORT_MODULE && *n == import.name());
        let Some((_, params, results)) = expected else {
            return Err(RunFailure::BadModule(format!("unexpected import {name}")));
        };
        let ExternType::Func(ty) = import.ty() else {
            return Err(RunFailure::BadModule(format!(
                "import {name} is not a function"
            )));
        };
        let got_params: Vec<&str> = ty.params().map(|v| val_name(&v)).collect();
        let got_results: Vec<&str> = ty.results().map(|v| val_name(&v)).collect();
        if got_params != *params || got_results != *results {
            return Err(RunFailure::BadModule(format!(
                "import {name} has type {got_params:?} -> {got_results:?}"
            )));
        }
    }
    Ok(())
}

fn check_exports(module: &Module) -> Result<(), RunFailure> {
    let func = |name: &str, params: &[&str], results: &[&str]| -> Result<(), RunFailure> {
        match module.get_export(name) {
            Some(ExternType::Func(ty)) => {
                let p: Vec<&str> = ty.params().map(|v| val_name(&v)).collect();
                let r: Vec<&str> = ty.results().map(|v| val_name(&v)).collect();
                if p == params && r == results {
                    Ok(())
                } else {
                    Err(RunFailure::BadModule(format!(
                        "export {name} has the wrong type"
                    )))
                }
            }
            _ => Err(RunFailure::BadModule(format!("missing export {name}"))),
        }
    };
    func(abi::EXPORT_INPUT, &["i32"], &["i32"])?;
    func(abi::EXPORT_RUN, &["i32", "i32", "i32"], &["i64"])?;
    match module.get_export(abi::EXPORT_MEMORY) {
        Some(ExternType::Memory(_)) => Ok(()),
        _ => Err(RunFailure::BadModule("missing exported memory".into())),
    }
}
