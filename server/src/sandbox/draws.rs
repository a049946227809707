//! The host side of a guest's draws: the imports behind the SDK's `Rng`, and the store state.
//!
//! A call runs in one of two modes. *Sample* answers each choice point from a seeded RNG.
//! *Replay* answers the first choices from a forced prefix, then the first alternative of each
//! new choice point, which it records: that is one path of the enumeration in
//! `coverage::distribution`. A continuous draw, or a point with more alternatives than the path
//! budget, makes a replayed run not enumerable. Weights and lengths from the guest are checked.

use guest_sdk::abi::{self, MAX_CHOICES};
use rand::{Rng as _, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wasmtime::{Caller, Engine, Linker, Memory, ResourceLimiter};

use crate::coverage::ChoicePoint;

/// Why a host import stopped the guest (carried through the trap as its error).
#[derive(Debug, thiserror::Error)]
pub enum HostAbort {
    #[error("continuous draw")]
    ContinuousDraw,
    #[error("a choice point with {0} alternatives exceeds the path budget")]
    TooManyAlternatives(usize),
    #[error("the program chose differently on a replay (it keeps state between calls)")]
    Nondeterministic,
    #[error("invalid draw: {0}")]
    BadDraw(String),
}

/// The replay mode's state for one run.
#[derive(Default)]
pub struct Replay {
    pub prefix: Vec<u32>,
    pub position: usize,
    pub new_points: Vec<ChoicePoint>,
    pub max_alternatives: usize,
}

/// The memory cap, which remembers that it refused a growth (to tell out-of-memory apart).
pub struct MemoryCap {
    pub max_bytes: usize,
    pub refused: Option<usize>,
}

impl ResourceLimiter for MemoryCap {
    fn memory_growing(
        &mut self,
        _current: usize,
        desired: usize,
        _maximum: Option<usize>,
    ) -> wasmtime::Result<bool> {
        if desired > self.max_bytes {
            self.refused = Some(desired);
            return Ok(false);
        }
        Ok(true)
    }

    fn table_growing(
        &mut self,
        _current: usize,
        desired: usize,
        _maximum: Option<usize>,
    ) -> wasmtime::Result<bool> {
        Ok(desired <= 100_000)
    }

    fn instances(&self) -> usize {
        1
    }

    fn tables(&self) -> usize {
        4
    }

    fn memories(&self) -> usize {
        1
    }
}

/// Everything a store holds besides the instance.
pub struct HostState {
    pub memory: Option<Memory>,
    pub cap: MemoryCap,
    pub rng: ChaCha8Rng,
    /// `Some` while a replayed run is in progress.
    pub replay: Option<Replay>,
    pub panic_message: Option<String>,
    scratch: Vec<f64>,
}

impl HostState {
    pub fn new(max_memory: usize, seed: u64) -> HostState {
        HostState {
            memory: None,
            cap: MemoryCap {
                max_bytes: max_memory,
                refused: None,
            },
            rng: ChaCha8Rng::seed_from_u64(seed),
            replay: None,
            panic_message: None,
            scratch: Vec::new(),
        }
    }

    /// Answers a choice point over `n` alternatives with `weight(i)` (unnormalized, total > 0).
    fn choose(
        &mut self,
        n: usize,
        total: f64,
        weight: impl Fn(usize) -> f64,
    ) -> Result<u32, HostAbort> {
        match &mut self.replay {
            None => {
                let mut target = self.rng.random::<f64>() * total;
                let mut last = 0;
                for i in 0..n {
                    let w = weight(i);
                    if w > 0.0 {
                        last = i;
                        if target < w {
                            return Ok(i as u32);
                        }
                        target -= w;
                    }
                }
                Ok(last as u32)
            }
            Some(replay) => {
                if replay.position < replay.prefix.len() {
                    let i = replay.prefix[replay.position];
                    replay.position += 1;
                    if (i as usize) < n && weight(i as usize) > 0.0 {
                        return Ok(i);
                    }
                    return Err(HostAbort::Nondeterministic);
                }
                let alternatives: Vec<(u32, f64)> = (0..n)
                    .filter_map(|i| {
                        let w = weight(i);
                        (w > 0.0).then(|| (i as u32, w / total))
                    })
                    .collect();
                if alternatives.len() > replay.max_alternatives {
                    return Err(HostAbort::TooManyAlternatives(alternatives.len()));
                }
                let first = alternatives[0].0;
                replay.position += 1;
                replay.new_points.push(ChoicePoint { alternatives });
                Ok(first)
            }
        }
    }
}

fn memory(caller: &Caller<'_, HostState>) -> Result<Memory, HostAbort> {
    caller
        .data()
        .memory
        .ok_or_else(|| HostAbort::BadDraw("no memory".into()))
}

fn abort(e: HostAbort) -> wasmtime::Error {
    wasmtime::Error::new(e)
}

/// The linker with the SDK's imports (and nothing else).
pub fn linker(engine: &Engine) -> wasmtime::Result<Linker<HostState>> {
    let mut linker = Linker::new(engine);
    linker.func_wrap(
        abi::IMPORT_MODULE,
        "choose",
        |mut caller: Caller<'_, HostState>, ptr: u32, n: u32| -> wasmtime::Result<u32> {
            let mem = memory(&caller).map_err(abort)?;
            if n == 0 || n > MAX_CHOICES {
                return Err(abort(HostAbort::BadDraw(format!("{n} weights"))));
            }
            let (start, len) = (ptr as usize, n as usize * 8);
            let mut weights = std::mem::take(&mut caller.data_mut().scratch);
            weights.clear();
            {
                let data = mem.data(&caller);
                let bytes = data
                    .get(start..start.saturating_add(len))
                    .ok_or_else(|| abort(HostAbort::BadDraw("weights out of bounds".into())))?;
                weights.extend(
                    bytes
                        .as_chunks::<8>()
                        .0
                        .iter()
                        .map(|c| f64::from_le_bytes(*c)),
                );
            }
            let valid = weights.iter().all(|w| w.is_finite() && *w >= 0.0);
            let total: f64 = weights.iter().sum();
            if !valid || total <= 0.0 || !total.is_finite() {
                return Err(abort(HostAbort::BadDraw(format!("weights {weights:?}"))));
            }
            let state = caller.data_mut();
            let result = state.choose(weights.len(), total, |i| weights[i]);
            state.scratch = weights;
            result.map_err(abort)
        },
    )?;
    linker.func_wrap(
        abi::IMPORT_MODULE,
        "choose_uniform",
        |mut caller: Caller<'_, HostState>, n: u32| -> wasmtime::Result<u32> {
            if n == 0 || n > MAX_CHOICES {
                return Err(abort(HostAbort::BadDraw(format!("uniform over {n}"))));
            }
            let state = caller.data_mut();
            if state.replay.is_none() {
                return Ok(state.rng.random_range(0..n));
            }
            state.choose(n as usize, n as f64, |_| 1.0).map_err(abort)
        },
    )?;
    linker.func_wrap(
        abi::IMPORT_MODULE,
        "uniform01",
        |mut caller: Caller<'_, HostState>| -> wasmtime::Result<f64> {
            let state = caller.data_mut();
            if state.replay.is_some() {
                return Err(abort(HostAbort::ContinuousDraw));
            }
            Ok(state.rng.random::<f64>())
        },
    )?;
    linker.func_wrap(
        abi::IMPORT_MODULE,
        "panic",
        |mut caller: Caller<'_, HostState>, ptr: u32, len: u32| {
            let Ok(mem) = memory(&caller) else { return };
            let len = (len as usize).min(4096);
            let text = mem
                .data(&caller)
                .get(ptr as usize..(ptr as usize).saturating_add(len))
                .map(|b| String::from_utf8_lossy(b).into_owned());
            caller.data_mut().panic_message = text;
        },
    )?;
    Ok(linker)
}
