//! Proposers: who writes candidate programs. One trait, [`Proposer`], answers a prompt for a
//! node of a learning run; four implementations:
//! - `openai` ([`OpenAi`]): the OpenAI-compatible chat client in [`client`];
//! - `replay` ([`Replay`]): serves the stored exchanges of an earlier run, by key, refusing a
//!   prompt that differs from the recorded one, so a run is reproduced offline exactly;
//! - `scripted` ([`Scripted`]): hand-written replies from a file, served in order per kind and
//!   labelled "hand-written (scripted)" wherever they show;
//! - `tabular` ([`tabular::Tabular`]): writes a lookup-table program from the training counts
//!   (the paper's tabular baseline), no LLM at all.
//!
//! A reply's code blocks are read by [`crate::guest::source::reply`], below this layer, and the
//! corpus of replies under `tests/replies/` by [`crate::guest::source::corpus`]. This is an
//! adapter layer: it may do IO (HTTP), and it knows nothing of the tree or the store.

pub mod client;
pub mod tabular;

use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

pub use client::{ApiKey, ChatClient, Completion, LlmConfig, LlmError, Message, Prices};

use crate::logic::coverage::Sample;
use crate::logic::tree::Target;

pub use crate::logic::tree::Purpose;

/// One question to a proposer.
#[derive(Clone, Copy, Debug)]
pub struct Ask<'a> {
    /// The tree asking: a kind's, or the joint one's (`all`).
    pub target: Target,
    /// The node being built, and the exchange's number within it (0 first).
    pub sequence: usize,
    pub attempt: usize,
    /// The exchange's number within the kind, over the whole run (0 first).
    pub ordinal: usize,
    pub purpose: Purpose,
    pub messages: &'a [Message],
    /// The kind's training samples (what the tabular proposer counts; none for `all`).
    pub train: &'a [Sample],
}

/// A proposer's answer with its accounting.
#[derive(Clone, Debug, PartialEq)]
pub struct Answer {
    pub text: String,
    pub model: String,
    pub prompt_tokens: Option<i64>,
    pub completion_tokens: Option<i64>,
    pub latency: Duration,
}

/// Why a proposer gave no answer.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProposeError {
    #[error(transparent)]
    Llm(#[from] LlmError),
    /// A scripted or replayed source has no answer for this question.
    #[error("{0}")]
    Exhausted(String),
    /// A replayed run asked something else here: the replay would not be exact.
    #[error("{0}")]
    Mismatch(String),
}

/// Who writes candidate programs.
#[async_trait::async_trait]
pub trait Proposer: Send + Sync {
    /// `openai`, `replay`, `scripted` or `tabular`.
    fn name(&self) -> &'static str;
    /// How its answers are labelled wherever they are shown.
    fn label(&self) -> String;
    /// Whether asking it to refine can give something new (the tabular table cannot).
    fn refines(&self) -> bool {
        true
    }
    async fn answer(&self, ask: Ask<'_>) -> Result<Answer, ProposeError>;
}

/// The chat client as a proposer.
#[derive(Clone, Debug)]
pub struct OpenAi {
    pub client: Arc<ChatClient>,
}

#[async_trait::async_trait]
impl Proposer for OpenAi {
    fn name(&self) -> &'static str {
        "openai"
    }
    fn label(&self) -> String {
        format!("LLM ({})", self.client.model())
    }
    async fn answer(&self, ask: Ask<'_>) -> Result<Answer, ProposeError> {
        let c = self.client.complete(ask.messages).await?;
        Ok(Answer {
            text: c.content,
            model: c.model,
            prompt_tokens: c.prompt_tokens,
            completion_tokens: c.completion_tokens,
            latency: c.latency,
        })
    }
}

/// The label of hand-written replies.
pub const SCRIPTED_LABEL: &str = "hand-written (scripted)";

/// Hand-written replies per tree (a kind's, or `all` for joint learning), served in order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Script {
    pub replies: BTreeMap<Target, Vec<String>>,
}

