//! The model's answers as the planners ask for them during one call: states and observations
//! interned to dense ids, and each condition's exact distribution (where the model can enumerate
//! it) fetched once and kept for the call; a condition that cannot be enumerated is sampled at
//! every use (`rollouts` samples when a distribution is wanted, one when a draw is).
//!
//! It also gathers what the planners share on top of those answers: an action's determinized
//! branches from a categorical belief ([`Queries::branches`]), a belief resampled down to a
//! number of states ([`resample_down`]), and the range of the rewards the call looked at (what
//! a plan answer reports as the rewards within the planner's reach).
//!
//! What the model answered is also remembered from one call to the next ([`PlanMemory`], which
//! the model holds between calls): the exact answers by the ids of a memory-wide interner, so a
//! later call asks the model only about conditions no earlier call met, and translates the rest
//! from memory-wide ids to its own. A call's own ids are handed out in the order a call starting
//! empty would hand them out, so its answer never depends on what earlier calls remembered (a
//! session restored from the store plans exactly as the one that stayed in memory).
//!
//! Pure logic over [`Model`]; draws from exact distributions use the caller's random number
//! generator.

use rand::Rng;

use super::intern::{FxHashMap, Interner};
use super::Model;

/// A condition's answer: exact (kept for the call), or not enumerable (sampled at every use).
#[derive(Clone)]
enum Known<T> {
    Exact(T),
    Sampled,
}

/// The (reward, done) of one (s, a, s'): the probability of each done flag and the reward mass
/// E[r · 1{done = flag}] with it, indexed by the flag.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RewardSplit {
    pub mass: [f64; 2],
    pub reward: [f64; 2],
}

impl RewardSplit {
    fn from_outcomes(outcomes: &[((f64, bool), f64)]) -> RewardSplit {
        let mut split = RewardSplit::default();
        for &((r, done), p) in outcomes {
            if p.is_finite() && p > 0.0 {
                split.mass[usize::from(done)] += p;
                split.reward[usize::from(done)] += p * r;
            }
        }
        split
    }
}

/// Per (state, action): the outcome ids with their probabilities.
type Table = FxHashMap<(u32, u32), Known<Vec<(u32, f64)>>>;

/// The model's exact answers kept from one planner call to the next, by memory-wide ids: what a
/// session's model holds between calls ([`Model::take_plan_memory`]). Bounded: a call that ends
/// holding more than [`PlanMemory::BUDGET_BYTES`] gives back an empty memory (a wide belief's
/// search, typically the first of an episode, is not worth its bytes to a session kept in
/// memory; the narrow beliefs after it are what gain).
#[derive(Default)]
pub struct PlanMemory {
    states: Interner,
    observations: Interner,
    transitions: Table,
    observe: Table,
    rewards: FxHashMap<(u32, u32, u32), Known<RewardSplit>>,
    bytes: usize,
}

impl PlanMemory {
    /// The most a memory keeps (estimated) after a call.
    pub const BUDGET_BYTES: usize = 3 << 20;

    /// An estimate of the bytes held.
    pub fn bytes(&self) -> usize {
        self.bytes
    }

    fn intern_state(&mut self, value: Vec<u8>) -> u32 {
        intern_counted(&mut self.states, &mut self.bytes, value)
    }

    fn intern_observation(&mut self, value: Vec<u8>) -> u32 {
        intern_counted(&mut self.observations, &mut self.bytes, value)
    }

    fn note_outcomes(&mut self, known: &Known<Vec<(u32, f64)>>) {
        self.bytes += 48
            + match known {
                Known::Exact(outcomes) => 16 * outcomes.len(),
                Known::Sampled => 0,
            };
    }
}

/// `value`'s id in `ids`, adding what a value seen first now holds (the interner keeps it as a
/// key and as a value) to `bytes`.
fn intern_counted(ids: &mut Interner, bytes: &mut usize, value: Vec<u8>) -> u32 {
    let (id, new) = ids.id_owned_new(value);
    if new {
        *bytes += 2 * ids.get(id).len() + 64;
    }
    id
}

