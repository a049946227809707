//! An experiment's results as data: one row per finished episode with its normalized return,
//! the summary per (domain, method), and the paper's two appendix tables (candidate programs per
//! kind and phase; coverage after the offline phase), gathered from the store into one
//! [`ResultsDocument`] that `results.json` and `GET /v1/experiments/{id}/results` hold.
//!
//! Normalization follows the paper's figure: an episode's discounted return divided by the
//! oracle's mean discounted return over the same domain's worlds (every seed and episode the
//! oracle played). A summary's mean is the method's mean discounted return over the same divisor,
//! so the oracle's is exactly 1; its standard error is across all the method's episodes.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::spec::{DomainMethods, Method};
use super::{parse_spec, ExperimentError, Experiments};
use crate::app::learn::RunState;
use crate::store::experiments::{EpisodeRow, ExperimentRunRow, ExperimentTableRow};
use crate::store::StoreError;

/// One finished episode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ResultRow {
    pub method: Method,
    pub domain: String,
    pub seed: usize,
    pub episode: usize,
    /// The world it played: the same for every method at (domain, seed, episode).
    pub world_seed: u64,
    #[serde(rename = "return")]
    pub total_return: f64,
    pub discounted_return: f64,
    /// The discounted return divided by the oracle's mean on the domain's worlds (null while the
    /// oracle has no positive mean).
    pub normalized_return: Option<f64>,
    pub steps: usize,
    pub success: bool,
    /// Actions taken at random: every action of `random`, unseen histories of behavior cloning,
    /// unparsable direct-LLM answers, steps after a planner's belief emptied.
    pub random_actions: usize,
    /// What it acted with: `oracle`, `uniform-prior`, `random`, `behavior-cloning`, `direct-llm`,
    /// or a learned model set named by the digest of its programs (`sha256:…`).
    pub model_set: String,
    /// The LLM exchanges this episode cost: its own (direct-llm), or those of the learning run
    /// that made its model set, counted on the first episode that used it.
    pub llm_calls: i64,
    pub tokens: i64,
    /// Why the episode ended early: a learned model that failed while running (return 0).
    pub failure: Option<String>,
    /// The world's first state.
    #[schema(value_type = Object)]
    pub initial_state: serde_json::Value,
}

/// One (domain, method): the figure's bar.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct SummaryRow {
    pub domain: String,
    pub method: Method,
    pub mean_normalized_return: Option<f64>,
    /// Of the normalized return, across all the method's episodes.
    pub standard_error: Option<f64>,
    pub success_rate: f64,
    pub episodes: usize,
    pub mean_discounted_return: f64,
    pub random_actions: usize,
    pub failures: usize,
}

/// The divisor of one domain's normalized returns.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Normalizer {
    pub domain: String,
    /// The oracle's mean discounted return over its episodes of the domain.
    pub oracle_mean_discounted_return: Option<f64>,
    pub oracle_episodes: usize,
}

/// Candidate programs of one kind in one phase (the paper's runtime-statistics table).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct NodeStat {
    pub domain: String,
    pub kind: String,
    /// `offline` (the run from the demonstrations, per seed) or `online` (each run after an
    /// episode of `ours`).
    pub phase: String,
    pub mean: f64,
    pub std: f64,
    pub runs: usize,
}

/// Coverage of one kind's best program after the offline phase (the paper's coverage table).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct CoverageStat {
    pub domain: String,
    /// `ours` (the offline run ours and ours-offline share) or `tabular`.
    pub method: String,
    pub kind: String,
    /// `train` or `test`.
    pub split: String,
    pub mean: f64,
    pub std: f64,
    pub runs: usize,
}

/// Where one (domain, method)'s episode time went.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct EpisodeTime {
    pub domain: String,
    pub method: Method,
    pub episodes: usize,
    pub steps: usize,
    /// Wall time of the episodes (each from its first step to being stored).
    pub seconds: f64,
    /// Of which in planner calls; the rest is the belief filter, the world and the store.
    pub planner_seconds: f64,
}

/// The size of one (domain, kind)'s table of the tabular baseline.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct TableStat {
    pub domain: String,
    pub kind: String,
    /// Distinct conditions.
    pub conditions: usize,
    /// Distinct (condition, outcome) pairs.
    pub entries: usize,
    /// Training samples counted.
    pub samples: usize,
    /// Bytes of the conditions and outcomes kept (canonical wire bytes).
    pub bytes: usize,
}

