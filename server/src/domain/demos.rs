//! Demonstrations: episodes recorded in a domain's simulated world (its oracle run as the world)
//! by a demonstrator that sees the full state, as the paper's human demonstrators did.
//!
//! Nothing here knows a domain. The demonstrator is one of three [`Policy`]s:
//! - `expert`: the domain's own `expert.rs`, a program like any model program
//!   (`fn expert_func(state: &State, step: usize, rng: &mut Rng) -> Action`), compiled and run
//!   in the sandbox; the default where the domain ships one;
//! - `planner`: the domain's own planner acting on the true state (a belief that is the state
//!   itself) with the oracle as its model; the default otherwise;
//! - `random`: a uniformly random action at every step.
//!
//! On a share `epsilon` of the steps (the domain's `[demos] epsilon`, 0.1 by default) a uniformly
//! random action replaces the demonstrator's, so that the data shows mistakes and their
//! consequences, not only the shortest path. Everything is seeded: the same domain, policy,
//! epsilon and seed give the same episodes.
//!
//! [`record`] is the use case the command line (`pomdp-coder demos`) and `POST /v1/datasets`
//! (`record`) call; [`record_blocking`] is its blocking core.

use std::sync::Arc;

use guest_sdk::{abi, Export};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::domain::dataset::{self, Episode};
use crate::domain::world::World;
use crate::domain::Domain;
use crate::guest::builder::ProgramBuilder;
use crate::guest::model::SandboxModel;
use crate::guest::modelset::ModelSetError;
use crate::guest::pool::Interrupted;
use crate::guest::sandbox::{GuestInstance, Program, RunFailure};
use crate::logic::plan::{self, Belief, PlannerChoice};
use crate::logic::seeds;
use crate::logic::settings::Overrides;

/// Episodes per domain, as in the paper.
pub const EPISODES: usize = 10;

/// The most episodes one recording may ask for.
pub const MAX_EPISODES: usize = 1000;

/// Who chooses the demonstrated actions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum Policy {
    /// The domain's planner on the true state.
    Planner,
    /// The domain's own `expert.rs`.
    Expert,
    /// A uniformly random action at every step.
    Random,
}

impl Policy {
    /// The policy's name, as the command line and the API spell it.
    pub fn name(self) -> &'static str {
        match self {
            Policy::Planner => "planner",
            Policy::Expert => "expert",
            Policy::Random => "random",
        }
    }

    /// Parses `planner`, `expert` or `random`.
    pub fn parse(text: &str) -> Option<Policy> {
        [Policy::Planner, Policy::Expert, Policy::Random]
            .into_iter()
            .find(|p| p.name() == text)
    }

    /// The domain's default: its own expert where it ships `expert.rs`, else its planner.
    pub fn default_for(domain: &Domain) -> Policy {
        if domain.expert_path().is_file() {
            Policy::Expert
        } else {
            Policy::Planner
        }
    }
}

/// What to record.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Recording {
    pub policy: Policy,
    /// The share of steps on which a uniformly random action replaces the demonstrator's.
    pub epsilon: f64,
    pub episodes: usize,
    pub seed: u64,
}

impl Recording {
    /// `episodes` episodes seeded `seed`, with the domain's default policy and epsilon where
    /// they are not given; the values are checked.
    pub fn resolve(
        domain: &Domain,
        policy: Option<Policy>,
        epsilon: Option<f64>,
        episodes: usize,
        seed: u64,
    ) -> Result<Recording, DemoError> {
        let epsilon = epsilon.unwrap_or(domain.spec.demos.epsilon);
        if !(0.0..=1.0).contains(&epsilon) {
            return Err(DemoError::Invalid(
                "epsilon",
                format!("the random share must be between 0 and 1, not {epsilon}"),
            ));
        }
        if episodes == 0 || episodes > MAX_EPISODES {
            return Err(DemoError::Invalid(
                "episodes",
                format!("record 1 to {MAX_EPISODES} episodes, not {episodes}"),
            ));
        }
        Ok(Recording {
            policy: policy.unwrap_or_else(|| Policy::default_for(domain)),
            epsilon,
            episodes,
            seed,
        })
    }
}

