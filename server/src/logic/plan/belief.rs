//! The belief: weighted particles over canonical states, identical particles merged into one
//! entry of their total weight, with the number of particles the entries stand for.
//!
//! Pure logic: queries (probabilities, entropy, effective sample size, the most likely states)
//! read the weights normalized; sampling takes the caller's random number generator.

use std::collections::BTreeMap;

use rand::Rng;
use sha2::{Digest, Sha256};

/// Weighted particles over canonical states, identical states merged.
///
/// Stored weights need not sum to one: every query normalizes, and [`Belief::normalize`]
/// rescales them in place. Only finite positive weights are ever stored.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Belief {
    weights: BTreeMap<Vec<u8>, f64>,
    particles: usize,
    /// The bytes of the distinct states held (what a memory budget is checked against).
    bytes: usize,
}

/// A belief's identity: a hash of its merged, normalized particle map, for the planner's closed
/// set. Weights are rounded to 2⁻³² before hashing, so that beliefs equal up to floating-point
/// noise share an identity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct BeliefId(pub [u8; 32]);

impl Belief {
    /// The empty belief (no particles).
    pub fn new() -> Belief {
        Belief::default()
    }

    /// Equally weighted particles, identical ones merged.
    pub fn from_particles<I: IntoIterator<Item = Vec<u8>>>(particles: I) -> Belief {
        let mut belief = Belief::new();
        for state in particles {
            belief.add(state, 1.0);
        }
        belief
    }

    /// Weighted particles, identical ones merged; each pair counts as one particle.
    pub fn from_weighted<I: IntoIterator<Item = (Vec<u8>, f64)>>(particles: I) -> Belief {
        let mut belief = Belief::new();
        for (state, weight) in particles {
            belief.add(state, weight);
        }
        belief
    }

    /// Adds one particle of `weight`, merged into the entry of an identical state. Weights that
    /// are not finite and positive carry no mass and are ignored (the particle is not counted).
    pub fn add(&mut self, state: Vec<u8>, weight: f64) {
        if !(weight.is_finite() && weight > 0.0) {
            return;
        }
        *self.entry(state) += weight;
        self.particles += 1;
    }

    /// The weight of `state`'s entry, made (and its bytes counted) when new.
    fn entry(&mut self, state: Vec<u8>) -> &mut f64 {
        use std::collections::btree_map::Entry;
        match self.weights.entry(state) {
            Entry::Occupied(e) => e.into_mut(),
            Entry::Vacant(e) => {
                self.bytes += e.key().len();
                e.insert(0.0)
            }
        }
    }

    /// The bytes of the distinct states held.
    pub fn bytes(&self) -> usize {
        self.bytes
    }

    /// Adds `count` identical particles of `weight` each (as `count` calls of [`Belief::add`]).
    pub fn add_many(&mut self, state: Vec<u8>, weight: f64, count: usize) {
        if count == 0 || !(weight.is_finite() && weight > 0.0) {
            return;
        }
        *self.entry(state) += weight * count as f64;
        self.particles += count;
    }

    /// Rescales the weights to sum to one and returns the total before; a belief of total zero is
    /// left empty.
    pub fn normalize(&mut self) -> f64 {
        let total = self.total_weight();
        if total > 0.0 && total.is_finite() {
            for weight in self.weights.values_mut() {
                *weight /= total;
            }
        } else {
            self.weights.clear();
            self.particles = 0;
            self.bytes = 0;
        }
        total
    }

    /// The sum of the stored weights.
    pub fn total_weight(&self) -> f64 {
        self.weights.values().sum()
    }

    /// How many particles the belief represents (merged ones included).
    pub fn particles(&self) -> usize {
        self.particles
    }

    /// How many distinct states carry weight.
    pub fn len(&self) -> usize {
        self.weights.len()
    }

    /// Whether no state carries weight.
    pub fn is_empty(&self) -> bool {
        self.weights.is_empty()
    }

