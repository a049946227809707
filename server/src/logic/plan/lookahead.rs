//! The default planner, for a domain that names none: a depth-limited expectimax over beliefs,
//! deepened one step at a time while its budget lasts, with the fully observable MDP's values
//! ([`super::mdp`]) at its leaves.
//!
//! Why this shape: the paper's belief search minimizes a determinized cost, so a reward beyond
//! its expansions cannot guide it (in a corridor with a far dock it walks into the near wall,
//! where observations are most predictable), and POMCP's estimates are returns sampled through
//! random rollouts, so a penalty of −100 drowns its exploration unless c is tuned. Here every
//! action's value is an expected discounted return computed from the model's exact distributions
//! (where it can enumerate them): Q(b, a) = Σ over the (observation, done) branches of
//! p̂ · (r̂ + γ · V(b′)), with V(b′) the best Q one step deeper and, at the depth reached,
//! Σ_s b′(s) · V_h(s) from the MDP solved on the states reachable from the belief (h the steps
//! the episode has left there). Every leaf of one search lies at the same depth, so the
//! estimate's optimism (it assumes the state known from then on) shifts every action alike
//! rather than favouring shallow paths. No setting depends on the domain's reward scale.
//!
//! Details: beliefs are categorical, as in the belief search ([`Queries::branches`]), resampled
//! down to `particles` states before an expansion; a belief met again at the same remaining
//! depth is valued once; depth d + 1 starts only when depth d completed and its expected cost
//! (the last depth's, times the last growth) fits in what is left of `expansions`; a depth that
//! runs out of them anyway is dropped (the deepest complete one answers); ties at the root are
//! broken at random.
//!
//! A portfolio of two, per call: when nothing within reach carried a reward (the MDP's values
//! are all alike, e.g. because the reward lies past the `mdp_states` it could value), the
//! paper's belief search, whose determinized paths run much deeper along the likeliest
//! observations, is asked too (`fallback_expansions`, at its default settings otherwise), and its
//! answer is taken when it saw a reward; the plan then names it as the planner that chose.
//!
//! Pure logic over [`Model`], seeded by the caller's random number generator.

use rand::Rng;
use serde::{Deserialize, Serialize};

use super::astar;
use super::intern::{belief_key, FxHashMap};
use super::mdp::MdpValues;
use super::queries::{resample_down, Queries};
use super::{Belief, Model, Plan, PlannerKind};

/// The default planner's settings. A missing field takes its default; none of them depends on
/// the domain but the discount and the steps the episode has left, which the caller sets.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(default)]
pub struct LookaheadSettings {
    /// Belief nodes expanded per call, over every depth tried.
    pub expansions: usize,
    /// The deepest search, in steps.
    pub max_depth: usize,
    /// Steps the episode has left, the current one included (the caller lowers it as the
    /// episode goes).
    pub horizon: usize,
    /// γ.
    pub discount: f64,
    /// Most states of the fully observable MDP valued for the leaves.
    pub mdp_states: usize,
    /// Samples per stochastic model query (where a distribution cannot be enumerated).
    pub rollouts: usize,
    /// Most distinct states a belief is expanded with (a larger one is resampled down).
    pub particles: usize,
    /// When no reward was within reach (the MDP's states past `mdp_states` hid it), the paper's
    /// belief search (at its defaults) with this many expansions is asked too, and its answer
    /// taken when it saw a reward; 0: never.
    pub fallback_expansions: usize,
}

impl Default for LookaheadSettings {
    /// 2000 expansions, depth up to 12, horizon 100, γ = 0.95, 2000 MDP states, 10 samples per
    /// stochastic query, 64 states per expansion, a fallback of 1000 belief search expansions.
    fn default() -> LookaheadSettings {
        LookaheadSettings {
            expansions: 2000,
            max_depth: 12,
            horizon: 100,
            discount: 0.95,
            mdp_states: 2000,
            rollouts: 10,
            particles: 64,
            fallback_expansions: 1000,
        }
    }
}

/// Ties at the root: values this close (relative) count as equal.
const TIE: f64 = 1e-9;