impl Script {
    /// Parses the script format: a line `=== KIND` starts a reply for that kind (initial,
    /// transition, observation, reward, or `all`: one reply holding the four functions, for a
    /// run learning them jointly from episodes without states); the lines up to the next `===`
    /// line are the reply. Lines before the first `===` are comments.
    pub fn parse(text: &str) -> Result<Script, String> {
        let mut script = Script::default();
        let mut current: Option<(Target, String)> = None;
        for (i, line) in text.lines().enumerate() {
            if let Some(rest) = line.strip_prefix("===") {
                if let Some((kind, reply)) = current.take() {
                    script.replies.entry(kind).or_default().push(reply);
                }
                let name = rest.trim();
                let kind = Target::parse(name).ok_or_else(|| {
                    format!(
                        "line {}: `=== {name}` does not name a model kind (initial, transition, observation, reward) nor `all`",
                        i + 1
                    )
                })?;
                current = Some((kind, String::new()));
            } else if let Some((_, reply)) = &mut current {
                reply.push_str(line);
                reply.push('\n');
            }
        }
        if let Some((kind, reply)) = current {
            script.replies.entry(kind).or_default().push(reply);
        }
        if script.replies.is_empty() {
            return Err("the script has no replies (a reply starts with a line `=== KIND`)".into());
        }
        Ok(script)
    }
}

/// The scripted proposer: the `ordinal`-th reply of the kind.
#[derive(Clone, Debug)]
pub struct Scripted {
    pub script: Script,
}

#[async_trait::async_trait]
impl Proposer for Scripted {
    fn name(&self) -> &'static str {
        "scripted"
    }
    fn label(&self) -> String {
        SCRIPTED_LABEL.into()
    }
    async fn answer(&self, ask: Ask<'_>) -> Result<Answer, ProposeError> {
        let start = Instant::now();
        let replies = self.script.replies.get(&ask.target);
        let text = replies.and_then(|r| r.get(ask.ordinal)).ok_or_else(|| {
            ProposeError::Exhausted(format!(
                "the script has {} replies for {}; reply {} was asked for",
                replies.map_or(0, Vec::len),
                ask.target,
                ask.ordinal + 1
            ))
        })?;
        Ok(Answer {
            text: text.clone(),
            model: SCRIPTED_LABEL.into(),
            prompt_tokens: None,
            completion_tokens: None,
            latency: start.elapsed(),
        })
    }
}

/// One recorded exchange, as the replay proposer serves it.
#[derive(Clone, Debug, PartialEq)]
pub struct Recorded {
    pub messages: Vec<Message>,
    pub response: String,
    pub model: String,
    pub prompt_tokens: Option<i64>,
    pub completion_tokens: Option<i64>,
}

/// The replay proposer: the recorded answer of the same (kind, node, attempt).
#[derive(Clone, Debug)]
pub struct Replay {
    pub run_id: String,
    pub recorded: BTreeMap<(Target, usize, usize), Recorded>,
}

#[async_trait::async_trait]
impl Proposer for Replay {
    fn name(&self) -> &'static str {
        "replay"
    }
    fn label(&self) -> String {
        format!("replay of run {}", self.run_id)
    }
    async fn answer(&self, ask: Ask<'_>) -> Result<Answer, ProposeError> {
        let start = Instant::now();
        let key = (ask.target, ask.sequence, ask.attempt);
        let recorded = self.recorded.get(&key).ok_or_else(|| {
            ProposeError::Exhausted(format!(
                "run {} has no answered exchange for {} node {} attempt {}",
                self.run_id, ask.target, ask.sequence, ask.attempt
            ))
        })?;
        if recorded.messages != ask.messages {
            return Err(ProposeError::Mismatch(format!(
                "the prompt for {} node {} attempt {} differs from the one run {} recorded",
                ask.target, ask.sequence, ask.attempt, self.run_id
            )));
        }
        Ok(Answer {
            text: recorded.response.clone(),
            model: recorded.model.clone(),
            prompt_tokens: recorded.prompt_tokens,
            completion_tokens: recorded.completion_tokens,
            latency: start.elapsed(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use guest_sdk::ModelKind;

    #[test]
    fn scripts_split_on_kind_lines() {
        let script = Script::parse(
            "# comment\n=== observation\nfirst\n```rust\nfn observation_func() {}\n```\n=== observation\nsecond\n=== reward\nr\n",
        )
        .unwrap();
        let kind = Target::Kind;
        assert_eq!(script.replies[&kind(ModelKind::Observation)].len(), 2);
        assert!(script.replies[&kind(ModelKind::Observation)][0].contains("fn observation_func"));
        assert_eq!(
            script.replies[&kind(ModelKind::Reward)],
            vec!["r\n".to_string()]
        );
        let joint = Script::parse("=== all\nthe four functions\n").unwrap();
        assert_eq!(joint.replies[&Target::All].len(), 1);
        assert!(Script::parse("=== nothing\n").is_err());
        assert!(Script::parse("no replies").is_err());
    }
}
