//! How a sampled draw turns random words into a value, the same on both sides of the ABI.
//!
//! When the host samples a program (rather than replaying its choices), the guest draws from a
//! pool of 32-bit words the host fills from its seeded generator, one import call per pool
//! instead of one per draw. These functions turn the words into draws exactly as `rand` 0.9 turns
//! the words of the host's ChaCha8 generator into `random::<f64>()` and `random_range(0..n)` (a
//! test in the server checks it on many seeds), so a seed gives the same draws whichever side
//! does the arithmetic. The host uses them too, for a program that asks it for a draw directly.

/// A source of 32-bit random words, in the order the host's generator makes them.
pub trait Words {
    fn next_u32(&mut self) -> u32;

    /// Two words, the first as the low half (as a block generator makes a 64-bit word).
    #[inline]
    fn next_u64(&mut self) -> u64 {
        let low = self.next_u32() as u64;
        let high = self.next_u32() as u64;
        (high << 32) | low
    }
}

/// A float in [0, 1): the top 53 bits of a 64-bit word, scaled.
#[inline]
pub fn unit(words: &mut impl Words) -> f64 {
    (words.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// An integer in `0..n` (`n > 0`), by a widening multiply with one word, and a second word to
/// correct the rare biased case.
#[inline]
pub fn below(n: u32, words: &mut impl Words) -> u32 {
    let wide = |word: u32| (word as u64) * (n as u64);
    let first = wide(words.next_u32());
    let (mut result, low) = ((first >> 32) as u32, first as u32);
    if low > n.wrapping_neg() {
        let high = (wide(words.next_u32()) >> 32) as u32;
        result += low.checked_add(high).is_none() as u32;
    }
    result
}

/// An index drawn with probability proportional to `weights` (finite, non-negative, with the
/// finite positive sum `total`): a uniform point on `[0, total)` and the weight it falls in.
#[inline]
pub fn weighted(
    n: usize,
    total: f64,
    weight: impl Fn(usize) -> f64,
    words: &mut impl Words,
) -> usize {
    let mut target = unit(words) * total;
    let mut last = 0;
    for i in 0..n {
        let w = weight(i);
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
