//! The paper's belief-space planner (its appendix, Algorithm "BeliefPlanner"): a best-first graph
//! search over beliefs with determinized observation branches, which returns the first action on
//! the path to the node of least accumulated cost.
//!
//! Pure logic over [`Model`]; the resampling offsets come from the caller's random number
//! generator, everything else from the model's own samplers.
//!
//! How the paper's lines are read here (interpretations are marked so in the code too):
//! - Expanding belief b under action a draws `particles` states s ~ b (systematic resampling),
//!   one s' ~ T(s, a) and one (r, done) ~ R(s, a, s') per state, and `rollouts` observations
//!   o ~ O(s', a) per next state ("rollouts per stochastic model query").
//! - The distinct (o, done) pairs sampled are the branches. The branch's weight on each next
//!   state is the exact Pr[o | s', a] when the observation model can be enumerated, otherwise
//!   the fraction of that state's sampled observations equal to o; states whose `done` differs
//!   from the branch's get none. p̂ is the mean weight over the drawn states, so Σ p̂ ≤ 1 over the
//!   branches; b' = Branch(b, a, o) is the weighted next states; r̂ is the reward averaged with the
//!   same weights (the reward expected on that branch). A branch with done is terminal: a leaf.
//! - g' = g − r̂ − λ·ln p̂ + α·H(b') + cost(a), exactly as the paper's line: the entropy term is
//!   part of the accumulated cost, not a separate A* heuristic, and the queue pops least g.
//! - The closed set and the cost table are keyed by (belief identity, done).
//! - The budget H counts expansions; popping a terminal or closed node does not count.
//! - The answer is the least-g node among every node the search discovered (the cost table:
//!   expanded, still open, and terminal leaves already popped), excluding the root; ties go to
//!   the earlier discovered node.

use std::cmp::Ordering;
use std::collections::{BTreeMap, BTreeSet, BinaryHeap, HashSet};

use rand::Rng;

use super::{Belief, BeliefId, Model};

/// The planner's settings (the paper's appendix table; DOMAINS.md gives them per domain).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannerSettings {
    /// H: the budget of node expansions.
    pub expansions: usize,
    /// Samples per stochastic model query (observations drawn per next state).
    pub rollouts: usize,
    /// λ: weight of the negative log-probability of an observation branch.
    pub lambda: f64,
    /// α: weight of the child belief's entropy.
    pub alpha: f64,
    /// cost(a), the same for every action.
    pub action_cost: f64,
    /// States drawn from a belief to expand it.
    pub particles: usize,
}

/// The planner's answer.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The index of the first action in the list the planner was given.
    pub index: usize,
    /// That action's canonical bytes.
    pub action: Vec<u8>,
    /// The accumulated cost g of the best node.
    pub cost: f64,
    /// The best node's depth (1 for a child of the root).
    pub depth: usize,
    /// Expansions done.
    pub expansions: usize,
    /// Nodes discovered (cost-table entries, the root included).
    pub discovered: usize,
}

/// The first action of the least-cost path from `belief`; None when there are no actions, the
/// belief is empty, or no branch could be formed.
pub fn plan<M: Model>(
    belief: &Belief,
    actions: &[Vec<u8>],
    model: &mut M,
    settings: &PlannerSettings,
    rng: &mut impl Rng,
) -> Result<Option<Plan>, M::Error> {
    if actions.is_empty() || belief.is_empty() {
        return Ok(None);
    }
    let root_key = (belief.identity(), false);
    let mut nodes = vec![Node {
        belief: belief.clone(),
        g: 0.0,
        first_action: None,
        depth: 0,
        key: root_key,
    }];
    let mut cost: BTreeMap<(BeliefId, bool), usize> = BTreeMap::from([(root_key, 0)]);
    let mut closed: HashSet<(BeliefId, bool)> = HashSet::new();
    let mut open = BinaryHeap::from([Entry { g: 0.0, node: 0 }]);
    let mut expansions = 0;

    while expansions < settings.expansions {
        let Some(Entry { node: index, .. }) = open.pop() else {
            break;
        };
        let key = nodes[index].key;
        if key.1 || closed.contains(&key) {
            continue;
        }
        closed.insert(key);
        expansions += 1;
        // A closed node is never expanded again: its particles can go.
        let parent = std::mem::take(&mut nodes[index].belief);
        let (g, depth, first_action) = {
            let node = &nodes[index];
            (node.g, node.depth, node.first_action)
        };
        for (action_index, action) in actions.iter().enumerate() {
            for branch in branches(&parent, action, model, settings, rng)? {
                let child_g = g - branch.reward - settings.lambda * branch.probability.ln()
                    + settings.alpha * branch.belief.entropy()
                    + settings.action_cost;
                let child_key = (branch.belief.identity(), branch.done);
                let better = match cost.get(&child_key) {
                    Some(&known) => child_g < nodes[known].g,
                    None => true,
                };
                if better {
                    let child = nodes.len();
                    nodes.push(Node {
                        belief: branch.belief,
                        g: child_g,
                        first_action: Some(first_action.unwrap_or(action_index)),
                        depth: depth + 1,
                        key: child_key,
                    });
                    cost.insert(child_key, child);
                    open.push(Entry {
                        g: child_g,
                        node: child,
                    });
                }
            }
        }
    }

    let best = cost
        .values()
        .copied()
        .filter(|&index| index != 0)
        .min_by(|&a, &b| nodes[a].g.total_cmp(&nodes[b].g).then(a.cmp(&b)));
    Ok(best.map(|index| {
        let node = &nodes[index];
        let first = node
            .first_action
            .expect("only the root has no first action");
        Plan {
            index: first,
            action: actions[first].clone(),
            cost: node.g,
            depth: node.depth,
            expansions,
            discovered: cost.len(),
        }
    }))
}

