//! The model's answers as the planners ask for them during one call: states and observations
//! as dense ids of the call's own, and each condition's exact distribution (where the model can
//! enumerate it) fetched once and kept for the call; a condition that cannot be enumerated is
//! sampled at every use (`rollouts` samples when a distribution is wanted, one when a draw is).
//!
//! It also gathers what the planners share on top of those answers: an action's determinized
//! branches from a categorical belief ([`Queries::branches`]), a belief resampled down to a
//! number of states ([`resample_down`]), and the range of the rewards the call looked at (what
//! a plan answer reports as the rewards within the planner's reach).
//!
//! The answers come from the model's [`Answers`] (shared by every model of one program, kept
//! between calls; a model without any gets a fresh one for the call), so a call asks the model
//! only about conditions no call met before. Their ids are the memory's; a call hands out its
//! own in the order a call starting empty would, so its answer never depends on what others
//! asked before it (a session restored from the store plans exactly as one that stayed in
//! memory, and sessions sharing a program plan as if alone).
//!
//! Pure logic over [`Model`]; draws from exact distributions use the caller's random number
//! generator.

use std::sync::Arc;

use rand::Rng;

use super::answers::{Answers, Known, RewardSplit};
use super::intern::FxHashMap;
use super::Model;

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

/// Where a condition's outcomes are in a call's pool; `len == 0`: not enumerable.
#[derive(Clone, Copy)]
struct Span {
    start: u32,
    len: u32,
}

/// One call's exact distributions by its own ids: (id, action) → outcomes in one pool.
#[derive(Default)]
struct Table {
    spans: FxHashMap<(u32, u32), Span>,
    pool: Vec<(u32, f64)>,
}

impl Table {
    fn span(&self, key: (u32, u32)) -> Option<Span> {
        self.spans.get(&key).copied()
    }

    fn outcomes(&self, span: Span) -> &[(u32, f64)] {
        &self.pool[span.start as usize..(span.start + span.len) as usize]
    }

    /// Keeps `known` (memory-wide ids) under `key`, its outcomes translated by `ids`, handed
    /// out in the outcomes' order.
    fn insert(&mut self, key: (u32, u32), known: Known<&[(u32, f64)]>, ids: &mut LocalIds) -> Span {
        let start = u32::try_from(self.pool.len()).expect("a pool under 2³² outcomes");
        if let Known::Exact(outcomes) = known {
            self.pool
                .extend(outcomes.iter().map(|&(g, p)| (ids.of(g), p)));
        }
        let span = Span {
            start,
            len: self.pool.len() as u32 - start,
        };
        self.spans.insert(key, span);
        span
    }
}

/// One planner call's view of the model.
pub struct Queries<'a, M: Model> {
    pub model: &'a mut M,
    pub actions: &'a [Vec<u8>],
    pub rollouts: usize,
    /// The model's answers (or the call's own), by memory-wide ids.
    answers: Arc<Answers>,
    /// The memory-wide id of each action.
    action_ids: Vec<u32>,
    states: LocalIds,
    observations: LocalIds,
    transitions: Table,
    observe: Table,
    rewards: FxHashMap<(u32, u32, u32), Known<RewardSplit>>,
    /// The least and greatest reward (mean given the done flag) among the outcomes asked for.
    rewards_seen: Option<(f64, f64)>,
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

/// Outcomes as `branches` walks them: exact ones where they are in a call's pool, drawn ones
/// of their own.
enum Outs {
    Pool(Span),
    Drawn(Vec<(u32, f64)>),
}

impl Outs {
    fn len(&self) -> usize {
        match self {
            Outs::Pool(span) => span.len as usize,
            Outs::Drawn(drawn) => drawn.len(),
        }
    }

    fn get(&self, pool: &[(u32, f64)], i: usize) -> (u32, f64) {
        match self {
            Outs::Pool(span) => pool[span.start as usize + i],
            Outs::Drawn(drawn) => drawn[i],
        }
    }
}

