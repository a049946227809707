//! Planning with a learned model set: the particle-filter belief ([`belief`]), its update from
//! an action and an observation ([`filter`]), and three planners behind one entry point
//! ([`choose_action`]): the paper's belief-space best-first planner ([`astar`]), POMCP
//! ([`pomcp`]), and the default planner for a domain that names none ([`lookahead`]: a
//! depth-limited expectimax over beliefs, valued at its leaves by the fully observable MDP of
//! [`mdp`]).
//!
//! Pure logic, no IO, not async: the model set is reached through the [`Model`] trait (the
//! sandboxed implementation lives elsewhere), randomness of the filter and planners themselves is
//! the caller's (`&mut impl rand::Rng`). States, actions and observations are opaque canonical
//! bytes: equal bytes are equal values.

mod answers;
pub mod astar;
pub mod belief;
pub mod filter;
pub mod intern;
pub mod lookahead;
mod mdp;
pub mod pomcp;
mod queries;

#[cfg(test)]
pub(crate) mod toy;

use std::sync::Arc;

pub use answers::{Answers, SharedAnswers, SHARED_ANSWER_BYTES};
pub use astar::{plan, BeliefSearchSettings};
pub use belief::{Belief, BeliefId};
pub use filter::{initial_belief, update, FilterSettings, Method, UpdateOutcome};
pub use lookahead::LookaheadSettings;
pub use pomcp::{PomcpSettings, RolloutPolicy};

/// An exact outcome distribution: each outcome once, with its probability (they sum to one).
pub type Outcomes<T> = Vec<(T, f64)>;

/// A model set (initial, transition, observation, reward) as the filter and the planners see it.
///
/// The samplers carry their own seeded randomness, so the methods take none. Every value is a
/// canonical encoding; `Err` means the model could not be run at all (the caller decides whether
/// that ends the session).
///
/// The `*_distribution` methods are optional: a model that can enumerate a condition's outcomes
/// exactly (and cheaply, e.g. because it makes no draw there) answers `Some`, and the planners and
/// the filter then use the exact distribution instead of samples (a deterministic condition costs
/// one model call instead of one per particle and rollout). The default answers `None`.
pub trait Model {
    /// Why a model call failed.
    type Error;

    /// Refuses a belief built from this model once its distinct states hold more than the
    /// model's memory budget: `bytes` is what the belief holds now.
    fn check_kept(&self, bytes: usize) -> Result<(), Self::Error> {
        let _ = bytes;
        Ok(())
    }

    /// A state drawn from the initial model.
    fn sample_initial(&mut self) -> Result<Vec<u8>, Self::Error>;

    /// A next state drawn from the transition model.
    fn sample_transition(&mut self, state: &[u8], action: &[u8]) -> Result<Vec<u8>, Self::Error>;

    /// An observation drawn from the observation model of the next state and the action.
    fn sample_observation(
        &mut self,
        next_state: &[u8],
        action: &[u8],
    ) -> Result<Vec<u8>, Self::Error>;

    /// The exact probability of `observation`, when the observation model can be enumerated;
    /// None otherwise.
    fn observation_probability(
        &mut self,
        next_state: &[u8],
        action: &[u8],
        observation: &[u8],
    ) -> Result<Option<f64>, Self::Error>;

    /// A reward drawn from the reward model, and whether the episode ends.
    fn sample_reward(
        &mut self,
        state: &[u8],
        action: &[u8],
        next_state: &[u8],
    ) -> Result<(f64, bool), Self::Error>;

    /// Where the planners keep this model's exact answers from one call to the next (shared by
    /// every model of one program); None, the default: each call keeps its own. Plans never
    /// depend on what is kept, only their cost does.
    fn answers(&self) -> Option<Arc<Answers>> {
        None
    }

    /// The exact next-state distribution, when the transition model can be enumerated there.
    fn transition_distribution(
        &mut self,
        _state: &[u8],
        _action: &[u8],
    ) -> Result<Option<Outcomes<Vec<u8>>>, Self::Error> {
        Ok(None)
    }

    /// The exact observation distribution, when the observation model can be enumerated there.
    fn observation_distribution(
        &mut self,
        _next_state: &[u8],
        _action: &[u8],
    ) -> Result<Option<Outcomes<Vec<u8>>>, Self::Error> {
        Ok(None)
    }

    /// The exact (reward, done) distribution, when the reward model can be enumerated there.
    fn reward_distribution(
        &mut self,
        _state: &[u8],
        _action: &[u8],
        _next_state: &[u8],
    ) -> Result<Option<Outcomes<(f64, bool)>>, Self::Error> {
        Ok(None)
    }
}

