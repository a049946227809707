//! An experiment's files: `results.json`, `results.csv`, `summary.csv`, `figure.svg`,
//! `nodes.md` / `nodes.csv`, `coverage.md` / `coverage.csv` and `report.md`, rendered from its
//! [`ResultsDocument`] and status ([`Outputs`]), served over HTTP and written by the command
//! line. CSV goes through the `csv` crate; every column is documented in the README.

use guest_sdk::ModelKind;
use std::path::{Path, PathBuf};

use super::figure;
use super::results::{CoverageStat, NodeStat, ResultsDocument};
use super::spec::ExperimentSpec;
use super::{parse_spec, ExperimentError, ExperimentStatus, Experiments};
use crate::logic::seeds::WORLD_STRIDE;
use crate::logic::settings::EpisodeSettings;

/// The columns of `results.csv`, in order.
pub const RESULTS_COLUMNS: [&str; 15] = [
    "method",
    "domain",
    "seed",
    "episode",
    "world_seed",
    "return",
    "discounted_return",
    "normalized_return",
    "steps",
    "success",
    "random_actions",
    "model_set",
    "llm_calls",
    "tokens",
    "failure",
];

/// The columns of `summary.csv`, in order.
pub const SUMMARY_COLUMNS: [&str; 10] = [
    "domain",
    "method",
    "mean_normalized_return",
    "standard_error",
    "success_rate",
    "episodes",
    "mean_discounted_return",
    "random_actions",
    "failures",
    "proposer",
];

/// The columns of `nodes.csv` and `coverage.csv`.
pub const NODES_COLUMNS: [&str; 6] = ["domain", "kind", "phase", "mean", "std", "runs"];
pub const COVERAGE_COLUMNS: [&str; 7] =
    ["domain", "method", "kind", "split", "mean", "std", "runs"];

/// Every file of an experiment, rendered.
#[derive(Clone, Debug)]
pub struct Outputs {
    pub document: ResultsDocument,
    pub results_json: String,
    pub results_csv: String,
    pub summary_csv: String,
    pub figure_svg: String,
    pub nodes_md: String,
    pub nodes_csv: String,
    pub coverage_md: String,
    pub coverage_csv: String,
    pub report_md: String,
}

impl Outputs {
    /// Writes every file into `dir` (made if missing); returns the paths written.
    pub fn write(&self, dir: &Path) -> std::io::Result<Vec<PathBuf>> {
        std::fs::create_dir_all(dir)?;
        let mut written = Vec::new();
        for (name, text) in [
            ("results.json", &self.results_json),
            ("results.csv", &self.results_csv),
            ("summary.csv", &self.summary_csv),
            ("figure.svg", &self.figure_svg),
            ("nodes.md", &self.nodes_md),
            ("nodes.csv", &self.nodes_csv),
            ("coverage.md", &self.coverage_md),
            ("coverage.csv", &self.coverage_csv),
            ("report.md", &self.report_md),
        ] {
            let path = dir.join(name);
            std::fs::write(&path, text)?;
            written.push(path);
        }
        Ok(written)
    }
}

fn opt(v: Option<f64>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

fn csv_text(header: &[&str], rows: Vec<Vec<String>>) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header).expect("CSV writes to memory");
    for row in rows {
        w.write_record(&row).expect("CSV writes to memory");
    }
    String::from_utf8(w.into_inner().expect("CSV flushes to memory")).expect("CSV is UTF-8")
}

/// `results.csv`: one row per finished episode.
pub fn results_csv(doc: &ResultsDocument) -> String {
    let rows = doc
        .episodes
        .iter()
        .map(|r| {
            vec![
                r.method.name().to_string(),
                r.domain.clone(),
                r.seed.to_string(),
                r.episode.to_string(),
                r.world_seed.to_string(),
                r.total_return.to_string(),
                r.discounted_return.to_string(),
                opt(r.normalized_return),
                r.steps.to_string(),
                r.success.to_string(),
                r.random_actions.to_string(),
                r.model_set.clone(),
                r.llm_calls.to_string(),
                r.tokens.to_string(),
                r.failure.clone().unwrap_or_default(),
            ]
        })
        .collect();
    csv_text(&RESULTS_COLUMNS, rows)
}

