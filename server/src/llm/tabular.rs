//! The paper's tabular baseline as a proposer: a program whose model function looks its
//! condition up in a table of the training counts (`logic::coverage::table::CountTable`, written
//! out as constants) and draws an outcome in proportion to them. It covers what it saw and
//! nothing else: a condition it never saw gets the most frequent training outcome. The
//! experiments evaluate the same counts natively instead (`guest::table`): large tables pass the
//! limit on untrusted source, and a table the server counted is not untrusted code.
//!
//! The table holds canonical wire bytes, so the program is the same for every domain: it encodes
//! its arguments with `guest_sdk::wire::encode` (the condition's bytes are the concatenation of
//! its parts') and decodes the chosen outcome with `guest_sdk::wire::decode`.

use std::fmt::Write;
use std::time::Instant;

use guest_sdk::ModelKind;

use super::{Answer, Ask, ProposeError, Proposer};
use crate::logic::coverage::table::CountTable;
use crate::logic::coverage::Sample;

/// The tabular proposer.
#[derive(Clone, Copy, Debug, Default)]
pub struct Tabular;

#[async_trait::async_trait]
impl Proposer for Tabular {
    fn name(&self) -> &'static str {
        "tabular"
    }
    fn label(&self) -> String {
        "tabular (training counts)".into()
    }
    fn refines(&self) -> bool {
        false
    }
    async fn answer(&self, ask: Ask<'_>) -> Result<Answer, ProposeError> {
        let start = Instant::now();
        let crate::logic::tree::Target::Kind(kind) = ask.target else {
            return Err(ProposeError::Exhausted(
                "the tabular baseline counts states: it cannot learn from episodes without them"
                    .into(),
            ));
        };
        let conditions = distinct_conditions(ask.train);
        let text = format!(
            "A lookup table of the {} training samples over {} conditions (no generalization).\n\n```rust\n{}```\n",
            ask.train.len(),
            conditions,
            program(kind, ask.train)
        );
        Ok(Answer {
            text,
            model: "tabular".into(),
            prompt_tokens: None,
            completion_tokens: None,
            latency: start.elapsed(),
        })
    }
}

fn distinct_conditions(samples: &[Sample]) -> usize {
    let mut seen: Vec<&[u8]> = samples.iter().map(|s| s.condition.as_slice()).collect();
    seen.sort();
    seen.dedup();
    seen.len()
}

fn bytes(b: &[u8]) -> String {
    let items: Vec<String> = b.iter().map(|x| x.to_string()).collect();
    format!("&[{}]", items.join(", "))
}

/// The lookup-table program of `kind` over `train` (the counts of `CountTable`, written out).
pub fn program(kind: ModelKind, train: &[Sample]) -> String {
    let table = CountTable::count(train);
    let mut out = String::new();
    out.push_str(
        "// The tabular baseline: the training counts, condition -> [(outcome, count)],\n",
    );
    out.push_str("// in canonical wire bytes.\n");
    out.push_str("const TABLE: &[(&[u8], &[(&[u8], f64)])] = &[\n");
    for (condition, outcomes) in table.rows() {
        let entries: Vec<String> = outcomes
            .iter()
            .map(|(o, c)| format!("({}, {}.0)", bytes(o), c))
            .collect();
        let _ = writeln!(
            out,
            "    ({}, &[{}]),",
            bytes(condition),
            entries.join(", ")
        );
    }
    out.push_str("];\n\n");
    match table.fallback() {
        Some(f) => {
            let _ = writeln!(out, "const FALLBACK: Option<&[u8]> = Some({});\n", bytes(f));
        }
        None => out.push_str("const FALLBACK: Option<&[u8]> = None;\n\n"),
    }
    // TABLE is written in the BTreeMap's order, sorted by condition bytes, so a lookup is a
    // binary search (a linear scan made planning with large tables slow: every belief update
    // looks up thousands of conditions).
    out.push_str(
        "fn table_outcome(key: &[u8], rng: &mut Rng) -> &'static [u8] {\n\
         \x20   match TABLE.binary_search_by(|(condition, _)| (*condition).cmp(key)) {\n\
         \x20       Ok(i) => {\n\
         \x20           let outcomes = TABLE[i].1;\n\
         \x20           if outcomes.len() == 1 {\n\
         \x20               return outcomes[0].0;\n\
         \x20           }\n\
         \x20           let weights: Vec<f64> = outcomes.iter().map(|o| o.1).collect();\n\
         \x20           outcomes[rng.categorical(&weights)].0\n\
         \x20       }\n\
         \x20       Err(_) => FALLBACK.expect(\"the table is empty\"),\n\
         \x20   }\n\
         }\n\n",
    );
    let (signature, key, outcome) = match kind {
        ModelKind::Initial => (
            "fn initial_func(_empty_state: &State, rng: &mut Rng) -> State",
            "Vec::new()",
            "State",
        ),
        ModelKind::Transition => (
            "fn transition_func(state: &State, action: Action, rng: &mut Rng) -> State",
            "[guest_sdk::wire::encode(state), guest_sdk::wire::encode(&action)].concat()",
            "State",
        ),
        ModelKind::Observation => (
            "fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation",
            "[guest_sdk::wire::encode(next_state), guest_sdk::wire::encode(&action)].concat()",
            "Observation",
        ),
        ModelKind::Reward => (
            "fn reward_func(state: &State, action: Action, next_state: &State, rng: &mut Rng) -> (f64, bool)",
            "[\n        guest_sdk::wire::encode(state),\n        guest_sdk::wire::encode(&action),\n        guest_sdk::wire::encode(next_state),\n    ]\n    .concat()",
            "(f64, bool)",
        ),
    };
    let _ = write!(
        out,
        "{signature} {{\n    let key: Vec<u8> = {key};\n    \
         guest_sdk::wire::decode::<{outcome}>(table_outcome(&key, rng)).expect(\"a recorded outcome decodes\")\n}}\n"
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::coverage::Split;

    #[test]
    fn the_table_counts_each_condition() {
        let s = |c: u8, o: u8| Sample {
            episode: 0,
            step: 0,
            split: Split::Train,
            condition: vec![c],
            outcome: vec![o],
        };
        let text = program(
            ModelKind::Observation,
            &[s(1, 2), s(1, 2), s(1, 3), s(4, 2)],
        );
        assert!(
            text.contains("(&[1], &[(&[2], 2.0), (&[3], 1.0)]),"),
            "{text}"
        );
        assert!(text.contains("(&[4], &[(&[2], 1.0)]),"));
        assert!(text.contains("const FALLBACK: Option<&[u8]> = Some(&[2]);"));
        assert!(text.contains("fn observation_func("));
    }
}
