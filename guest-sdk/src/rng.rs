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
