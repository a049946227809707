//! The prompts of `prompts/` (minijinja templates, compiled into the binary) rendered for one
//! domain and model kind: the initial proposal (a few training samples), the refinement (a
//! node's counterexamples), the bug fix (rustc's diagnostics or the failure while running) and
//! the re-ask after a reply with no usable code. Every prompt is a system and a user message.
//! A joint tree (`all`, learning from episodes without states) asks for the four functions at
//! once: its initial prompt shows episodes as the agent saw them, its refinement the steps the
//! model explains worst, each with the belief before it and what the model predicted.

use guest_sdk::ModelKind;
use minijinja::{context, Environment};
use serde::{Deserialize, Serialize};

use crate::domain::Domain;
use crate::llm::Message;
use crate::logic::tree::Target;

/// The templates, by name.
const TEMPLATES: &[(&str, &str)] = &[
    ("system.j2", include_str!("../../../../prompts/system.j2")),
    ("initial.j2", include_str!("../../../../prompts/initial.j2")),
    ("refine.j2", include_str!("../../../../prompts/refine.j2")),
    (
        "initial_all.j2",
        include_str!("../../../../prompts/initial_all.j2"),
    ),
    (
        "refine_all.j2",
        include_str!("../../../../prompts/refine_all.j2"),
    ),
    ("fix.j2", include_str!("../../../../prompts/fix.j2")),
    ("reask.j2", include_str!("../../../../prompts/reask.j2")),
    ("rules.j2", include_str!("../../../../prompts/rules.j2")),
];

/// The function template shown for `kind`.
pub fn function_template(kind: ModelKind) -> &'static str {
    match kind {
        ModelKind::Initial => include_str!("../../../../prompts/function_initial.rs"),
        ModelKind::Transition => include_str!("../../../../prompts/function_transition.rs"),
        ModelKind::Observation => include_str!("../../../../prompts/function_observation.rs"),
        ModelKind::Reward => include_str!("../../../../prompts/function_reward.rs"),
    }
}

/// A condition the model fails on, as the refinement prompt shows it (and a node stores it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct Counterexample {
    /// The condition in the dataset's JSON (`{}` for the initial model).
    #[schema(value_type = Object)]
    pub condition: serde_json::Value,
    /// Outcomes the world produced that the model gives no support, distinct, at most 5.
    #[schema(value_type = Vec<Value>)]
    pub real: Vec<serde_json::Value>,
    /// The model's own most likely outcomes for the condition, at most 5.
    pub model: Vec<ModelOutcome>,
}

/// One of the model's outcomes with its probability (exact) or frequency (sampled).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct ModelOutcome {
    #[schema(value_type = Value)]
    pub outcome: serde_json::Value,
    pub probability: f64,
}

/// An episode as a joint tree's initial prompt shows it: its first steps, one a line, and how
/// many more it has.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ShownEpisode {
    pub steps: Vec<String>,
    pub more: usize,
}

/// The prompt renderer of one domain and tree (a kind's, or the joint one's).
pub struct Prompts<'a> {
    env: Environment<'static>,
    domain: &'a Domain,
    target: Target,
    /// The tree learns from episodes without states (the joint tree, or a kind's with the
    /// others given): its prompts show steps as the agent saw them.
    seen: bool,
}

/// What the kind models, its input and its output, in the prompts' words.
fn words(kind: ModelKind) -> (&'static str, &'static str, &'static str) {
    match kind {
        ModelKind::Initial => (
            "the initial state distribution",
            "on the empty state (and the `rng`)",
            "a State drawn from the initial state distribution",
        ),
        ModelKind::Transition => (
            "the transition distribution P(next_state | state, action)",
            "on a State and an Action (and the `rng`)",
            "the next State",
        ),
        ModelKind::Observation => (
            "the observation distribution P(observation | next_state, action)",
            "on the next State and the Action just taken (and the `rng`)",
            "an Observation",
        ),
        ModelKind::Reward => (
            "the reward function R(state, action, next_state) and when the episode ends",
            "on a State, an Action and the next State (and the `rng`)",
            "a tuple (reward: f64, done: bool)",
        ),
    }
}

fn json(v: &serde_json::Value) -> String {
    serde_json::to_string(v).unwrap_or_default()
}