/// Where one (domain, role)'s learning time went.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct LearningTime {
    pub domain: String,
    /// `offline` (shared by ours and ours-offline), `tabular`, `ours`, `ours-online`.
    pub role: String,
    pub runs: usize,
    /// Wall time driving the runs and building their model sets (LLM latency included).
    pub seconds: f64,
}

/// Everything an experiment produced, as data.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ResultsDocument {
    pub experiment_id: String,
    pub state: RunState,
    /// `openai`, `scripted`, `replay` or `none`.
    pub proposer: String,
    /// Who answered the prompts, e.g. `hand-written (scripted)`.
    pub proposer_label: String,
    pub grid: Vec<DomainMethods>,
    pub seeds: usize,
    pub episodes_per_seed: usize,
    pub normalizers: Vec<Normalizer>,
    /// Model set digest → the stored model sets with those programs.
    pub model_sets: BTreeMap<String, Vec<String>>,
    /// One row per finished episode, in (domain, method, seed, episode) order.
    pub episodes: Vec<ResultRow>,
    pub summary: Vec<SummaryRow>,
    pub nodes: Vec<NodeStat>,
    pub coverage: Vec<CoverageStat>,
    /// The tabular baseline's tables, evaluated natively.
    pub tables: Vec<TableStat>,
    pub episode_time: Vec<EpisodeTime>,
    pub learning_time: Vec<LearningTime>,
}

