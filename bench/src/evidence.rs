//! `pomdp-coder-bench evidence`: the evidence against the coverage pipeline, per domain, on the
//! same episodes. Three figures a domain:
//! - speed: scoring the oracle's four kinds by coverage (the tree's per-kind scoring, states
//!   known) and by evidence (the joint tree's scoring, the same episodes without their states),
//!   on the domain's demonstrations and on ten random-action episodes cut to 40 steps, median
//!   of the runs, one thread, with the evidence's reruns checked bit-identical;
//! - agreement: over the oracle and mechanical mutants of it (one numeric literal of its source
//!   changed each: an integer plus one, a float halved), whether the candidate with the highest
//!   evidence is one with the highest coverage (the mean of the four kinds', both halves), and
//!   the share of pairs the two scores order alike. The candidates are scored by the same
//!   functions a learning run scores replies with (`learn::score`), here called directly
//!   rather than through a proposer: no LLM and no fake of one takes part.

use std::sync::Arc;
use std::time::Instant;

use anyhow::anyhow;
use guest_sdk::ModelKind;
use serde::Serialize;

use crate::{median, ms};
use pomdp_coder::app::learn::score::{self, KindData, SeenData};
use pomdp_coder::domain::dataset::{self, Episode};
use pomdp_coder::domain::demos::{self, Policy, Recording};
use pomdp_coder::domain::observed::{self, ObservedStep};
use pomdp_coder::domain::Domain;
use pomdp_coder::edge::cli::print_json;
use pomdp_coder::edge::config::Config;
use pomdp_coder::guest::builder::ProgramBuilder;
use pomdp_coder::guest::outcomes::Effort;
use pomdp_coder::guest::sandbox::Program;
use pomdp_coder::logic::evidence::EvidenceSettings;
use pomdp_coder::logic::tree::Score;

/// Steps each random episode is cut to, and how many are recorded.
const RANDOM_STEPS: usize = 40;
const RANDOM_EPISODES: usize = 10;

/// One dataset's timings.
#[derive(Serialize)]
struct Timing {
    episodes: usize,
    steps: usize,
    coverage_ms: f64,
    evidence_ms: f64,
    /// Coverage's time over the evidence's.
    ratio: f64,
    /// The evidence's reruns gave the same figures to the bit.
    identical: bool,
    exact: bool,
}

/// One domain's figures.
#[derive(Serialize)]
struct DomainFigures {
    domain: String,
    demos: Timing,
    random: Timing,
    /// Candidates scored (the oracle and the mutants that built and ran).
    candidates: usize,
    /// Mutants left out because they did not build or failed while scored.
    failed_mutants: usize,
    /// The candidate with the highest evidence has the highest coverage.
    agree: bool,
    /// Pairs with distinct coverage: those evidence orders the same way, the opposite way, and
    /// those it ties (typically two candidates that each make some step impossible: 0 both).
    concordant_pairs: usize,
    discordant_pairs: usize,
    pairs: usize,
    /// (label, mean coverage, mean predictive) of each candidate.
    scores: Vec<(String, f64, f64)>,
}

/// Runs the benchmark on each of `domains` (every built-in one when empty): the figures as a
/// table, or one JSON object with `json`.
pub fn bench_evidence(
    config: Config,
    domains: Vec<String>,
    mutants: usize,
    runs: usize,
    json: bool,
) -> anyhow::Result<()> {
    let rt = pomdp_coder::edge::cli::runtime()?;
    let registry = config.registry();
    let programs = Arc::new(ProgramBuilder::new(&config.guest())?);
    let names = if domains.is_empty() {
        registry.names("").0
    } else {
        domains
    };
    let paths = config.limits.enumeration_paths;
    let mut figures = Vec::new();
    for name in names {
        let domain = registry.builtin(&name)?;
        figures.push(domain_figures(
            &rt, &programs, name, domain, paths, mutants, runs,
        )?);
    }
    if json {
        print_json(&serde_json::json!({ "domains": figures, "runs": runs }));
        return Ok(());
    }
    print_table(&figures, runs);
    Ok(())
}

