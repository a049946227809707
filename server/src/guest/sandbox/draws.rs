//! The host side of a guest's draws: the imports behind the SDK's `Rng`, and the store state.
//!
//! A call runs in one of two modes. *Sample* draws from a seeded RNG: the guest asks for its
//! words in pools (`random_words`) and makes each draw itself with `guest_sdk::sampling`, the
//! arithmetic the host would have done, so one import call serves many draws. *Replay* answers
//! every choice point here: the first choices from a forced prefix, then the first alternative of
//! each new choice point, which it records: that is one path of the enumeration in
//! `coverage::distribution`. A continuous draw, or a point with more alternatives than the path
//! budget, makes a replayed run not enumerable. A fitting build names the draw site of its next
//! choice point (`site`), which the recorded point keeps. Weights, lengths and pointers from the
//! guest are checked.

use guest_sdk::abi::{self, MAX_CHOICES, MAX_RANDOM_WORDS};
use guest_sdk::sampling::{self, Words};
use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wasmtime::{Caller, Engine, Linker, Memory, ResourceLimiter};

use crate::logic::coverage::ChoicePoint;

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
    /// The RNG was reseeded: the guest drops the words it holds at its next sampled call.
    pub fresh_words: bool,
    /// The draw site a replayed call named for its next choice point (a fitting build's
    /// `site`), taken by that point.
    pub site: Option<u32>,
    /// When the call in progress passes its wall-clock limit (moved on by the time the call
    /// spent waiting for a worker, which is not the program's).
    pub call_deadline: std::time::Instant,
}

/// The host RNG's words, in the order the guest's pool takes them (also how a native model
/// draws as a guest seeded alike would: `guest::table`).
pub struct HostWords<'a>(pub &'a mut ChaCha8Rng);

impl Words for HostWords<'_> {
    fn next_u32(&mut self) -> u32 {
        self.0.next_u32()
    }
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
            fresh_words: false,
            site: None,
            call_deadline: std::time::Instant::now(),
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
            None => Ok(sampling::weighted(n, total, weight, &mut HostWords(&mut self.rng)) as u32),
            Some(replay) => {
                let site = self.site.take();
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
                replay.new_points.push(ChoicePoint { alternatives, site });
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
    linker.func_wrap(abi::IMPORT_MODULE, "choose", choose)?;
    linker.func_wrap(abi::IMPORT_MODULE, "choose_uniform", choose_uniform)?;
    linker.func_wrap(abi::IMPORT_MODULE, "uniform01", uniform01)?;
    linker.func_wrap(abi::IMPORT_MODULE, "random_words", random_words)?;
    linker.func_wrap(abi::IMPORT_MODULE, "site", site)?;
    linker.func_wrap(abi::IMPORT_MODULE, "panic", panic_message)?;
    Ok(linker)
}

/// `choose(ptr, n)`: a draw from the `n` weights at `ptr` in the guest's memory (read in
/// place), each finite and non-negative, their total positive.
fn choose(mut caller: Caller<'_, HostState>, ptr: u32, n: u32) -> wasmtime::Result<u32> {
    let mem = memory(&caller).map_err(abort)?;
    if n == 0 || n > MAX_CHOICES {
        return Err(abort(HostAbort::BadDraw(format!("{n} weights"))));
    }
    let (start, len) = (ptr as usize, n as usize * 8);
    // The weights are read in place: no copy, and the memory and the state borrowed
    // together.
    let (data, state) = mem.data_and_store_mut(&mut caller);
    let bytes = data
        .get(start..start.saturating_add(len))
        .ok_or_else(|| abort(HostAbort::BadDraw("weights out of bounds".into())))?;
    let weight = |i: usize| {
        let mut word = [0; 8];
        word.copy_from_slice(&bytes[i * 8..i * 8 + 8]);
        f64::from_le_bytes(word)
    };
    let mut total = 0.0;
    let mut valid = true;
    for i in 0..n as usize {
        let w = weight(i);
        valid &= w.is_finite() && w >= 0.0;
        total += w;
    }
    if !valid || total <= 0.0 || !total.is_finite() {
        let weights: Vec<f64> = (0..n as usize).map(weight).collect();
        return Err(abort(HostAbort::BadDraw(format!("weights {weights:?}"))));
    }
    state.choose(n as usize, total, weight).map_err(abort)
}

/// `choose_uniform(n)`: a uniform draw of one of `n`.
fn choose_uniform(mut caller: Caller<'_, HostState>, n: u32) -> wasmtime::Result<u32> {
    if n == 0 || n > MAX_CHOICES {
        return Err(abort(HostAbort::BadDraw(format!("uniform over {n}"))));
    }
    let state = caller.data_mut();
    if state.replay.is_none() {
        return Ok(sampling::below(n, &mut HostWords(&mut state.rng)));
    }
    state.choose(n as usize, n as f64, |_| 1.0).map_err(abort)
}