/// The action of highest expected discounted return from `belief`; None when there are no
/// actions or the belief is empty.
pub fn plan<M: Model>(
    belief: &Belief,
    actions: &[Vec<u8>],
    model: &mut M,
    settings: &LookaheadSettings,
    rng: &mut impl Rng,
) -> Result<Option<Plan>, M::Error> {
    if actions.is_empty() || belief.is_empty() {
        return Ok(None);
    }
    let mut q = Queries::new(model, actions, settings.rollouts);
    let mut root: Vec<(u32, f64)> = belief
        .iter()
        .map(|(state, p)| (q.state_id(state), p))
        .collect();
    root.sort_by_key(|e| e.0);
    let root = resample_down(root, settings.particles, rng);
    let horizon = settings.horizon.max(1);
    let deepest = settings.max_depth.clamp(1, horizon);
    let states: Vec<u32> = root.iter().map(|e| e.0).collect();
    // A leaf at depth D has horizon − D steps left.
    let mdp = MdpValues::solve(
        &mut q,
        &states,
        settings.mdp_states,
        settings.discount,
        horizon - 1,
        horizon - deepest,
    )?;
    let mut search = Search {
        q,
        mdp,
        settings,
        budget: settings.expansions.max(1),
        expanded: 0,
        memo: FxHashMap::default(),
        leaves: 0,
    };
    let mut best: Option<(usize, Vec<f64>)> = None;
    // Expansions the last two complete depths took, for the next one's estimate.
    let (mut before, mut last) = (0usize, 0usize);
    for depth in 1..=deepest {
        if before > 0 {
            // The next depth costs about as many times more as the last did: when that cannot
            // fit in what is left, stop rather than spend the rest on a search that is dropped.
            let growth = (last as f64 / before as f64).max(1.0);
            if last as f64 * growth > (search.budget - search.expanded) as f64 {
                break;
            }
        }
        search.memo.clear();
        search.leaves = 0;
        let start = search.expanded;
        match search.root(&root, depth, horizon - depth, rng)? {
            Some(values) => best = Some((depth, values)),
            None => break,
        }
        (before, last) = (last.max(1), search.expanded - start);
        if search.leaves == 0 {
            // Every branch ended the episode before this depth: deeper is the same search.
            break;
        }
    }
    let Some((depth, values)) = best else {
        return Ok(None);
    };
    let top = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let tied: Vec<usize> = (0..values.len())
        .filter(|&a| values[a] >= top - TIE * top.abs().max(1.0))
        .collect();
    let index = tied[rng.random_range(0..tied.len())];
    let plan = Plan {
        planner: PlannerKind::Lookahead,
        index,
        action: actions[index].clone(),
        cost: -values[index],
        value: values[index],
        rewards_seen: search.q.rewards_seen(),
        depth,
        expansions: search.expanded,
        discovered: search.mdp.states(),
    };
    if plan.reward_in_reach() || settings.fallback_expansions == 0 {
        return Ok(Some(plan));
    }
    // Blind: the determinized belief search reaches further along the likeliest observations;
    // its answer is taken when it saw a reward.
    let fallback = astar::BeliefSearchSettings {
        expansions: settings.fallback_expansions,
        ..astar::BeliefSearchSettings::default()
    };
    let searched = astar::plan(belief, actions, search.q.model, &fallback, rng)?;
    Ok(Some(match searched {
        Some(found) if found.reward_in_reach() => found,
        _ => plan,
    }))
}

/// One planner call's working state.
struct Search<'a, M: Model> {
    q: Queries<'a, M>,
    mdp: MdpValues,
    settings: &'a LookaheadSettings,
    budget: usize,
    expanded: usize,
    /// (belief identity, depth left) → V, for the depth being searched.
    memo: FxHashMap<(u64, usize), f64>,
    /// Leaves valued in the depth being searched.
    leaves: usize,
}