/// A planner's answer, with what the planner saw on the way.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The planner that chose (the lookahead answers with the belief search's choice when it
    /// saw no reward and the belief search did).
    pub planner: PlannerKind,
    /// The index of the first action in the list the planner was given.
    pub index: usize,
    /// That action's canonical bytes.
    pub action: Vec<u8>,
    /// The belief search: f = g + α·H of the best node. POMCP and the lookahead: minus
    /// `value`.
    pub cost: f64,
    /// The planner's estimate of what the action is worth. POMCP and the lookahead: the
    /// expected discounted return from the belief; the belief search: the reward expected along
    /// its best (determinized) path, undiscounted.
    pub value: f64,
    /// The least and greatest reward among the outcomes the planner looked at (None when it
    /// looked at none). When they are equal, nothing the planner could reach told its actions
    /// apart by reward: it planned blind.
    pub rewards_seen: Option<(f64, f64)>,
    /// The belief search: the best node's depth (1 for a child of the root). POMCP: the
    /// deepest tree node. The lookahead: the depth it searched to.
    pub depth: usize,
    /// The belief search and the lookahead: belief nodes expanded. POMCP: simulations run.
    pub expansions: usize,
    /// The belief search: distinct nodes discovered, the root included. POMCP: tree nodes.
    /// The lookahead: states of the fully observable MDP it valued.
    pub discovered: usize,
}

impl Plan {
    /// Whether some outcome within the planner's reach carried a reward different from the
    /// others (so that rewards, not only observations, guided the choice).
    pub fn reward_in_reach(&self) -> bool {
        self.rewards_seen.is_some_and(|(lo, hi)| hi > lo)
    }
}

/// Which planner, without its settings (`belief_search`, `pomcp`, `lookahead` in JSON and TOML).
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, utoipa::ToSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum PlannerKind {
    /// The paper's belief-space best-first planner ([`astar`]).
    BeliefSearch,
    /// POMCP ([`pomcp`]).
    Pomcp,
    /// The default planner ([`lookahead`]).
    Lookahead,
}

impl PlannerKind {
    /// Every kind, in the order the command line lists them.
    pub const ALL: [PlannerKind; 3] = [
        PlannerKind::BeliefSearch,
        PlannerKind::Pomcp,
        PlannerKind::Lookahead,
    ];

    /// The kind as JSON and TOML spell it.
    pub fn as_str(self) -> &'static str {
        match self {
            PlannerKind::BeliefSearch => "belief_search",
            PlannerKind::Pomcp => "pomcp",
            PlannerKind::Lookahead => "lookahead",
        }
    }

    /// The kind spelled `name` (JSON's `belief_search` or the command line's `belief-search`;
    /// `astar` is the belief search too).
    pub fn parse(name: &str) -> Option<PlannerKind> {
        match name {
            "astar" => Some(PlannerKind::BeliefSearch),
            _ => PlannerKind::ALL
                .into_iter()
                .find(|k| k.as_str() == name || k.as_str().replace('_', "-") == name),
        }
    }
}

/// Which planner proposes the next action, with its settings (serialized as
/// `{"kind": "belief_search", ...settings}`, `{"kind": "pomcp", ...settings}` or
/// `{"kind": "lookahead", ...settings}`; a missing setting takes its default).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PlannerChoice {
    /// The paper's belief-space best-first planner ([`astar`]).
    BeliefSearch(BeliefSearchSettings),
    /// POMCP ([`pomcp`]).
    Pomcp(PomcpSettings),
    /// The default planner ([`lookahead`]).
    Lookahead(LookaheadSettings),
}

impl PlannerChoice {
    /// The planner's name as the command line spells it (`belief-search`, `pomcp`,
    /// `lookahead`).
    pub fn name(&self) -> &'static str {
        match self {
            PlannerChoice::BeliefSearch(_) => "belief-search",
            PlannerChoice::Pomcp(_) => "pomcp",
            PlannerChoice::Lookahead(_) => "lookahead",
        }
    }

    /// Which planner this is.
    pub fn kind(&self) -> PlannerKind {
        match self {
            PlannerChoice::BeliefSearch(_) => PlannerKind::BeliefSearch,
            PlannerChoice::Pomcp(_) => PlannerKind::Pomcp,
            PlannerChoice::Lookahead(_) => PlannerKind::Lookahead,
        }
    }

    /// The same planner looking no further than the `steps_left` steps the episode has left
    /// (POMCP's depth, the lookahead's horizon; the belief search has no horizon).
    pub fn within(mut self, steps_left: usize) -> PlannerChoice {
        match &mut self {
            PlannerChoice::BeliefSearch(_) => {}
            PlannerChoice::Pomcp(p) => p.depth = p.depth.min(steps_left),
            PlannerChoice::Lookahead(p) => p.horizon = p.horizon.min(steps_left),
        }
        self
    }
}

