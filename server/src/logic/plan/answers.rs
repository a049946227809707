//! A model's exact answers by dense ids, shared: every model of one program (the planning
//! sessions of one model set) and every planner call on them read and fill the same
//! [`SharedAnswers`], since a condition's exact distribution depends only on the program and the
//! condition. The states, actions and observations met are interned once, each into one byte
//! arena; each condition's distribution is kept by ids (its outcomes in one pool), or the fact
//! that the model cannot enumerate it. A session holds none of it.
//!
//! Thread-safe: lookups take a read lock and inserts a write lock, and a model is never run
//! under either, so two callers that miss at once may both ask the model (the answers are
//! equal; the first kept stays).
//!
//! Bounded by an estimate of its bytes: [`SharedAnswers::current`] hands out the current
//! generation ([`Answers`]); one that outgrows its budget keeps no more distributions (it still
//! interns, so ids handed out stay valid for the callers holding it), and the next `current`
//! starts a new, empty generation. The old one is freed when the last caller lets go of it.
//!
//! Ids are this memory's own, in order of first sight by any caller: a planner call translates
//! them to ids of its own (`queries`), so no plan depends on what others asked before it.

use std::hash::{BuildHasher, RandomState};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use parking_lot::{Mutex, RwLock, RwLockReadGuard, RwLockWriteGuard};

use hashbrown::HashTable;

use super::intern::FxHashMap;
use super::Outcomes;

/// A condition's answer: exact (its outcomes by id with their probabilities), or not
/// enumerable (sampled at every use).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Known<T> {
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
    pub fn from_outcomes(outcomes: &[((f64, bool), f64)]) -> RewardSplit {
        let mut split = RewardSplit::default();
        for &((r, done), p) in outcomes {
            if p.is_finite() && p > 0.0 {
                split.mass[usize::from(done)] += p;
                split.reward[usize::from(done)] += p * r;
            }
        }
        split
    }

    /// A model's exact (reward, done) outcomes as a split; `Sampled` when there are none.
    pub fn known(exact: Option<Outcomes<(f64, bool)>>) -> Known<RewardSplit> {
        match exact {
            Some(outcomes) if !outcomes.is_empty() => {
                Known::Exact(RewardSplit::from_outcomes(&outcomes))
            }
            _ => Known::Sampled,
        }
    }
}

/// Byte strings interned into one arena: dense ids in order of first sight, each string stored
/// once (the index holds ids and hashes them through the arena). The strings are a guest's
/// outputs, so they are hashed with randomly keyed SipHash (std's), which they cannot make
/// collide.
#[derive(Default)]
struct Arena {
    bytes: Vec<u8>,
    /// Where each id's bytes end in `bytes` (they start where the previous id's end).
    ends: Vec<usize>,
    index: HashTable<u32>,
    keys: RandomState,
}

fn slice<'a>(bytes: &'a [u8], ends: &[usize], id: u32) -> &'a [u8] {
    let id = id as usize;
    let start = if id == 0 { 0 } else { ends[id - 1] };
    &bytes[start..ends[id]]
}

/// What an arena entry costs beyond its bytes (its end, its index slot with slack), roughly.
const ARENA_ENTRY: usize = 16;

impl Arena {
    fn find(&self, value: &[u8]) -> Option<u32> {
        let (bytes, ends) = (&self.bytes, &self.ends);
        self.index
            .find(self.keys.hash_one(value), |&id| {
                slice(bytes, ends, id) == value
            })
            .copied()
    }

    /// `value`'s id, and the bytes it added (0 when it was known).
    fn intern(&mut self, value: &[u8]) -> (u32, usize) {
        if let Some(id) = self.find(value) {
            return (id, 0);
        }
        let id = u32::try_from(self.ends.len()).expect("fewer than 2³² distinct values");
        self.bytes.extend_from_slice(value);
        self.ends.push(self.bytes.len());
        let (bytes, ends, keys) = (&self.bytes, &self.ends, &self.keys);
        self.index.insert_unique(keys.hash_one(value), id, |&id| {
            keys.hash_one(slice(bytes, ends, id))
        });
        (id, value.len() + ARENA_ENTRY)
    }

    fn get(&self, id: u32) -> &[u8] {
        slice(&self.bytes, &self.ends, id)
    }
}

