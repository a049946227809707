//! The paper's belief-space planner (its appendix, Algorithm "BeliefPlanner"): a best-first graph
//! search over beliefs with determinized observation branches, which returns the first action on
//! the path to the discovered node of least cost.
//!
//! Pure logic over [`Model`]; the only randomness of its own (resampling a belief down to
//! `particles` states) comes from the caller's random number generator, everything else from
//! the model's own samplers.
//!
//! The appendix leaves details open; they are read the way the paper's released code
//! (`PO_DAStar`) runs them, since its experiment settings (DOMAINS.md) were tuned for that code:
//! - A node's belief is categorical: its distinct states with their probabilities (beliefs are
//!   merged particle sets). Expanding it under action a takes every state s (when there are more
//!   than `particles`, a systematic resample of `particles` of them, merged), its next states s',
//!   the (reward, done) of (s, a, s') and the observations o of (s', a). Each of those three is the
//!   model's exact distribution where it can enumerate it (a deterministic condition is one
//!   outcome), otherwise `rollouts` samples ("rollouts per stochastic model query"; the reward is
//!   drawn once, as the released code does).
//! - A branch is one (o, done) outcome: b' = Branch(b, a, o) weighs each s' by
//!   Pr\[s\] · Pr[s' | s, a] · Pr[done | s, a, s'] · Pr[o | s', a]; p̂ = Pr[o, done | b, a] is its
//!   total mass and r̂ the reward expected on it. A done branch is terminal: a leaf. (The released
//!   code branches on o alone and calls a branch terminal when all its particles are; splitting by
//!   done keeps particles that ended the episode out of beliefs that go on.)
//! - g' = g − r̂ − λ·ln p̂ + cost(a) accumulates along the path; the entropy term is the
//!   heuristic: nodes are ordered, and the answer chosen, by f = g' + α·H(b'). (The appendix's
//!   line adds α·ĥ into g' itself; the released code adds it only to the priority. Accumulated,
//!   the entropy of every belief on the way outweighs the reward: with λ = α = 1 on MiniGrid the
//!   agent wanders. With it as the heuristic, −ln p̂ and H(b') nearly cancel over a split, and
//!   the search is a shortest path to reward through the most favourable observations.)
//! - Cost table and closed set are keyed by (belief identity, done); a child enters the open
//!   queue when its key is new or its g is lower than the key's. Ties in the queue go first in,
//!   first out.
//! - The budget H counts nodes taken from the queue that were not closed yet, terminal leaves
//!   included (as the released code counts them).
//! - The answer is the least-f node among every node discovered (expanded, still open, and
//!   terminal leaves), the root excepted unless a path came back to it; ties go to the key
//!   discovered first. A failure leaf (done without positive reward) is the answer only when
//!   nothing else was discovered.
//!
//! One addition of ours, off by default, the risk premium (`risk`, μ, a `domain.toml` planner
//! setting; MiniGrid Lava's is 3, every other domain's 0): determinized branches are
//! optimistic, so a path that ends at the goal assumes the world where every step on it was safe,
//! and a step that ends the episode in failure with probability p_fail (MiniGrid Lava's first
//! step, taken before anything was seen) costs it nothing more than −λ·ln(1 − p_fail), which the
//! branch's own probability pays anyway wherever on the path the risk is taken. The premium
//! −μ·ln(1 − p_fail) on the branches that go on charges the risk when it is taken, so a path
//! that first looks (turns, or moves where it has seen) beats one that steps blindly.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashSet};
use std::hash::BuildHasherDefault;

use rand::Rng;
use serde::{Deserialize, Serialize};

use super::intern::{belief_key, entropy, FxHashMap, FxHasher};
use super::queries::{resample_down, Queries};
use super::{Belief, Model, Plan};