    /// The normalized probability of `state` (0 for a state not in the belief).
    pub fn probability(&self, state: &[u8]) -> f64 {
        let total = self.total_weight();
        match self.weights.get(state) {
            Some(weight) if total > 0.0 => weight / total,
            _ => 0.0,
        }
    }

    /// The distinct states with their normalized probabilities, in byte order.
    pub fn iter(&self) -> impl Iterator<Item = (&[u8], f64)> + '_ {
        let total = self.total_weight();
        self.weights
            .iter()
            .map(move |(state, weight)| (state.as_slice(), weight / total))
    }

    /// The Shannon entropy of the normalized distribution, in nats.
    pub fn entropy(&self) -> f64 {
        -self
            .iter()
            .map(|(_, p)| if p > 0.0 { p * p.ln() } else { 0.0 })
            .sum::<f64>()
    }

    /// Kish's effective sample size of the merged weights, `1 / Σ pᵢ²`: the effective number of
    /// distinct states (N for N equally weighted distinct states, 1 for a point mass, 0 when
    /// empty).
    pub fn effective_sample_size(&self) -> f64 {
        let squares: f64 = self.iter().map(|(_, p)| p * p).sum();
        if squares > 0.0 {
            1.0 / squares
        } else {
            0.0
        }
    }

    /// The `k` most likely states with their normalized probabilities, most likely first (ties
    /// in byte order).
    pub fn top(&self, k: usize) -> Vec<(Vec<u8>, f64)> {
        let mut states: Vec<(Vec<u8>, f64)> =
            self.iter().map(|(state, p)| (state.to_vec(), p)).collect();
        states.sort_by(|a, b| b.1.total_cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
        states.truncate(k);
        states
    }

    /// A state drawn proportionally to its weight; None when the belief is empty.
    pub fn sample(&self, rng: &mut impl Rng) -> Option<&[u8]> {
        let total = self.total_weight();
        if total <= 0.0 {
            return None;
        }
        let mut target = rng.random::<f64>() * total;
        let mut last = None;
        for (state, weight) in &self.weights {
            if target < *weight {
                return Some(state);
            }
            target -= weight;
            last = Some(state.as_slice());
        }
        // Rounding can leave a sliver of `target` past the last entry.
        last
    }

    /// `n` states drawn proportionally to weight by systematic (low-variance) resampling: one
    /// uniform offset, `n` evenly spaced pointers into the cumulative weights. Each state appears
    /// ⌊n·p⌋ or ⌈n·p⌉ times. Empty when the belief is.
    pub fn resample(&self, n: usize, rng: &mut impl Rng) -> Vec<Vec<u8>> {
        let total = self.total_weight();
        if n == 0 || total <= 0.0 {
            return Vec::new();
        }
        let step = total / n as f64;
        let offset = rng.random::<f64>() * step;
        let mut out = Vec::with_capacity(n);
        let mut entries = self.weights.iter().peekable();
        let mut cumulative = 0.0;
        for i in 0..n {
            let pointer = offset + i as f64 * step;
            while let Some((state, weight)) = entries.peek() {
                if pointer < cumulative + **weight {
                    out.push(state.to_vec());
                    break;
                }
                cumulative += **weight;
                entries.next();
            }
            if out.len() <= i {
                // Rounding ran the pointer past the end: the last state takes it.
                let last = self.weights.keys().next_back().expect("non-empty");
                out.push(last.clone());
            }
        }
        out
    }

    /// The identity of the merged, normalized particle map (the particle count is not part of
    /// it).
    pub fn identity(&self) -> BeliefId {
        let mut hasher = Sha256::new();
        for (state, p) in self.iter() {
            hasher.update((state.len() as u64).to_le_bytes());
            hasher.update(state);
            let quantized = (p * 4_294_967_296.0).round() as u64;
            hasher.update(quantized.to_le_bytes());
        }
        BeliefId(hasher.finalize().into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn random_particles(rng: &mut ChaCha8Rng) -> Vec<(Vec<u8>, f64)> {
        let n = rng.random_range(1..60);
        let states = rng.random_range(1..8u8);
        (0..n)
            .map(|_| {
                let state = vec![rng.random_range(0..states), 7];
                (state, rng.random::<f64>() * 3.0 + 1e-3)
            })
            .collect()
    }

    #[test]
    fn weights_sum_to_one_after_normalization() {
        for seed in 0..200 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut belief = Belief::from_weighted(random_particles(&mut rng));
            belief.normalize();
            let sum: f64 = belief.weights.values().sum();
            assert!((sum - 1.0).abs() < 1e-12, "seed {seed}: sum {sum}");
            let queried: f64 = belief.iter().map(|(_, p)| p).sum();
            assert!((queried - 1.0).abs() < 1e-12, "seed {seed}");
        }
    }

    #[test]
    fn merging_identical_particles_keeps_the_distribution() {
        for seed in 0..200 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let particles = random_particles(&mut rng);
            let merged = Belief::from_weighted(particles.clone());
            // The distribution by hand, over the unmerged list.
            let total: f64 = particles.iter().map(|(_, w)| w).sum();
            for (state, _) in &particles {
                let expected: f64 = particles
                    .iter()
                    .filter(|(s, _)| s == state)
                    .map(|(_, w)| w / total)
                    .sum();
                assert!((merged.probability(state) - expected).abs() < 1e-12);
            }
            assert_eq!(merged.particles(), particles.len());
            let distinct: std::collections::BTreeSet<_> = particles.iter().map(|p| &p.0).collect();
            assert_eq!(merged.len(), distinct.len());
            // Order of insertion does not matter; neither does normalization.
            let mut reversed = Belief::from_weighted(particles.into_iter().rev());
            assert_eq!(reversed.identity(), merged.identity());
            reversed.normalize();
            assert_eq!(reversed.identity(), merged.identity());
        }
    }

    #[test]
    fn entropy_ess_and_top() {
        let uniform = Belief::from_particles((0..4u8).map(|s| vec![s]));
        assert!((uniform.entropy() - 4f64.ln()).abs() < 1e-12);
        assert!((uniform.effective_sample_size() - 4.0).abs() < 1e-12);
        let point = Belief::from_particles(vec![vec![1], vec![1], vec![1]]);
        assert_eq!(point.entropy(), 0.0);
        assert_eq!(point.effective_sample_size(), 1.0);
        assert_eq!(point.particles(), 3);
        let skewed = Belief::from_weighted(vec![(vec![0], 1.0), (vec![1], 3.0), (vec![2], 1.0)]);
        assert_eq!(
            skewed.top(2),
            vec![(vec![1], 0.6), (vec![0], 0.2)],
            "most likely first, ties in byte order"
        );
        assert!(Belief::new().is_empty());
        assert_eq!(Belief::new().effective_sample_size(), 0.0);
    }

    #[test]
    fn ignores_massless_particles_and_empties_on_zero_total() {
        let mut belief = Belief::new();
        belief.add(vec![0], 0.0);
        belief.add(vec![1], f64::NAN);
        belief.add(vec![2], -1.0);
        assert!(belief.is_empty());
        assert_eq!(belief.particles(), 0);
        assert_eq!(belief.normalize(), 0.0);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        assert_eq!(belief.sample(&mut rng), None);
        assert!(belief.resample(5, &mut rng).is_empty());
    }

    #[test]
    fn sampling_and_resampling_follow_the_weights() {
        let belief = Belief::from_weighted(vec![(vec![0], 0.25), (vec![1], 0.75)]);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let draws = 20_000;
        let ones = (0..draws)
            .filter(|_| belief.sample(&mut rng) == Some(&[1][..]))
            .count();
        assert!((ones as f64 / draws as f64 - 0.75).abs() < 0.02);
        for seed in 0..50 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let drawn = belief.resample(1000, &mut rng);
            assert_eq!(drawn.len(), 1000);
            assert_eq!(drawn.iter().filter(|s| s[0] == 1).count(), 750);
        }
    }
}