/// Where a condition's outcomes are in the pool; `len == 0` for a condition that cannot be
/// enumerated (an exact answer has at least one outcome).
#[derive(Clone, Copy)]
struct Span {
    start: u32,
    len: u32,
}

/// What a distribution entry costs beyond its outcomes (key, span, slot with slack), roughly.
const TABLE_ENTRY: usize = 24;
/// What a reward entry costs (key, split, slot with slack), roughly.
const REWARD_ENTRY: usize = 64;

#[derive(Default)]
struct Tables {
    states: Arena,
    actions: Arena,
    observations: Arena,
    /// (state, action) → next states.
    transitions: FxHashMap<(u32, u32), Span>,
    /// (next state, action) → observations.
    observe: FxHashMap<(u32, u32), Span>,
    /// Every exact distribution's (id, probability) outcomes, end to end.
    pool: Vec<(u32, f64)>,
    rewards: FxHashMap<(u32, u32, u32), Known<RewardSplit>>,
    bytes: usize,
}

impl Tables {
    fn outcomes(&self, span: Span) -> Known<&[(u32, f64)]> {
        if span.len == 0 {
            return Known::Sampled;
        }
        let start = span.start as usize;
        Known::Exact(&self.pool[start..start + span.len as usize])
    }
}

/// Which distribution table.
#[derive(Clone, Copy)]
enum Kind {
    Transition,
    Observation,
}

/// One generation of a program's answers (see the module's text).
pub struct Answers {
    tables: RwLock<Tables>,
    budget_bytes: usize,
    full: AtomicBool,
}

impl Answers {
    /// An empty generation that keeps distributions while it holds under about `budget_bytes`.
    pub fn new(budget_bytes: usize) -> Answers {
        Answers {
            tables: RwLock::new(Tables::default()),
            budget_bytes,
            full: AtomicBool::new(false),
        }
    }