/// One call's own ids for memory-wide ones, handed out in order of first use.
#[derive(Default)]
struct LocalIds {
    global: Vec<u32>,
    local: FxHashMap<u32, u32>,
}

impl LocalIds {
    fn of(&mut self, global: u32) -> u32 {
        if let Some(&id) = self.local.get(&global) {
            return id;
        }
        let id = u32::try_from(self.global.len()).expect("fewer than 2³² distinct values");
        self.global.push(global);
        self.local.insert(global, id);
        id
    }

    fn global(&self, local: u32) -> u32 {
        self.global[local as usize]
    }
}

/// `known`'s outcomes in `ids`' local ids (handed out in the outcomes' order).
fn localized(known: &Known<Vec<(u32, f64)>>, ids: &mut LocalIds) -> Known<Vec<(u32, f64)>> {
    match known {
        Known::Exact(outcomes) => {
            Known::Exact(outcomes.iter().map(|&(g, p)| (ids.of(g), p)).collect())
        }
        Known::Sampled => Known::Sampled,
    }
}

/// One planner call's view of the model.
pub struct Queries<'a, M: Model> {
    pub model: &'a mut M,
    pub actions: &'a [Vec<u8>],
    pub rollouts: usize,
    /// Taken from the model for the call, given back when the call ends.
    memory: PlanMemory,
    states: LocalIds,
    observations: LocalIds,
    transitions: Table,
    observe: Table,
    /// The least and greatest reward (mean given the done flag) among the outcomes asked for.
    rewards_seen: Option<(f64, f64)>,
}

impl<M: Model> Drop for Queries<'_, M> {
    fn drop(&mut self) {
        let memory = std::mem::take(&mut self.memory);
        if memory.bytes <= PlanMemory::BUDGET_BYTES {
            self.model.keep_plan_memory(memory);
        }
    }
}

/// A branch being gathered: its (observation id, done), weighted next states and reward mass.
type Accumulated = ((u32, bool), Vec<(u32, f64)>, f64);

/// One determinized outcome of an action from a categorical belief: an (observation, done)
/// pair, with the belief it leads to.
#[derive(Debug)]
pub struct Branch {
    pub done: bool,
    /// p̂: the probability of this (observation, done) outcome.
    pub probability: f64,
    /// r̂: the reward expected on this branch.
    pub reward: f64,
    /// b' = Branch(b, a, o), sorted by state id, normalized.
    pub belief: Vec<(u32, f64)>,
}

/// `belief` itself, or when it has more than `n` states, a systematic resample of `n` of them,
/// merged (the offset drawn from `rng`).
pub fn resample_down(belief: Vec<(u32, f64)>, n: usize, rng: &mut impl Rng) -> Vec<(u32, f64)> {
    let n = n.max(1);
    if belief.len() <= n {
        return belief;
    }
    let step = 1.0 / n as f64;
    let mut pointer = rng.random::<f64>() * step;
    let mut cumulative = 0.0;
    let mut out: Vec<(u32, f64)> = Vec::new();
    let mut drawn = 0;
    for &(state, p) in &belief {
        cumulative += p;
        let mut count = 0;
        while drawn < n && pointer < cumulative {
            count += 1;
            drawn += 1;
            pointer += step;
        }
        if count > 0 {
            out.push((state, count as f64));
        }
    }
    if drawn < n {
        // Rounding left pointers past the end: the last state takes them.
        let last = belief.last().expect("non-empty").0;
        match out.last_mut() {
            Some(e) if e.0 == last => e.1 += (n - drawn) as f64,
            _ => out.push((last, (n - drawn) as f64)),
        }
    }
    for e in &mut out {
        e.1 /= n as f64;
    }
    out
}