/// `uniform01()`: a uniform draw from [0, 1), refused while the draws are replayed (a
/// continuous draw cannot be enumerated).
fn uniform01(mut caller: Caller<'_, HostState>) -> wasmtime::Result<f64> {
    let state = caller.data_mut();
    if state.replay.is_some() {
        return Err(abort(HostAbort::ContinuousDraw));
    }
    Ok(sampling::unit(&mut HostWords(&mut state.rng)))
}

/// `random_words(ptr, n)`: `n` random words written at `ptr`, refused while the draws are
/// replayed; a word costs a unit of fuel.
fn random_words(mut caller: Caller<'_, HostState>, ptr: u32, n: u32) -> wasmtime::Result<()> {
    let mem = memory(&caller).map_err(abort)?;
    // The host's work counts against the call's fuel: a word a unit.
    let fuel = caller.get_fuel()?;
    caller.set_fuel(fuel.saturating_sub(n as u64))?;
    let (data, state) = mem.data_and_store_mut(&mut caller);
    if state.replay.is_some() {
        // A replayed call's draws must each be answered (and recorded) here.
        return Err(abort(HostAbort::BadDraw(
            "random words asked for while the draws are replayed".into(),
        )));
    }
    if n > MAX_RANDOM_WORDS {
        return Err(abort(HostAbort::BadDraw(format!("{n} random words"))));
    }
    let start = ptr as usize;
    let bytes = data
        .get_mut(start..start.saturating_add(n as usize * 4))
        .ok_or_else(|| abort(HostAbort::BadDraw("random words out of bounds".into())))?;
    for word in bytes.as_chunks_mut::<4>().0 {
        *word = state.rng.next_u32().to_le_bytes();
    }
    Ok(())
}

/// `site(site)`: the site of the next choice point, kept while the draws are replayed.
fn site(mut caller: Caller<'_, HostState>, site: u32) {
    // Only a replayed call records its choice points; a sampled one has no use for it.
    let state = caller.data_mut();
    if state.replay.is_some() {
        state.site = Some(site);
    }
}

/// `panic(ptr, len)`: the guest's panic message (its first 4096 bytes) before it traps.
fn panic_message(mut caller: Caller<'_, HostState>, ptr: u32, len: u32) {
    let Ok(mem) = memory(&caller) else { return };
    let len = (len as usize).min(4096);
    let text = mem
        .data(&caller)
        .get(ptr as usize..(ptr as usize).saturating_add(len))
        .map(|b| String::from_utf8_lossy(b).into_owned());
    caller.data_mut().panic_message = text;
}

#[cfg(test)]
mod tests {
    use rand::Rng as _;

    use super::*;

    /// The host's draws as they were made before the guest drew from pools: `rand` 0.9 on the
    /// same generator.
    fn rand_weighted(rng: &mut ChaCha8Rng, weights: &[f64]) -> usize {
        let total: f64 = weights.iter().sum();
        let mut target = rng.random::<f64>() * total;
        let mut last = 0;
        for (i, &w) in weights.iter().enumerate() {
            if w > 0.0 {
                last = i;
                if target < w {
                    return i;
                }
                target -= w;
            }
        }
        last
    }

    #[test]
    fn sampling_from_words_draws_what_rand_draws_from_the_same_generator() {
        // Sizes with the rare second word of `below` (near 2^32) included.
        let sizes = [1, 2, 3, 6, 7, 100, 65_536, 3_000_000_000, u32::MAX];
        let weights: [&[f64]; 3] = [&[0.7, 0.3], &[0.5, 0.0, 2.0, 1.5], &[0.0, 1e-300, 1.0]];
        for seed in 0..200u64 {
            let mut reference = ChaCha8Rng::seed_from_u64(seed);
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut words = HostWords(&mut rng);
            for step in 0..300u64 {
                let pick = (seed + step) as usize;
                match step % 3 {
                    0 => assert_eq!(
                        sampling::unit(&mut words).to_bits(),
                        reference.random::<f64>().to_bits()
                    ),
                    1 => {
                        let n = sizes[pick % sizes.len()];
                        assert_eq!(sampling::below(n, &mut words), reference.random_range(0..n));
                    }
                    _ => {
                        let w = weights[pick % weights.len()];
                        let total = w.iter().fold(0.0, |sum, x| sum + x);
                        let ours = sampling::weighted(w.len(), total, |i| w[i], &mut words);
                        assert_eq!(ours, rand_weighted(&mut reference, w), "{w:?}");
                    }
                }
            }
            assert_eq!(words.next_u32(), reference.next_u32(), "seed {seed}");
        }
    }
}