/// A search node. Replaced nodes stay in the arena (their queue entries go stale harmlessly:
/// the better copy pops first and closes the key).
struct Node {
    belief: Belief,
    g: f64,
    first_action: Option<usize>,
    depth: usize,
    key: (BeliefId, bool),
}

/// A queue entry; the heap pops the least g, then the earliest node.
struct Entry {
    g: f64,
    node: usize,
}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .g
            .total_cmp(&self.g)
            .then_with(|| other.node.cmp(&self.node))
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

/// One determinized outcome of an action.
#[derive(Debug)]
struct Branch {
    done: bool,
    /// p̂: the estimated probability of this (observation, done) outcome.
    probability: f64,
    /// r̂: the reward expected on this branch.
    reward: f64,
    /// b' = Branch(b, a, o).
    belief: Belief,
}

/// The branches of `action` from `belief` (see the module's notes), in (observation, done)
/// order.
fn branches<M: Model>(
    belief: &Belief,
    action: &[u8],
    model: &mut M,
    settings: &PlannerSettings,
    rng: &mut impl Rng,
) -> Result<Vec<Branch>, M::Error> {
    let states = belief.resample(settings.particles.max(1), rng);
    let n = states.len();
    let rollouts = settings.rollouts.max(1);
    let mut next_states = Vec::with_capacity(n);
    let mut rewards = Vec::with_capacity(n);
    let mut dones = Vec::with_capacity(n);
    let mut sampled: Vec<BTreeMap<Vec<u8>, usize>> = Vec::with_capacity(n);
    let mut outcomes: BTreeSet<(Vec<u8>, bool)> = BTreeSet::new();
    for state in &states {
        let next_state = model.sample_transition(state, action)?;
        let (reward, done) = model.sample_reward(state, action, &next_state)?;
        let mut counts = BTreeMap::new();
        for _ in 0..rollouts {
            let observation = model.sample_observation(&next_state, action)?;
            outcomes.insert((observation.clone(), done));
            *counts.entry(observation).or_insert(0) += 1;
        }
        next_states.push(next_state);
        rewards.push(reward);
        dones.push(done);
        sampled.push(counts);
    }

    // Once the model says it cannot enumerate, stop asking for this action.
    let mut enumerable = true;
    let mut out = Vec::with_capacity(outcomes.len());
    for (observation, done) in outcomes {
        let mut child = Belief::new();
        let mut mass = 0.0;
        let mut reward = 0.0;
        for j in (0..n).filter(|&j| dones[j] == done) {
            let exact = if enumerable {
                model.observation_probability(&next_states[j], action, &observation)?
            } else {
                None
            };
            let weight = match exact {
                Some(p) if p.is_finite() && p > 0.0 => p,
                Some(_) => 0.0,
                None => {
                    enumerable = false;
                    sampled[j].get(&observation).copied().unwrap_or(0) as f64 / rollouts as f64
                }
            };
            if weight > 0.0 {
                child.add(next_states[j].clone(), weight);
                mass += weight;
                reward += weight * rewards[j];
            }
        }
        if mass > 0.0 {
            child.normalize();
            out.push(Branch {
                done,
                probability: mass / n as f64,
                reward: reward / mass,
                belief: child,
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::toy::{actions, Tiger, LEFT, LISTEN, OPEN_RIGHT, RIGHT};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// DOMAINS.md's Tiger settings; the planner's particle count is this test's choice.
    const TIGER: PlannerSettings = PlannerSettings {
        expansions: 50,
        rollouts: 10,
        lambda: 0.01,
        alpha: 0.0,
        action_cost: 0.01,
        particles: 300,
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

    #[test]
    fn listens_from_the_uniform_belief() {
        for seed in 0..5 {
            for enumerable in [true, false] {
                let plan = plan_tiger(&belief_left(0.5), enumerable, seed);
                assert_eq!(plan.action, vec![LISTEN], "seed {seed}: {plan:?}");
                assert!(plan.depth >= 2, "the best path ends by opening a door");
                assert_eq!(plan.expansions, 50);
            }
        }
    }

    /// With these costs one more LISTEN pays while the posterior gain of hearing the likely side
    /// exceeds cost(a) + λ·(−ln p̂) ≈ 0.012: from 0.97 (→ 0.9945) and 0.98 (→ 0.9964) it still
    /// listens; from about 0.985 on it opens. Hence 0.995 here.
    #[test]
    fn opens_the_right_door_when_the_tiger_is_surely_left() {
        for seed in 0..5 {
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
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let out = branches(&belief_left(0.5), &[LISTEN], &mut model, &TIGER, &mut rng).unwrap();
        assert_eq!(out.len(), 2);
        for branch in &out {
            assert!(!branch.done);
            assert!((branch.probability - 0.5).abs() < 1e-12);
            assert_eq!(branch.reward, 0.0);
            assert!((branch.belief.top(1)[0].1 - 0.85).abs() < 1e-12);
        }
        let open = branches(
            &belief_left(0.5),
            &[OPEN_RIGHT],
            &mut model,
            &TIGER,
            &mut rng,
        )
        .unwrap();
        assert_eq!(open.len(), 1);
        assert!(open[0].done);
        assert!((open[0].probability - 1.0).abs() < 1e-12);
        assert!((open[0].reward - 0.5).abs() < 1e-12);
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
