//! POMCP (Silver and Veness, 2010): UCT over action-observation histories, each simulation
//! starting from a state drawn from the belief (the root's particles), with uniformly random
//! rollouts below the tree, beside the paper's belief-space planner because it is the standard
//! online solver users compare against.
//!
//! Pure logic over [`Model`], seeded by the caller's random number generator: root states, UCB
//! ties, rollout actions and draws from the model's exact distributions (where it can enumerate a
//! condition; otherwise the model's own samplers) all come from it. A tree lives for one call.
//!
//! Details: an action never tried at a history node is tried first (in a random order); after
//! that UCB1, Q(h, a) + c·√(ln N(h) / N(h, a)); a history node is added per simulation (the first
//! new one met), below which the rollout runs to `depth`; a done step ends a simulation. The
//! answer is the root action of highest mean return (ties to the more visited, then the first).

use rand::seq::SliceRandom;
use rand::Rng;
use serde::{Deserialize, Serialize};

use super::intern::FxHashMap;
use super::queries::Queries;
use super::{Belief, Model, Plan};

/// How actions are chosen below the tree.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum RolloutPolicy {
    /// Each action with equal probability.
    #[default]
    UniformRandom,
}

/// POMCP's settings. A missing field takes the default.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(default)]
pub struct PomcpSettings {
    /// Simulations per call.
    pub simulations: usize,
    /// c, UCB1's exploration constant (in units of return).
    pub exploration: f64,
    /// Steps simulated from the root, in the tree and the rollout together.
    pub depth: usize,
    /// γ.
    pub discount: f64,
    /// Actions below the tree.
    pub rollout: RolloutPolicy,
}

impl Default for PomcpSettings {
    /// 1000 simulations, c = 1, depth 50, γ = 0.98, uniform random rollouts.
    fn default() -> PomcpSettings {
        PomcpSettings {
            simulations: 1000,
            exploration: 1.0,
            depth: 50,
            discount: 0.98,
            rollout: RolloutPolicy::UniformRandom,
        }
    }
}

/// Statistics of one (history, action) pair.
#[derive(Clone, Default)]
struct ActionNode {
    visits: u32,
    value: f64,
    /// Observation id → history node.
    children: FxHashMap<u32, usize>,
}

/// One history node.
struct HistoryNode {
    visits: u32,
    actions: Vec<ActionNode>,
    depth: usize,
}

/// The root action of highest estimated return from `belief`; None when there are no actions,
/// the belief is empty or no simulation ran.
pub fn plan<M: Model>(
    belief: &Belief,
    actions: &[Vec<u8>],
    model: &mut M,
    settings: &PomcpSettings,
    rng: &mut impl Rng,
) -> Result<Option<Plan>, M::Error> {
    if actions.is_empty() || belief.is_empty() || settings.simulations == 0 {
        return Ok(None);
    }
    let mut q = Queries::new(model, actions, 1);
    let root_states: Vec<(u32, f64)> = belief
        .iter()
        .map(|(state, p)| (q.state_id(state), p))
        .collect();
    let mut tree = Tree {
        q,
        settings,
        nodes: vec![HistoryNode {
            visits: 0,
            actions: vec![ActionNode::default(); actions.len()],
            depth: 0,
        }],
        deepest: 0,
    };
    for _ in 0..settings.simulations {
        let mut target = rng.random::<f64>();
        let mut state = root_states.last().expect("non-empty").0;
        for &(id, p) in &root_states {
            if target < p {
                state = id;
                break;
            }
            target -= p;
        }
        tree.simulate(state, 0, settings.depth, rng)?;
    }
    let root = &tree.nodes[0];
    let mut best: Option<usize> = None;
    for (i, a) in root.actions.iter().enumerate() {
        if a.visits == 0 {
            continue;
        }
        let better = match best {
            None => true,
            Some(b) => {
                let other = &root.actions[b];
                a.value > other.value || (a.value == other.value && a.visits > other.visits)
            }
        };
        if better {
            best = Some(i);
        }
    }
    Ok(best.map(|index| Plan {
        planner: super::PlannerKind::Pomcp,
        index,
        action: actions[index].clone(),
        cost: -root.actions[index].value,
        value: root.actions[index].value,
        rewards_seen: tree.q.rewards_seen(),
        depth: tree.deepest,
        expansions: settings.simulations,
        discovered: tree.nodes.len(),
    }))
}

struct Tree<'a, M: Model> {
    q: Queries<'a, M>,
    settings: &'a PomcpSettings,
    nodes: Vec<HistoryNode>,
    deepest: usize,
}

