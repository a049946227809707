//! Small helpers the planners share: a fast non-cryptographic hasher for their in-memory tables
//! (the Firefox/rustc "Fx" multiply-rotate hash; the keys are the planner's own, not an
//! adversary's) and an interner that gives each distinct canonical byte string a dense `u32` id
//! for the duration of one planner call.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// The Fx hash: fast on short keys, not DoS-resistant (fine for tables of one planner call).
#[derive(Clone, Copy, Default)]
pub struct FxHasher {
    hash: u64,
}

const SEED: u64 = 0x51_7c_c1_b7_27_22_0a_95;

impl FxHasher {
    #[inline]
    fn add(&mut self, word: u64) {
        self.hash = (self.hash.rotate_left(5) ^ word).wrapping_mul(SEED);
    }
}

impl Hasher for FxHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        let (chunks, rest) = bytes.as_chunks::<8>();
        for chunk in chunks {
            self.add(u64::from_le_bytes(*chunk));
        }
        if !rest.is_empty() {
            let mut word = [0u8; 8];
            word[..rest.len()].copy_from_slice(rest);
            self.add(u64::from_le_bytes(word));
        }
    }

    #[inline]
    fn write_u8(&mut self, i: u8) {
        self.add(u64::from(i));
    }

    #[inline]
    fn write_u32(&mut self, i: u32) {
        self.add(u64::from(i));
    }

    #[inline]
    fn write_u64(&mut self, i: u64) {
        self.add(i);
    }

    #[inline]
    fn write_usize(&mut self, i: usize) {
        self.add(i as u64);
    }

    #[inline]
    fn finish(&self) -> u64 {
        self.hash
    }
}

/// A `HashMap` with the Fx hash.
pub type FxHashMap<K, V> = HashMap<K, V, BuildHasherDefault<FxHasher>>;

/// Dense ids for distinct byte strings, in order of first sight.
#[derive(Default)]
pub struct Interner {
    ids: FxHashMap<Vec<u8>, u32>,
    values: Vec<Vec<u8>>,
}

impl Interner {
    /// The id of an owned `value`, and whether it was first seen now.
    pub fn id_owned_new(&mut self, value: Vec<u8>) -> (u32, bool) {
        if let Some(&id) = self.ids.get(&value) {
            return (id, false);
        }
        (self.insert(value), true)
    }

    /// The id of `value` if it has one.
    pub fn find(&self, value: &[u8]) -> Option<u32> {
        self.ids.get(value).copied()
    }

    fn insert(&mut self, value: Vec<u8>) -> u32 {
        let id = u32::try_from(self.values.len()).expect("fewer than 2³² distinct values");
        self.ids.insert(value.clone(), id);
        self.values.push(value);
        id
    }

    /// The bytes of `id`.
    pub fn get(&self, id: u32) -> &[u8] {
        &self.values[id as usize]
    }
}

/// A 64-bit identity of a belief over interned ids: its sorted (id, weight) pairs, weights
/// rounded to 2⁻³² so that beliefs equal up to floating-point noise share it.
pub fn belief_key(entries: &[(u32, f64)]) -> u64 {
    let mut h = FxHasher::default();
    for &(id, p) in entries {
        h.write_u32(id);
        h.write_u64((p * 4_294_967_296.0).round() as u64);
    }
    // A final avalanche (splitmix64), so that nearby inputs spread over the table.
    let mut z = h.finish().wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The Shannon entropy (nats) of normalized weights.
pub fn entropy(entries: &[(u32, f64)]) -> f64 {
    -entries
        .iter()
        .map(|&(_, p)| if p > 0.0 { p * p.ln() } else { 0.0 })
        .sum::<f64>()
}