/// The planner's settings (the paper's appendix table; DOMAINS.md gives them per domain). A
/// missing field takes the default, the released code's MiniGrid settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(default)]
pub struct BeliefSearchSettings {
    /// H: the budget of node expansions.
    pub expansions: usize,
    /// Samples per stochastic model query (where a distribution cannot be enumerated).
    pub rollouts: usize,
    /// λ: weight of the negative log-probability of an observation branch.
    pub lambda: f64,
    /// α: weight of the child belief's entropy (the heuristic).
    pub alpha: f64,
    /// cost(a), the same for every action.
    pub action_cost: f64,
    /// Most distinct states a belief is expanded with (a larger one is resampled down).
    pub particles: usize,
    /// μ: weight of the risk premium −μ·ln(1 − p_fail) on the branches that go on after an
    /// action that ends the episode without reward with probability p_fail (0, the default:
    /// none, the paper's planner).
    pub risk: f64,
}

impl Default for BeliefSearchSettings {
    /// The released code's MiniGrid settings: 1000 expansions, 1 rollout, λ = α = 1, action
    /// cost 0.01, 10 particles; no risk premium (MiniGrid Lava's `domain.toml` sets one).
    fn default() -> BeliefSearchSettings {
        BeliefSearchSettings {
            expansions: 1000,
            rollouts: 1,
            lambda: 1.0,
            alpha: 1.0,
            action_cost: 0.01,
            particles: 10,
            risk: 0.0,
        }
    }
}

/// The first action of the least-cost path from `belief`; None when there are no actions, the
/// belief is empty, or no branch could be formed.
pub fn plan<M: Model>(
    belief: &Belief,
    actions: &[Vec<u8>],
    model: &mut M,
    settings: &BeliefSearchSettings,
    rng: &mut impl Rng,
) -> Result<Option<Plan>, M::Error> {
    if actions.is_empty() || belief.is_empty() {
        return Ok(None);
    }
    let mut search = Search {
        q: Queries::new(model, actions, settings.rollouts),
        settings,
    };
    let mut root: Vec<(u32, f64)> = belief
        .iter()
        .map(|(state, p)| (search.q.state_id(state), p))
        .collect();
    root.sort_by_key(|e| e.0);
    search.run(root, rng)
}

type Key = (u64, bool);

/// A search node. Replaced nodes stay in the arena (their queue entries go stale harmlessly:
/// the better copy pops first and closes the key).
struct Node {
    /// The belief over interned states, sorted by id, normalized; taken when expanded.
    belief: Vec<(u32, f64)>,
    g: f64,
    f: f64,
    /// Σ r̂ along the path from the root (the reward this determinized path expects).
    reward: f64,
    first_action: Option<usize>,
    depth: usize,
    key: Key,
    /// A terminal leaf without positive reward (the episode failed there).
    failure: bool,
}

/// A queue entry; the heap pops the least f, then the earliest pushed.
struct Entry {
    f: f64,
    seq: usize,
    node: usize,
}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .f
            .total_cmp(&self.f)
            .then_with(|| other.seq.cmp(&self.seq))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Entry {}

/// One planner call's working state: the model's answers and the settings.
struct Search<'a, M: Model> {
    q: Queries<'a, M>,
    settings: &'a BeliefSearchSettings,
}

/// The search graph: every node discovered, the cost table and closed set by key, and the open
/// queue.
struct Graph {
    nodes: Vec<Node>,
    /// Key → its best node so far.
    table: FxHashMap<Key, usize>,
    /// The keys in the order they were discovered (ties of the answer go to the first).
    order: Vec<Key>,
    closed: HashSet<Key, BuildHasherDefault<FxHasher>>,
    open: BinaryHeap<Entry>,
    /// The next queue entry's sequence number.
    seq: usize,
}

impl Graph {
    /// The graph of the root belief alone, open.
    fn rooted(root: Vec<(u32, f64)>) -> Graph {
        let root_key = (belief_key(&root), false);
        let nodes = vec![Node {
            belief: root,
            g: 0.0,
            f: 0.0,
            reward: 0.0,
            first_action: None,
            depth: 0,
            key: root_key,
            failure: false,
        }];
        let mut table: FxHashMap<Key, usize> = FxHashMap::default();
        table.insert(root_key, 0);
        Graph {
            nodes,
            table,
            order: vec![root_key],
            closed: HashSet::default(),
            open: BinaryHeap::from([Entry {
                f: 0.0,
                seq: 0,
                node: 0,
            }]),
            seq: 1,
        }
    }