/// An exact distribution's positive outcomes as ids given by `intern`; `Sampled` when the
/// model could not enumerate the condition or gave no outcome positive mass.
fn interned(
    exact: Option<Vec<(Vec<u8>, f64)>>,
    mut intern: impl FnMut(Vec<u8>) -> u32,
) -> Known<Vec<(u32, f64)>> {
    match exact {
        Some(outcomes) if outcomes.iter().any(|(_, p)| p.is_finite() && *p > 0.0) => Known::Exact(
            outcomes
                .into_iter()
                .filter(|(_, p)| p.is_finite() && *p > 0.0)
                .map(|(value, p)| (intern(value), p))
                .collect(),
        ),
        _ => Known::Sampled,
    }
}

/// Counts of sampled ids as probabilities.
fn frequencies(draws: impl Iterator<Item = u32>) -> Vec<(u32, f64)> {
    let mut counts: Vec<(u32, f64)> = Vec::new();
    let mut n = 0usize;
    for id in draws {
        n += 1;
        match counts.iter_mut().find(|c| c.0 == id) {
            Some(c) => c.1 += 1.0,
            None => counts.push((id, 1.0)),
        }
    }
    for c in &mut counts {
        c.1 /= n.max(1) as f64;
    }
    counts
}

/// A draw from exact outcomes (probabilities summing to about one).
fn draw(outcomes: &[(u32, f64)], rng: &mut impl Rng) -> u32 {
    let total: f64 = outcomes.iter().map(|o| o.1).sum();
    let mut target = rng.random::<f64>() * total;
    for &(id, p) in outcomes {
        if target < p {
            return id;
        }
        target -= p;
    }
    outcomes.last().expect("non-empty outcomes").0
}