impl<M: Model> Search<'_, M> {
    /// Q(root, a) for every action, searched `depth` steps deep with leaves `leaf_h` steps from
    /// the episode's end; None when the budget ran out.
    fn root(
        &mut self,
        root: &[(u32, f64)],
        depth: usize,
        leaf_h: usize,
        rng: &mut impl Rng,
    ) -> Result<Option<Vec<f64>>, M::Error> {
        if self.expanded >= self.budget {
            return Ok(None);
        }
        self.expanded += 1;
        let mut values = Vec::with_capacity(self.q.actions.len());
        for a in 0..self.q.actions.len() {
            match self.action_value(root, a, depth, leaf_h, rng)? {
                Some(v) => values.push(v),
                None => return Ok(None),
            }
        }
        Ok(Some(values))
    }

    /// Q(b, a) with `depth` steps to search (b already resampled).
    fn action_value(
        &mut self,
        belief: &[(u32, f64)],
        a: usize,
        depth: usize,
        leaf_h: usize,
        rng: &mut impl Rng,
    ) -> Result<Option<f64>, M::Error> {
        let mut total = 0.0;
        for branch in self.q.branches(belief, a)? {
            let mut value = branch.reward;
            if !branch.done {
                match self.value(branch.belief, depth - 1, leaf_h, rng)? {
                    Some(v) => value += self.settings.discount * v,
                    None => return Ok(None),
                }
            }
            total += branch.probability * value;
        }
        Ok(Some(total))
    }

    /// V(b) with `depth` steps to search; None when the budget ran out.
    fn value(
        &mut self,
        belief: Vec<(u32, f64)>,
        depth: usize,
        leaf_h: usize,
        rng: &mut impl Rng,
    ) -> Result<Option<f64>, M::Error> {
        if depth == 0 {
            self.leaves += 1;
            return Ok(Some(
                belief
                    .iter()
                    .map(|&(s, p)| p * self.mdp.value(s, leaf_h))
                    .sum(),
            ));
        }
        let key = (belief_key(&belief), depth);
        if let Some(&v) = self.memo.get(&key) {
            return Ok(Some(v));
        }
        if self.expanded >= self.budget {
            return Ok(None);
        }
        self.expanded += 1;
        let belief = resample_down(belief, self.settings.particles, rng);
        let mut best = f64::NEG_INFINITY;
        for a in 0..self.q.actions.len() {
            match self.action_value(&belief, a, depth, leaf_h, rng)? {
                Some(v) => best = best.max(v),
                None => return Ok(None),
            }
        }
        self.memo.insert(key, best);
        Ok(Some(best))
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

    fn plan_tiger(p: f64, enumerable: bool, settings: &LookaheadSettings) -> Plan {
        let mut model = Tiger::new(1, enumerable);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        plan(&belief_left(p), &actions(), &mut model, settings, &mut rng)
            .unwrap()
            .expect("a plan")
    }

    const TIGER: LookaheadSettings = LookaheadSettings {
        expansions: 2000,
        max_depth: 12,
        horizon: 20,
        discount: 0.98,
        mdp_states: 100,
        rollouts: 10,
        particles: 64,
        fallback_expansions: 0,
    };

    #[test]
    fn listens_when_unsure_and_opens_the_treasure_door_when_sure() {
        for enumerable in [true, false] {
            let unsure = plan_tiger(0.5, enumerable, &TIGER);
            assert_eq!(unsure.action, vec![LISTEN], "{unsure:?}");
            assert!(unsure.reward_in_reach());
            assert_eq!(unsure.rewards_seen, Some((0.0, 1.0)));
            let sure = plan_tiger(0.999, enumerable, &TIGER);
            assert_eq!(sure.action, vec![OPEN_RIGHT], "{sure:?}");
            assert!((sure.value - 0.999).abs() < 1e-9, "{sure:?}");
        }
    }

    /// Opening at once from the uniform belief is worth 0.5; listening until sure is worth more,
    /// and no more than the MDP's bound (1: the door known at once).
    #[test]
    fn the_value_is_an_expected_return_between_acting_blind_and_knowing() {
        let plan = plan_tiger(0.5, true, &TIGER);
        assert!(plan.value > 0.5 && plan.value < 1.0, "{plan:?}");
        assert!(plan.depth >= 3, "{plan:?}");
        assert_eq!(plan.discovered, 2, "two states valued");
    }

    #[test]
    fn a_small_budget_answers_from_a_shallower_depth() {
        let small = LookaheadSettings {
            expansions: 3,
            ..TIGER
        };
        let plan = plan_tiger(0.5, true, &small);
        assert!(plan.expansions <= 3, "{plan:?}");
        assert!(plan.depth >= 1 && plan.depth <= 2, "{plan:?}");
    }

    #[test]
    fn the_horizon_bounds_the_depth_and_the_last_step_takes_the_sure_reward() {
        let last = LookaheadSettings {
            horizon: 1,
            ..TIGER
        };
        let plan = plan_tiger(0.7, true, &last);
        // One step left: listening is worth nothing, opening the right door 0.7.
        assert_eq!(plan.action, vec![OPEN_RIGHT], "{plan:?}");
        assert_eq!(plan.depth, 1);
        assert!((plan.value - 0.7).abs() < 1e-12);
    }

    #[test]
    fn same_seed_same_plan() {
        assert_eq!(
            plan_tiger(0.8, false, &TIGER),
            plan_tiger(0.8, false, &TIGER)
        );
    }
}
