//! Reading an LLM's reply the way a person would: every Rust code block (```` ```rust ````,
//! ```` ```Rust ````, ```` ```rs ````, bare ```` ``` ```` and `~~~` fences), their items combined
//! by name with the later definition of a name winning, and the text outside the blocks as the
//! explanation.
//!
//! Before anything is validated, the reading drops what a person would skip: items that restate
//! the domain's API (its types, constants, `empty_state`: the API's own are in scope), imports of
//! what is already in scope, `#[cfg(test)]` items, `#[test]` functions and their modules, a
//! `fn main` of example usage, blocks of bare statements, and `<think>` reasoning. An inherent
//! `impl` on an API type (which cannot compile here, E0116: the API's types live in the prebuilt
//! domain library) becomes the impl of a local extension trait, declared after the candidate's
//! own lines so that rustc's line numbers stay the reply's. Every such [`Change`] is returned
//! with the reading, to be stored and shown; nothing is dropped silently, and what is kept is
//! validated as before, so nothing the validator refuses is let through.
//!
//! A reply with no code, code for another function only, or a refusal is a [`ReplyProblem`],
//! whose message is what the re-ask prompt tells the LLM. [`baseline`] keeps the reading this
//! one replaced, for `bench replies` only. Parsing untrusted text runs on the validator's
//! large-stack thread, after its nesting check.
//!
//! The seams, one file each: `fences` (the blocks and the explanation), `items` (an item cut
//! from its block's text and named), `combine` (the items combined by name and put together),
//! `drops` (what is left out, and why) and `rewrite` (the inherent impl on an API type made a
//! local trait's). This file holds the public API: [`read`],
//! [`Reading`], [`Change`], [`Api`], [`Reader`], [`Proposal`] and [`ReplyProblem`].

pub mod baseline;
mod combine;
mod drops;
mod fences;
mod items;
mod rewrite;

use std::collections::BTreeSet;
use std::fmt;

use guest_sdk::ModelKind;
use serde::{Deserialize, Serialize};

use self::combine::combine;
use self::fences::{split_fences, Block};
use crate::guest::outcome::Outcome;
use crate::guest::source::validate::{check_nesting, on_large_stack};

/// A usable reply: the program source and the prose explanation outside the code.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Proposal {
    pub source: String,
    pub explanation: String,
}

/// Why a reply cannot be used.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ReplyProblem {
    #[error("the reply has no fenced code block (```rust ... ```)")]
    NoCode,
    #[error("the reply's code does not define `fn {0}`")]
    WrongFunction(&'static str),
    #[error("the reply declines the task instead of writing `fn {0}`")]
    Refusal(&'static str),
}

impl ReplyProblem {
    /// The stable outcome name of a node that ends on this problem.
    pub fn outcome(&self) -> Outcome {
        match self {
            ReplyProblem::NoCode => Outcome::NoCode,
            ReplyProblem::WrongFunction(_) => Outcome::WrongFunction,
            ReplyProblem::Refusal(_) => Outcome::Refusal,
        }
    }
}

/// Phrases that open a refusal.
pub(crate) const REFUSALS: &[&str] = &[
    "i can't",
    "i cannot",
    "i can not",
    "i'm sorry",
    "i am sorry",
    "i won't",
    "i will not",
    "i'm unable",
    "i am unable",
];

/// What reading a reply did to its code.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum ChangeAction {
    /// An item left out of the program.
    Dropped,
    /// An item compiled in another form.
    Rewrote,
    /// Text that looked like code and was read as explanation or skipped.
    Ignored,
}

/// One change made while reading a reply, e.g. "dropped `struct State` (line 2): the API
/// defines it".
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct Change {
    pub action: ChangeAction,
    /// The item as a person names it (`struct State`, `fn flip`, `use guest_sdk::Rng`,
    /// `impl State`), or what was ignored (`a code block`).
    pub item: String,
    /// The reply's line (1-based) where it starts.
    pub line: usize,
    pub reason: String,
}

