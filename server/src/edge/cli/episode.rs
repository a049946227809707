//! `pomdp-coder episode`: planning episodes in the domain's simulated world, with the
//! oracle's models or a learned model set, and the paper's outer loop (`--relearn`).

use anyhow::anyhow;
use clap::Args;

use super::{dataset, learn, planner_kind, print_json, setup, DataDir, Domain, DomainArg};
use crate::guest::modelset::Models;

/// Run planning episodes in the domain's simulated world (the oracle run as the world).
#[derive(Args)]
pub struct EpisodeArgs {
    #[command(flatten)]
    pub domain: DomainArg,
    /// The model set to plan with: `oracle` (the domain's own oracle) or the id of a model
    /// set that `learn` made (a kind it lacks is taken from the oracle).
    #[arg(long, default_value = "oracle")]
    pub models: Models,
    /// The planner: `belief-search` (or `astar`: the paper's belief-space best-first
    /// planner), `pomcp` or `lookahead` (the default planner); default: the domain's
    /// (`[planner]` in its `domain.toml`; `lookahead` when it has none).
    #[arg(long)]
    pub planner: Option<String>,
    /// Planner settings overriding the domain's, as a JSON object in the form of a
    /// `domain.toml`'s `[planner]` table (e.g. `{"lambda": 0.1}`; POMCP: `simulations`,
    /// `exploration`, `depth`; lookahead: `expansions`, `max_depth`, `mdp_states`, `rollouts`,
    /// `expansion_particles`, `fallback_expansions`; `preset: "paper"` starts from the paper's
    /// settings), bounded as a session's are.
    #[arg(long)]
    pub planner_settings: Option<String>,
    #[arg(long, default_value_t = 10)]
    pub episodes: usize,
    /// Episode i is seeded with seed + i.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Particles for the belief and each planner expansion (the domain's by default).
    #[arg(long)]
    pub particles: Option<usize>,
    /// The planner's budget of expansions (POMCP: simulations; the domain's by default).
    #[arg(long)]
    pub expansions: Option<usize>,
    /// Print each state on stderr as the episode goes.
    #[arg(long)]
    pub render: bool,
    /// The paper's outer loop (Algorithm 1): after each episode but the last, add its
    /// trajectory to the dataset of the run that learned `--models` and learn again from
    /// that run's trees (as `learn --continue` does); the next episode plans with the new
    /// model set.
    #[arg(long, requires = "models")]
    pub relearn: bool,
    /// With `--relearn`: candidates of a kind in flight at once in each new run (default: the
    /// continued run's).
    #[arg(long, requires = "relearn")]
    pub parallel: Option<usize>,
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub dir: DataDir,
}

/// Runs `episode`.
pub fn run(args: EpisodeArgs) -> anyhow::Result<()> {
    let domain = args.domain.clone();
    let data_dir = args.dir.data.clone();
    use crate::app::episode;
    use crate::logic::settings::Overrides;
    let kind = args.planner.as_deref().map(planner_kind).transpose()?;
    if args.episodes == 0 || args.particles == Some(0) || args.expansions == Some(0) {
        return Err(anyhow!(
            "--episodes, --particles and --expansions must be at least 1"
        ));
    }
    let s = setup(data_dir, &domain)?;
    let world = s.oracle()?;
    let mut models_id = args.models.clone();
    let (mut models, set) = match &models_id {
        Models::Oracle => (world.clone(), None),
        Models::Set(id) => {
            let (program, row) = s.model_set(id)?;
            (program, Some(row))
        }
    };
    let mut run_id = relearned_run(args.relearn, set, &models_id)?;
    let planner = planner_of(&args, kind)?;
    let settings = s
        .domain
        .episode_settings(&Overrides {
            planner,
            particles: args.particles,
            budget: args.expansions,
            ..Overrides::default()
        })
        .map_err(|e| anyhow!("{e} (--planner-settings, --particles, --expansions)"))?;
    let mut results = Vec::with_capacity(args.episodes);
    let mut summaries = Vec::with_capacity(args.episodes);
    for e in 0..args.episodes {
        let seed = crate::logic::seeds::nth(args.seed, e);
        let render = |step: &dataset::Step| {
            if args.render {
                render_step(&s.domain, e, step);
            }
        };
        let result = episode::run_episode_with(&s.domain, &world, &models, &settings, seed, render)
            .map_err(|f| anyhow!("episode {e}: a model failed while running: {f}"))?;
        if args.render {
            if let Some(last) = result.trajectory.last() {
                eprint!(
                    "{}",
                    crate::domain::render::state(&last.next_state, s.domain.spec.picture.as_ref())
                );
            }
        }
        if !args.json {
            println!(
                "episode {e} (seed {seed}): {} in {} steps, return {}, discounted return {:.4}",
                if result.success { "success" } else { "failure" },
                result.steps,
                result.total_return,
                result.discounted_return
            );
        }
        let mut summary = result.summary_json();
        summary["models"] = serde_json::json!(models_id.name());
        if let (Some(run), true) = (&run_id, e + 1 < args.episodes) {
            let learned = s.rt.block_on(learn::relearn(
                &s.config,
                &s.registry,
                &s.programs,
                run,
                &result.trajectory,
                args.parallel,
                args.json,
            ))?;
            let set = learned
                .model_set_id
                .clone()
                .ok_or_else(|| anyhow!("run {} succeeded without a model set", learned.id))?;
            if !args.json {
                println!("relearned: run {}, model set {set}", learned.id);
            }
            summary["relearned"] = serde_json::json!({"run_id": learned.id, "model_set_id": set});
            models = s.model_set(&set)?.0;
            models_id = Models::Set(set);
            run_id = Some(learned.id);
        }
        summaries.push(summary);
        results.push(result);
    }
    print_means(&results, summaries, args.json)
}