/// The mean and sample standard deviation of `values` (0 for one value; zeros for none).
pub fn mean_std(values: &[f64]) -> (f64, f64) {
    if values.is_empty() {
        return (0.0, 0.0);
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    if values.len() < 2 {
        return (mean, 0.0);
    }
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

/// Result rows of stored episodes (in their order) and each domain's normalizer.
pub fn rows(episodes: &[EpisodeRow]) -> Result<(Vec<ResultRow>, Vec<Normalizer>), StoreError> {
    let mut oracle: BTreeMap<&str, Vec<f64>> = BTreeMap::new();
    for e in episodes {
        if e.method == Method::Oracle.name() {
            oracle
                .entry(&e.domain)
                .or_default()
                .push(e.discounted_return);
        }
    }
    let mut divisors = BTreeMap::new();
    let mut normalizers = Vec::new();
    let mut domains: Vec<&str> = episodes.iter().map(|e| e.domain.as_str()).collect();
    domains.dedup();
    for domain in domains {
        let values = oracle.get(domain).cloned().unwrap_or_default();
        let mean = (!values.is_empty()).then(|| mean_std(&values).0);
        let divisor = mean.filter(|m| *m > 0.0);
        divisors.insert(domain.to_string(), divisor);
        normalizers.push(Normalizer {
            domain: domain.to_string(),
            oracle_mean_discounted_return: mean,
            oracle_episodes: values.len(),
        });
    }
    let mut out = Vec::with_capacity(episodes.len());
    for e in episodes {
        let method = Method::parse(&e.method)
            .ok_or_else(|| StoreError::Corrupt(format!("method `{}` of an episode", e.method)))?;
        let initial_state = serde_json::from_str(&e.initial_state).map_err(|err| {
            StoreError::Corrupt(format!(
                "initial state of {} episode {}: {err}",
                e.domain, e.episode
            ))
        })?;
        out.push(ResultRow {
            method,
            domain: e.domain.clone(),
            seed: e.seed as usize,
            episode: e.episode as usize,
            world_seed: e.world_seed as u64,
            total_return: e.total_return,
            discounted_return: e.discounted_return,
            normalized_return: divisors[&e.domain].map(|d| e.discounted_return / d),
            steps: e.steps as usize,
            success: e.success,
            random_actions: e.random_actions as usize,
            model_set: e.models.clone(),
            llm_calls: e.llm_calls,
            tokens: e.tokens,
            failure: e.failure.clone(),
            initial_state,
        });
    }
    Ok((out, normalizers))
}

/// The summary per (domain, method), in the grid's domain order and the figure's method order.
pub fn summarize(
    rows: &[ResultRow],
    normalizers: &[Normalizer],
    grid: &[DomainMethods],
) -> Vec<SummaryRow> {
    let mut out = Vec::new();
    for dm in grid {
        let divisor = normalizers
            .iter()
            .find(|n| n.domain == dm.domain)
            .and_then(|n| n.oracle_mean_discounted_return)
            .filter(|m| *m > 0.0);
        for method in Method::ALL {
            if !dm.methods.contains(&method) {
                continue;
            }
            let mine: Vec<&ResultRow> = rows
                .iter()
                .filter(|r| r.domain == dm.domain && r.method == method)
                .collect();
            if mine.is_empty() {
                continue;
            }
            let returns: Vec<f64> = mine.iter().map(|r| r.discounted_return).collect();
            let (mean, std) = mean_std(&returns);
            let n = mine.len();
            out.push(SummaryRow {
                domain: dm.domain.clone(),
                method,
                mean_normalized_return: divisor.map(|d| mean / d),
                standard_error: divisor
                    .filter(|_| n >= 2)
                    .map(|d| std / (n as f64).sqrt() / d),
                success_rate: mine.iter().filter(|r| r.success).count() as f64 / n as f64,
                episodes: n,
                mean_discounted_return: mean,
                random_actions: mine.iter().map(|r| r.random_actions).sum(),
                failures: mine.iter().filter(|r| r.failure.is_some()).count(),
            });
        }
    }
    out
}

/// Model set digest → the stored model sets with those programs, in the episodes' order.
fn model_sets_of(episodes: &[EpisodeRow]) -> BTreeMap<String, Vec<String>> {
    let mut model_sets: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for e in episodes {
        if let Some(set) = &e.model_set_id {
            let ids = model_sets.entry(e.models.clone()).or_default();
            if !ids.contains(set) {
                ids.push(set.clone());
            }
        }
    }
    model_sets
}

/// Where each (domain, method)'s episode time went, in the order the pairs first appear.
fn episode_time(episodes: &[EpisodeRow]) -> Result<Vec<EpisodeTime>, StoreError> {
    let mut episode_time: Vec<EpisodeTime> = Vec::new();
    for e in episodes {
        let method = Method::parse(&e.method)
            .ok_or_else(|| StoreError::Corrupt(format!("method `{}`", e.method)))?;
        let i = match episode_time
            .iter()
            .position(|t| t.domain == e.domain && t.method == method)
        {
            Some(i) => i,
            None => {
                episode_time.push(EpisodeTime {
                    domain: e.domain.clone(),
                    method,
                    episodes: 0,
                    steps: 0,
                    seconds: 0.0,
                    planner_seconds: 0.0,
                });
                episode_time.len() - 1
            }
        };
        let t = &mut episode_time[i];
        t.episodes += 1;
        t.steps += e.steps as usize;
        t.seconds += e.wall_ms as f64 / 1000.0;
        t.planner_seconds += e.planner_ms as f64 / 1000.0;
    }
    Ok(episode_time)
}

/// Node counts per (domain, kind), one value per run.
type NodeCounts = BTreeMap<(String, String), Vec<f64>>;

/// The appendix tables as they are gathered from an experiment's runs and tables: the values
/// behind each statistic, in the order they were read.
#[derive(Default)]
struct Appendix {
    offline_nodes: NodeCounts,
    online_nodes: NodeCounts,
    offline_fitted_nodes: NodeCounts,
    online_fitted_nodes: NodeCounts,
    /// (domain, method, kind, split) → coverage, one value per run.
    coverage: BTreeMap<(String, String, String, String), Vec<f64>>,
    learning_time: Vec<LearningTime>,
    tables: Vec<TableStat>,
}

impl Appendix {
    /// Counts one learning run's wall time to its (domain, role).
    fn add_run_time(&mut self, run: &ExperimentRunRow) {
        match self
            .learning_time
            .iter_mut()
            .find(|t| t.domain == run.domain && t.role == run.role)
        {
            Some(t) => {
                t.runs += 1;
                t.seconds += run.wall_ms as f64 / 1000.0;
            }
            None => self.learning_time.push(LearningTime {
                domain: run.domain.clone(),
                role: run.role.clone(),
                runs: 1,
                seconds: run.wall_ms as f64 / 1000.0,
            }),
        }
    }

    /// The node counts of the phase a run of `role` belongs to, if it is one the tables show.
    fn nodes_of(&mut self, role: &str) -> Option<&mut NodeCounts> {
        match role {
            "offline" => Some(&mut self.offline_nodes),
            "ours" => Some(&mut self.online_nodes),
            "offline-fitted" => Some(&mut self.offline_fitted_nodes),
            "ours-fitted" => Some(&mut self.online_fitted_nodes),
            _ => None,
        }
    }

    /// One run's coverage of `kind` on `split`.
    fn add_coverage(&mut self, domain: &str, method: &str, kind: &str, split: &str, value: f64) {
        self.coverage
            .entry((
                domain.to_string(),
                method.to_string(),
                kind.to_string(),
                split.to_string(),
            ))
            .or_default()
            .push(value);
    }

    /// One table of the tabular baseline: its coverage, its size and (unless a tabular
    /// learning run already counted it) its learning time.
    fn add_table(&mut self, t: ExperimentTableRow) {
        for (split, value) in [("train", t.train_coverage), ("test", t.test_coverage)] {
            if let Some(v) = value {
                self.add_coverage(&t.domain, Method::Tabular.name(), &t.kind, split, v);
            }
        }
        if !self
            .learning_time
            .iter()
            .any(|l| l.domain == t.domain && l.role == "tabular")
        {
            self.learning_time.push(LearningTime {
                domain: t.domain.clone(),
                role: "tabular".into(),
                runs: 1,
                seconds: t.wall_ms as f64 / 1000.0,
            });
        }
        self.tables.push(TableStat {
            domain: t.domain,
            kind: t.kind,
            conditions: t.conditions as usize,
            entries: t.entries as usize,
            samples: t.samples as usize,
            bytes: t.bytes as usize,
        });
    }

    /// The statistics: node counts per phase, coverage, tables and learning time.
    fn finish(
        self,
    ) -> (
        Vec<NodeStat>,
        Vec<CoverageStat>,
        Vec<TableStat>,
        Vec<LearningTime>,
    ) {
        let mut nodes = Vec::new();
        for (phase, table) in [
            ("offline", &self.offline_nodes),
            ("online", &self.online_nodes),
            ("offline-fitted", &self.offline_fitted_nodes),
            ("online-fitted", &self.online_fitted_nodes),
        ] {
            for ((domain, kind), values) in table {
                let (mean, std) = mean_std(values);
                nodes.push(NodeStat {
                    domain: domain.clone(),
                    kind: kind.clone(),
                    phase: phase.into(),
                    mean,
                    std,
                    runs: values.len(),
                });
            }
        }
        let coverage = self
            .coverage
            .into_iter()
            .map(|((domain, method, kind, split), values)| {
                let (mean, std) = mean_std(&values);
                CoverageStat {
                    domain,
                    method,
                    kind,
                    split,
                    mean,
                    std,
                    runs: values.len(),
                }
            })
            .collect();
        (nodes, coverage, self.tables, self.learning_time)
    }
}

impl Experiments {
    /// The results of experiment `id` of `user_id` so far (every finished episode).
    pub async fn results(
        &self,
        user_id: &str,
        id: &str,
    ) -> Result<Option<ResultsDocument>, ExperimentError> {
        let store = &self.inner.store;
        let Some(row) = store.experiment(user_id, id).await? else {
            return Ok(None);
        };
        let spec = parse_spec(&row)?;
        let episodes = store.experiment_episodes(id, false).await?;
        let (rows, normalizers) = rows(&episodes)?;
        let summary = summarize(&rows, &normalizers, &spec.grid);
        let model_sets = model_sets_of(&episodes);
        let episode_time = episode_time(&episodes)?;
        // The appendix tables, from the runs the experiment made, then the tabular baseline's
        // tables (an experiment made before they were counted natively has a tabular learning
        // run instead, read with the runs).
        let mut appendix = Appendix::default();
        self.gather_runs(user_id, id, &mut appendix).await?;
        for t in store.experiment_tables(id).await? {
            appendix.add_table(t);
        }
        let (nodes, coverage, tables, learning_time) = appendix.finish();
        Ok(Some(ResultsDocument {
            experiment_id: row.id.clone(),
            state: row.state,
            proposer: row.proposer.clone(),
            proposer_label: row.proposer_label.clone(),
            grid: spec.grid.clone(),
            seeds: spec.seeds,
            episodes_per_seed: spec.episodes,
            normalizers,
            model_sets,
            episodes: rows,
            summary,
            nodes,
            coverage,
            tables,
            episode_time,
            learning_time,
        }))
    }

    /// Adds to `appendix` what each learning run of experiment `id` made: its time, the
    /// candidates it made per kind, and (for the runs a coverage row stands for) its best
    /// programs' coverage.
    async fn gather_runs(
        &self,
        user_id: &str,
        id: &str,
        appendix: &mut Appendix,
    ) -> Result<(), ExperimentError> {
        let store = &self.inner.store;
        for run in store.experiment_runs(id).await? {
            appendix.add_run_time(&run);
            if let Some(table) = appendix.nodes_of(&run.role) {
                let nodes = store.nodes(&run.run_id, None).await?;
                for k in store.run_kinds(&run.run_id).await? {
                    let made = nodes
                        .iter()
                        .filter(|n| n.kind == k.kind && !n.carried)
                        .count();
                    table
                        .entry((run.domain.clone(), k.kind.clone()))
                        .or_default()
                        .push(made as f64);
                }
            }
            let method = match run.role.as_str() {
                "offline" => "ours",
                "offline-fitted" => "ours-fitted",
                "tabular" => "tabular",
                _ => continue,
            };
            let Some(summary) = self.inner.learner.status(user_id, &run.run_id).await? else {
                continue;
            };
            for (kind, k) in &summary.kinds {
                for (split, value) in [("train", k.train_coverage), ("test", k.test_coverage)] {
                    if let Some(v) = value {
                        appendix.add_coverage(&run.domain, method, kind.name(), split, v);
                    }
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn episode(domain: &str, method: &str, seed: i64, k: i64, ret: f64) -> EpisodeRow {
        EpisodeRow {
            experiment_id: "e".into(),
            domain: domain.into(),
            method: method.into(),
            seed,
            episode: k,
            world_seed: crate::logic::seeds::experiment_world(seed as usize, k as usize) as i64,
            total_return: ret,
            discounted_return: ret,
            steps: 3,
            success: ret > 0.0,
            random_actions: 0,
            models: method.into(),
            model_set_id: None,
            llm_calls: 0,
            tokens: 0,
            failure: None,
            initial_state: "{}".into(),
            trajectory: None,
            wall_ms: 0,
            planner_ms: 0,
            created_at: String::new(),
        }
    }

    #[test]
    fn returns_are_normalized_by_the_oracles_mean_and_the_oracle_is_exactly_one() {
        let episodes = vec![
            episode("d", "oracle", 0, 0, 0.9),
            episode("d", "oracle", 0, 1, 0.7),
            episode("d", "oracle", 1, 0, 0.31),
            episode("d", "random", 0, 0, 0.4),
            episode("d", "random", 0, 1, 0.0),
            episode("d", "random", 1, 0, 0.2),
        ];
        let (rows, normalizers) = rows(&episodes).unwrap();
        let m = (0.9 + 0.7 + 0.31) / 3.0;
        assert!((normalizers[0].oracle_mean_discounted_return.unwrap() - m).abs() < 1e-12);
        assert!((rows[3].normalized_return.unwrap() - 0.4 / m).abs() < 1e-12);
        let grid = vec![DomainMethods {
            domain: "d".into(),
            methods: vec![Method::Oracle, Method::Random],
        }];
        let summary = summarize(&rows, &normalizers, &grid);
        assert_eq!(summary[0].method, Method::Oracle);
        assert_eq!(summary[0].mean_normalized_return, Some(1.0));
        let random = &summary[1];
        assert!((random.mean_normalized_return.unwrap() - 0.2 / m).abs() < 1e-12);
        // The standard error of the normalized returns: sd / sqrt(n) / m.
        let (_, sd) = mean_std(&[0.4, 0.0, 0.2]);
        assert!((random.standard_error.unwrap() - sd / 3f64.sqrt() / m).abs() < 1e-12);
        assert!((random.success_rate - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(random.episodes, 3);
    }

    #[test]
    fn no_positive_oracle_mean_leaves_returns_unnormalized() {
        let episodes = vec![
            episode("d", "oracle", 0, 0, 0.0),
            episode("d", "random", 0, 0, 0.0),
        ];
        let (rows, normalizers) = rows(&episodes).unwrap();
        assert_eq!(normalizers[0].oracle_mean_discounted_return, Some(0.0));
        assert!(rows.iter().all(|r| r.normalized_return.is_none()));
    }

    #[test]
    fn standard_deviations_are_the_samples() {
        assert_eq!(mean_std(&[]), (0.0, 0.0));
        assert_eq!(mean_std(&[2.0]), (2.0, 0.0));
        let (m, s) = mean_std(&[2.0, 2.0, 3.0, 3.0, 3.0]);
        assert!((m - 2.6).abs() < 1e-12);
        assert!((s - 0.5477225575051661).abs() < 1e-12);
    }
}