/// `summary.csv`: one row per (domain, method).
pub fn summary_csv(doc: &ResultsDocument) -> String {
    let rows = doc
        .summary
        .iter()
        .map(|s| {
            vec![
                s.domain.clone(),
                s.method.name().to_string(),
                opt(s.mean_normalized_return),
                opt(s.standard_error),
                s.success_rate.to_string(),
                s.episodes.to_string(),
                s.mean_discounted_return.to_string(),
                s.random_actions.to_string(),
                s.failures.to_string(),
                doc.proposer_label.clone(),
            ]
        })
        .collect();
    csv_text(&SUMMARY_COLUMNS, rows)
}

pub fn nodes_csv(nodes: &[NodeStat]) -> String {
    let rows = nodes
        .iter()
        .map(|n| {
            vec![
                n.domain.clone(),
                n.kind.clone(),
                n.phase.clone(),
                n.mean.to_string(),
                n.std.to_string(),
                n.runs.to_string(),
            ]
        })
        .collect();
    csv_text(&NODES_COLUMNS, rows)
}

pub fn coverage_csv(coverage: &[CoverageStat]) -> String {
    let rows = coverage
        .iter()
        .map(|c| {
            vec![
                c.domain.clone(),
                c.method.clone(),
                c.kind.clone(),
                c.split.clone(),
                c.mean.to_string(),
                c.std.to_string(),
                c.runs.to_string(),
            ]
        })
        .collect();
    csv_text(&COVERAGE_COLUMNS, rows)
}

fn capitalized(word: &str) -> String {
    let mut chars = word.chars();
    match chars.next() {
        Some(c) => c.to_uppercase().chain(chars).collect(),
        None => String::new(),
    }
}

const KINDS: [&str; 4] = ["transition", "reward", "observation", "initial"];

/// A markdown table: one row per (`first`, kind), one column per domain, `cell` filling each.
fn kind_table(
    domains: &[String],
    firsts: &[&str],
    cell: impl Fn(&str, &str, &str) -> Option<String>,
    kind_first: bool,
) -> String {
    let mut text = format!(
        "| | {} |\n|---|{}\n",
        domains.join(" | "),
        "---|".repeat(domains.len())
    );
    for kind in KINDS {
        for first in firsts {
            let cells: Vec<String> = domains
                .iter()
                .map(|d| cell(d, kind, first).unwrap_or_else(|| "–".into()))
                .collect();
            let label = if kind_first {
                format!("{} {}", capitalized(kind), capitalized(first))
            } else {
                format!("{} {}", capitalized(first), capitalized(kind))
            };
            text.push_str(&format!("| {label} | {} |\n", cells.join(" | ")));
        }
    }
    text
}

/// `nodes.md`: the paper's runtime-statistics table, mean ± standard deviation of the candidate
/// programs made per kind, offline (per seed) and online (per update), for `ours`.
pub fn nodes_md(doc: &ResultsDocument) -> String {
    let domains: Vec<String> = doc
        .grid
        .iter()
        .filter(|d| doc.nodes.iter().any(|n| n.domain == d.domain))
        .map(|d| d.domain.clone())
        .collect();
    let mut text = String::from(
        "# Candidate programs per kind\n\nThe mean ± standard deviation of the candidate programs (tree nodes) made per model kind: offline, per learning seed (the run from the demonstrations that `ours` and `ours-offline` share); online, per run after an episode of `ours` (nodes carried over from the run before are not counted); offline-fitted and online-fitted, the same of `ours-fitted` where the experiment has it.\n\n",
    );
    if domains.is_empty() {
        text.push_str("No learning run of `ours` or `ours-offline` in this experiment.\n");
        return text;
    }
    // ours-fitted's runs, where the experiment has them, in columns of their own.
    let phases: Vec<&str> = ["offline", "online", "offline-fitted", "online-fitted"]
        .into_iter()
        .filter(|p| !p.ends_with("fitted") || doc.nodes.iter().any(|n| n.phase == *p))
        .collect();
    text.push_str(&kind_table(
        &domains,
        &phases,
        |domain, kind, phase| {
            doc.nodes
                .iter()
                .find(|n| n.domain == domain && n.kind == kind && n.phase == phase)
                .map(|n| format!("{:.2} ± {:.2}", n.mean, n.std))
        },
        false,
    ));
    text
}