    fn read(&self) -> RwLockReadGuard<'_, Tables> {
        self.tables.read()
    }

    fn write(&self) -> RwLockWriteGuard<'_, Tables> {
        self.tables.write()
    }

    /// The estimated bytes held.
    pub fn bytes(&self) -> usize {
        self.read().bytes
    }

    /// Whether this generation outgrew its budget (it keeps no more distributions).
    pub fn is_full(&self) -> bool {
        self.full.load(Ordering::Relaxed)
    }

    fn intern(&self, pick: fn(&mut Tables) -> &mut Arena, value: &[u8]) -> u32 {
        let mut tables = self.write();
        let (id, added) = pick(&mut tables).intern(value);
        tables.bytes += added;
        id
    }

    /// The id of the state `value`.
    pub fn state_id(&self, value: &[u8]) -> u32 {
        // (Not in the match's scrutinee: its read guard would live through the write.)
        let known = self.read().states.find(value);
        known.unwrap_or_else(|| self.intern(|t| &mut t.states, value))
    }

    /// The id of the action `value`.
    pub fn action_id(&self, value: &[u8]) -> u32 {
        // (Not in the match's scrutinee: its read guard would live through the write.)
        let known = self.read().actions.find(value);
        known.unwrap_or_else(|| self.intern(|t| &mut t.actions, value))
    }

    /// The id of the observation `value`.
    pub fn observation_id(&self, value: &[u8]) -> u32 {
        // (Not in the match's scrutinee: its read guard would live through the write.)
        let known = self.read().observations.find(value);
        known.unwrap_or_else(|| self.intern(|t| &mut t.observations, value))
    }

    /// The bytes of state `id`.
    pub fn state(&self, id: u32) -> Vec<u8> {
        self.read().states.get(id).to_vec()
    }

    /// The bytes of action `id`.
    pub fn action(&self, id: u32) -> Vec<u8> {
        self.read().actions.get(id).to_vec()
    }

    /// The answers under one read lock, for several look-ups at once (the lock is held until
    /// the view is dropped: keep nothing else waiting on it).
    pub fn view(&self) -> View<'_> {
        View(self.read())
    }

    /// Keeps what the model answered for (state `s`, action `a`): its exact next states, or
    /// None where it cannot enumerate them. Returns the answer by ids (as kept, when a caller
    /// kept it first).
    pub fn keep_transition(
        &self,
        s: u32,
        a: u32,
        exact: Option<Outcomes<Vec<u8>>>,
    ) -> Known<Vec<(u32, f64)>> {
        self.keep(Kind::Transition, (s, a), exact)
    }

    /// Keeps what the model answered for (next state `s2`, action `a`)'s observations.
    pub fn keep_observation(
        &self,
        s2: u32,
        a: u32,
        exact: Option<Outcomes<Vec<u8>>>,
    ) -> Known<Vec<(u32, f64)>> {
        self.keep(Kind::Observation, (s2, a), exact)
    }

    fn keep(
        &self,
        kind: Kind,
        key: (u32, u32),
        exact: Option<Outcomes<Vec<u8>>>,
    ) -> Known<Vec<(u32, f64)>> {
        let mut guard = self.write();
        let tables = &mut *guard;
        let table = match kind {
            Kind::Transition => &tables.transitions,
            Kind::Observation => &tables.observe,
        };
        if let Some(&span) = table.get(&key) {
            return match tables.outcomes(span) {
                Known::Exact(outcomes) => Known::Exact(outcomes.to_vec()),
                Known::Sampled => Known::Sampled,
            };
        }
        let positive: Vec<(Vec<u8>, f64)> = exact
            .unwrap_or_default()
            .into_iter()
            .filter(|(_, p)| p.is_finite() && *p > 0.0)
            .collect();
        let mut added = 0;
        let outcomes: Vec<(u32, f64)> = positive
            .iter()
            .map(|(value, p)| {
                let arena = match kind {
                    Kind::Transition => &mut tables.states,
                    Kind::Observation => &mut tables.observations,
                };
                let (id, bytes) = arena.intern(value);
                added += bytes;
                (id, *p)
            })
            .collect();
        tables.bytes += added;
        if !self.is_full() {
            let cost = TABLE_ENTRY + 16 * outcomes.len();
            if tables.bytes + cost > self.budget_bytes {
                self.full.store(true, Ordering::Relaxed);
            } else {
                let start = u32::try_from(tables.pool.len()).expect("a pool under 2³² outcomes");
                tables.pool.extend_from_slice(&outcomes);
                let span = Span {
                    start,
                    len: outcomes.len() as u32,
                };
                match kind {
                    Kind::Transition => tables.transitions.insert(key, span),
                    Kind::Observation => tables.observe.insert(key, span),
                };
                tables.bytes += cost;
            }
        }
        if outcomes.is_empty() {
            Known::Sampled
        } else {
            Known::Exact(outcomes)
        }
    }

    /// Keeps the model's (reward, done) answer for (`s`, `a`, `s2`).
    pub fn keep_reward(&self, s: u32, a: u32, s2: u32, known: Known<RewardSplit>) {
        if self.is_full() {
            return;
        }
        let mut tables = self.write();
        if tables.bytes + REWARD_ENTRY > self.budget_bytes {
            self.full.store(true, Ordering::Relaxed);
        } else if tables.rewards.insert((s, a, s2), known).is_none() {
            tables.bytes += REWARD_ENTRY;
        }
    }

    /// The outcomes' ids as bytes (states for a transition, observations otherwise).
    fn values(&self, kind: Kind, outcomes: &[(u32, f64)]) -> Outcomes<Vec<u8>> {
        let tables = self.read();
        let arena = match kind {
            Kind::Transition => &tables.states,
            Kind::Observation => &tables.observations,
        };
        outcomes
            .iter()
            .map(|&(id, p)| (arena.get(id).to_vec(), p))
            .collect()
    }

    /// By bytes, for callers without ids (the filter, through a model): (state, action)'s exact
    /// next states, kept, `compute` asked on a miss; None where they cannot be enumerated.
    pub fn transition_of<E>(
        &self,
        state: &[u8],
        action: &[u8],
        compute: impl FnOnce() -> Result<Option<Outcomes<Vec<u8>>>, E>,
    ) -> Result<Option<Outcomes<Vec<u8>>>, E> {
        self.by_bytes(Kind::Transition, state, action, compute)
    }

    /// By bytes: (next state, action)'s exact observations, kept, `compute` asked on a miss.
    pub fn observation_of<E>(
        &self,
        next_state: &[u8],
        action: &[u8],
        compute: impl FnOnce() -> Result<Option<Outcomes<Vec<u8>>>, E>,
    ) -> Result<Option<Outcomes<Vec<u8>>>, E> {
        self.by_bytes(Kind::Observation, next_state, action, compute)
    }

    fn by_bytes<E>(
        &self,
        kind: Kind,
        state: &[u8],
        action: &[u8],
        compute: impl FnOnce() -> Result<Option<Outcomes<Vec<u8>>>, E>,
    ) -> Result<Option<Outcomes<Vec<u8>>>, E> {
        let key = (self.state_id(state), self.action_id(action));
        let kept = {
            let tables = self.read();
            let table = match kind {
                Kind::Transition => &tables.transitions,
                Kind::Observation => &tables.observe,
            };
            table.get(&key).map(|&span| match tables.outcomes(span) {
                Known::Exact(outcomes) => Known::Exact(outcomes.to_vec()),
                Known::Sampled => Known::Sampled,
            })
        };
        let known = match kept {
            Some(known) => known,
            None => self.keep(kind, key, compute()?),
        };
        Ok(match known {
            Known::Exact(outcomes) => Some(self.values(kind, &outcomes)),
            Known::Sampled => None,
        })
    }

    /// By bytes: the exact probability of `observation` on (next state, action), `compute`
    /// (its exact observations) asked on a miss; None where they cannot be enumerated.
    pub fn observation_probability<E>(
        &self,
        next_state: &[u8],
        action: &[u8],
        observation: &[u8],
        compute: impl FnOnce() -> Result<Option<Outcomes<Vec<u8>>>, E>,
    ) -> Result<Option<f64>, E> {
        let key = (self.state_id(next_state), self.action_id(action));
        let kept = self
            .view()
            .observation(key.0, key.1)
            .map(|known| match known {
                Known::Exact(outcomes) => Known::Exact(outcomes.to_vec()),
                Known::Sampled => Known::Sampled,
            });
        let known = match kept {
            Some(known) => known,
            None => self.keep(Kind::Observation, key, compute()?),
        };
        Ok(match known {
            Known::Exact(outcomes) => {
                let id = self.read().observations.find(observation);
                Some(id.map_or(0.0, |id| {
                    outcomes.iter().find(|o| o.0 == id).map_or(0.0, |o| o.1)
                }))
            }
            Known::Sampled => None,
        })
    }

    /// By bytes: (state, action, next state)'s exact (reward, done) outcomes, kept as a split,
    /// `compute` asked on a miss.
    pub fn reward_of<E>(
        &self,
        state: &[u8],
        action: &[u8],
        next_state: &[u8],
        compute: impl FnOnce() -> Result<Option<Outcomes<(f64, bool)>>, E>,
    ) -> Result<Known<RewardSplit>, E> {
        let (s, a, s2) = (
            self.state_id(state),
            self.action_id(action),
            self.state_id(next_state),
        );
        let kept = self.view().reward(s, a, s2);
        if let Some(known) = kept {
            return Ok(known);
        }
        let known = RewardSplit::known(compute()?);
        self.keep_reward(s, a, s2, known);
        Ok(known)
    }
}

