//! The episodes a policy plays instead of a planner (random, behavior cloning, direct-LLM), and
//! what an experiment's token budget has spent: the direct-LLM cells reserve each request
//! against it, as its learning runs do.

use super::{
    budget, run_policy_episode, split_script, ActionSource, Arc, Cell, DirectLlm, DirectPrompt,
    DomainCtx, Drive, Duration, ExchangeKey, ExperimentError, Instant, Policy, PolicyEpisodeError,
    PolicyError, ProposerChoice, Stop, StoreError, Timed, TokenBudget,
};

/// Why a drive stopped at its budget.
pub(super) const BUDGET: &str =
    "the experiment's token budget cannot hold the next request; resume with a larger `max_tokens` to go on";

/// The experiment `id`'s budget of `limit` tokens, with what its learning runs and direct-LLM
/// exchanges have spent.
pub(super) async fn spent_budget(
    store: &crate::store::Store,
    id: &str,
    limit: i64,
) -> Result<Arc<TokenBudget>, Stop> {
    Ok(TokenBudget::new(limit, answered(store, id).await?))
}

/// The tokens experiment `id`'s learning runs and direct-LLM exchanges have spent.
pub(crate) async fn spent(store: &crate::store::Store, id: &str) -> Result<i64, StoreError> {
    Ok(answered(store, id)
        .await?
        .iter()
        .map(|((p, c), _)| p + c)
        .sum())
}

/// What each answered exchange of experiment `id` spent, as a budget counts it.
async fn answered(
    store: &crate::store::Store,
    id: &str,
) -> Result<Vec<((i64, i64), usize)>, StoreError> {
    let mut spent = Vec::new();
    for run in store.experiment_runs(id).await? {
        let exchanges = store.exchanges(&run.run_id, None).await?;
        spent.extend(budget::answered(&exchanges));
    }
    for e in store.all_action_exchanges(id).await? {
        if let Some(reply) = &e.response {
            let tokens = budget::exchange_tokens(
                e.prompt_tokens,
                e.completion_tokens,
                e.prompt.len(),
                reply.len(),
            );
            spent.push((tokens, e.prompt.len()));
        }
    }
    Ok(spent)
}

impl Drive<'_> {
    /// One episode with `policy` choosing the actions; the policy comes back (with its counts).
    pub(super) async fn act<P: Policy + Send + 'static>(
        &self,
        dc: &DomainCtx,
        ws: u64,
        mut policy: P,
    ) -> Result<(Timed, P), Stop> {
        let (domain, world) = (dc.domain.clone(), dc.oracle.clone());
        let max_steps = dc.settings.max_steps;
        let pool = &self.x.inner.programs.pool;
        let (result, wall, policy) = pool
            .run(None, move || {
                let start = Instant::now();
                let result = run_policy_episode(&domain, &world, ws, max_steps, &mut policy);
                (result, start.elapsed(), policy)
            })
            .await
            .map_err(|e| Stop::Service(ExperimentError::Service(e.to_string())))?;
        match result {
            Ok(result) => Ok((
                Timed {
                    result,
                    wall,
                    planner: Duration::ZERO,
                },
                policy,
            )),
            Err(PolicyEpisodeError::Policy(PolicyError::Cancelled)) => Err(Stop::Cancelled),
            Err(PolicyEpisodeError::Policy(PolicyError::Budget)) => {
                Err(Stop::Budget(BUDGET.into()))
            }
            Err(e) => Err(Stop::Failed(e.to_string())),
        }
    }

    pub(super) async fn direct(
        &self,
        cell: &Cell,
        dc: &DomainCtx,
        k: usize,
        ws: u64,
    ) -> Result<(Timed, i64, i64), Stop> {
        let store = &self.x.inner.store;
        let method = cell.method.name();
        let seed = cell.seed as i64;
        let source = match &self.spec.proposer {
            Some(ProposerChoice::Openai) => {
                ActionSource::Llm(self.x.inner.llm.clone().ok_or_else(|| {
                    Stop::Failed("no LLM is configured: set LLM_BASE_URL and LLM_MODEL".into())
                })?)
            }
            Some(ProposerChoice::Scripted(text)) => ActionSource::Scripted(split_script(text).1),
            Some(ProposerChoice::Replay(original)) => ActionSource::Replay {
                experiment_id: original.clone(),
                recorded: store
                    .action_exchanges(original, &cell.domain, method, seed, k as i64)
                    .await?
                    .into_iter()
                    .map(|r| ((r.step, r.attempt), r))
                    .collect(),
            },
            None => return Err(Stop::Failed("direct-llm needs a proposer".into())),
        };
        let stored = store
            .action_exchanges(self.id(), &cell.domain, method, seed, k as i64)
            .await?;
        let mut policy = DirectLlm::new(
            DirectPrompt::new(&dc.domain, &dc.demos),
            source,
            store.clone(),
            ExchangeKey {
                experiment_id: self.id().to_string(),
                domain: cell.domain.clone(),
                method: method.to_string(),
                seed,
                episode: k as i64,
            },
            stored,
            tokio::runtime::Handle::current(),
            self.token.clone(),
        );
        policy.budget = self.budget.clone();
        let (result, policy) = self.act(dc, ws, policy).await?;
        Ok((result, policy.calls as i64, policy.tokens))
    }
}