/// `coverage.md`: the paper's coverage table, train and test coverage of each kind's best
/// program after the offline phase, mean ± standard deviation over seeds.
pub fn coverage_md(doc: &ResultsDocument) -> String {
    let mut text = String::from(
        "# Coverage after the offline phase\n\nThe mean ± standard deviation over learning seeds of the coverage of each kind's best program on the training and test halves of the demonstrations, after the offline run.\n",
    );
    let mut any = false;
    for method in ["ours", "ours-fitted", "tabular"] {
        let domains: Vec<String> = doc
            .grid
            .iter()
            .filter(|d| {
                doc.coverage
                    .iter()
                    .any(|c| c.domain == d.domain && c.method == method)
            })
            .map(|d| d.domain.clone())
            .collect();
        if domains.is_empty() {
            continue;
        }
        any = true;
        text.push_str(&format!("\n## {method}\n\n"));
        text.push_str(&kind_table(
            &domains,
            &["train", "test"],
            |domain, kind, split| {
                doc.coverage
                    .iter()
                    .find(|c| {
                        c.domain == domain
                            && c.method == method
                            && c.kind == kind
                            && c.split == split
                    })
                    .map(|c| format!("{:.2} ± {:.2}", c.mean, c.std))
            },
            true,
        ));
    }
    if !any {
        text.push_str("\nNo learning run in this experiment.\n");
    }
    text
}

fn duration(seconds: f64) -> String {
    let s = seconds.round() as u64;
    match s {
        0..=59 => format!("{seconds:.1} s"),
        60..=3599 => format!("{} min {} s", s / 60, s % 60),
        _ => format!("{} h {} min", s / 3600, (s % 3600) / 60),
    }
}

/// What the report says beyond the document: the experiment's status and spec, the effective
/// planner settings per domain, and the LLM models that answered.
pub struct ReportContext<'a> {
    pub status: &'a ExperimentStatus,
    pub spec: &'a ExperimentSpec,
    pub planners: Vec<(String, EpisodeSettings)>,
    pub models: Vec<String>,
    /// Per domain whose folder has no demonstrations, the dataset the experiment recorded.
    pub recorded: Vec<(String, String)>,
}

/// `report.md`: the figure and tables with the exact command, every setting, the proposer and
/// its model, the program's version and commit, and the wall time.
pub fn report_md(doc: &ResultsDocument, ctx: &ReportContext<'_>) -> String {
    let mut t = String::new();
    report_header(&mut t, doc, ctx);
    report_settings(&mut t, ctx);
    report_results(&mut t, doc);
    t.push('\n');
    t.push_str(&nodes_md(doc).replacen("# ", "## ", 1));
    t.push('\n');
    t.push_str(
        &coverage_md(doc)
            .replacen("# ", "## ", 1)
            .replace("\n## ours", "\n### ours")
            .replace("\n## tabular", "\n### tabular"),
    );
    report_tables(&mut t, doc);
    report_time(&mut t, doc, ctx.status);
    report_methods(&mut t, ctx.spec);
    t
}

/// The report's title and opening: the state and progress, the proposer and the models that
/// answered, the program's version and commit, and the exact command.
fn report_header(t: &mut String, doc: &ResultsDocument, ctx: &ReportContext<'_>) {
    let status = ctx.status;
    let spec = ctx.spec;
    t.push_str(&format!("# Experiment {}\n\n", status.id));
    t.push_str(&format!(
        "State **{}**{}; {} of {} episodes in {} of {} cells; wall time {} (over every drive).\n\n",
        status.state,
        status
            .error
            .as_ref()
            .map(|e| format!(" ({e})"))
            .unwrap_or_default(),
        status.episodes_done,
        status.episodes_total,
        status.cells_done,
        status.cells_total,
        duration(status.wall_seconds),
    ));
    t.push_str(&format!(
        "Proposer: **{}**{}.\n\n",
        doc.proposer_label,
        if ctx.models.is_empty() {
            String::new()
        } else {
            format!(" (models that answered: {})", ctx.models.join(", "))
        }
    ));
    t.push_str(&format!(
        "Program: pomdp-coder {} at git commit `{}`.\n\nCommand:\n\n```sh\n{}\n```\n\n",
        spec.version, spec.git_commit, status.command
    ));
}