/// The answers read under one lock ([`Answers::view`]).
pub struct View<'a>(RwLockReadGuard<'a, Tables>);

impl View<'_> {
    /// (state `s`, action `a`)'s kept next states, None when not kept.
    pub fn transition(&self, s: u32, a: u32) -> Option<Known<&[(u32, f64)]>> {
        let span = *self.0.transitions.get(&(s, a))?;
        Some(self.0.outcomes(span))
    }

    /// (next state `s2`, action `a`)'s kept observations, None when not kept.
    pub fn observation(&self, s2: u32, a: u32) -> Option<Known<&[(u32, f64)]>> {
        let span = *self.0.observe.get(&(s2, a))?;
        Some(self.0.outcomes(span))
    }

    /// (`s`, `a`, `s2`)'s kept (reward, done) split, None when not kept.
    pub fn reward(&self, s: u32, a: u32, s2: u32) -> Option<Known<RewardSplit>> {
        self.0.rewards.get(&(s, a, s2)).copied()
    }
}

/// Bytes of answers one program's [`SharedAnswers`] keeps before it starts a new generation.
pub const SHARED_ANSWER_BYTES: usize = 32 << 20;

/// A program's answers, renewed when a generation is full (see the module's text).
pub struct SharedAnswers {
    current: Mutex<Arc<Answers>>,
    budget_bytes: usize,
}

