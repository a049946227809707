//! What an experiment is asked for ([`ExperimentRequest`], the typed input of the command line
//! and of `POST /v1/experiments`) and what it resolves to ([`ExperimentSpec`], stored with the
//! experiment): the methods, by their names, the grid per domain, the protocol's numbers, the
//! proposer, and the rule that makes worlds common to every method.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::domain::Domain;
use crate::logic::settings::{EpisodeSettings, Overrides, SettingError};

/// The methods of the paper's comparison, by the names used everywhere they appear.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, ToSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The domain's oracle models with the domain's planner.
    Oracle,
    /// Algorithm 1: learned from the demonstrations, then learning again after every episode.
    Ours,
    /// Ours with `fit` on: every candidate's probabilities fitted to the data (exact maximum
    /// likelihood) before it is scored, offline and online.
    OursFitted,
    /// Learned once from the demonstrations, never updated.
    OursOffline,
    /// No demonstrations: the first episode acts at random, then learning on its own episodes.
    OursOnline,
    /// Learned once from the demonstrations with their states removed: the four kinds jointly,
    /// scored by their evidence.
    OursObservations,
    /// The oracle with a hand-made initial model that puts the object uniformly where it can be
    /// (`uniform_prior.rs` in the domain's folder).
    UniformPrior,
    /// The training counts of every kind (the tabular baseline's tables, evaluated natively),
    /// planned with the domain's planner.
    Tabular,
    /// Observation history → the majority demonstrated action; random on an unseen history.
    BehaviorCloning,
    /// The LLM chooses every action, asked with the paper's direct-LLM prompt.
    DirectLlm,
    /// A uniformly random action at every step.
    Random,
}

impl Method {
    /// Every method, in the order the figure and the tables show them.
    pub const ALL: [Method; 11] = [
        Method::Oracle,
        Method::Ours,
        Method::OursFitted,
        Method::OursOffline,
        Method::OursOnline,
        Method::OursObservations,
        Method::UniformPrior,
        Method::Tabular,
        Method::BehaviorCloning,
        Method::DirectLlm,
        Method::Random,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Method::Oracle => "oracle",
            Method::Ours => "ours",
            Method::OursFitted => "ours-fitted",
            Method::OursOffline => "ours-offline",
            Method::OursOnline => "ours-online",
            Method::OursObservations => "ours-observations",
            Method::UniformPrior => "uniform-prior",
            Method::Tabular => "tabular",
            Method::BehaviorCloning => "behavior-cloning",
            Method::DirectLlm => "direct-llm",
            Method::Random => "random",
        }
    }

    pub fn parse(text: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == text)
    }

    /// Whether the method asks the experiment's proposer (an LLM, a replay or a script).
    pub fn needs_proposer(self) -> bool {
        matches!(
            self,
            Method::Ours
                | Method::OursFitted
                | Method::OursOffline
                | Method::OursOnline
                | Method::OursObservations
                | Method::DirectLlm
        )
    }

    /// What the method is, in one line (for the report).
    pub fn description(self) -> &'static str {
        match self {
            Method::Oracle => "the domain's oracle models planned with the domain's planner (the normalizer)",
            Method::Ours => "Algorithm 1: every kind learned from the demonstrations, then learned again after each episode with its trajectory added",
            Method::OursFitted => "Algorithm 1 with fitting: as ours, every candidate that compiles having its probabilities fitted to the data by exact maximum likelihood before it is scored",
            Method::OursOffline => "learned once from the demonstrations, never updated",
            Method::OursOnline => "no demonstrations: the first episode acts at random, then learning on the episodes collected so far",
            Method::OursObservations => "learned once from the demonstrations with their states removed (what the agent saw): the four kinds jointly, each candidate scored by the geometric mean predictive probability of the steps",
            Method::UniformPrior => "the oracle's transition, observation and reward with a hand-made initial model that puts the object uniformly on the cells where it can be",
            Method::Tabular => "the training counts of every kind (the tabular baseline's lookup tables, evaluated natively), planned with the domain's planner",
            Method::BehaviorCloning => "a table from the observation history to the majority demonstrated action; a random action on an unseen history",
            Method::DirectLlm => "the LLM picks every action, asked with the paper's direct-LLM prompt",
            Method::Random => "a uniformly random action at every step",
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Who answers the prompts of the methods that need a proposer. JSON: `"openai"`,
/// `{"scripted": "<script text>"}`, `{"replay": "<experiment id>"}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum ProposerChoice {
    /// The configured OpenAI-compatible endpoint (`LLM_BASE_URL`, `LLM_MODEL`).
    Openai,
    /// Hand-written replies: `=== KIND` sections for learning (as `learn --proposer scripted`
    /// reads them) and `=== action` sections for direct-LLM answers, served in order.
    Scripted(String),
    /// Every LLM exchange of an earlier, finished experiment of the same user, served again.
    Replay(String),
}