/// The run that learned the model set, which `--relearn` continues after each episode.
fn relearned_run(
    relearn: bool,
    set: Option<crate::store::learning::ModelSetRow>,
    models: &Models,
) -> anyhow::Result<Option<String>> {
    match (relearn, set) {
        (false, _) => Ok(None),
        (true, None) => Err(anyhow!("--relearn needs --models: a model set `learn` made")),
        (true, Some(set)) => Ok(Some(set.run_id.ok_or_else(|| {
            anyhow!(
                "the model set `{models}` was assembled from programs, not learned: nothing to relearn"
            )
        })?)),
    }
}

/// The planner settings `--planner-settings` and `--planner` name together (they must agree).
fn planner_of(
    args: &EpisodeArgs,
    kind: Option<crate::logic::plan::PlannerKind>,
) -> anyhow::Result<crate::logic::settings::PlannerSettings> {
    let mut planner: crate::logic::settings::PlannerSettings = match &args.planner_settings {
        Some(text) => serde_json::from_str(text).map_err(|e| {
            anyhow!("--planner-settings must be a JSON object of planner settings: {e}")
        })?,
        None => Default::default(),
    };
    match (kind, planner.kind) {
        (Some(a), Some(b)) if a != b => {
            return Err(anyhow!(
                "--planner {} and --planner-settings' `kind` {} disagree",
                a.as_str(),
                b.as_str()
            ))
        }
        (Some(a), _) => planner.kind = Some(a),
        _ => {}
    }
    Ok(planner)
}

/// Episode `e`'s step as `--render` shows it on stderr: the state, the observation, the reward.
fn render_step(domain: &Domain, e: usize, step: &dataset::Step) {
    eprintln!("episode {e}, action {}:", step.action);
    eprint!(
        "{}",
        crate::domain::render::state(&step.state, domain.spec.picture.as_ref())
    );
    eprintln!(
        "observation {}, reward {}{}",
        step.observation,
        step.reward,
        if step.done { ", done" } else { "" }
    );
}

/// The episodes' means, printed (with each episode's summary under `--json`).
fn print_means(
    results: &[crate::app::episode::EpisodeResult],
    summaries: Vec<serde_json::Value>,
    json: bool,
) -> anyhow::Result<()> {
    let means = crate::app::episode::EpisodeMeans::of(results);
    if json {
        let mut value = serde_json::to_value(means)?;
        value["episodes"] = serde_json::Value::Array(summaries);
        print_json(&value);
    } else {
        println!(
            "mean return {:.4}, mean discounted return {:.4}, success rate {:.2}, mean steps {:.1}",
            means.mean_return, means.mean_discounted_return, means.success_rate, means.mean_steps
        );
    }
    Ok(())
}
