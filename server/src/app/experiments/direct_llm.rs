//! The direct-LLM baseline: the LLM picks every action, asked with the paper's direct-LLM prompt
//! (`prompts/direct_llm.j2`: the domain's description and goal, its code API, the actions by
//! number, example rollouts from the demonstrations, the episode so far) and answering
//! `next_action:int = N` with a sentence of reasoning.
//!
//! An answer that does not parse is asked again in the same conversation (up to
//! [`MAX_REASKS`] times), then a random action is taken and counted. Every exchange is stored
//! under (experiment, cell, episode, step, attempt) before its answer is used, and an answer
//! already stored under its key (same prompt) is used instead of asking again, so a resumed
//! episode asks nothing twice; a replay serves another experiment's stored answers by key.

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::app::learn::budget::{self, TokenBudget};
use std::time::Instant;

use minijinja::{context, Environment};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::Value;
use tokio_util::sync::CancellationToken;

use super::policy::{Act, HistoryStep, Policy, PolicyError};
use crate::domain::dataset::Episode;
use crate::domain::Domain;
use crate::llm::{ChatClient, Message, SCRIPTED_LABEL};
use crate::store::experiments::ActionExchangeRow;
use crate::store::Store;

/// Re-asks after an answer that does not parse, before a random action is taken.
pub const MAX_REASKS: usize = 5;
/// Demonstrations shown as example rollouts (the released code's history length: the last 3).
pub const EXAMPLE_EPISODES: usize = 3;

const TEMPLATE: &str = include_str!("../../../../prompts/direct_llm.j2");

/// Renders the direct-LLM prompt of one domain.
pub struct DirectPrompt {
    env: Environment<'static>,
    description: String,
    goal: String,
    api: String,
    actions: Vec<Value>,
    examples: String,
}

fn json(v: &Value) -> String {
    serde_json::to_string(v).expect("JSON values print")
}

impl DirectPrompt {
    /// The prompt of `domain`, with the last [`EXAMPLE_EPISODES`] of `demonstrations` as its
    /// example rollouts.
    pub fn new(domain: &Domain, demonstrations: &[Episode]) -> DirectPrompt {
        let mut env = Environment::new();
        env.add_template("direct_llm.j2", TEMPLATE)
            .expect("the direct-LLM template parses (a unit test renders it)");
        let actions = domain.spec.actions.clone();
        let start = demonstrations.len().saturating_sub(EXAMPLE_EPISODES);
        let mut examples = String::new();
        for episode in &demonstrations[start..] {
            examples.push_str("============\n");
            if let Some(first) = episode.first() {
                examples.push_str(&format!("Initial state:\n{}\n", json(&first.state)));
            }
            for step in episode {
                let index = actions.iter().position(|a| *a == step.action);
                examples.push_str(&format!(
                    "\nAction:\n```\nnext_action = {}\n```\nObservation:\n{}\nReward:\n{}\n",
                    index.map_or_else(|| json(&step.action), |i| i.to_string()),
                    json(&step.observation),
                    step.reward
                ));
            }
        }
        DirectPrompt {
            env,
            description: domain.spec.description.trim().to_string(),
            goal: domain.spec.goal.trim().to_string(),
            api: domain.api.source.trim().to_string(),
            actions,
            examples: examples.trim_end().to_string(),
        }
    }

    /// The messages that ask for the action after `history`.
    pub fn messages(&self, history: &[HistoryStep]) -> Vec<Message> {
        let mut current = String::new();
        for (index, observation) in history {
            current.push_str(&format!(
                "\nAction:\n```\nnext_action = {index}\n```\nObservation:\n{}\n",
                json(observation)
            ));
        }
        if current.is_empty() {
            current = "(no action has been taken yet: this is the first step)".into();
        }
        let names: Vec<String> = self
            .actions
            .iter()
            .enumerate()
            .map(|(i, a)| {
                format!(
                    "{i} = {}",
                    a.as_str().map_or_else(|| json(a), str::to_string)
                )
            })
            .collect();
        let text = self
            .env
            .get_template("direct_llm.j2")
            .and_then(|t| {
                t.render(context! {
                    env_description => self.description,
                    goal_description => self.goal,
                    code_api => self.api,
                    actions => names.join(", "),
                    examples => self.examples,
                    current_episode => current.trim(),
                    last_action => self.actions.len().saturating_sub(1),
                })
            })
            .expect("the direct-LLM template renders (a unit test renders it)");
        vec![Message::user(text.trim())]
    }

