//! The `Rng` model programs draw from (the analog of `pyro.sample` in the paper's code).
//!
//! Every discrete draw (`bernoulli`, `categorical`, `uniform_int`, `choice`) is one *choice point*
//! with known weights, answered by whoever runs the program: in the sandbox, the host, which
//! either replays a prefix of choices to enumerate the program exactly (every draw then asks the
//! host) or samples it (the draw is then made here, from the host's seeded random words: see
//! [`crate::sampling`]); natively, a [`ChoiceSource`]. Continuous draws (`uniform`, `normal`) are
//! reported as such, and a program that makes one can only be sampled, not enumerated.
//!
//! Bad arguments (a probability outside [0, 1], negative or all-zero weights, an empty slice) are
//! the program's bug: they panic with a message that says which call and which value.

/// What answers a program's draws when it runs natively (the sandbox answers them on wasm).
pub trait ChoiceSource {
    /// Picks an index with probability proportional to `weights` (finite, non-negative, not all
    /// zero: `Rng` checks this before asking).
    fn choose(&mut self, weights: &[f64]) -> usize;
    /// Picks an index uniformly among `n > 0`.
    fn choose_uniform(&mut self, n: u32) -> u32;
    /// A uniform float in [0, 1).
    fn uniform01(&mut self) -> f64;
    /// The next choice point is draw site `site` of the program's source (a fitting build's
    /// tag, see [`Rng::__fit_bernoulli`]); a source that does not fit ignores it.
    fn site(&mut self, _site: u32) {}
}

/// The source of all randomness in a model program.
pub struct Rng {
    #[cfg(not(target_arch = "wasm32"))]
    source: Box<dyn ChoiceSource>,
    #[cfg(target_arch = "wasm32")]
    _private: (),
}

impl Rng {
    /// An `Rng` backed by the host; only the export glue makes one.
    #[cfg(target_arch = "wasm32")]
    #[doc(hidden)]
    pub fn __from_host() -> Rng {
        Rng { _private: () }
    }