/// The settings section: the grid, seeds, worlds and learning settings, the planner and filter
/// per domain, and the demonstrations the experiment recorded.
fn report_settings(t: &mut String, ctx: &ReportContext<'_>) {
    let status = ctx.status;
    let spec = ctx.spec;
    t.push_str("## Settings\n\n| setting | value |\n|---|---|\n");
    for dm in &spec.grid {
        let names: Vec<&str> = dm.methods.iter().map(|m| m.name()).collect();
        t.push_str(&format!(
            "| methods on {} | {} |\n",
            dm.domain,
            names.join(", ")
        ));
    }
    t.push_str(&format!(
        "| learning seeds | 0 to {} |\n| episodes per seed | {} |\n| worlds | episode k of seed s plays the world seeded {WORLD_STRIDE}·s + k, for every method |\n| learning | budget M = {}, smoothing C = {} |\n| cells at once | {} |\n\n",
        spec.seeds - 1,
        spec.episodes,
        spec.budget.map_or_else(|| "25 (default)".into(), |b| b.to_string()),
        spec.smoothing.map_or_else(|| "25 (default)".into(), |c| c.to_string()),
        status.jobs,
    ));
    t.push_str("Planner and filter per domain (the domain's `[planner]` settings");
    if spec.particles.is_some() || spec.expansions.is_some() {
        t.push_str(", with the experiment's particles and expansions");
    }
    t.push_str("):\n\n| domain | planner | particles | rejuvenations per episode | max steps | γ |\n|---|---|---|---|---|---|\n");
    for (domain, s) in &ctx.planners {
        t.push_str(&format!(
            "| {domain} | `{}` | {} | {} | {} | {} |\n",
            serde_json::to_string(&s.planner).unwrap_or_default(),
            s.particles,
            s.rejuvenations,
            s.max_steps,
            s.discount
        ));
    }

    if !ctx.recorded.is_empty() {
        t.push_str(
            "\nDemonstrations recorded by the experiment (the domain's folder has none):\n\n",
        );
        for (domain, dataset) in &ctx.recorded {
            t.push_str(&format!("- {domain}: {dataset}\n"));
        }
    }
}

/// The results section: the figure, the summary per (domain, method) and the divisors.
fn report_results(t: &mut String, doc: &ResultsDocument) {
    t.push_str("\n## Results\n\n![the results figure](figure.svg)\n\n");
    t.push_str("Discounted return divided by the oracle's mean discounted return on the same worlds; ± the standard error across all the method's episodes; successes of episodes.\n\n");
    t.push_str("| domain | method | normalized return | success | mean discounted return | random actions | model failures |\n|---|---|---|---|---|---|---|\n");
    for s in &doc.summary {
        t.push_str(&format!(
            "| {} | {} | {} | {}/{} | {:.4} | {} | {} |\n",
            s.domain,
            s.method,
            match (s.mean_normalized_return, s.standard_error) {
                (Some(m), Some(e)) => format!("{m:.3} ± {e:.3}"),
                (Some(m), None) => format!("{m:.3}"),
                _ => "–".into(),
            },
            (s.success_rate * s.episodes as f64).round() as usize,
            s.episodes,
            s.mean_discounted_return,
            s.random_actions,
            s.failures
        ));
    }
    t.push_str("\n| domain | oracle's mean discounted return (the divisor) | its episodes |\n|---|---|---|\n");
    for n in &doc.normalizers {
        t.push_str(&format!(
            "| {} | {} | {} |\n",
            n.domain,
            n.oracle_mean_discounted_return
                .map_or_else(|| "–".into(), |m| format!("{m:.4}")),
            n.oracle_episodes
        ));
    }
}

/// The tabular baseline's table sizes, if it ran.
fn report_tables(t: &mut String, doc: &ResultsDocument) {
    if !doc.tables.is_empty() {
        t.push_str("\n## The tabular baseline's tables\n\nThe training counts of each kind, evaluated natively by the server (counted tables are data, not untrusted code): distinct conditions, distinct (condition, outcome) entries, training samples counted, and the bytes of their canonical encodings.\n\n| domain | kind | conditions | entries | samples | bytes |\n|---|---|---|---|---|---|\n");
        for kind in ModelKind::ALL {
            for s in doc.tables.iter().filter(|s| s.kind == kind.name()) {
                t.push_str(&format!(
                    "| {} | {} | {} | {} | {} | {} |\n",
                    s.domain, s.kind, s.conditions, s.entries, s.samples, s.bytes
                ));
            }
        }
    }
}