    /// Adds `child`, which improves on its key's node (or is the first of its key, `new_key`):
    /// it goes into the cost table and the open queue.
    fn add(&mut self, child: Node, new_key: bool) {
        let (key, f) = (child.key, child.f);
        let index = self.nodes.len();
        self.nodes.push(child);
        if new_key {
            self.order.push(key);
        }
        self.table.insert(key, index);
        self.open.push(Entry {
            f,
            seq: self.seq,
            node: index,
        });
        self.seq += 1;
    }

    /// The least-f node discovered, the root excepted; a failure leaf only when nothing else
    /// was discovered; ties to the key discovered first.
    fn best(&self) -> Option<usize> {
        let mut best: Option<usize> = None;
        for key in &self.order {
            let index = self.table[key];
            if self.nodes[index].first_action.is_none() {
                continue;
            }
            let rank = |n: &Node| (n.failure, n.f);
            if best.is_none_or(|b| {
                let (a, b) = (rank(&self.nodes[index]), rank(&self.nodes[b]));
                (!a.0 && b.0) || (a.0 == b.0 && a.1 < b.1)
            }) {
                best = Some(index);
            }
        }
        best
    }
}

impl<M: Model> Search<'_, M> {
    /// The search from `root` within the budget of expansions: the first action of the best
    /// node discovered.
    fn run(&mut self, root: Vec<(u32, f64)>, rng: &mut impl Rng) -> Result<Option<Plan>, M::Error> {
        let mut graph = Graph::rooted(root);
        let mut expansions = 0;
        while expansions < self.settings.expansions {
            let Some(Entry { node: index, .. }) = graph.open.pop() else {
                break;
            };
            let key = graph.nodes[index].key;
            if !graph.closed.insert(key) {
                continue;
            }
            expansions += 1;
            if key.1 {
                continue;
            }
            self.expand(&mut graph, index, rng)?;
        }
        Ok(graph.best().map(|index| {
            let node = &graph.nodes[index];
            let first = node
                .first_action
                .expect("only the root has no first action");
            Plan {
                planner: super::PlannerKind::BeliefSearch,
                index: first,
                action: self.q.actions[first].clone(),
                cost: node.f,
                value: node.reward,
                rewards_seen: self.q.rewards_seen(),
                depth: node.depth,
                expansions,
                discovered: graph.table.len(),
            }
        }))
    }

    /// Expands node `index` under every action: each determinized branch becomes a child,
    /// added to the graph if it improves on its key's node, its g charged the risk premium of the action's failure branches.
    fn expand(
        &mut self,
        graph: &mut Graph,
        index: usize,
        rng: &mut impl Rng,
    ) -> Result<(), M::Error> {
        // A closed node is never expanded again: its belief can go.
        let parent = std::mem::take(&mut graph.nodes[index].belief);
        let parent = resample_down(parent, self.settings.particles, rng);
        let (g, reward, depth, first_action) = {
            let node = &graph.nodes[index];
            (node.g, node.reward, node.depth, node.first_action)
        };
        for action_index in 0..self.q.actions.len() {
            let branches = self.q.branches(&parent, action_index)?;
            let p_fail: f64 = branches
                .iter()
                .filter(|b| b.done && b.reward <= 0.0)
                .map(|b| b.probability)
                .sum();
            let premium = if p_fail > 0.0 && p_fail < 1.0 {
                -self.settings.risk * (1.0 - p_fail).ln()
            } else {
                0.0
            };
            for branch in branches {
                let failure = branch.done && branch.reward <= 0.0;
                let child_g = g - branch.reward - self.settings.lambda * branch.probability.ln()
                    + self.settings.action_cost
                    + if branch.done { 0.0 } else { premium };
                let child_key = (belief_key(&branch.belief), branch.done);
                let known = graph.table.get(&child_key).copied();
                if known.is_some_and(|k| child_g >= graph.nodes[k].g) {
                    continue;
                }
                let child_f = child_g + self.settings.alpha * entropy(&branch.belief);
                let new_key = known.is_none();
                graph.add(
                    Node {
                        belief: branch.belief,
                        g: child_g,
                        f: child_f,
                        reward: reward + branch.reward,
                        first_action: Some(first_action.unwrap_or(action_index)),
                        depth: depth + 1,
                        key: child_key,
                        failure,
                    },
                    new_key,
                );
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::plan::toy::{actions, Tiger, LEFT, LISTEN, OPEN_LEFT, OPEN_RIGHT, RIGHT};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// DOMAINS.md's Tiger settings.
    const TIGER: BeliefSearchSettings = BeliefSearchSettings {
        expansions: 50,
        rollouts: 10,
        lambda: 0.01,
        alpha: 0.0,
        action_cost: 0.01,
        particles: 3000,
        risk: 1.0,
    };

    fn belief_left(p: f64) -> Belief {
        Belief::from_weighted(vec![(vec![LEFT], p), (vec![RIGHT], 1.0 - p)])
    }

    fn plan_tiger(belief: &Belief, enumerable: bool, seed: u64) -> Plan {
        let mut model = Tiger::new(seed, enumerable);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        plan(belief, &actions(), &mut model, &TIGER, &mut rng)
            .unwrap()
            .expect("a plan")
    }

    fn search(model: &mut Tiger) -> Search<'_, Tiger> {
        static ACTIONS: std::sync::OnceLock<Vec<Vec<u8>>> = std::sync::OnceLock::new();
        Search {
            q: Queries::new(model, ACTIONS.get_or_init(actions), TIGER.rollouts),
            settings: &TIGER,
        }
    }

    #[test]
    fn listens_from_the_uniform_belief() {
        for seed in 0..5 {
            for enumerable in [true, false] {
                let plan = plan_tiger(&belief_left(0.5), enumerable, seed);
                assert_eq!(plan.action, vec![LISTEN], "seed {seed}: {plan:?}");
                assert!(plan.depth >= 2, "the best path ends by opening a door");
                // The listening chain runs out where beliefs equal to 2⁻³² share an identity.
                assert!((10..=50).contains(&plan.expansions), "{plan:?}");
            }
        }
    }

    /// With these costs one more LISTEN pays while the posterior gain of hearing the likely side
    /// exceeds cost(a) + λ·(−ln p̂) ≈ 0.012: from 0.97 (→ 0.9945) it still listens; from 0.9945
    /// (→ 0.999) it opens.
    #[test]
    fn opens_the_right_door_when_the_tiger_is_surely_left() {
        for seed in 0..5 {
            let plan = plan_tiger(&belief_left(0.97), true, seed);
            assert_eq!(plan.action, vec![LISTEN], "seed {seed}: {plan:?}");
            for enumerable in [true, false] {
                let plan = plan_tiger(&belief_left(0.995), enumerable, seed);
                assert_eq!(plan.action, vec![OPEN_RIGHT], "seed {seed}: {plan:?}");
                assert_eq!(plan.depth, 1);
            }
        }
    }

    #[test]
    fn listen_branches_are_the_exact_posteriors() {
        let mut model = Tiger::new(1, true);
        let mut search = search(&mut model);
        let root: Vec<(u32, f64)> = vec![
            (search.q.state_id(&[LEFT]), 0.5),
            (search.q.state_id(&[RIGHT]), 0.5),
        ];
        let out = search.q.branches(&root, usize::from(LISTEN)).unwrap();
        assert_eq!(out.len(), 2);
        for branch in &out {
            assert!(!branch.done);
            assert!((branch.probability - 0.5).abs() < 1e-12);
            assert_eq!(branch.reward, 0.0);
            let top = branch.belief.iter().map(|e| e.1).fold(0.0, f64::max);
            assert!((top - 0.85).abs() < 1e-12);
        }
        let open = search.q.branches(&root, usize::from(OPEN_RIGHT)).unwrap();
        assert_eq!(open.len(), 1);
        assert!(open[0].done);
        assert!((open[0].probability - 1.0).abs() < 1e-12);
        assert!((open[0].reward - 0.5).abs() < 1e-12);
        let open = search.q.branches(&root, usize::from(OPEN_LEFT)).unwrap();
        assert_eq!(open.len(), 1);
    }

    #[test]
    fn a_deterministic_model_is_asked_once_per_condition() {
        let mut model = Tiger::new(2, true);
        plan(
            &belief_left(0.5),
            &actions(),
            &mut model,
            &TIGER,
            &mut ChaCha8Rng::seed_from_u64(2),
        )
        .unwrap()
        .expect("a plan");
        // 2 states × 3 actions: one transition, reward and observation query each.
        assert_eq!(model.calls, 3 * 6);
    }

    #[test]
    fn same_seed_same_plan() {
        for enumerable in [true, false] {
            let a = plan_tiger(&belief_left(0.7), enumerable, 9);
            let b = plan_tiger(&belief_left(0.7), enumerable, 9);
            assert_eq!(a, b);
        }
    }

    #[test]
    fn a_large_belief_is_resampled_down() {
        let settings = BeliefSearchSettings {
            particles: 4,
            ..TIGER
        };
        let belief: Vec<(u32, f64)> = (0..10).map(|i| (i, 0.1)).collect();
        let capped = resample_down(
            belief,
            settings.particles,
            &mut ChaCha8Rng::seed_from_u64(3),
        );
        assert_eq!(capped.len(), 4);
        assert!((capped.iter().map(|e| e.1).sum::<f64>() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn settings_take_defaults_for_missing_fields() {
        let s: BeliefSearchSettings = serde_json::from_str(r#"{"expansions": 7}"#).unwrap();
        assert_eq!(
            s,
            BeliefSearchSettings {
                expansions: 7,
                ..BeliefSearchSettings::default()
            }
        );
    }

    /// A cliff: in world 1 (probability 0.2) the first STEP falls (done, reward 0); in world 0
    /// two STEPs reach the goal (reward 1). LOOK shows the world and changes nothing.
    struct Cliff;

    const STEP: u8 = 0;
    const LOOK: u8 = 1;

    impl Model for Cliff {
        type Error = std::convert::Infallible;
        fn sample_initial(&mut self) -> Result<Vec<u8>, Self::Error> {
            Ok(vec![0, 0])
        }
        fn sample_transition(&mut self, s: &[u8], a: &[u8]) -> Result<Vec<u8>, Self::Error> {
            Ok(match (a[0], s[0], s[1]) {
                (STEP, 1, 0) => vec![1, 3],
                (STEP, w, p) if p < 2 => vec![w, p + 1],
                _ => s.to_vec(),
            })
        }
        fn sample_observation(&mut self, s2: &[u8], a: &[u8]) -> Result<Vec<u8>, Self::Error> {
            Ok(if a[0] == LOOK {
                vec![9, s2[0]]
            } else {
                vec![s2[1]]
            })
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
            s: &[u8],
            a: &[u8],
            s2: &[u8],
        ) -> Result<(f64, bool), Self::Error> {
            Ok(match (a[0], s[1], s2[1]) {
                (STEP, 1, 2) => (1.0, true),
                (STEP, 0, 3) => (0.0, true),
                _ => (0.0, false),
            })
        }
    }

    #[test]
    fn the_risk_premium_looks_before_a_blind_step() {
        let belief = Belief::from_weighted(vec![(vec![0, 0], 0.8), (vec![1, 0], 0.2)]);
        let actions = vec![vec![STEP], vec![LOOK]];
        let first = |risk: f64| {
            let settings = BeliefSearchSettings {
                expansions: 100,
                rollouts: 1,
                lambda: 1.0,
                alpha: 1.0,
                action_cost: 0.01,
                particles: 10,
                risk,
            };
            let mut rng = ChaCha8Rng::seed_from_u64(0);
            plan(&belief, &actions, &mut Cliff, &settings, &mut rng)
                .unwrap()
                .expect("a plan")
        };
        // Determinized, the best branch (world 0) steps at once: −ln 0.8 is paid either way.
        assert_eq!(first(0.0).action, vec![STEP]);
        let cautious = first(3.0);
        assert_eq!(cautious.action, vec![LOOK], "{cautious:?}");
        assert_eq!(cautious.depth, 3);
    }

    #[test]
    fn nothing_to_plan_is_none() {
        let mut model = Tiger::new(0, true);
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        assert_eq!(
            plan(&Belief::new(), &actions(), &mut model, &TIGER, &mut rng).unwrap(),
            None
        );
        assert_eq!(
            plan(&belief_left(0.5), &[], &mut model, &TIGER, &mut rng).unwrap(),
            None
        );
    }
}