    /// An `Rng` that asks `source` (native builds: benchmarks and tests).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn native(source: Box<dyn ChoiceSource>) -> Rng {
        Rng { source }
    }

    #[inline]
    fn choose_weighted(&mut self, weights: &[f64]) -> usize {
        #[cfg(target_arch = "wasm32")]
        {
            if crate::abi::guest::sampled() {
                let total = weights.iter().fold(0.0, |sum, w| sum + w);
                let words = &mut crate::abi::guest::PoolWords;
                crate::sampling::weighted(weights.len(), total, |i| weights[i], words)
            } else {
                crate::abi::guest::choose(weights)
            }
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            self.source.choose(weights)
        }
    }

    #[inline]
    fn choose_uniform(&mut self, n: u32) -> u32 {
        #[cfg(target_arch = "wasm32")]
        {
            if crate::abi::guest::sampled() {
                crate::sampling::below(n, &mut crate::abi::guest::PoolWords)
            } else {
                crate::abi::guest::choose_uniform(n)
            }
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            self.source.choose_uniform(n)
        }
    }

    #[inline]
    fn uniform01(&mut self) -> f64 {
        #[cfg(target_arch = "wasm32")]
        {
            if crate::abi::guest::sampled() {
                crate::sampling::unit(&mut crate::abi::guest::PoolWords)
            } else {
                crate::abi::guest::uniform01()
            }
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            self.source.uniform01()
        }
    }

    /// `true` with probability `p` (a choice point with weights `[1 - p, p]`).
    #[inline]
    pub fn bernoulli(&mut self, p: f64) -> bool {
        assert!(
            (0.0..=1.0).contains(&p),
            "Rng::bernoulli: probability must be in [0, 1], got {p}"
        );
        self.choose_weighted(&[1.0 - p, p]) == 1
    }

    /// An index in `0..weights.len()` drawn with probability proportional to `weights`.
    pub fn categorical(&mut self, weights: &[f64]) -> usize {
        check_weights(weights);
        self.choose_weighted(weights)
    }

    /// Tags the next choice point as draw site `site` (asked of the host only when it records
    /// the choices).
    #[inline]
    fn tag(&mut self, site: u32) {
        #[cfg(target_arch = "wasm32")]
        {
            if !crate::abi::guest::sampled() {
                crate::abi::guest::site(site);
            }
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            self.source.site(site);
        }
    }

    /// [`Rng::bernoulli`] at draw site `site`: what the server's fitting build of a program
    /// calls in place of `bernoulli` (the LLM never sees it), so that the host knows which
    /// place in the source each choice point's probability came from.
    #[doc(hidden)]
    #[inline]
    pub fn __fit_bernoulli(&mut self, site: u32, p: f64) -> bool {
        self.tag(site);
        self.bernoulli(p)
    }

    /// [`Rng::categorical`] at draw site `site` (see [`Rng::__fit_bernoulli`]).
    #[doc(hidden)]
    pub fn __fit_categorical(&mut self, site: u32, weights: &[f64]) -> usize {
        self.tag(site);
        self.categorical(weights)
    }

    /// An integer drawn uniformly from `low..=high` (both ends included).
    #[inline]
    pub fn uniform_int(&mut self, low: i64, high: i64) -> i64 {
        assert!(low <= high, "Rng::uniform_int: empty range {low}..={high}");
        let span = (high as i128) - (low as i128) + 1;
        assert!(
            span <= crate::abi::MAX_CHOICES as i128,
            "Rng::uniform_int: range {low}..={high} has more than {} values",
            crate::abi::MAX_CHOICES
        );
        low + self.choose_uniform(span as u32) as i64
    }

    /// One of `items`, drawn uniformly.
    #[inline]
    pub fn choice<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        assert!(!items.is_empty(), "Rng::choice: empty slice");
        assert!(
            items.len() <= crate::abi::MAX_CHOICES as usize,
            "Rng::choice: more than {} items",
            crate::abi::MAX_CHOICES
        );
        &items[self.choose_uniform(items.len() as u32) as usize]
    }

    /// A float drawn uniformly from `[low, high)` (a continuous draw: the program can then only
    /// be sampled, not enumerated).
    #[inline]
    pub fn uniform(&mut self, low: f64, high: f64) -> f64 {
        assert!(
            low.is_finite() && high.is_finite() && low <= high,
            "Rng::uniform: bad range [{low}, {high})"
        );
        low + (high - low) * self.uniform01()
    }

    /// A float drawn from a normal distribution (Box-Muller over two continuous draws).
    pub fn normal(&mut self, mean: f64, std_dev: f64) -> f64 {
        assert!(
            mean.is_finite() && std_dev.is_finite() && std_dev >= 0.0,
            "Rng::normal: bad parameters mean {mean}, std_dev {std_dev}"
        );
        let u1 = 1.0 - self.uniform01(); // in (0, 1]
        let u2 = self.uniform01();
        mean + std_dev * (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

fn check_weights(weights: &[f64]) {
    assert!(!weights.is_empty(), "Rng::categorical: no weights");
    assert!(
        weights.len() <= crate::abi::MAX_CHOICES as usize,
        "Rng::categorical: more than {} weights",
        crate::abi::MAX_CHOICES
    );
    let mut total = 0.0;
    for (i, &w) in weights.iter().enumerate() {
        assert!(
            w.is_finite() && w >= 0.0,
            "Rng::categorical: weight {i} is {w}; weights must be finite and non-negative"
        );
        total += w;
    }
    assert!(total > 0.0, "Rng::categorical: all weights are zero");
    assert!(
        total.is_finite(),
        "Rng::categorical: the weights sum to more than the largest float"
    );
}

#[cfg(test)]
mod tests {
    use std::cell::RefCell;
    use std::panic::{catch_unwind, AssertUnwindSafe};
    use std::rc::Rc;

    use rand::{RngCore, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::sampling::{self, Words};

    /// The host's sampling mode, natively: a seeded generator's words turned into draws by
    /// [`crate::sampling`], as the guest does on wasm.
    struct Seeded(ChaCha8Rng);

    impl Words for Seeded {
        fn next_u32(&mut self) -> u32 {
            self.0.next_u32()
        }
    }

    impl ChoiceSource for Seeded {
        fn choose(&mut self, weights: &[f64]) -> usize {
            let total = weights.iter().fold(0.0, |sum, w| sum + w);
            sampling::weighted(weights.len(), total, |i| weights[i], self)
        }
        fn choose_uniform(&mut self, n: u32) -> u32 {
            sampling::below(n, self)
        }
        fn uniform01(&mut self) -> f64 {
            sampling::unit(self)
        }
    }

    fn seeded(seed: u64) -> Rng {
        Rng::native(Box::new(Seeded(ChaCha8Rng::seed_from_u64(seed))))
    }

    /// What an `Rng` asked its source.
    #[derive(Debug, PartialEq)]
    enum Ask {
        Choose(Vec<f64>),
        Uniform(u32),
        Unit,
        Site(u32),
    }

    /// Records every question and answers the last alternative (or 0.75 for a float).
    struct Recorder(Rc<RefCell<Vec<Ask>>>);

    impl ChoiceSource for Recorder {
        fn choose(&mut self, weights: &[f64]) -> usize {
            self.0.borrow_mut().push(Ask::Choose(weights.to_vec()));
            weights.len() - 1
        }
        fn choose_uniform(&mut self, n: u32) -> u32 {
            self.0.borrow_mut().push(Ask::Uniform(n));
            n - 1
        }
        fn uniform01(&mut self) -> f64 {
            self.0.borrow_mut().push(Ask::Unit);
            0.75
        }
        fn site(&mut self, site: u32) {
            self.0.borrow_mut().push(Ask::Site(site));
        }
    }

    fn recorder() -> (Rng, Rc<RefCell<Vec<Ask>>>) {
        let asks = Rc::new(RefCell::new(Vec::new()));
        (Rng::native(Box::new(Recorder(asks.clone()))), asks)
    }

    /// One draw of every kind, as bits (floats compared exactly).
    fn draws(rng: &mut Rng, n: usize) -> Vec<u64> {
        let items = ["a", "b", "c"];
        let mut out = Vec::new();
        for _ in 0..n {
            out.push(rng.bernoulli(0.3) as u64);
            out.push(rng.categorical(&[0.2, 0.0, 0.5, 0.3]) as u64);
            out.push(rng.uniform_int(-5, 5) as u64);
            let item = rng.choice(&items);
            out.push(items.iter().position(|i| i == item).unwrap() as u64);
            out.push(rng.uniform(-1.0, 1.0).to_bits());
            out.push(rng.normal(2.0, 0.5).to_bits());
        }
        out
    }

    #[test]
    fn a_seed_gives_the_same_draws_and_different_seeds_different_ones() {
        let runs: Vec<Vec<u64>> = (0..20).map(|seed| draws(&mut seeded(seed), 50)).collect();
        for (seed, run) in runs.iter().enumerate() {
            assert_eq!(&draws(&mut seeded(seed as u64), 50), run, "seed {seed}");
            assert!(
                runs[seed + 1..].iter().all(|other| other != run),
                "seed {seed}"
            );
        }
    }

    /// Whether `count` of `n` draws is within four standard errors of probability `p`.
    fn near(count: usize, n: usize, p: f64) -> bool {
        let frequency = count as f64 / n as f64;
        (frequency - p).abs() <= 4.0 * (p * (1.0 - p) / n as f64).sqrt()
    }

    #[test]
    fn bernoulli_is_true_with_its_probability() {
        let n = 20_000;
        for (seed, p) in [0.05, 0.3, 0.5, 0.9].into_iter().enumerate() {
            let mut rng = seeded(seed as u64);
            let trues = (0..n).filter(|_| rng.bernoulli(p)).count();
            assert!(near(trues, n, p), "p {p}: {trues} of {n}");
        }
        let mut rng = seeded(9);
        assert!((0..1000).all(|_| !rng.bernoulli(0.0)));
        assert!((0..1000).all(|_| rng.bernoulli(1.0)));
    }

    #[test]
    fn categorical_draws_in_proportion_to_unnormalised_weights() {
        let weights = [2.0, 0.0, 5.0, 13.0];
        let n = 40_000;
        let mut rng = seeded(3);
        let mut counts = [0usize; 4];
        for _ in 0..n {
            counts[rng.categorical(&weights)] += 1;
        }
        assert_eq!(counts[1], 0, "a zero weight was drawn");
        for (count, w) in counts.iter().zip(weights) {
            assert!(near(*count, n, w / 20.0), "{counts:?}");
        }
        assert!((0..100).all(|_| rng.categorical(&[0.0, 0.0, 4.0]) == 2));
    }

    #[test]
    fn uniform_int_covers_both_ends_of_its_range_evenly() {
        let n = 30_000;
        let mut rng = seeded(5);
        let mut counts = [0usize; 5];
        for _ in 0..n {
            let value = rng.uniform_int(-2, 2);
            assert!((-2..=2).contains(&value), "{value}");
            counts[(value + 2) as usize] += 1;
        }
        assert!(counts.iter().all(|&c| near(c, n, 0.2)), "{counts:?}");
        assert!((0..100).all(|_| rng.uniform_int(7, 7) == 7));
        // Ranges at the ends of i64 do not overflow.
        let top = rng.uniform_int(i64::MAX - 1, i64::MAX);
        assert!(top >= i64::MAX - 1);
        let span = crate::abi::MAX_CHOICES as i64;
        let bottom = rng.uniform_int(i64::MIN, i64::MIN + span - 1);
        assert!(bottom < i64::MIN + span);
    }

    #[test]
    fn choice_picks_every_item_of_the_slice() {
        let items = [10, 20, 30, 40];
        let mut rng = seeded(6);
        let mut seen = [false; 4];
        for _ in 0..200 {
            let item = rng.choice(&items);
            let index = items.iter().position(|i| std::ptr::eq(i, item)).unwrap();
            seen[index] = true;
        }
        assert_eq!(seen, [true; 4]);
        assert_eq!(*rng.choice(&["only"]), "only");
    }

    #[test]
    fn uniform_and_normal_have_their_range_mean_and_spread() {
        let n = 20_000;
        let mut rng = seeded(8);
        let values: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 5.0)).collect();
        assert!(values.iter().all(|v| (-3.0..5.0).contains(v)));
        let mean = values.iter().sum::<f64>() / n as f64;
        // The uniform's standard deviation is 8 / sqrt(12).
        assert!((mean - 1.0).abs() < 4.0 * (8.0 / 12f64.sqrt()) / (n as f64).sqrt());
        assert_eq!(rng.uniform(2.5, 2.5), 2.5);

        let values: Vec<f64> = (0..n).map(|_| rng.normal(10.0, 2.0)).collect();
        let mean = values.iter().sum::<f64>() / n as f64;
        let variance = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        assert!(
            (mean - 10.0).abs() < 4.0 * 2.0 / (n as f64).sqrt(),
            "mean {mean}"
        );
        assert!(
            (variance.sqrt() - 2.0).abs() < 0.05,
            "standard deviation {}",
            variance.sqrt()
        );
        let within_one = values.iter().filter(|v| (*v - 10.0).abs() < 2.0).count();
        assert!(
            near(within_one, n, 0.6827),
            "{within_one} within one deviation"
        );
        assert!(values.iter().all(|v| v.is_finite()));
        assert_eq!(rng.normal(-1.0, 0.0), -1.0);
    }

    #[test]
    fn each_draw_asks_its_source_one_choice_point() {
        let (mut rng, asks) = recorder();
        assert!(rng.bernoulli(0.25));
        assert_eq!(rng.categorical(&[1.0, 2.0, 3.0]), 2);
        assert_eq!(rng.uniform_int(10, 14), 14);
        assert_eq!(*rng.choice(&['x', 'y']), 'y');
        assert_eq!(rng.uniform(2.0, 4.0), 3.5);
        rng.normal(0.0, 1.0);
        assert_eq!(
            *asks.borrow(),
            [
                Ask::Choose(vec![0.75, 0.25]),
                Ask::Choose(vec![1.0, 2.0, 3.0]),
                Ask::Uniform(5),
                Ask::Uniform(2),
                Ask::Unit,
                Ask::Unit,
                Ask::Unit,
            ]
        );
    }

    #[test]
    fn a_fitting_draw_names_its_site_just_before_its_choice_point() {
        let (mut rng, asks) = recorder();
        assert!(rng.__fit_bernoulli(4, 0.5));
        assert_eq!(rng.__fit_categorical(9, &[1.0, 0.0]), 1);
        rng.bernoulli(0.5);
        assert_eq!(
            *asks.borrow(),
            [
                Ask::Site(4),
                Ask::Choose(vec![0.5, 0.5]),
                Ask::Site(9),
                Ask::Choose(vec![1.0, 0.0]),
                Ask::Choose(vec![0.5, 0.5]),
            ]
        );
    }

    /// The panic message of `draw`, which must panic before asking the source anything.
    fn refusal(draw: impl FnOnce(&mut Rng)) -> String {
        let (mut rng, asks) = recorder();
        let payload = catch_unwind(AssertUnwindSafe(|| draw(&mut rng))).unwrap_err();
        assert!(asks.borrow().is_empty(), "asked {:?}", asks.borrow());
        match payload.downcast::<String>() {
            Ok(message) => *message,
            Err(payload) => payload.downcast::<&str>().unwrap().to_string(),
        }
    }

    /// A draw made on an `Rng` for its refusal.
    type Draw = Box<dyn FnOnce(&mut Rng)>;

    #[test]
    fn bad_arguments_panic_naming_the_call_and_the_value() {
        let too_many = vec![1.0; crate::abi::MAX_CHOICES as usize + 1];
        let cases: [(Draw, &str); 14] = [
            (
                Box::new(|r| {
                    let _ = r.bernoulli(1.5);
                }),
                "Rng::bernoulli: probability must be in [0, 1], got 1.5",
            ),
            (
                Box::new(|r| {
                    let _ = r.bernoulli(-0.1);
                }),
                "got -0.1",
            ),
            (
                Box::new(|r| {
                    let _ = r.bernoulli(f64::NAN);
                }),
                "got NaN",
            ),
            (
                Box::new(|r| {
                    let _ = r.categorical(&[]);
                }),
                "Rng::categorical: no weights",
            ),
            (
                Box::new(|r| {
                    let _ = r.categorical(&[1.0, -1.0]);
                }),
                "weight 1 is -1",
            ),
            (
                Box::new(|r| {
                    let _ = r.categorical(&[f64::INFINITY]);
                }),
                "weight 0 is inf",
            ),
            (
                Box::new(|r| {
                    let _ = r.categorical(&[0.0, 0.0]);
                }),
                "all weights are zero",
            ),
            (
                Box::new(|r| {
                    let _ = r.categorical(&[f64::MAX, f64::MAX]);
                }),
                "sum to more than",
            ),
            (
                Box::new(move |r| {
                    let _ = r.categorical(&too_many);
                }),
                "more than 65536 weights",
            ),
            (
                Box::new(|r| {
                    let _ = r.uniform_int(3, 2);
                }),
                "Rng::uniform_int: empty range 3..=2",
            ),
            (
                Box::new(|r| {
                    let _ = r.uniform_int(0, 65_536);
                }),
                "0..=65536 has more than 65536 values",
            ),
            (
                Box::new(|r| {
                    let _ = r.choice::<u8>(&[]);
                }),
                "Rng::choice: empty slice",
            ),
            (
                Box::new(|r| {
                    let _ = r.uniform(1.0, f64::INFINITY);
                }),
                "Rng::uniform: bad range [1, inf)",
            ),
            (
                Box::new(|r| {
                    let _ = r.normal(0.0, -1.0);
                }),
                "Rng::normal: bad parameters mean 0, std_dev -1",
            ),
        ];
        for (draw, expected) in cases {
            let message = refusal(draw);
            assert!(message.contains(expected), "{message:?} lacks {expected:?}");
        }
        assert!(refusal(|r| {
            let _ = r.uniform_int(i64::MIN, i64::MAX);
        })
        .contains("more than"));
    }
}
