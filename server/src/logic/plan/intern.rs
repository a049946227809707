//! Small helpers the planners share: a fast non-cryptographic hasher for their in-memory tables
//! (the Firefox/rustc "Fx" multiply-rotate hash; the keys are the planner's own, not an
//! adversary's), and a belief's identity and entropy over interned ids.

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