impl fmt::Display for Change {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.action {
            ChangeAction::Dropped => write!(f, "dropped `{}`", self.item)?,
            ChangeAction::Rewrote => write!(f, "rewrote `{}`", self.item)?,
            ChangeAction::Ignored => write!(f, "ignored {}", self.item)?,
        }
        write!(f, " (line {}): {}", self.line, self.reason)
    }
}

/// A reply read: the proposal (or why there is none) and what reading changed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Reading {
    pub proposal: Result<Proposal, ReplyProblem>,
    pub changes: Vec<Change>,
}

/// The names a domain's `api.rs` defines at its top level, which a reply must not restate.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Api {
    /// Structs, enums, unions, type aliases and traits.
    types: BTreeSet<String>,
    /// Constants, statics and functions (`empty_state`).
    values: BTreeSet<String>,
}

impl Api {
    /// The names of `api_source`'s top-level items (none if it does not parse).
    pub fn of(api_source: &str) -> Api {
        let source = api_source.to_string();
        on_large_stack(move || {
            let mut api = Api::default();
            if check_nesting(&source).is_some() {
                return api;
            }
            let Ok(file) = syn::parse_file(&source) else {
                return api;
            };
            for item in &file.items {
                match item {
                    syn::Item::Struct(i) => api.types.insert(i.ident.to_string()),
                    syn::Item::Enum(i) => api.types.insert(i.ident.to_string()),
                    syn::Item::Union(i) => api.types.insert(i.ident.to_string()),
                    syn::Item::Type(i) => api.types.insert(i.ident.to_string()),
                    syn::Item::Trait(i) => api.types.insert(i.ident.to_string()),
                    syn::Item::Const(i) => api.values.insert(i.ident.to_string()),
                    syn::Item::Static(i) => api.values.insert(i.ident.to_string()),
                    syn::Item::Fn(i) => api.values.insert(i.sig.ident.to_string()),
                    _ => false,
                };
            }
            api
        })
        .unwrap_or_default()
    }

    fn defines(&self, name: &str) -> bool {
        self.types.contains(name) || self.values.contains(name)
    }

    fn is_type(&self, name: &str) -> bool {
        self.types.contains(name)
    }
}

/// Which reading a learning run uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum Reader {
    /// [`read`]: every Rust block, combined by name.
    #[default]
    Current,
    /// [`baseline::extract_last_block`], the reading [`read`] replaced, kept only as the
    /// baseline of `bench replies`.
    BaselineLastBlock,
}

impl Reader {
    pub fn is_current(&self) -> bool {
        *self == Reader::Current
    }

    /// Reads `reply` with this reading.
    pub fn read(self, reply: &str, kind: ModelKind, api: &Api) -> Reading {
        match self {
            Reader::Current => read(reply, kind, api),
            Reader::BaselineLastBlock => Reading {
                proposal: baseline::extract_last_block(reply, kind),
                changes: Vec::new(),
            },
        }
    }
}

/// Reads `reply` for `kind`'s function against the domain's `api`.
pub fn read(reply: &str, kind: ModelKind, api: &Api) -> Reading {
    let text = reply.to_string();
    let api_names = api.clone();
    on_large_stack(move || read_here(&text, kind, &api_names)).unwrap_or_else(|| {
        // The reader failed on this text (a bug, not the reply's fault): read it as before.
        Reading {
            proposal: baseline::extract_last_block(reply, kind),
            changes: Vec::new(),
        }
    })
}

/// Reads submitted source (`POST /v1/programs`, `coverage --program`, `sample --program`, a
/// registered domain's `oracle.rs`) the way a reply is read, so that every entry of untrusted
/// source accepts the same code and reports the same changes: fenced or not, it is read for
/// `kinds[0]`'s function and must define every function of `kinds`.
pub fn read_program(source: &str, kinds: &[ModelKind], api: &Api) -> Reading {
    let Some(&first) = kinds.first() else {
        return Reading {
            proposal: Err(ReplyProblem::NoCode),
            changes: Vec::new(),
        };
    };
    let mut reading = read(source, first, api);
    if let Ok(proposal) = &reading.proposal {
        if let Some(missing) = kinds
            .iter()
            .find(|k| !defines_fn(&proposal.source, k.function_name()))
        {
            reading.proposal = Err(ReplyProblem::WrongFunction(missing.function_name()));
        }
    }
    reading
}