/// The next action from `belief` by the chosen planner; None when there are no actions, the
/// belief is empty or the planner found nothing (the caller then acts at random, as the released
/// code does).
pub fn choose_action<M: Model, R: rand::Rng>(
    planner: &PlannerChoice,
    belief: &Belief,
    actions: &[Vec<u8>],
    model: &mut M,
    rng: &mut R,
) -> Result<Option<Plan>, M::Error> {
    match planner {
        PlannerChoice::BeliefSearch(settings) => plan(belief, actions, model, settings, rng),
        PlannerChoice::Pomcp(settings) => pomcp::plan(belief, actions, model, settings, rng),
        PlannerChoice::Lookahead(settings) => {
            lookahead::plan(belief, actions, model, settings, rng)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::plan::toy::{actions, Tiger, LEFT, LISTEN, RIGHT};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn planner_choice_is_tagged_json_with_defaults() {
        let choice: PlannerChoice =
            serde_json::from_str(r#"{"kind": "pomcp", "simulations": 10}"#).unwrap();
        assert_eq!(
            choice,
            PlannerChoice::Pomcp(PomcpSettings {
                simulations: 10,
                ..PomcpSettings::default()
            })
        );
        let search = PlannerChoice::BeliefSearch(BeliefSearchSettings::default());
        let json = serde_json::to_value(search).unwrap();
        assert_eq!(json["kind"], "belief_search");
        assert_eq!(json["expansions"], 1000);
        assert_eq!(
            serde_json::from_value::<PlannerChoice>(json).unwrap(),
            search
        );
    }

    #[test]
    fn choose_action_dispatches_to_either_planner() {
        let belief = Belief::from_particles(vec![vec![LEFT], vec![RIGHT]]);
        for choice in [
            PlannerChoice::BeliefSearch(BeliefSearchSettings {
                expansions: 50,
                lambda: 0.01,
                alpha: 0.0,
                ..BeliefSearchSettings::default()
            }),
            PlannerChoice::Pomcp(PomcpSettings {
                simulations: 2000,
                depth: 10,
                ..PomcpSettings::default()
            }),
            PlannerChoice::Lookahead(LookaheadSettings::default()),
        ] {
            let mut model = Tiger::new(1, true);
            let mut rng = ChaCha8Rng::seed_from_u64(1);
            let plan = choose_action(&choice, &belief, &actions(), &mut model, &mut rng)
                .unwrap()
                .expect("a plan");
            assert_eq!(plan.action, vec![LISTEN], "{}", choice.name());
        }
    }

    /// A model that keeps its answers between calls, or shares them with another model, plans
    /// exactly as one that starts every call empty, whichever state each call meets first (its
    /// ids are the call's own).
    #[test]
    fn a_plan_does_not_depend_on_what_was_asked_before_it() {
        let beliefs = [
            Belief::from_particles(vec![vec![RIGHT]]),
            Belief::from_particles(vec![vec![LEFT], vec![RIGHT], vec![RIGHT]]),
            Belief::from_particles(vec![vec![LEFT]]),
            Belief::from_particles(vec![vec![RIGHT], vec![LEFT]]),
        ];
        for choice in [
            PlannerChoice::BeliefSearch(BeliefSearchSettings {
                expansions: 200,
                ..BeliefSearchSettings::default()
            }),
            PlannerChoice::Pomcp(PomcpSettings {
                simulations: 300,
                depth: 8,
                ..PomcpSettings::default()
            }),
            PlannerChoice::Lookahead(LookaheadSettings {
                horizon: 6,
                ..LookaheadSettings::default()
            }),
        ] {
            let mut plans = Vec::new();
            // Nothing kept; the model's own answers kept from call to call; answers shared
            // with another model that planned the same beliefs first, in the reverse order.
            for kept in 0..3 {
                let mut model = Tiger::new(3, true);
                model.answers = (kept > 0).then(|| Arc::new(Answers::new(usize::MAX)));
                if kept == 2 {
                    let mut other = Tiger::new(4, true);
                    other.answers = model.answers.clone();
                    let mut rng = ChaCha8Rng::seed_from_u64(6);
                    for b in beliefs.iter().rev() {
                        choose_action(&choice, b, &actions(), &mut other, &mut rng).unwrap();
                    }
                }
                let mut rng = ChaCha8Rng::seed_from_u64(5);
                let answers: Vec<_> = beliefs
                    .iter()
                    .map(|b| {
                        let p = choose_action(&choice, b, &actions(), &mut model, &mut rng)
                            .unwrap()
                            .expect("a plan");
                        format!("{p:?}")
                    })
                    .collect();
                plans.push((answers, model.calls));
            }
            assert_eq!(plans[0].0, plans[2].0, "{}", choice.name());
            assert!(plans[2].1 < plans[1].1, "{}", choice.name());
            assert_eq!(plans[0].0, plans[1].0, "{}", choice.name());
            // And remembering saved model calls.
            assert!(
                plans[1].1 < plans[0].1,
                "{}: {:?}",
                choice.name(),
                (plans[0].1, plans[1].1)
            );
        }
    }
}