/// A kept answer's outcomes as a slice.
fn as_slice(known: &Known<Vec<(u32, f64)>>) -> Known<&[(u32, f64)]> {
    match known {
        Known::Exact(outcomes) => Known::Exact(outcomes),
        Known::Sampled => Known::Sampled,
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
        let answers = model
            .answers()
            .unwrap_or_else(|| Arc::new(Answers::new(usize::MAX)));
        let action_ids = actions.iter().map(|a| answers.action_id(a)).collect();
        Queries {
            model,
            actions,
            rollouts: rollouts.max(1),
            answers,
            action_ids,
            states: LocalIds::default(),
            observations: LocalIds::default(),
            transitions: Table::default(),
            observe: Table::default(),
            rewards: FxHashMap::default(),
            rewards_seen: None,
        }
    }

    /// This call's id of the state `value`.
    pub fn state_id(&mut self, value: &[u8]) -> u32 {
        let global = self.answers.state_id(value);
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

    /// (s, a)'s exact transition distribution in this call's pool, asked of the answers (and,
    /// where they lack it, of the model) once per call.
    fn transition_span(&mut self, s: u32, a: u32) -> Result<Span, M::Error> {
        if let Some(span) = self.transitions.span((s, a)) {
            return Ok(span);
        }
        let (g, ga) = (self.states.global(s), self.action_ids[a as usize]);
        let kept = (self.answers.view().transition(g, ga))
            .map(|known| self.transitions.insert((s, a), known, &mut self.states));
        if let Some(span) = kept {
            return Ok(span);
        }
        let state = self.answers.state(g);
        let exact = self
            .model
            .transition_distribution(&state, &self.actions[a as usize])?;
        let known = self.answers.keep_transition(g, ga, exact);
        Ok(self
            .transitions
            .insert((s, a), as_slice(&known), &mut self.states))
    }

    fn sample_transition(&mut self, s: u32, a: u32) -> Result<u32, M::Error> {
        let state = self.answers.state(self.states.global(s));
        let next = self
            .model
            .sample_transition(&state, &self.actions[a as usize])?;
        let g = self.answers.state_id(&next);
        Ok(self.states.of(g))
    }

    /// The next states of (s, a) with their probabilities: exact, or `rollouts` samples.
    pub fn next_states(&mut self, s: u32, a: u32) -> Result<Vec<(u32, f64)>, M::Error> {
        let span = self.transition_span(s, a)?;
        if span.len > 0 {
            return Ok(self.transitions.outcomes(span).to_vec());
        }
        let mut draws = Vec::with_capacity(self.rollouts);
        for _ in 0..self.rollouts {
            draws.push(self.sample_transition(s, a)?);
        }
        Ok(frequencies(draws.into_iter()))
    }

    /// One next state of (s, a).
    pub fn draw_next_state(&mut self, s: u32, a: u32, rng: &mut impl Rng) -> Result<u32, M::Error> {
        let span = self.transition_span(s, a)?;
        if span.len > 0 {
            return Ok(draw(self.transitions.outcomes(span), rng));
        }
        self.sample_transition(s, a)
    }

    /// (s', a)'s exact observation distribution in this call's pool (as `transition_span`).
    fn observation_span(&mut self, s2: u32, a: u32) -> Result<Span, M::Error> {
        if let Some(span) = self.observe.span((s2, a)) {
            return Ok(span);
        }
        let (g, ga) = (self.states.global(s2), self.action_ids[a as usize]);
        let kept = (self.answers.view().observation(g, ga))
            .map(|known| self.observe.insert((s2, a), known, &mut self.observations));
        if let Some(span) = kept {
            return Ok(span);
        }
        let state = self.answers.state(g);
        let exact = self
            .model
            .observation_distribution(&state, &self.actions[a as usize])?;
        let known = self.answers.keep_observation(g, ga, exact);
        Ok(self
            .observe
            .insert((s2, a), as_slice(&known), &mut self.observations))
    }

    fn sample_observation(&mut self, s2: u32, a: u32) -> Result<u32, M::Error> {
        let state = self.answers.state(self.states.global(s2));
        let o = self
            .model
            .sample_observation(&state, &self.actions[a as usize])?;
        let g = self.answers.observation_id(&o);
        Ok(self.observations.of(g))
    }

    /// The observations of (s', a) with their probabilities: exact, or `rollouts` samples.
    pub fn observations_of(&mut self, s2: u32, a: u32) -> Result<Vec<(u32, f64)>, M::Error> {
        let span = self.observation_span(s2, a)?;
        if span.len > 0 {
            return Ok(self.observe.outcomes(span).to_vec());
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
        let span = self.observation_span(s2, a)?;
        if span.len > 0 {
            return Ok(draw(self.observe.outcomes(span), rng));
        }
        self.sample_observation(s2, a)
    }

    /// The (reward, done) of (s, a, s'): exact, or one sample.
    pub fn reward_of(&mut self, s: u32, a: u32, s2: u32) -> Result<RewardSplit, M::Error> {
        let known = match self.rewards.get(&(s, a, s2)) {
            Some(&known) => known,
            None => {
                let (g, ga, g2) = (
                    self.states.global(s),
                    self.action_ids[a as usize],
                    self.states.global(s2),
                );
                let kept = self.answers.view().reward(g, ga, g2);
                let known = match kept {
                    Some(known) => known,
                    None => {
                        let (state, next) = (self.answers.state(g), self.answers.state(g2));
                        let exact = self.model.reward_distribution(
                            &state,
                            &self.actions[a as usize],
                            &next,
                        )?;
                        let known = RewardSplit::known(exact);
                        self.answers.keep_reward(g, ga, g2, known);
                        known
                    }
                };
                self.rewards.insert((s, a, s2), known);
                known
            }
        };
        let split = match known {
            Known::Exact(split) => split,
            Known::Sampled => {
                let (state, next) = (
                    self.answers.state(self.states.global(s)),
                    self.answers.state(self.states.global(s2)),
                );
                let (r, done) =
                    self.model
                        .sample_reward(&state, &self.actions[a as usize], &next)?;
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

    /// (s, a)'s next states without copying exact ones out of the call's pool.
    fn next_outcomes(&mut self, s: u32, a: u32) -> Result<Outs, M::Error> {
        let span = self.transition_span(s, a)?;
        Ok(if span.len > 0 {
            Outs::Pool(span)
        } else {
            Outs::Drawn(self.next_states(s, a)?)
        })
    }

    /// (s', a)'s observations without copying exact ones out of the call's pool.
    fn observation_outcomes(&mut self, s2: u32, a: u32) -> Result<Outs, M::Error> {
        let span = self.observation_span(s2, a)?;
        Ok(if span.len > 0 {
            Outs::Pool(span)
        } else {
            Outs::Drawn(self.observations_of(s2, a)?)
        })
    }

    /// The branches of action `a` from `belief` (categorical, sorted by state id), in
    /// (observation id, done) order: every state s, its next states s' (exact, or `rollouts`
    /// samples), the (reward, done) of (s, a, s') and the observations of (s', a). A branch's
    /// belief weighs each s' by Pr\[s\] · Pr[s' | s, a] · Pr[done | s, a, s'] · Pr[o | s', a].
    pub fn branches(&mut self, belief: &[(u32, f64)], a: usize) -> Result<Vec<Branch>, M::Error> {
        let a = a as u32;
        // (observation, done) → (weighted next states, reward mass).
        let mut acc: Vec<Accumulated> = Vec::new();
        for &(s, p) in belief {
            let next = self.next_outcomes(s, a)?;
            for i in 0..next.len() {
                let (s2, q) = next.get(&self.transitions.pool, i);
                let split = self.reward_of(s, a, s2)?;
                let observations = self.observation_outcomes(s2, a)?;
                for done in [false, true] {
                    let m = split.mass[usize::from(done)];
                    if m <= 0.0 {
                        continue;
                    }
                    let r = split.reward[usize::from(done)];
                    for j in 0..observations.len() {
                        let (o, po) = observations.get(&self.observe.pool, j);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::plan::toy::{actions, Tiger, LEFT, LISTEN, RIGHT};
    use crate::logic::plan::Outcomes;

    /// Six states in a ring: action 0 moves one or two ahead (even odds), action 1 stays; each
    /// state shows one of three signs, its own more often; reaching state 5 pays 1 and ends. It
    /// keeps its exact answers in the one it holds.
    struct Ring(Arc<Answers>);

    impl Model for Ring {
        type Error = std::convert::Infallible;
        fn answers(&self) -> Option<Arc<Answers>> {
            Some(self.0.clone())
        }
        fn sample_initial(&mut self) -> Result<Vec<u8>, Self::Error> {
            Ok(vec![0])
        }
        fn sample_transition(&mut self, s: &[u8], _: &[u8]) -> Result<Vec<u8>, Self::Error> {
            Ok(s.to_vec())
        }
        fn sample_observation(&mut self, s2: &[u8], _: &[u8]) -> Result<Vec<u8>, Self::Error> {
            Ok(vec![s2[0] % 3])
        }
        fn observation_probability(
            &mut self,
            _: &[u8],
            _: &[u8],
            _: &[u8],
        ) -> Result<Option<f64>, Self::Error> {
            Ok(None)
        }
        fn sample_reward(
            &mut self,
            _: &[u8],
            _: &[u8],
            _: &[u8],
        ) -> Result<(f64, bool), Self::Error> {
            Ok((0.0, false))
        }
        fn transition_distribution(
            &mut self,
            s: &[u8],
            a: &[u8],
        ) -> Result<Option<Outcomes<Vec<u8>>>, Self::Error> {
            let mut next = match a[0] {
                0 => vec![(vec![(s[0] + 1) % 6], 0.5), (vec![(s[0] + 2) % 6], 0.5)],
                _ => vec![(s.to_vec(), 1.0)],
            };
            next.sort_by(|x, y| x.0.cmp(&y.0));
            Ok(Some(next))
        }
        fn observation_distribution(
            &mut self,
            s2: &[u8],
            _: &[u8],
        ) -> Result<Option<Outcomes<Vec<u8>>>, Self::Error> {
            let mut signs = vec![(vec![s2[0] % 3], 0.7), (vec![(s2[0] + 1) % 3], 0.3)];
            signs.sort_by(|x, y| x.0.cmp(&y.0));
            Ok(Some(signs))
        }
        fn reward_distribution(
            &mut self,
            _: &[u8],
            _: &[u8],
            s2: &[u8],
        ) -> Result<Option<Outcomes<(f64, bool)>>, Self::Error> {
            Ok(Some(vec![(
                if s2[0] == 5 {
                    (1.0, true)
                } else {
                    (0.0, false)
                },
                1.0,
            )]))
        }
    }

    /// Every branch three actions deep from `roots`, with the bytes of each state id named.
    fn explore(answers: &Arc<Answers>, roots: &[u8]) -> String {
        let actions = vec![vec![0], vec![1]];
        let mut model = Ring(answers.clone());
        let mut q = Queries::new(&mut model, &actions, 1);
        let mut frontier: Vec<Vec<(u32, f64)>> = vec![{
            let mut root: Vec<(u32, f64)> = roots
                .iter()
                .map(|&r| (q.state_id(&[r]), 1.0 / roots.len() as f64))
                .collect();
            root.sort_by_key(|e| e.0);
            root
        }];
        let mut seen = Vec::new();
        for _ in 0..3 {
            let mut next = Vec::new();
            for belief in &frontier {
                for a in 0..actions.len() {
                    for branch in q.branches(belief, a).unwrap() {
                        seen.push(format!("{branch:?}"));
                        if !branch.done {
                            next.push(branch.belief);
                        }
                    }
                }
            }
            frontier = next;
        }
        let names: Vec<Vec<u8>> = (0..q.states.global.len() as u32)
            .map(|id| q.answers.state(q.states.global(id)))
            .collect();
        format!("{seen:?} {names:?}")
    }

    /// Read from answers that other calls filled in another order (all of it kept, or part of
    /// it), a call's branches and ids are those of a call on empty answers.
    #[test]
    fn branches_on_answers_others_filled_are_those_of_a_call_alone() {
        let alone = explore(&Arc::new(Answers::new(usize::MAX)), &[0, 3]);
        let filled = Arc::new(Answers::new(usize::MAX));
        explore(&filled, &[4]);
        explore(&filled, &[2, 5]);
        assert_eq!(explore(&filled, &[0, 3]), alone);
        // Part of it: other calls' answers, within budgets they outgrow at different points.
        for budget in (200..2_000).step_by(100) {
            for filler in [&[3, 1][..], &[5], &[2, 4, 0]] {
                let partial = Arc::new(Answers::new(budget));
                explore(&partial, filler);
                assert!(partial.is_full(), "{budget}");
                assert_eq!(explore(&partial, &[0, 3]), alone, "{budget} {filler:?}");
            }
        }
    }

    /// Ids order a call's beliefs and break its ties, so a call hands out its own in the order
    /// it meets values, whatever order the shared answers met them in.
    #[test]
    fn a_calls_ids_follow_its_own_first_sight_not_the_shared_answers() {
        let actions = actions();
        let mut model = Tiger::new(0, true);
        model.answers = Some(Arc::new(Answers::new(usize::MAX)));
        {
            let mut other = Queries::new(&mut model, &actions, 1);
            assert_eq!(other.state_id(&[RIGHT]), 0);
            assert_eq!(other.state_id(&[LEFT]), 1);
            let listen = u32::from(LISTEN);
            // Observations met in the order RIGHT's exact distribution lists them.
            other.observations_of(0, listen).unwrap();
        }
        let calls = model.calls;
        let mut q = Queries::new(&mut model, &actions, 1);
        assert_eq!(q.state_id(&[LEFT]), 0);
        assert_eq!(q.state_id(&[RIGHT]), 1);
        assert_eq!(q.state_id(&[LEFT]), 0);
        let listen = u32::from(LISTEN);
        // LEFT's observations were not asked before: its own ids, in its outcomes' order.
        let heard = q.observations_of(0, listen).unwrap();
        assert_eq!(heard.iter().map(|o| o.0).collect::<Vec<_>>(), vec![0, 1]);
        assert_eq!(heard[0].1, 0.85, "HEAR_LEFT first, as the model lists it");
        // RIGHT's were asked by the other call: read from the answers, not the model.
        let asked = q.model.calls;
        let right = q.observations_of(1, listen).unwrap();
        assert_eq!(q.model.calls, asked);
        assert_eq!(right, vec![(0, 0.15), (1, 0.85)]);
        assert!(calls < q.model.calls);
    }
}