    /// What the re-ask says after an answer that could not be used.
    pub fn reask(&self, problem: &str) -> Message {
        Message::user(format!(
            "I could not use your answer: {problem}. Answer again with one line `next_action:int = N` in a code block, N an integer from 0 to {}, and one sentence of reasoning.",
            self.actions.len().saturating_sub(1)
        ))
    }
}

/// The action an answer names: the last `next_action` assignment (`next_action:int = N`,
/// `next_action: int = N` or `next_action = N`) whose N is one of the `actions` action numbers.
pub fn parse_action(answer: &str, actions: usize) -> Result<usize, String> {
    let mut found = None;
    let mut rest = answer;
    while let Some(at) = rest.find("next_action") {
        let after = &rest[at + "next_action".len()..];
        rest = after;
        let mut tail = after.trim_start();
        if let Some(t) = tail.strip_prefix(':') {
            tail = t.trim_start();
            match tail.strip_prefix("int") {
                Some(t) => tail = t.trim_start(),
                None => continue,
            }
        }
        let Some(t) = tail.strip_prefix('=') else {
            continue;
        };
        let digits: String = t
            .trim_start()
            .chars()
            .take_while(|c| c.is_ascii_digit() || *c == '-')
            .collect();
        if let Ok(n) = digits.parse::<i64>() {
            found = Some(n);
        }
    }
    match found {
        None => Err("it has no line `next_action:int = N`".into()),
        Some(n) if n < 0 || n as usize >= actions => Err(format!(
            "{n} is not an action number (0 to {})",
            actions.saturating_sub(1)
        )),
        Some(n) => Ok(n as usize),
    }
}

/// Where the answers come from.
#[derive(Clone)]
pub enum ActionSource {
    /// The chat client.
    Llm(std::sync::Arc<ChatClient>),
    /// Hand-written answers, served in order within an episode (cycling).
    Scripted(Vec<String>),
    /// Another experiment's stored exchanges of the same episode, by (step, attempt).
    Replay {
        experiment_id: String,
        recorded: BTreeMap<(i64, i64), ActionExchangeRow>,
    },
}

/// Where an episode's exchanges are stored.
#[derive(Clone, Debug)]
pub struct ExchangeKey {
    pub experiment_id: String,
    pub domain: String,
    pub method: String,
    pub seed: i64,
    pub episode: i64,
}

/// The direct-LLM policy of one episode.
pub struct DirectLlm {
    pub prompt: DirectPrompt,
    pub source: ActionSource,
    pub store: Store,
    pub key: ExchangeKey,
    /// This episode's exchanges stored by an earlier process, by (step, attempt).
    pub stored: BTreeMap<(i64, i64), ActionExchangeRow>,
    pub handle: tokio::runtime::Handle,
    pub token: CancellationToken,
    /// Answers used so far (stored or fresh) and their tokens.
    pub calls: usize,
    pub tokens: i64,
    /// Asks so far in this episode (the scripted answers' order).
    ordinal: usize,
    /// The cell's turn on the CPU, given back while a request waits on the LLM.
    turn: Option<Arc<super::turns::Turn>>,
    /// The experiment's token budget, each request reserved against it.
    pub budget: Option<Arc<TokenBudget>>,
}

impl DirectLlm {
    pub fn new(
        prompt: DirectPrompt,
        source: ActionSource,
        store: Store,
        key: ExchangeKey,
        stored: Vec<ActionExchangeRow>,
        handle: tokio::runtime::Handle,
        token: CancellationToken,
    ) -> DirectLlm {
        DirectLlm {
            prompt,
            source,
            store,
            key,
            stored: stored
                .into_iter()
                .map(|r| ((r.step, r.attempt), r))
                .collect(),
            handle,
            token,
            calls: 0,
            tokens: 0,
            ordinal: 0,
            turn: super::turns::current(),
            budget: None,
        }
    }

    /// The answer to `messages` at (step, attempt): stored, else asked and stored first.
    fn answer(
        &mut self,
        messages: &[Message],
        step: i64,
        attempt: i64,
    ) -> Result<String, PolicyError> {
        let ordinal = self.ordinal;
        self.ordinal += 1;
        let prompt = serde_json::to_string(messages).expect("messages serialize");
        if let Some(response) = self.stored_answer(&prompt, step, attempt)? {
            return Ok(response);
        }
        if self.token.is_cancelled() {
            return Err(PolicyError::Cancelled);
        }
        let start = Instant::now();
        let answered = match &self.source {
            ActionSource::Llm(client) => self.ask_llm(client, messages, &prompt)?,
            ActionSource::Scripted(replies) => scripted_answer(replies, ordinal),
            ActionSource::Replay {
                experiment_id,
                recorded,
            } => replayed_answer(experiment_id, recorded, &prompt, step, attempt),
        };
        self.store_exchange(step, attempt, prompt, &answered, start)?;
        let answer = answered.map_err(PolicyError::Failed)?;
        self.calls += 1;
        self.tokens += answer.prompt_tokens.unwrap_or(0) + answer.completion_tokens.unwrap_or(0);
        Ok(answer.text)
    }