impl<'a> Prompts<'a> {
    pub fn new(domain: &'a Domain, target: Target) -> Prompts<'a> {
        let mut env = Environment::new();
        for (name, text) in TEMPLATES {
            env.add_template(name, text)
                .expect("the prompt templates parse (a unit test renders each)");
        }
        env.set_trim_blocks(false);
        Prompts {
            env,
            domain,
            target,
            seen: target == Target::All,
        }
    }

    /// The prompts of a kind's tree that learns from episodes without states (the others
    /// given): `initial_all` and the refinement show steps as the agent saw them.
    pub fn seen(mut self) -> Prompts<'a> {
        self.seen = true;
        self
    }

    fn base(&self) -> minijinja::Value {
        let common = context! {
            env_description => self.domain.spec.description.trim(),
            goal_description => self.domain.spec.goal.trim(),
            code_api => self.domain.api.source.trim(),
        };
        let kind = match self.target {
            Target::Kind(kind) => kind,
            Target::All => {
                let templates: Vec<&str> = ModelKind::ALL
                    .iter()
                    .map(|&k| function_template(k).trim())
                    .collect();
                return context! {
                    ..common,
                    ..context! {
                        joint => true,
                        what_to_model => "its initial state distribution, its transition distribution P(next_state | state, action), its observation distribution P(observation | next_state, action), and its reward function R(state, action, next_state) with when the episode ends",
                        model_name => "initial_func`, `transition_func`, `observation_func` and `reward_func",
                        signatures => ModelKind::ALL.iter().map(|k| k.signature()).collect::<Vec<_>>(),
                        code_template => templates.join("\n\n"),
                    }
                };
            }
        };
        let (what, input, output) = words(kind);
        context! {
            ..common,
            ..context! {
                joint => false,
                what_to_model => what,
                model_input => input,
                model_output => output,
                model_name => kind.function_name(),
                signature => kind.signature(),
                code_template => function_template(kind).trim(),
            }
        }
    }

    fn render(&self, name: &str, extra: minijinja::Value) -> String {
        let ctx = context! { ..self.base(), ..extra };
        self.env
            .get_template(name)
            .and_then(|t| t.render(ctx))
            .expect("the prompt templates render (a unit test renders each)")
    }

    fn messages(&self, user: String) -> Vec<Message> {
        vec![
            Message::system(self.render("system.j2", context! {}).trim()),
            Message::user(user.trim()),
        ]
    }

    /// The initial proposal prompt with `samples` (condition, outcome) in the dataset's JSON.
    pub fn initial(&self, samples: &[(serde_json::Value, serde_json::Value)]) -> Vec<Message> {
        let samples: Vec<String> = samples
            .iter()
            .map(|(c, o)| format!("{} -> {}", json(c), json(o)))
            .collect();
        self.messages(self.render("initial.j2", context! { samples }))
    }

    /// The initial prompt of a tree learning from episodes without states, with `episodes` as
    /// the agent saw them.
    pub fn initial_all(&self, episodes: &[ShownEpisode]) -> Vec<Message> {
        self.messages(self.render("initial_all.j2", context! { episodes }))
    }

    /// The refinement prompt for a node's `code` and its `counterexamples`.
    pub fn refine(&self, code: &str, counterexamples: &[Counterexample]) -> Vec<Message> {
        self.refine_fitted(code, counterexamples, &[])
    }

    /// [`Prompts::refine`] of a node whose numbers were fitted to the data (a run with `fit`):
    /// `fitted` says, a line a site, what the LLM wrote and what the data set (`code` holds the
    /// fitted values). Without lines the prompt is `refine`'s, byte for byte.
    pub fn refine_fitted(
        &self,
        code: &str,
        counterexamples: &[Counterexample],
        fitted: &[String],
    ) -> Vec<Message> {
        if self.seen {
            return self.refine_all(code, counterexamples);
        }
        let experiences: Vec<minijinja::Value> = counterexamples
            .iter()
            .map(|c| {
                let model: Vec<minijinja::Value> = c
                    .model
                    .iter()
                    .map(|m| {
                        context! {
                            outcome => json(&m.outcome),
                            probability => format!("{:.4}", m.probability),
                        }
                    })
                    .collect();
                context! {
                    condition => json(&c.condition),
                    real => c.real.iter().map(json).collect::<Vec<_>>(),
                    model => model,
                }
            })
            .collect();
        self.messages(self.render(
            "refine.j2",
            context! { code => code.trim_end(), experiences, fitted },
        ))
    }