impl<'a, M: Model> Queries<'a, M> {
    pub fn new(model: &'a mut M, actions: &'a [Vec<u8>], rollouts: usize) -> Queries<'a, M> {
        let memory = model.take_plan_memory();
        Queries {
            model,
            actions,
            rollouts: rollouts.max(1),
            memory,
            states: LocalIds::default(),
            observations: LocalIds::default(),
            transitions: FxHashMap::default(),
            observe: FxHashMap::default(),
            rewards_seen: None,
        }
    }

    /// This call's id of the state `value`.
    pub fn state_id(&mut self, value: &[u8]) -> u32 {
        let global = match self.memory.states.find(value) {
            Some(id) => id,
            None => self.memory.intern_state(value.to_vec()),
        };
        self.states.of(global)
    }

    /// The least and greatest reward among the outcomes this call asked for (None before any).
    pub fn rewards_seen(&self) -> Option<(f64, f64)> {
        self.rewards_seen
    }

    fn saw(&mut self, split: &RewardSplit) {
        for flag in 0..2 {
            if split.mass[flag] > 0.0 {
                let r = split.reward[flag] / split.mass[flag];
                if r.is_finite() {
                    self.rewards_seen = Some(match self.rewards_seen {
                        None => (r, r),
                        Some((lo, hi)) => (lo.min(r), hi.max(r)),
                    });
                }
            }
        }
    }

    /// Asks for (s, a)'s exact transition distribution once.
    fn learn_transition(&mut self, s: u32, a: u32) -> Result<(), M::Error> {
        if self.transitions.contains_key(&(s, a)) {
            return Ok(());
        }
        let g = self.states.global(s);
        if !self.memory.transitions.contains_key(&(g, a)) {
            let exact = self
                .model
                .transition_distribution(self.memory.states.get(g), &self.actions[a as usize])?;
            let memory = &mut self.memory;
            let known = interned(exact, |value| memory.intern_state(value));
            memory.note_outcomes(&known);
            memory.transitions.insert((g, a), known);
        }
        let known = localized(&self.memory.transitions[&(g, a)], &mut self.states);
        self.transitions.insert((s, a), known);
        Ok(())
    }

    fn sample_transition(&mut self, s: u32, a: u32) -> Result<u32, M::Error> {
        let next = self.model.sample_transition(
            self.memory.states.get(self.states.global(s)),
            &self.actions[a as usize],
        )?;
        let g = self.memory.intern_state(next);
        Ok(self.states.of(g))
    }

    /// The next states of (s, a) with their probabilities: exact, or `rollouts` samples.
    pub fn next_states(&mut self, s: u32, a: u32) -> Result<Vec<(u32, f64)>, M::Error> {
        self.learn_transition(s, a)?;
        if let Some(Known::Exact(outcomes)) = self.transitions.get(&(s, a)) {
            return Ok(outcomes.clone());
        }
        let mut draws = Vec::with_capacity(self.rollouts);
        for _ in 0..self.rollouts {
            draws.push(self.sample_transition(s, a)?);
        }
        Ok(frequencies(draws.into_iter()))
    }

    /// One next state of (s, a).
    pub fn draw_next_state(&mut self, s: u32, a: u32, rng: &mut impl Rng) -> Result<u32, M::Error> {
        self.learn_transition(s, a)?;
        if let Some(Known::Exact(outcomes)) = self.transitions.get(&(s, a)) {
            return Ok(draw(outcomes, rng));
        }
        self.sample_transition(s, a)
    }

    fn learn_observation(&mut self, s2: u32, a: u32) -> Result<(), M::Error> {
        if self.observe.contains_key(&(s2, a)) {
            return Ok(());
        }
        let g = self.states.global(s2);
        if !self.memory.observe.contains_key(&(g, a)) {
            let exact = self
                .model
                .observation_distribution(self.memory.states.get(g), &self.actions[a as usize])?;
            let memory = &mut self.memory;
            let known = interned(exact, |value| memory.intern_observation(value));
            memory.note_outcomes(&known);
            memory.observe.insert((g, a), known);
        }
        let known = localized(&self.memory.observe[&(g, a)], &mut self.observations);
        self.observe.insert((s2, a), known);
        Ok(())
    }

    fn sample_observation(&mut self, s2: u32, a: u32) -> Result<u32, M::Error> {
        let o = self.model.sample_observation(
            self.memory.states.get(self.states.global(s2)),
            &self.actions[a as usize],
        )?;
        let g = self.memory.intern_observation(o);
        Ok(self.observations.of(g))
    }

    /// The observations of (s', a) with their probabilities: exact, or `rollouts` samples.
    pub fn observations_of(&mut self, s2: u32, a: u32) -> Result<Vec<(u32, f64)>, M::Error> {
        self.learn_observation(s2, a)?;
        if let Some(Known::Exact(outcomes)) = self.observe.get(&(s2, a)) {
            return Ok(outcomes.clone());
        }
        let mut draws = Vec::with_capacity(self.rollouts);
        for _ in 0..self.rollouts {
            draws.push(self.sample_observation(s2, a)?);
        }
        Ok(frequencies(draws.into_iter()))
    }

    /// One observation of (s', a).
    pub fn draw_observation(
        &mut self,
        s2: u32,
        a: u32,
        rng: &mut impl Rng,
    ) -> Result<u32, M::Error> {
        self.learn_observation(s2, a)?;
        if let Some(Known::Exact(outcomes)) = self.observe.get(&(s2, a)) {
            return Ok(draw(outcomes, rng));
        }
        self.sample_observation(s2, a)
    }

    /// The (reward, done) of (s, a, s'): exact, or one sample.
    pub fn reward_of(&mut self, s: u32, a: u32, s2: u32) -> Result<RewardSplit, M::Error> {
        // Kept by memory-wide ids: a reward split names no state, so it needs no translation.
        let key = (self.states.global(s), a, self.states.global(s2));
        if !self.memory.rewards.contains_key(&key) {
            let exact = self.model.reward_distribution(
                self.memory.states.get(key.0),
                &self.actions[a as usize],
                self.memory.states.get(key.2),
            )?;
            let known = match exact {
                Some(outcomes) if !outcomes.is_empty() => {
                    Known::Exact(RewardSplit::from_outcomes(&outcomes))
                }
                _ => Known::Sampled,
            };
            self.memory.rewards.insert(key, known);
            self.memory.bytes += 80;
        }
        let split = match self.memory.rewards.get(&key) {
            Some(Known::Exact(split)) => *split,
            _ => {
                let (r, done) = self.model.sample_reward(
                    self.memory.states.get(key.0),
                    &self.actions[a as usize],
                    self.memory.states.get(key.2),
                )?;
                RewardSplit::from_outcomes(&[((r, done), 1.0)])
            }
        };
        self.saw(&split);
        Ok(split)
    }

    /// One (reward, done) of (s, a, s'): the done flag drawn, the reward its expectation given
    /// the flag.
    pub fn draw_reward(
        &mut self,
        s: u32,
        a: u32,
        s2: u32,
        rng: &mut impl Rng,
    ) -> Result<(f64, bool), M::Error> {
        let split = self.reward_of(s, a, s2)?;
        let total = split.mass[0] + split.mass[1];
        let done = if split.mass[0] <= 0.0 {
            true
        } else if split.mass[1] <= 0.0 {
            false
        } else {
            rng.random::<f64>() * total >= split.mass[0]
        };
        let flag = usize::from(done);
        Ok((split.reward[flag] / split.mass[flag], done))
    }

    /// The branches of action `a` from `belief` (categorical, sorted by state id), in
    /// (observation id, done) order: every state s, its next states s' (exact, or `rollouts`
    /// samples), the (reward, done) of (s, a, s') and the observations of (s', a). A branch's
    /// belief weighs each s' by Pr[s] · Pr[s' | s, a] · Pr[done | s, a, s'] · Pr[o | s', a].
    pub fn branches(&mut self, belief: &[(u32, f64)], a: usize) -> Result<Vec<Branch>, M::Error> {
        let a = a as u32;
        // (observation, done) → (weighted next states, reward mass).
        let mut acc: Vec<Accumulated> = Vec::new();
        for &(s, p) in belief {
            for (s2, q) in self.next_states(s, a)? {
                let split = self.reward_of(s, a, s2)?;
                let observations = self.observations_of(s2, a)?;
                for done in [false, true] {
                    let m = split.mass[usize::from(done)];
                    if m <= 0.0 {
                        continue;
                    }
                    let r = split.reward[usize::from(done)];
                    for &(o, po) in &observations {
                        let w = p * q * m * po;
                        if w <= 0.0 {
                            continue;
                        }
                        let reward_mass = p * q * r * po;
                        match acc.iter_mut().find(|e| e.0 == (o, done)) {
                            Some(e) => {
                                e.1.push((s2, w));
                                e.2 += reward_mass;
                            }
                            None => acc.push(((o, done), vec![(s2, w)], reward_mass)),
                        }
                    }
                }
            }
        }
        acc.sort_by_key(|e| e.0);
        let mut out = Vec::with_capacity(acc.len());
        for ((_, done), mut states, reward_mass) in acc {
            states.sort_by_key(|e| e.0);
            let mut merged: Vec<(u32, f64)> = Vec::with_capacity(states.len());
            for (s2, w) in states {
                match merged.last_mut() {
                    Some(last) if last.0 == s2 => last.1 += w,
                    _ => merged.push((s2, w)),
                }
            }
            let mass: f64 = merged.iter().map(|e| e.1).sum();
            if !(mass > 0.0 && mass.is_finite()) {
                continue;
            }
            for e in &mut merged {
                e.1 /= mass;
            }
            out.push(Branch {
                done,
                probability: mass,
                reward: reward_mass / mass,
                belief: merged,
            });
        }
        Ok(out)
    }
}