/// Where the time goes: per (domain, method) episode time, per (domain, role) learning time,
/// and the totals.
fn report_time(t: &mut String, doc: &ResultsDocument, status: &ExperimentStatus) {
    t.push_str("\n## Where the time goes\n\nEpisodes (wall time of each, from its first step to being stored; the planner's share is its calls; the rest is the belief filter, the simulated world, the model's guest calls outside the planner and the store):\n\n| domain | method | episodes | steps | seconds | per episode | planner per step | rest per step |\n|---|---|---|---|---|---|---|---|\n");
    for e in &doc.episode_time {
        let per_step = |s: f64| {
            if e.steps == 0 {
                "–".to_string()
            } else {
                format!("{:.1} ms", 1000.0 * s / e.steps as f64)
            }
        };
        t.push_str(&format!(
            "| {} | {} | {} | {} | {:.1} | {:.2} s | {} | {} |\n",
            e.domain,
            e.method,
            e.episodes,
            e.steps,
            e.seconds,
            e.seconds / e.episodes.max(1) as f64,
            per_step(e.planner_seconds),
            per_step(e.seconds - e.planner_seconds),
        ));
    }
    if !doc.learning_time.is_empty() {
        t.push_str("\nLearning (driving each run to its end and building its model set, compiles and LLM latency included):\n\n| domain | run | runs | seconds |\n|---|---|---|---|\n");
        for l in &doc.learning_time {
            t.push_str(&format!(
                "| {} | {} | {} | {:.1} |\n",
                l.domain, l.role, l.runs, l.seconds
            ));
        }
    }
    let episodes: f64 = doc.episode_time.iter().map(|e| e.seconds).sum();
    let planner: f64 = doc.episode_time.iter().map(|e| e.planner_seconds).sum();
    let learning: f64 = doc.learning_time.iter().map(|l| l.seconds).sum();
    t.push_str(&format!(
        "\nIn all: {:.1} s in episodes ({:.1} s of it planning), {:.1} s learning; cells run {} at once, so these add up to more than the wall time.\n",
        episodes, planner, learning, status.jobs
    ));
}

/// What each method of the experiment is, and how rows name their model sets.
fn report_methods(t: &mut String, spec: &ExperimentSpec) {
    t.push_str("\n## Methods\n\n");
    for method in spec.methods() {
        t.push_str(&format!("- `{method}`: {}.\n", method.description()));
    }
    t.push_str("\nEvery row of `results.csv` names the model set it planned with by the digest of its programs (`results.json` maps each digest to the stored model sets); the tabular baseline's rows name its tables by the digest of their counts (`table:sha256:…`).\n");
}

impl Experiments {
    /// Every file of experiment `id` of `user_id`, rendered from what is stored now.
    pub async fn outputs(
        &self,
        user_id: &str,
        id: &str,
    ) -> Result<Option<Outputs>, ExperimentError> {
        let Some(document) = self.results(user_id, id).await? else {
            return Ok(None);
        };
        let store = &self.inner.store;
        let row = store
            .experiment(user_id, id)
            .await?
            .ok_or_else(|| ExperimentError::NotFound(format!("no experiment {id}")))?;
        let spec = parse_spec(&row)?;
        let status = self.status_of(&row, false).await?;
        let mut planners = Vec::new();
        for dm in &spec.grid {
            if let Ok(domain) = self.resolve_domain(user_id, &dm.domain, &spec.domain_dirs) {
                if let Ok(s) = spec.episode_settings(&domain) {
                    planners.push((dm.domain.clone(), s));
                }
            }
        }
        let mut models = Vec::new();
        for run in store.experiment_runs(id).await? {
            for e in store.exchanges(&run.run_id, None).await? {
                if !e.model.is_empty() && !models.contains(&e.model) {
                    models.push(e.model);
                }
            }
        }
        for e in store.all_action_exchanges(id).await? {
            if !e.model.is_empty() && !models.contains(&e.model) {
                models.push(e.model);
            }
        }
        models.retain(|m| !m.starts_with("tabular"));
        let recorded = self.recorded_demonstrations(user_id, id, &spec).await?;
        let report = report_md(
            &document,
            &ReportContext {
                status: &status,
                spec: &spec,
                planners,
                models,
                recorded,
            },
        );
        Ok(Some(Outputs {
            results_json: serde_json::to_string_pretty(&document).expect("results serialize")
                + "\n",
            results_csv: results_csv(&document),
            summary_csv: summary_csv(&document),
            figure_svg: figure::render(&document),
            nodes_md: nodes_md(&document),
            nodes_csv: nodes_csv(&document.nodes),
            coverage_md: coverage_md(&document),
            coverage_csv: coverage_csv(&document.coverage),
            report_md: report,
            document,
        }))
    }
}