impl SharedAnswers {
    /// Answers of about `budget_bytes` a generation.
    pub fn new(budget_bytes: usize) -> SharedAnswers {
        SharedAnswers {
            current: Mutex::new(Arc::new(Answers::new(budget_bytes))),
            budget_bytes,
        }
    }

    /// The generation to use now (a new one when the last is full).
    pub fn current(&self) -> Arc<Answers> {
        let mut current = self.current.lock();
        if current.is_full() {
            *current = Arc::new(Answers::new(self.budget_bytes));
        }
        current.clone()
    }
}

impl Default for SharedAnswers {
    fn default() -> SharedAnswers {
        SharedAnswers::new(SHARED_ANSWER_BYTES)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_arena_interns_each_value_once_in_order_of_first_sight() {
        let mut arena = Arena::default();
        let values: Vec<Vec<u8>> = (0..2000u32)
            .map(|i| i.to_le_bytes()[..1 + (i % 4) as usize].to_vec())
            .collect();
        let ids: Vec<u32> = values.iter().map(|v| arena.intern(v).0).collect();
        for (value, &id) in values.iter().zip(&ids) {
            assert_eq!(arena.get(id), value.as_slice());
            assert_eq!(arena.find(value), Some(id));
            assert_eq!(arena.intern(value), (id, 0));
        }
        let mut distinct = values.clone();
        distinct.sort();
        distinct.dedup();
        assert_eq!(arena.ends.len(), distinct.len());
        assert_eq!(ids[0], 0);
        assert_eq!(arena.find(b"not there"), None);
    }

    #[test]
    fn a_distribution_is_kept_once_and_a_full_generation_is_renewed() {
        let shared = SharedAnswers::new(2 * (TABLE_ENTRY + 16 + 2 * (ARENA_ENTRY + 2)) + 8);
        let answers = shared.current();
        let asked = std::cell::Cell::new(0);
        let transition = |state: &[u8]| {
            answers
                .transition_of::<()>(state, b"a", || {
                    asked.set(asked.get() + 1);
                    Ok(Some(vec![(state.to_vec(), 0.5), (b"zz".to_vec(), 0.5)]))
                })
                .unwrap()
        };
        let first = transition(b"s1");
        assert_eq!(
            first,
            Some(vec![(b"s1".to_vec(), 0.5), (b"zz".to_vec(), 0.5)])
        );
        assert_eq!(transition(b"s1"), first);
        assert_eq!(asked.get(), 1);
        for state in [b"s2", b"s3", b"s4"] {
            transition(state);
        }
        assert!(answers.is_full(), "{} bytes", answers.bytes());
        // The full generation still answers by ids; the next caller gets a new one.
        let renewed = shared.current();
        assert!(!Arc::ptr_eq(&answers, &renewed));
        assert_eq!(renewed.bytes(), 0);
        assert!(Arc::ptr_eq(&renewed, &shared.current()));
    }

    #[test]
    fn an_observation_probability_is_read_from_the_kept_distribution() {
        let answers = Answers::new(usize::MAX);
        let exact = || Ok::<_, ()>(Some(vec![(b"o1".to_vec(), 0.25), (b"o2".to_vec(), 0.75)]));
        let p = |o: &[u8]| {
            answers
                .observation_probability(b"s", b"a", o, exact)
                .unwrap()
        };
        assert_eq!(p(b"o2"), Some(0.75));
        assert_eq!(p(b"o1"), Some(0.25));
        assert_eq!(p(b"o3"), Some(0.0));
        let sampled = answers
            .observation_probability::<()>(b"t", b"a", b"o1", || Ok(None))
            .unwrap();
        assert_eq!(sampled, None);
        let reward = answers
            .reward_of::<()>(b"s", b"a", b"t", || Ok(Some(vec![((1.0, true), 1.0)])))
            .unwrap();
        assert_eq!(
            reward,
            Known::Exact(RewardSplit {
                mass: [0.0, 1.0],
                reward: [0.0, 1.0]
            })
        );
        let again = answers
            .reward_of::<()>(b"s", b"a", b"t", || panic!("kept"))
            .unwrap();
        assert_eq!(again, reward);
    }
}