impl ProposerChoice {
    pub fn name(&self) -> &'static str {
        match self {
            ProposerChoice::Openai => "openai",
            ProposerChoice::Scripted(_) => "scripted",
            ProposerChoice::Replay(_) => "replay",
        }
    }
}

/// Default learning seeds (0 to 4) and episodes per seed: the paper's.
pub const DEFAULT_SEEDS: usize = 5;
pub const DEFAULT_EPISODES: usize = 10;
/// Bounds on a grid, so that one request cannot ask for years of work.
pub const MAX_SEEDS: usize = 100;
pub const MAX_EPISODES: usize = 1000;
pub const MAX_DOMAINS: usize = 32;
pub const MAX_JOBS: usize = 64;

/// What starts an experiment. JSON: `{"domains": ["tiger"], "methods": ["all"], "seeds": 5,
/// "episodes": 10, "proposer": "openai"}`; everything but `domains` is optional (a replay,
/// `{"proposer": {"replay": ID}}`, needs nothing else: it takes the replayed experiment's grid).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ExperimentRequest {
    /// Domain names (built in, or the caller's own); a replay: the replayed experiment's when
    /// empty.
    #[serde(default)]
    pub domains: Vec<String>,
    /// Method names, or `all` (every method each domain supports) or `llm-free` (those that ask
    /// no proposer). Default: `all` (a replay: the replayed experiment's).
    #[serde(default)]
    pub methods: Option<Vec<String>>,
    /// Learning seeds 0 to `seeds` − 1 (default 5; a replay: the replayed experiment's).
    #[serde(default)]
    pub seeds: Option<usize>,
    /// Episodes per seed (default 10; a replay: the replayed experiment's).
    #[serde(default)]
    pub episodes: Option<usize>,
    /// Needed when a method asks a proposer (ours, ours-offline, ours-online, direct-llm).
    #[serde(default)]
    pub proposer: Option<ProposerChoice>,
    /// Particles for the belief and each planner expansion (each domain's by default).
    #[serde(default)]
    pub particles: Option<usize>,
    /// The planner's budget of expansions (each domain's by default).
    #[serde(default)]
    pub expansions: Option<usize>,
    /// M, the most refinements per kind in each learning run (default 25).
    #[serde(default)]
    pub budget: Option<usize>,
    /// C, the Thompson smoothing constant (default 25).
    #[serde(default)]
    pub smoothing: Option<f64>,
    /// Cells working on the CPU at once (default: the number of cores); a cell waiting on the
    /// LLM holds none.
    #[serde(default)]
    pub jobs: Option<usize>,
    /// Candidates of a kind in flight at once in each learning run (default 1).
    #[serde(default)]
    pub parallel: Option<usize>,
    /// The most tokens (prompt and completion) the experiment's learning runs and direct-LLM
    /// cells may spend together; when the next request's estimate would pass it, the
    /// experiment stops in state `budget_exhausted` with everything done kept, and
    /// `POST /v1/experiments/{id}/resume` with a larger budget goes on.
    #[serde(default)]
    pub max_tokens: Option<i64>,

    /// Demonstrations recorded of a domain whose folder has none (default 10, the paper's).
    #[serde(default)]
    pub demos: Option<usize>,
}

/// The methods one domain runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct DomainMethods {
    pub domain: String,
    pub methods: Vec<Method>,
}

/// An experiment as stored: the request resolved and checked.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExperimentSpec {
    /// Per domain, in the order asked, the methods it runs (the oracle always: it normalizes).
    pub grid: Vec<DomainMethods>,
    /// Domains read from a folder named on the command line, by name.
    #[serde(default)]
    pub domain_dirs: BTreeMap<String, PathBuf>,
    pub seeds: usize,
    pub episodes: usize,
    pub proposer: Option<ProposerChoice>,
    pub particles: Option<usize>,
    pub expansions: Option<usize>,
    pub budget: Option<usize>,
    pub smoothing: Option<f64>,
    pub jobs: usize,
    /// Candidates in flight per kind in each learning run (none: 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parallel: Option<usize>,
    /// The experiment's token budget (see [`ExperimentRequest::max_tokens`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_tokens: Option<i64>,

    /// Demonstrations recorded of a domain whose folder has none (none: the default, 10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub demos: Option<usize>,
    /// The program's version and the git commit of its checkout when the experiment started.
    pub version: String,
    pub git_commit: String,
}

impl ExperimentSpec {
    /// What every episode of `domain` in this experiment plans and filters with: the domain's
    /// settings, with the experiment's belief particles and planner budget in their place.
    pub fn episode_settings(&self, domain: &Domain) -> Result<EpisodeSettings, SettingError> {
        domain.episode_settings(&Overrides {
            particles: self.particles,
            budget: self.expansions,
            ..Overrides::default()
        })
    }