    /// A joint tree's refinement: each counterexample is a step (see `score::surprising_steps`)
    /// whose condition holds its episode, step, action, predictive probability and the belief
    /// before it, with what was seen and what the model predicted.
    fn refine_all(&self, code: &str, counterexamples: &[Counterexample]) -> Vec<Message> {
        let experiences: Vec<minijinja::Value> = counterexamples
            .iter()
            .map(|c| {
                let at = |key: &str| c.condition.get(key).cloned().unwrap_or_default();
                let belief: Vec<minijinja::Value> = at("belief")
                    .as_array()
                    .into_iter()
                    .flatten()
                    .map(|b| {
                        context! {
                            state => json(&b["state"]),
                            probability => format!("{:.4}", b["probability"].as_f64().unwrap_or(0.0)),
                        }
                    })
                    .collect();
                let model: Vec<minijinja::Value> = c
                    .model
                    .iter()
                    .map(|m| {
                        context! {
                            outcome => json(&m.outcome),
                            probability => format!("{:.4}", m.probability),
                        }
                    })
                    .collect();
                let predictive = at("predictive").as_f64().unwrap_or(0.0);
                context! {
                    episode => at("episode").as_u64().unwrap_or(0),
                    step => at("step").as_u64().unwrap_or(0),
                    unexplained => predictive == 0.0,
                    predictive => format!("{predictive:.4}"),
                    action => json(&at("action")),
                    seen => c.real.first().map(json).unwrap_or_default(),
                    belief,
                    model,
                }
            })
            .collect();
        self.messages(self.render(
            "refine_all.j2",
            context! { code => code.trim_end(), experiences },
        ))
    }

    /// The bug-fix prompt: `stage` is `compile` (rustc's diagnostics) or `run` (the failure);
    /// `reading` says what reading the reply changed to make `code`, one line each.
    pub fn fix(
        &self,
        code: &str,
        stage: &str,
        diagnostics: &str,
        reading: &[String],
    ) -> Vec<Message> {
        self.messages(self.render(
            "fix.j2",
            context! { code => code.trim_end(), stage, diagnostics => diagnostics.trim(), reading },
        ))
    }