/// The figures of domain `name`: the two scorings timed on its demonstrations and on random episodes,
/// and how they rank the oracle and up to `mutants` mutants of it.
fn domain_figures(
    rt: &tokio::runtime::Runtime,
    programs: &ProgramBuilder,
    name: String,
    domain: Arc<Domain>,
    paths: usize,
    mutants: usize,
    runs: usize,
) -> anyhow::Result<DomainFigures> {
    let oracle = domain
        .oracle_source()?
        .ok_or_else(|| anyhow!("{name} has no oracle"))?;
    let demos = dataset::parse_jsonl(&std::fs::read_to_string(domain.demos_path())?)?;
    let recording = Recording::resolve(&domain, Some(Policy::Random), None, RANDOM_EPISODES, 0)?;
    let mut random = rt.block_on(demos::record(programs, domain.clone(), recording, None))?;
    for episode in &mut random {
        episode.truncate(RANDOM_STEPS);
    }
    let codec = rt.block_on(programs.codec(&domain.api))?;
    let build = |source: &str| -> anyhow::Result<Option<Arc<Program>>> {
        let built = rt.block_on(programs.build(&domain.api, source, &ModelKind::ALL))?;
        Ok(built.program.ok())
    };
    let program = build(&oracle)?.ok_or_else(|| anyhow!("{name}: the oracle does not build"))?;
    let on_demos = Data::of(&codec, &demos)?;
    let on_random = Data::of(&codec, &random)?;
    let demos_timing = on_demos.time(&program, &codec, &domain, paths, runs)?;
    let random_timing = on_random.time(&program, &codec, &domain, paths, runs)?;

    let mut scores = Vec::new();
    let mut failed = 0;
    let candidates = std::iter::once(("oracle".to_string(), oracle.clone()))
        .chain(literal_mutants(&oracle).into_iter().take(mutants));
    for (label, source) in candidates {
        let scored = match build(&source)? {
            Some(p) => on_demos.scores(&p, &codec, &domain, paths),
            None => None,
        };
        match scored {
            Some((coverage, evidence)) => scores.push((label, coverage, evidence.value())),
            None if label == "oracle" => return Err(anyhow!("{name}: the oracle fails")),
            None => failed += 1,
        }
    }
    let ranking = Ranking::of(&scores);
    Ok(DomainFigures {
        domain: name,
        demos: demos_timing,
        random: random_timing,
        candidates: scores.len(),
        failed_mutants: failed,
        agree: ranking.agree,
        concordant_pairs: ranking.concordant,
        discordant_pairs: ranking.discordant,
        pairs: ranking.pairs,
        scores,
    })
}

/// How alike the two scores rank the candidates.
struct Ranking {
    /// The candidates with the highest evidence all have the highest coverage.
    agree: bool,
    /// Pairs with distinct coverage, and those evidence orders alike and the other way.
    pairs: usize,
    concordant: usize,
    discordant: usize,
}

impl Ranking {
    /// The ranking of `scores`, (label, coverage, evidence) each.
    fn of(scores: &[(String, f64, f64)]) -> Ranking {
        let best_coverage = scores.iter().map(|s| s.1).fold(f64::MIN, f64::max);
        let best_evidence = scores.iter().map(|s| s.2).fold(f64::MIN, f64::max);
        // Ties for the highest evidence: agreement needs every one of them at the top coverage.
        let agree = scores
            .iter()
            .filter(|s| s.2 == best_evidence)
            .all(|s| s.1 == best_coverage);
        let (mut pairs, mut concordant, mut discordant) = (0, 0, 0);
        for (i, a) in scores.iter().enumerate() {
            for b in &scores[i + 1..] {
                if a.1 != b.1 {
                    pairs += 1;
                    if a.2 != b.2 {
                        if (a.1 > b.1) == (a.2 > b.2) {
                            concordant += 1;
                        } else {
                            discordant += 1;
                        }
                    }
                }
            }
        }
        Ranking {
            agree,
            pairs,
            concordant,
            discordant,
        }
    }
}