    /// Every cell (domain, method, seed), in grid order.
    pub fn cells(&self) -> Vec<Cell> {
        let mut cells = Vec::new();
        for dm in &self.grid {
            for &method in &dm.methods {
                for seed in 0..self.seeds {
                    cells.push(Cell {
                        domain: dm.domain.clone(),
                        method,
                        seed,
                    });
                }
            }
        }
        cells
    }

    /// Every method of the grid, in the figure's order.
    pub fn methods(&self) -> Vec<Method> {
        Method::ALL
            .into_iter()
            .filter(|m| self.grid.iter().any(|d| d.methods.contains(m)))
            .collect()
    }

    pub fn domains(&self) -> Vec<String> {
        self.grid.iter().map(|d| d.domain.clone()).collect()
    }

    /// Episodes in the whole grid.
    pub fn total_episodes(&self) -> usize {
        self.cells().len() * self.episodes
    }
}

/// One cell of the grid: `episodes` episodes of one method at one learning seed of one domain.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Cell {
    pub domain: String,
    pub method: Method,
    pub seed: usize,
}

impl std::fmt::Display for Cell {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} / {} / seed {}", self.domain, self.method, self.seed)
    }
}

/// The methods named in a request, `all` and `llm-free` expanded for a domain that supports
/// `uniform-prior` or not. An unknown name is an error naming it.
pub fn expand_methods(
    names: &[String],
    supports_uniform_prior: bool,
) -> Result<Vec<Method>, String> {
    let mut methods = Vec::new();
    for name in names {
        match name.as_str() {
            "all" => methods.extend(
                Method::ALL
                    .into_iter()
                    .filter(|m| *m != Method::UniformPrior || supports_uniform_prior),
            ),
            "llm-free" => methods.extend(Method::ALL.into_iter().filter(|m| {
                !m.needs_proposer() && (*m != Method::UniformPrior || supports_uniform_prior)
            })),
            other => methods.push(Method::parse(other).ok_or_else(|| {
                format!(
                    "unknown method `{other}` (one of {}, or all, llm-free)",
                    Method::ALL.map(Method::name).join(", ")
                )
            })?),
        }
    }
    methods.push(Method::Oracle);
    methods.sort();
    methods.dedup();
    Ok(methods)
}

/// A script split into its learning replies (the `=== KIND` sections, as `llm::Script` reads
/// them) and its direct-LLM answers (the `=== action` sections), each in order.
pub fn split_script(text: &str) -> (String, Vec<String>) {
    let mut learning = String::new();
    let mut actions = Vec::new();
    let mut in_action = false;
    for line in text.lines() {
        if let Some(rest) = line.strip_prefix("===") {
            in_action = rest.trim() == "action";
            if in_action {
                actions.push(String::new());
                continue;
            }
        }
        if in_action {
            let reply = actions.last_mut().expect("an action section was opened");
            reply.push_str(line);
            reply.push('\n');
        } else {
            learning.push_str(line);
            learning.push('\n');
        }
    }
    (learning, actions)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn methods_expand_and_parse_by_their_names() {
        assert_eq!(
            Method::parse("behavior-cloning"),
            Some(Method::BehaviorCloning)
        );
        assert_eq!(
            serde_json::to_value(Method::OursOffline).unwrap(),
            serde_json::json!("ours-offline")
        );
        let all = expand_methods(&["all".into()], false).unwrap();
        assert_eq!(all.len(), 10);
        assert!(all.contains(&Method::OursFitted));
        assert!(!all.contains(&Method::UniformPrior));
        assert!(all.contains(&Method::OursObservations));
        let all = expand_methods(&["all".into()], true).unwrap();
        assert_eq!(all.len(), 11);
        let free = expand_methods(&["llm-free".into()], true).unwrap();
        assert_eq!(
            free,
            [
                Method::Oracle,
                Method::UniformPrior,
                Method::Tabular,
                Method::BehaviorCloning,
                Method::Random
            ]
        );
        assert_eq!(
            expand_methods(&["random".into()], false).unwrap(),
            [Method::Oracle, Method::Random]
        );
        let err = expand_methods(&["randm".into()], false).unwrap_err();
        assert!(err.contains("unknown method `randm`"), "{err}");
    }

    #[test]
    fn scripts_split_into_learning_and_action_replies() {
        let (learning, actions) = split_script(
            "# comment\n=== observation\nobs\n=== action\nnext_action:int = 2\n=== action\nbad\n=== reward\nr\n",
        );
        assert_eq!(learning, "# comment\n=== observation\nobs\n=== reward\nr\n");
        assert_eq!(actions, ["next_action:int = 2\n", "bad\n"]);
    }

    #[test]
    fn worlds_are_numbered_by_seed_and_episode() {
        assert_eq!(crate::logic::seeds::experiment_world(0, 3), 3);
        assert_eq!(crate::logic::seeds::experiment_world(2, 1), 20_001);
    }
}