    /// The conversation so far, the unusable reply, and the re-ask naming its `problem`.
    pub fn reask(&self, asked: &[Message], reply: &str, problem: &str) -> Vec<Message> {
        let mut messages = asked.to_vec();
        messages.push(Message::assistant(reply));
        messages.push(Message::user(
            self.render("reask.j2", context! { problem }).trim(),
        ));
        messages
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn tiger() -> Domain {
        (*crate::domain::registry::Registry::of_checkout()
            .builtin("tiger")
            .unwrap())
        .clone()
    }

    #[test]
    fn every_prompt_renders_with_its_data() {
        let domain = tiger();
        let p = Prompts::new(&domain, Target::Kind(ModelKind::Observation));
        let initial = p.initial(&[(
            json!({"next_state": {"tiger_location": 0}, "action": "LISTEN"}),
            json!("HEAR_LEFT"),
        )]);
        assert_eq!(initial.len(), 2);
        let text = &initial[1].content;
        assert!(
            text.contains(
                r#"{"action":"LISTEN","next_state":{"tiger_location":0}} -> "HEAR_LEFT""#
            ),
            "{text}"
        );
        assert!(text.contains("pub struct State"));
        assert!(text.contains("fn observation_func(next_state: &State"));
        assert!(text.contains("two closed doors"));

        let refine = p.refine(
            "fn observation_func() {}",
            &[Counterexample {
                condition: json!({"action": "LISTEN"}),
                real: vec![json!("HEAR_RIGHT")],
                model: vec![ModelOutcome {
                    outcome: json!("HEAR_LEFT"),
                    probability: 1.0,
                }],
            }],
        );
        let text = &refine[1].content;
        assert!(
            text.contains(r#"{"action":"LISTEN"} -> "HEAR_RIGHT""#),
            "{text}"
        );
        assert!(text.contains(r#"{"action":"LISTEN"} -> "HEAR_LEFT"   (probability 1.0000)"#));
        assert!(text.contains("impossible under your model"));
        let none = p.refine("fn observation_func() {}", &[]);
        assert!(none[1].content.contains("fails on held-out samples"));
        assert!(!none[1].content.contains("impossible under your model"));

        let fix = p.fix(
            "fn observation_func() {}",
            "compile",
            "error[E0308]: mismatched types\n --> candidate.rs:3:5",
            &["dropped `struct State` (line 2): the API defines it".to_string()],
        );
        assert!(fix[1].content.contains("does not compile"));
        assert!(fix[1].content.contains("candidate.rs:3:5"));
        assert!(fix[1].content.contains(
            "as follows (line numbers of your reply):\n- dropped `struct State` (line 2)"
        ));
        let fix = p.fix(
            "fn observation_func() {}",
            "run",
            "the program panicked: boom",
            &[],
        );
        assert!(fix[1].content.contains("failed while running"));
        assert!(fix[1].content.contains("boom"));
        assert!(!fix[1].content.contains("was read into"));

        let reask = p.reask(
            &initial,
            "no code here",
            "the reply has no fenced code block",
        );
        assert_eq!(reask.len(), 4);
        assert_eq!(reask[2].role, "assistant");
        assert!(reask[3].content.contains("no fenced code block"));
    }

    #[test]
    fn the_joint_prompts_ask_for_the_four_functions_and_show_what_was_seen() {
        let domain = tiger();
        let p = Prompts::new(&domain, Target::All);
        let initial = p.initial_all(&[ShownEpisode {
            steps: vec![
                r#""LISTEN" -> {"observation":"HEAR_LEFT","reward":-1.0,"done":false}"#.into(),
            ],
            more: 3,
        }]);
        let text = &initial[1].content;
        assert!(
            text.contains("Episode 1:\n\"LISTEN\" -> {\"observation\":\"HEAR_LEFT\""),
            "{text}"
        );
        assert!(text.contains("(and 3 more steps)"));
        for kind in ModelKind::ALL {
            assert!(text.contains(&format!("`{}`", kind.signature())), "{text}");
        }
        assert!(text.contains("fn reward_func("));
        assert!(text.contains("Put the four functions in a single"));
        let refine = p.refine(
            "fn initial_func() {}",
            &[Counterexample {
                condition: json!({"episode": 2, "step": 4, "action": "LISTEN", "predictive": 0.0,
                    "belief": [{"state": {"tiger_location": 0}, "probability": 1.0}]}),
                real: vec![json!({"observation": "HEAR_RIGHT", "reward": -1.0, "done": false})],
                model: vec![ModelOutcome {
                    outcome: json!({"observation": "HEAR_LEFT", "reward": -1.0, "done": false}),
                    probability: 1.0,
                }],
            }],
        );
        let text = &refine[1].content;
        assert!(
            text.contains("Episode 2, step 4: the first step your model calls impossible."),
            "{text}"
        );
        assert!(
            text.contains(r#"  {"tiger_location":0}   (probability 1.0000)"#),
            "{text}"
        );
        assert!(text.contains(r#"The agent took the action "LISTEN" and saw {"done":false,"observation":"HEAR_RIGHT","reward":-1.0}."#), "{text}");
        assert!(
            text.contains(
                r#"  {"done":false,"observation":"HEAR_LEFT","reward":-1.0}   (probability 1.0000)"#
            ),
            "{text}"
        );
        // A kind's prompts read as they did before joint learning.
        let kind = Prompts::new(&domain, Target::Kind(ModelKind::Reward));
        let text = &kind.initial(&[])[1].content;
        assert!(text.contains(
            "- You must implement the `reward_func` function with exactly this signature: `"
        ));
        assert!(text.contains("- Put the `reward_func` function in a single ```rust code block."));
        // A kind learned from what the agent saw, the others given, asks for its function only.
        let seen = Prompts::new(&domain, Target::Kind(ModelKind::Observation)).seen();
        let text = &seen.initial_all(&[])[1].content;
        assert!(
            text.contains("The world's other functions are given; write only `observation_func`."),
            "{text}"
        );
        assert!(text.contains("the template for the `observation_func` function"));
        assert!(!text.contains("fn reward_func("));
        let refine = seen.refine("fn observation_func() {}", &[]);
        assert!(refine[1]
            .content
            .contains("explains every training episode"));
    }
}