/// Why demonstrations could not be recorded.
#[derive(Debug, thiserror::Error)]
pub enum DemoError {
    /// A setting of the request is out of range (the field it names).
    #[error("{1}")]
    Invalid(&'static str, String),
    /// The domain cannot be recorded this way (no oracle to run as the world, no expert.rs).
    #[error("{0}")]
    Unusable(String),
    /// The domain's oracle or expert failed while recording.
    #[error("{0} failed while recording: {1}")]
    Failed(&'static str, RunFailure),
    /// The service could not build the programs.
    #[error("{0}")]
    Service(String),
    /// The recording stopped before its end (its budget ran out, its caller went away).
    #[error(transparent)]
    Interrupted(#[from] Interrupted),
}

/// Records demonstrations of `domain`: builds its oracle (the world) and, for the `expert`
/// policy, its `expert.rs`, then plays the episodes on the sandbox pool, for the current task's
/// user, within `budget` of wall-clock time (a request's; none for a job or a command).
pub async fn record(
    programs: &ProgramBuilder,
    domain: Arc<Domain>,
    recording: Recording,
    budget: Option<std::time::Duration>,
) -> Result<Vec<Episode>, DemoError> {
    let oracle = crate::domain::oracle::program(programs, &domain)
        .await
        .map_err(|e| match e {
            ModelSetError::Service(e) => DemoError::Service(e.to_string()),
            other => DemoError::Unusable(format!(
                "demonstrations are recorded in the domain's oracle run as the world: {other}"
            )),
        })?;
    let expert = match recording.policy {
        Policy::Expert => Some(expert(programs, &domain).await?),
        _ => None,
    };
    programs
        .pool
        .run(budget, move || {
            record_blocking(&domain, &oracle, expert.as_deref(), &recording)
        })
        .await?
}

/// The domain's `expert.rs`, built.
async fn expert(programs: &ProgramBuilder, domain: &Domain) -> Result<Arc<Program>, DemoError> {
    let source = tokio::fs::read_to_string(domain.expert_path())
        .await
        .map_err(|_| {
            DemoError::Unusable(format!(
                "the domain `{}` has no expert.rs; record with the `planner` or `random` policy",
                domain.name()
            ))
        })?;
    let built = programs
        .build_expert(&domain.api, &source)
        .await
        .map_err(|e| DemoError::Service(e.to_string()))?;
    built.program.map_err(|f| {
        DemoError::Unusable(format!(
            "the domain's expert.rs does not build ({}): {}",
            f.outcome(),
            f.diagnostics()
        ))
    })
}

/// A demonstrator, instantiated for one recording.
enum Demonstrator {
    Planner {
        model: Box<SandboxModel>,
        planner: PlannerChoice,
    },
    Expert(GuestInstance),
    Random,
}

impl Demonstrator {
    /// The demonstrator's action index at `step` in `state` (canonical bytes), None when it has
    /// no answer (then a random action is taken).
    fn choose(
        &mut self,
        state: &[u8],
        step: usize,
        actions: &[Vec<u8>],
        rng: &mut ChaCha8Rng,
    ) -> Result<Option<usize>, DemoError> {
        match self {
            Demonstrator::Random => Ok(None),
            Demonstrator::Planner { model, planner } => {
                // Demonstrators see the full state: the belief is the state itself.
                let belief = Belief::from_particles([state.to_vec()]);
                let planned =
                    plan::choose_action(planner, &belief, actions, model.as_mut(), rng)
                        .map_err(|f| DemoError::Failed("the oracle (as the planner's model)", f))?;
                Ok(planned.map(|p| p.index))
            }
            Demonstrator::Expert(instance) => {
                let input = [state, &guest_sdk::wire::encode(&step)].concat();
                let action = instance
                    .call(Export::Expert.op(), &input)
                    .map_err(|f| DemoError::Failed("expert.rs", f))?;
                match actions.iter().position(|a| *a == action) {
                    Some(index) => Ok(Some(index)),
                    None => Err(DemoError::Failed(
                        "expert.rs",
                        RunFailure::BadOutput(
                            "expert_func returned an action that is not in domain.toml's `actions`"
                                .into(),
                        ),
                    )),
                }
            }
        }
    }
}

/// Records `recording.episodes` episodes in `domain`'s world run by `oracle` (a program of all
/// four kinds); `expert` is the built `expert.rs` for the `expert` policy. Blocking.
pub fn record_blocking(
    domain: &Domain,
    oracle: &Program,
    expert: Option<&Program>,
    recording: &Recording,
) -> Result<Vec<Episode>, DemoError> {
    let seed = recording.seed;
    let oracle_failed = |f| DemoError::Failed("the oracle", f);
    let mut codec = oracle.instantiate(0).map_err(oracle_failed)?;
    let actions = action_wires(domain, &mut codec)?;
    let mut demonstrator = match (recording.policy, expert) {
        (Policy::Random, _) => Demonstrator::Random,
        (Policy::Planner, _) => Demonstrator::Planner {
            model: Box::new(
                SandboxModel::instantiate(oracle, seeds::demonstrator(seed))
                    .map_err(oracle_failed)?,
            ),
            planner: domain
                .episode_settings(&Overrides::default())
                .map_err(|e| DemoError::Unusable(e.message))?
                .planner,
        },
        (Policy::Expert, Some(program)) => Demonstrator::Expert(
            program
                .instantiate(seeds::demonstrator(seed))
                .map_err(|f| DemoError::Failed("expert.rs", f))?,
        ),
        (Policy::Expert, None) => {
            return Err(DemoError::Unusable(
                "the expert policy needs the domain's expert.rs, built".into(),
            ))
        }
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(recording.episodes);
    for e in 0..recording.episodes {
        let episode_seed = seeds::nth(seed, e + 1);
        let mut world = World::new(oracle, episode_seed).map_err(oracle_failed)?;
        if let Demonstrator::Expert(instance) = &mut demonstrator {
            instance.reseed(seeds::demonstrator(episode_seed));
        }
        let mut steps = Vec::new();
        while steps.len() < domain.spec.max_steps {
            let chosen =
                demonstrator.choose(world.state_wire(), steps.len(), &actions, &mut rng)?;
            let index = match chosen {
                Some(i) if !rng.random_bool(recording.epsilon) => i,
                _ => rng.random_range(0..actions.len()),
            };
            let step = world
                .step(&domain.spec.actions[index])
                .map_err(oracle_failed)?;
            let done = step.done;
            steps.push(step);
            if done {
                break;
            }
        }
        out.push(steps);
    }
    Ok(out)
}

/// The domain's actions in canonical bytes.
fn action_wires(domain: &Domain, codec: &mut GuestInstance) -> Result<Vec<Vec<u8>>, DemoError> {
    domain
        .spec
        .actions
        .iter()
        .map(|a| {
            dataset::to_wire(codec, abi::TYPE_ACTION, a).map_err(|e| {
                DemoError::Unusable(format!("the domain's action {a} does not encode: {e}"))
            })
        })
        .collect()
}