/// Prints the figures as a table, a row a domain, with a legend.
fn print_table(figures: &[DomainFigures], runs: usize) {
    println!(
        "evidence against coverage, the oracle's four kinds, median of {runs} runs, one thread"
    );
    println!(
        "{:<20} {:>6} {:>11} {:>11} {:>6} | {:>6} {:>11} {:>11} {:>6} | {:>5} {:>5} {:>13}",
        "domain",
        "steps",
        "coverage",
        "evidence",
        "ratio",
        "steps",
        "coverage",
        "evidence",
        "ratio",
        "cands",
        "agree",
        "pairs"
    );
    for f in figures {
        println!(
            "{:<20} {:>6} {:>8.1} ms {:>8.1} ms {:>6.1} | {:>6} {:>8.1} ms {:>8.1} ms {:>6.1} | {:>5} {:>5} {:>5}/{}/{}",
            f.domain,
            f.demos.steps,
            f.demos.coverage_ms,
            f.demos.evidence_ms,
            f.demos.ratio,
            f.random.steps,
            f.random.coverage_ms,
            f.random.evidence_ms,
            f.random.ratio,
            f.candidates,
            if f.agree { "yes" } else { "no" },
            f.concordant_pairs,
            f.discordant_pairs,
            f.pairs,
        );
        if !(f.demos.identical && f.random.identical) {
            println!("  {}: the evidence's reruns differ", f.domain);
        }
        if !(f.demos.exact && f.random.exact) {
            println!("  {}: a belief passed the beam (a lower bound)", f.domain);
        }
    }
    println!("(left: the domain's demos.jsonl; middle: {RANDOM_EPISODES} random-action episodes cut to {RANDOM_STEPS} steps; right: the oracle and mutants of it on the demos, whether the highest evidence is the highest coverage, and of the n pairs of distinct coverage, c that evidence orders alike and d it orders the other way; the rest it ties)");
}

/// One set of episodes, as both scorings read it.
struct Data {
    kinds: Vec<KindData>,
    seen: SeenData,
    steps: usize,
    episodes: usize,
}

impl Data {
    fn of(codec: &Program, episodes: &[Episode]) -> anyhow::Result<Data> {
        let mut instance = codec.instantiate(0)?;
        let wire = dataset::encode(&mut instance, episodes, &[])?;
        let kinds = ModelKind::ALL
            .iter()
            .map(|&k| KindData::new(k, dataset::samples(k, &wire), episodes.to_vec()))
            .collect();
        let observed: Vec<Vec<ObservedStep>> = ObservedStep::episodes(episodes);
        let steps = observed::encode(&mut instance, &observed, &[])?;
        Ok(Data {
            kinds,
            steps: episodes.iter().map(Vec::len).sum(),
            episodes: episodes.len(),
            seen: SeenData {
                steps,
                episodes: observed,
                settings: EvidenceSettings::default(),
            },
        })
    }

    fn effort(domain: &Domain, kind: ModelKind, paths: usize) -> Effort {
        Effort {
            paths,
            samples: domain.samples_for(kind) as u32,
            seed: 0,
        }
    }

    /// The coverage of `program`'s four kinds (their mean over both halves) and its evidence
    /// score; None when it fails.
    fn scores(
        &self,
        program: &Program,
        codec: &Program,
        domain: &Domain,
        paths: usize,
    ) -> Option<(f64, Score)> {
        let mut total = 0.0;
        for data in &self.kinds {
            let s = score::score(
                program,
                codec,
                data,
                Self::effort(domain, data.kind, paths),
                0,
            )
            .ok()?;
            total += s.score.value();
        }
        let evidence = score::score_seen(program, codec, &self.seen, paths).ok()?;
        Some((total / self.kinds.len() as f64, evidence.score))
    }