impl<M: Model> Tree<'_, M> {
    /// One simulation from `state` at history node `node`, `steps` left; the discounted return.
    fn simulate(
        &mut self,
        state: u32,
        node: usize,
        steps: usize,
        rng: &mut impl Rng,
    ) -> Result<f64, M::Error> {
        if steps == 0 {
            return Ok(0.0);
        }
        let a = self.select(node, rng);
        let s2 = self.q.draw_next_state(state, a as u32, rng)?;
        let (r, done) = self.q.draw_reward(state, a as u32, s2, rng)?;
        let value = if done {
            r
        } else {
            let o = self.q.draw_observation(s2, a as u32, rng)?;
            let known = self.nodes[node].actions[a].children.get(&o).copied();
            let future = match known {
                Some(child) => self.simulate(s2, child, steps - 1, rng)?,
                None => {
                    let depth = self.nodes[node].depth + 1;
                    self.deepest = self.deepest.max(depth);
                    let child = self.nodes.len();
                    self.nodes.push(HistoryNode {
                        visits: 0,
                        actions: vec![ActionNode::default(); self.q.actions.len()],
                        depth,
                    });
                    self.nodes[node].actions[a].children.insert(o, child);
                    self.rollout(s2, steps - 1, rng)?
                }
            };
            r + self.settings.discount * future
        };
        let h = &mut self.nodes[node];
        h.visits += 1;
        let stats = &mut h.actions[a];
        stats.visits += 1;
        stats.value += (value - stats.value) / f64::from(stats.visits);
        Ok(value)
    }

    /// An untried action (at random) if any, else the UCB1 choice (ties to the first).
    fn select(&self, node: usize, rng: &mut impl Rng) -> usize {
        let h = &self.nodes[node];
        let mut untried: Vec<usize> = (0..h.actions.len())
            .filter(|&i| h.actions[i].visits == 0)
            .collect();
        if !untried.is_empty() {
            untried.shuffle(rng);
            return untried[0];
        }
        let log_n = f64::from(h.visits.max(1)).ln();
        let mut best = 0;
        let mut best_score = f64::NEG_INFINITY;
        for (i, a) in h.actions.iter().enumerate() {
            let score = a.value + self.settings.exploration * (log_n / f64::from(a.visits)).sqrt();
            if score > best_score {
                best = i;
                best_score = score;
            }
        }
        best
    }

    /// The discounted return of the rollout policy from `state` for `steps` steps.
    fn rollout(
        &mut self,
        mut state: u32,
        steps: usize,
        rng: &mut impl Rng,
    ) -> Result<f64, M::Error> {
        let mut total = 0.0;
        let mut discount = 1.0;
        for _ in 0..steps {
            let a = match self.settings.rollout {
                RolloutPolicy::UniformRandom => rng.random_range(0..self.q.actions.len()) as u32,
            };
            let s2 = self.q.draw_next_state(state, a, rng)?;
            let (r, done) = self.q.draw_reward(state, a, s2, rng)?;
            total += discount * r;
            if done {
                break;
            }
            discount *= self.settings.discount;
            state = s2;
        }
        Ok(total)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::plan::toy::{actions, Tiger, LEFT, LISTEN, OPEN_RIGHT, RIGHT};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn belief_left(p: f64) -> Belief {
        Belief::from_weighted(vec![(vec![LEFT], p), (vec![RIGHT], 1.0 - p)])
    }

    fn run(p: f64, enumerable: bool, seed: u64) -> Plan {
        let settings = PomcpSettings {
            simulations: 3000,
            depth: 10,
            ..PomcpSettings::default()
        };
        let mut model = Tiger::new(seed, enumerable);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        plan(&belief_left(p), &actions(), &mut model, &settings, &mut rng)
            .unwrap()
            .expect("a plan")
    }

    #[test]
    fn listens_when_unsure_and_opens_when_sure() {
        for seed in 0..3 {
            for enumerable in [true, false] {
                assert_eq!(run(0.5, enumerable, seed).action, vec![LISTEN]);
                assert_eq!(run(0.999, enumerable, seed).action, vec![OPEN_RIGHT]);
            }
        }
    }

    #[test]
    fn same_seed_same_plan() {
        assert_eq!(run(0.8, true, 4), run(0.8, true, 4));
        assert_eq!(run(0.8, false, 4), run(0.8, false, 4));
    }

    #[test]
    fn settings_take_defaults_for_missing_fields() {
        let s: PomcpSettings =
            serde_json::from_str(r#"{"simulations": 50, "rollout": "uniform_random"}"#).unwrap();
        assert_eq!(
            s,
            PomcpSettings {
                simulations: 50,
                ..PomcpSettings::default()
            }
        );
    }
}
