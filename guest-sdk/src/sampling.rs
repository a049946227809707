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

#[cfg(test)]
mod tests {
    use rand::{Rng as _, RngCore, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;

    /// Words from a list, counting how many were drawn.
    struct Script {
        words: Vec<u32>,
        drawn: usize,
    }

    impl Script {
        fn new(words: &[u32]) -> Script {
            Script {
                words: words.to_vec(),
                drawn: 0,
            }
        }
    }

    impl Words for Script {
        fn next_u32(&mut self) -> u32 {
            let word = self.words[self.drawn];
            self.drawn += 1;
            word
        }
    }

    /// The host's generator as a source of words.
    struct Host(ChaCha8Rng);

    impl Words for Host {
        fn next_u32(&mut self) -> u32 {
            self.0.next_u32()
        }
    }

    #[test]
    fn a_64_bit_word_takes_its_low_half_first() {
        let mut words = Script::new(&[0x1111_2222, 0x3333_4444]);
        assert_eq!(words.next_u64(), 0x3333_4444_1111_2222);
    }

    #[test]
    fn unit_covers_zero_up_to_but_not_including_one() {
        assert_eq!(unit(&mut Script::new(&[0, 0])), 0.0);
        assert_eq!(unit(&mut Script::new(&[0, 1 << 31])), 0.5);
        let top = unit(&mut Script::new(&[u32::MAX, u32::MAX]));
        assert_eq!(top, 1.0 - f64::EPSILON / 2.0);
        assert!(top < 1.0);
    }

    #[test]
    fn below_stays_below_n_and_asks_a_second_word_only_in_the_biased_case() {
        for n in [1, 2, 3, 10, 1 << 16, u32::MAX] {
            for word in [0, 1, 0x5555_5555, 0x8000_0000, u32::MAX] {
                let mut words = Script::new(&[word, u32::MAX]);
                assert!(below(n, &mut words) < n, "n {n}, word {word:#x}");
            }
        }
        assert_eq!(below(1, &mut Script::new(&[u32::MAX])), 0);
        // n = 3: the word 0x5555_5555 leaves 0xFFFF_FFFF in the low half, above 2^32 - 3, so a
        // second word decides whether the result carries into 1.
        let mut words = Script::new(&[0x5555_5555, 0]);
        assert_eq!(below(3, &mut words), 0);
        assert_eq!(words.drawn, 2);
        let mut words = Script::new(&[0x5555_5555, u32::MAX]);
        assert_eq!(below(3, &mut words), 1);
        assert_eq!(words.drawn, 2);
        // An unbiased case takes one word.
        let mut words = Script::new(&[u32::MAX]);
        assert_eq!(below(3, &mut words), 2);
        assert_eq!(words.drawn, 1);
    }

    #[test]
    fn weighted_skips_zero_weights_at_both_ends() {
        let weights = [0.0, 2.0, 1.0, 0.0];
        let pick = |words: &[u32], total: f64| {
            weighted(
                weights.len(),
                total,
                |i| weights[i],
                &mut Script::new(words),
            )
        };
        // The lowest point falls in the first positive weight, the highest in the last.
        assert_eq!(pick(&[0, 0], 3.0), 1);
        assert_eq!(pick(&[u32::MAX, u32::MAX], 3.0), 2);
        // Half of 3.0 is 1.5, inside the weight 2.0.
        assert_eq!(pick(&[0, 1 << 31], 3.0), 1);
        // A total rounded above the weights' sum lands past them: the last positive weight.
        assert_eq!(pick(&[u32::MAX, u32::MAX], 4.0), 2);
        // A point exactly on a boundary belongs to the weight that starts there.
        let even = [1.0, 1.0];
        assert_eq!(
            weighted(2, 2.0, |i| even[i], &mut Script::new(&[0, 1 << 31])),
            1
        );
    }

    /// The module's promise: from the same generator, the same draws as `rand` 0.9 makes.
    #[test]
    fn draws_are_the_draws_rand_makes_from_the_same_generator() {
        let sizes = [1, 2, 3, 7, 100, 65_536, 3_000_000_000, u32::MAX];
        for seed in 0..50u64 {
            let mut reference = ChaCha8Rng::seed_from_u64(seed);
            let mut words = Host(ChaCha8Rng::seed_from_u64(seed));
            for step in 0..200 {
                if step % 2 == 0 {
                    let ours = unit(&mut words);
                    assert_eq!(ours.to_bits(), reference.random::<f64>().to_bits());
                } else {
                    let n = sizes[(seed as usize + step) % sizes.len()];
                    assert_eq!(below(n, &mut words), reference.random_range(0..n), "n {n}");
                }
            }
            // Both consumed the same number of words.
            assert_eq!(words.next_u32(), reference.next_u32(), "seed {seed}");
        }
    }

    #[test]
    fn weighted_draws_follow_the_weights() {
        let weights = [1.0, 0.0, 3.0, 6.0];
        let mut words = Host(ChaCha8Rng::seed_from_u64(11));
        let draws = 40_000;
        let mut counts = [0usize; 4];
        for _ in 0..draws {
            counts[weighted(4, 10.0, |i| weights[i], &mut words)] += 1;
        }
        assert_eq!(counts[1], 0);
        for (count, w) in counts.iter().zip(weights) {
            let p = w / 10.0;
            let error = 4.0 * (p * (1.0 - p) / draws as f64).sqrt();
            let frequency = *count as f64 / draws as f64;
            assert!((frequency - p).abs() <= error, "{counts:?}");
        }
    }
}