    fn time(
        &self,
        program: &Program,
        codec: &Program,
        domain: &Domain,
        paths: usize,
        runs: usize,
    ) -> anyhow::Result<Timing> {
        let (mut coverage, mut evidence, mut seen) = (Vec::new(), Vec::new(), Vec::new());
        let mut exact = true;
        for _ in 0..runs.max(1) {
            let start = Instant::now();
            for data in &self.kinds {
                score::score(
                    program,
                    codec,
                    data,
                    Self::effort(domain, data.kind, paths),
                    0,
                )?;
            }
            coverage.push(ms(start.elapsed()));
            let start = Instant::now();
            let scored = score::score_seen(program, codec, &self.seen, paths)?;
            evidence.push(ms(start.elapsed()));
            exact &= scored.exact;
            seen.push(format!("{:?} {:?}", scored.score, scored.counterexamples));
        }
        let (coverage_ms, evidence_ms) = (median(coverage), median(evidence));
        Ok(Timing {
            episodes: self.episodes,
            steps: self.steps,
            coverage_ms,
            evidence_ms,
            ratio: coverage_ms / evidence_ms.max(1e-9),
            identical: seen.windows(2).all(|w| w[0] == w[1]),
            exact,
        })
    }
}

/// Mutants of `source`, one numeric literal outside comments changed each (an integer plus
/// one, a float halved, 0.0 made 0.5), labelled by the line and the change.
pub(crate) fn literal_mutants(source: &str) -> Vec<(String, String)> {
    let bytes = source.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    let mut line = 1;
    while i < bytes.len() {
        let c = bytes[i];
        if c == b'\n' {
            line += 1;
        }
        if source[i..].starts_with("//") {
            i += source[i..].find('\n').unwrap_or(source.len() - i);
            continue;
        }
        if c == b'"' {
            i += 1 + source[i + 1..].find('"').unwrap_or(0) + 1;
            continue;
        }
        let starts = c.is_ascii_digit()
            && (i == 0
                || !(bytes[i - 1].is_ascii_alphanumeric()
                    || bytes[i - 1] == b'_'
                    || bytes[i - 1] == b'.'));
        if !starts {
            i += 1;
            continue;
        }
        let mut j = i;
        while j < bytes.len() && (bytes[j].is_ascii_digit() || bytes[j] == b'_') {
            j += 1;
        }
        let float = j + 1 < bytes.len() && bytes[j] == b'.' && bytes[j + 1].is_ascii_digit();
        if float {
            j += 1;
            while j < bytes.len() && (bytes[j].is_ascii_digit() || bytes[j] == b'_') {
                j += 1;
            }
        }
        let text = source[i..j].replace('_', "");
        let changed = if float {
            text.parse::<f64>().ok().map(|x| {
                let y = if x == 0.0 { 0.5 } else { x / 2.0 };
                format!("{y:?}")
            })
        } else {
            text.parse::<u64>().ok().map(|n| (n + 1).to_string())
        };
        if let Some(changed) = changed {
            let mutant = format!("{}{}{}", &source[..i], changed, &source[j..]);
            out.push((format!("line {line}: {text} -> {changed}"), mutant));
        }
        i = j;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mutants_change_one_literal_outside_comments_each() {
        let source = "// 5 in a comment\nfn f(x: u8) -> f64 { if x > 2 { 0.85 } else { 1_0.0 } }\nconst S: &str = \"7\";\n";
        let mutants = literal_mutants(source);
        let labels: Vec<&str> = mutants.iter().map(|m| m.0.as_str()).collect();
        assert_eq!(
            labels,
            [
                "line 2: 2 -> 3",
                "line 2: 0.85 -> 0.425",
                "line 2: 10.0 -> 5.0"
            ]
        );
        assert!(mutants[0].1.contains("x > 3"));
        assert!(mutants[1].1.contains("{ 0.425 }"));
        assert!(mutants
            .iter()
            .all(|m| m.1.contains("u8") && m.1.contains("\"7\"")));
    }
}