    /// The answer an earlier process stored at (step, attempt) for the same prompt (counted as
    /// used); none if nothing was answered there; an error if it answered a different prompt,
    /// since the episode then cannot be resumed exactly.
    fn stored_answer(
        &mut self,
        prompt: &str,
        step: i64,
        attempt: i64,
    ) -> Result<Option<String>, PolicyError> {
        let Some(row) = self.stored.get(&(step, attempt)) else {
            return Ok(None);
        };
        if let (Some(response), true) = (&row.response, row.prompt == prompt) {
            self.calls += 1;
            self.tokens += row.prompt_tokens.unwrap_or(0) + row.completion_tokens.unwrap_or(0);
            return Ok(Some(response.clone()));
        }
        if row.response.is_some() {
            return Err(PolicyError::Failed(format!(
                "the stored prompt of step {step} attempt {attempt} differs from this one: the episode cannot be resumed exactly"
            )));
        }
        Ok(None)
    }

    /// Asks the LLM (its tokens reserved against the budget, the CPU turn given back while it
    /// waits): its answer, or why it failed as the text to store.
    fn ask_llm(
        &self,
        client: &ChatClient,
        messages: &[Message],
        prompt: &str,
    ) -> Result<Result<Answer, String>, PolicyError> {
        let reservation = match &self.budget {
            Some(b) => Some(
                self.handle
                    .block_on(b.reserve(prompt.len()))
                    .ok_or(PolicyError::Budget)?,
            ),
            None => None,
        };
        let token = self.token.clone();
        let ask = async {
            tokio::select! {
                c = client.complete(messages) => Some(c),
                _ = token.cancelled() => None,
            }
        };
        let asked = match &self.turn {
            Some(turn) => turn.off_cpu_blocking(&self.handle, ask),
            None => self.handle.block_on(ask),
        };
        match asked {
            None => Err(PolicyError::Cancelled),
            Some(Ok(c)) => {
                if let Some(r) = reservation {
                    r.settle(budget::exchange_tokens(
                        c.prompt_tokens,
                        c.completion_tokens,
                        prompt.len(),
                        c.content.len(),
                    ));
                }
                Ok(Ok(Answer {
                    text: c.content,
                    model: c.model,
                    prompt_tokens: c.prompt_tokens,
                    completion_tokens: c.completion_tokens,
                }))
            }
            Some(Err(e)) => Ok(Err(e.to_string())),
        }
    }

    /// Who answers, as the stored exchange names it.
    fn source_label(&self) -> String {
        match &self.source {
            ActionSource::Llm(c) => format!("LLM ({})", c.model()),
            ActionSource::Scripted(_) => SCRIPTED_LABEL.to_string(),
            ActionSource::Replay { experiment_id, .. } => {
                format!("replay of experiment {experiment_id}")
            }
        }
    }

    /// Stores the exchange at (step, attempt), answered or failed, asked at `start`.
    fn store_exchange(
        &self,
        step: i64,
        attempt: i64,
        prompt: String,
        answered: &Result<Answer, String>,
        start: Instant,
    ) -> Result<(), PolicyError> {
        let label = self.source_label();
        let (response, error, model, prompt_tokens, completion_tokens) = match answered {
            Ok(a) => (
                Some(a.text.clone()),
                None,
                a.model.clone(),
                a.prompt_tokens,
                a.completion_tokens,
            ),
            Err(e) => (None, Some(e.clone()), String::new(), None, None),
        };
        let row = ActionExchangeRow {
            experiment_id: self.key.experiment_id.clone(),
            domain: self.key.domain.clone(),
            method: self.key.method.clone(),
            seed: self.key.seed,
            episode: self.key.episode,
            step,
            attempt,
            prompt,
            response,
            error,
            proposer: label,
            model,
            prompt_tokens,
            completion_tokens,
            latency_ms: start.elapsed().as_millis() as i64,
            created_at: String::new(),
        };
        let store = self.store.clone();
        self.handle
            .block_on(async move { store.put_action_exchange(&row).await })
            .map_err(|e| PolicyError::Failed(format!("storing an exchange: {e}")))
    }
}

/// One answer and what it cost.
struct Answer {
    text: String,
    /// The model that answered.
    model: String,
    prompt_tokens: Option<i64>,
    completion_tokens: Option<i64>,
}