/// What a block holds.
enum Content {
    /// Items, parsed.
    Items(syn::File),
    /// Statements outside any function (example usage).
    Statements,
    /// Something that is not Rust at all (a bare block of output or data).
    NotRust,
    /// Rust that does not parse: kept as it is, so that validation names the syntax error.
    Broken,
}

fn read_here(reply: &str, kind: ModelKind, api: &Api) -> Reading {
    let function = kind.function_name();
    let mut changes = Vec::new();
    let (mut blocks, mut prose) = split_fences(reply, &mut changes);
    if blocks.is_empty() {
        // Unfenced code that does define the function: read the whole reply as the code.
        if defines_fn(&prose, function) {
            blocks.push(Block {
                code: prose.clone(),
                first_line: 1,
                tagged: false,
            });
            prose.clear();
        } else {
            let lower = prose.trim_start().to_lowercase();
            let problem = if REFUSALS.iter().any(|r| lower.starts_with(r)) {
                ReplyProblem::Refusal(function)
            } else {
                ReplyProblem::NoCode
            };
            return Reading {
                proposal: Err(problem),
                changes,
            };
        }
    }
    let contents: Vec<Content> = blocks.iter().map(parse_block).collect();
    let mut kept: Vec<(&Block, &syn::File)> = Vec::new();
    let mut broken = false;
    for (block, content) in blocks.iter().zip(&contents) {
        match content {
            Content::Items(file) => kept.push((block, file)),
            Content::Statements => changes.push(Change {
                action: ChangeAction::Ignored,
                item: "a block of statements".into(),
                line: block.first_line,
                reason: "statements outside any function are example usage, never run".into(),
            }),
            Content::NotRust => changes.push(Change {
                action: ChangeAction::Ignored,
                item: "a code block".into(),
                line: block.first_line,
                reason: "it is not Rust".into(),
            }),
            Content::Broken => broken = true,
        }
    }
    let explanation = prose.trim().to_string();
    let source = if broken {
        // A block that does not parse cannot be combined by name: the Rust blocks as written, one
        // after the other, so that validation reports the syntax error at its line.
        let code: Vec<&str> = blocks
            .iter()
            .zip(&contents)
            .filter(|(_, c)| matches!(c, Content::Items(_) | Content::Broken))
            .map(|(b, _)| b.code.trim_matches('\n'))
            .collect();
        code.join("\n\n") + "\n"
    } else {
        combine(&kept, kind, api, &mut changes)
    };
    if source.trim().is_empty() || !defines_fn(&source, function) {
        return Reading {
            proposal: Err(ReplyProblem::WrongFunction(function)),
            changes,
        };
    }
    Reading {
        proposal: Ok(Proposal {
            source,
            explanation,
        }),
        changes,
    }
}

fn parse_block(block: &Block) -> Content {
    if check_nesting(&block.code).is_some() {
        return Content::Broken;
    }
    if let Ok(file) = syn::parse_file(&block.code) {
        return Content::Items(file);
    }
    let statements = syn::parse::Parser::parse_str(syn::Block::parse_within, &block.code);
    if statements.is_ok() {
        return Content::Statements;
    }
    if !block.tagged && !block.code.contains("fn ") {
        return Content::NotRust;
    }
    Content::Broken
}

