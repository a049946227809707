//! Thompson sampling over Beta distributions: draw one value from each arm's Beta(α, β) and
//! pick the largest. Pure; the caller supplies the random number generator.

use rand_distr::{Beta, Distribution};

/// The index of the arm whose draw is largest (the first on a tie). Arms with parameters Beta
/// cannot take (not finite, or not positive) draw 0. Panics on an empty slice.
pub fn select<R: rand::Rng + ?Sized>(arms: &[(f64, f64)], rng: &mut R) -> usize {
    assert!(!arms.is_empty(), "Thompson sampling needs at least one arm");
    let mut best = (0, f64::NEG_INFINITY);
    for (i, &(alpha, beta)) in arms.iter().enumerate() {
        let draw = match Beta::new(alpha, beta) {
            Ok(d) => d.sample(rng),
            Err(_) => 0.0,
        };
        if draw > best.1 {
            best = (i, draw);
        }
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn the_same_seed_picks_the_same_arms() {
        let arms = [(3.0, 5.0), (5.0, 3.0), (1.0, 1.0)];
        let picks = |seed| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            (0..20).map(|_| select(&arms, &mut rng)).collect::<Vec<_>>()
        };
        assert_eq!(picks(3), picks(3));
    }

    #[test]
    fn a_single_arm_is_always_chosen() {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        assert_eq!(select(&[(1.0, 26.0)], &mut rng), 0);
        assert_eq!(select(&[(f64::NAN, 1.0)], &mut rng), 0);
    }
}