/// The `ordinal`-th hand-written answer of an episode (cycling through the script).
fn scripted_answer(replies: &[String], ordinal: usize) -> Result<Answer, String> {
    match replies.get(ordinal % replies.len().max(1)) {
        Some(r) => Ok(Answer {
            text: r.clone(),
            model: SCRIPTED_LABEL.to_string(),
            prompt_tokens: None,
            completion_tokens: None,
        }),
        None => Err("the script has no `=== action` replies".into()),
    }
}

/// The answer experiment `experiment_id` recorded at (step, attempt), which must have been
/// asked the same prompt.
fn replayed_answer(
    experiment_id: &str,
    recorded: &BTreeMap<(i64, i64), ActionExchangeRow>,
    prompt: &str,
    step: i64,
    attempt: i64,
) -> Result<Answer, String> {
    match recorded.get(&(step, attempt)) {
        Some(r) if r.prompt != prompt => Err(format!(
            "the prompt of step {step} attempt {attempt} differs from the one experiment {experiment_id} recorded"
        )),
        Some(r) => match &r.response {
            Some(text) => Ok(Answer {
                text: text.clone(),
                model: r.model.clone(),
                prompt_tokens: r.prompt_tokens,
                completion_tokens: r.completion_tokens,
            }),
            None => Err(format!(
                "experiment {experiment_id} has no answer for step {step} attempt {attempt}"
            )),
        },
        None => Err(format!(
            "experiment {experiment_id} has no exchange for step {step} attempt {attempt}"
        )),
    }
}

impl Policy for DirectLlm {
    fn act(
        &mut self,
        history: &[HistoryStep],
        actions: &[Value],
        rng: &mut ChaCha8Rng,
    ) -> Result<Act, PolicyError> {
        let step = history.len() as i64;
        let mut messages = self.prompt.messages(history);
        for attempt in 0..=MAX_REASKS {
            let answer = self.answer(&messages, step, attempt as i64)?;
            match parse_action(&answer, actions.len()) {
                Ok(index) => {
                    return Ok(Act {
                        index,
                        random: false,
                    })
                }
                Err(problem) => {
                    messages.push(Message::assistant(answer));
                    messages.push(self.prompt.reask(&problem));
                }
            }
        }
        Ok(Act {
            index: rng.random_range(0..actions.len()),
            random: true,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn answers_parse_in_the_papers_form_and_its_variants() {
        assert_eq!(
            parse_action("```\nnext_action:int = 2\n```\nListen first.", 3),
            Ok(2)
        );
        assert_eq!(parse_action("next_action: int = 1", 3), Ok(1));
        assert_eq!(parse_action("I pick next_action = 0 now", 3), Ok(0));
        // The last assignment wins (an explanation may quote the form first).
        assert_eq!(
            parse_action(
                "The form is next_action:int = 0.\n```\nnext_action:int = 1\n```",
                3
            ),
            Ok(1)
        );
        assert!(parse_action("LISTEN", 3).unwrap_err().contains("no line"));
        assert!(parse_action("next_action:int = 7", 3)
            .unwrap_err()
            .contains("7 is not an action number"));
        assert!(parse_action("next_action:int = -1", 3).is_err());
        assert!(parse_action("next_action is LISTEN", 3).is_err());
    }

    #[test]
    fn the_prompt_shows_the_domain_the_examples_and_the_history() {
        let domain = crate::domain::registry::Registry::of_checkout()
            .builtin("tiger")
            .unwrap();
        let demos = crate::domain::dataset::parse_jsonl(
            &std::fs::read_to_string(domain.demos_path()).unwrap(),
        )
        .unwrap();
        let prompt = DirectPrompt::new(&domain, &demos);
        let first = prompt.messages(&[]);
        assert_eq!(first.len(), 1);
        let text = &first[0].content;
        assert!(text.starts_with("You are a robot exploring its environment."));
        assert!(text.contains("two closed doors"), "{text}");
        assert!(text.contains("0 = OPEN_LEFT, 1 = OPEN_RIGHT, 2 = LISTEN"));
        assert!(text.contains("pub struct State"));
        assert_eq!(text.matches("============").count(), EXAMPLE_EPISODES);
        assert!(text.contains("this is the first step"));
        assert!(text.contains("next_action:int = 0"));
        let later = prompt.messages(&[(2, serde_json::json!("HEAR_LEFT"))]);
        let text = &later[0].content;
        assert!(text.contains("next_action = 2\n```\nObservation:\n\"HEAR_LEFT\""));
        assert!(!text.contains("this is the first step"));
    }
}