/// Whether `code` has `fn name(` (with any spacing before the parenthesis or generics).
pub(crate) fn defines_fn(code: &str, name: &str) -> bool {
    let needle = format!("fn {name}");
    code.match_indices(&needle).any(|(i, _)| {
        let before_ok = i == 0 || !code[..i].ends_with(|c: char| c.is_alphanumeric() || c == '_');
        let rest = code[i + needle.len()..].trim_start();
        before_ok && (rest.starts_with('(') || rest.starts_with('<'))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const TIGER_API: &str = "\
pub struct State { pub tiger_location: u8 }
pub enum Action { OpenLeft, OpenRight, Listen }
pub enum Observation { HearLeft, HearRight, None }
pub const ACCURACY: f64 = 0.85;
pub fn empty_state() -> State { State { tiger_location: 0 } }
";

    pub(super) fn api() -> Api {
        Api::of(TIGER_API)
    }

    pub(super) fn read_obs(reply: &str) -> Reading {
        read(reply, ModelKind::Observation, &api())
    }

    pub(super) fn source(reading: &Reading) -> &str {
        &reading.proposal.as_ref().expect("a proposal").source
    }

    pub(super) fn said(reading: &Reading) -> Vec<String> {
        reading.changes.iter().map(|c| c.to_string()).collect()
    }

    #[test]
    fn the_api_names_are_its_top_level_items() {
        let a = api();
        assert!(a.is_type("State") && a.is_type("Observation"));
        assert!(a.defines("ACCURACY") && a.defines("empty_state"));
        assert!(!a.defines("tiger_location"));
        assert_eq!(Api::of("fn ("), Api::default());
    }
    #[test]
    fn a_plain_reply_is_its_block_and_its_explanation() {
        let reply = "The tiger is heard correctly 85% of the time.\n\n```rust\nuse guest_sdk::Rng;\nfn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {\n    Observation::None\n}\n```\nDone.";
        let r = read_obs(reply);
        let p = r.proposal.as_ref().unwrap();
        assert!(p.source.starts_with("fn observation_func("), "{}", p.source);
        assert!(p.explanation.starts_with("The tiger is heard"));
        assert!(p.explanation.ends_with("Done."));
        assert_eq!(
            said(&r),
            ["dropped `use guest_sdk::Rng` (line 4): the API's items and `Rng` are already in scope"]
        );
    }
    #[test]
    fn broken_code_is_kept_as_written_for_the_validator() {
        let reply = "```rust\nconst P: f64 = 0.85;\n```\n```rust\nfn observation_func(s: &State, a: Action, rng: &mut Rng) -> Observation {\n    ...\n}\n```";
        let r = read_obs(reply);
        assert_eq!(
            source(&r),
            "const P: f64 = 0.85;\n\nfn observation_func(s: &State, a: Action, rng: &mut Rng) -> Observation {\n    ...\n}\n"
        );
    }
    #[test]
    fn problems_are_named() {
        let reward = |text: &str| read(text, ModelKind::Reward, &api()).proposal;
        assert_eq!(
            reward("Here is my idea, no code."),
            Err(ReplyProblem::NoCode)
        );
        assert_eq!(
            reward("```rust\nfn transition_func() {}\n```"),
            Err(ReplyProblem::WrongFunction("reward_func"))
        );
        assert_eq!(
            reward("I'm sorry, but I can't help with that."),
            Err(ReplyProblem::Refusal("reward_func"))
        );
        assert_eq!(
            reward("```\nfn reward_func_helper() {}\n```"),
            Err(ReplyProblem::WrongFunction("reward_func"))
        );
        // Code that only restates the API defines nothing.
        let r = read(
            "```rust\npub struct State { pub tiger_location: u8 }\n```",
            ModelKind::Reward,
            &api(),
        );
        assert_eq!(r.proposal, Err(ReplyProblem::WrongFunction("reward_func")));
        assert_eq!(r.changes.len(), 1);
        // Unfenced code that defines the function is the code.
        let bare = "fn reward_func(s: &State, a: Action, n: &State, rng: &mut Rng) -> (f64, bool) { (0.0, false) }";
        assert!(reward(bare).is_ok());
    }
    #[test]
    fn hostile_nesting_does_not_crash_the_reader() {
        let deep = format!(
            "```rust\nfn observation_func() {{ {}1{} }}\n```",
            "(".repeat(100_000),
            ")".repeat(100_000)
        );
        let r = read_obs(&deep);
        assert!(source(&r).contains("((((("));
    }
}
