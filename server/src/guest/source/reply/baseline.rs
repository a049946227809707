//! The reading of replies before issue 14, kept only as the baseline that `bench replies`
//! measures the current reading against: it takes the last fenced block (``` fences only) that
//! defines the asked-for function, drops a few exact import lines, and ignores every other block.
//! Nothing but that benchmark (and a run whose settings name `baseline_last_block`) uses it.

use guest_sdk::ModelKind;

use super::{Proposal, ReplyProblem, REFUSALS};

/// Lines an LLM likes to add that the generated crate root already provides (and whose
/// repetition would not compile).
const PROVIDED_IMPORTS: &[&str] = &[
    "use guest_sdk::Rng;",
    "use guest_sdk::*;",
    "use domain::*;",
    "use crate::*;",
    "use super::*;",
];

/// The code block of `reply` that defines `kind`'s function (the last such block), with the
/// provided imports dropped, and the text outside code blocks.
pub fn extract_last_block(reply: &str, kind: ModelKind) -> Result<Proposal, ReplyProblem> {
    let function = kind.function_name();
    let (blocks, prose) = split_fences(reply);
    let defines = |code: &str| defines_fn(code, function);
    match blocks.iter().rev().find(|b| defines(b)) {
        Some(code) => {
            let source: Vec<&str> = code
                .lines()
                .filter(|l| !PROVIDED_IMPORTS.contains(&l.trim()))
                .collect();
            Ok(Proposal {
                source: source.join("\n").trim_matches('\n').to_string() + "\n",
                explanation: prose.trim().to_string(),
            })
        }
        None if !blocks.is_empty() => Err(ReplyProblem::WrongFunction(function)),
        None if defines(reply) => {
            // Unfenced code that does define the function: take the whole reply.
            Ok(Proposal {
                source: reply.trim().to_string() + "\n",
                explanation: String::new(),
            })
        }
        None => {
            let lower = reply.trim_start().to_lowercase();
            if REFUSALS.iter().any(|r| lower.starts_with(r)) {
                Err(ReplyProblem::Refusal(function))
            } else {
                Err(ReplyProblem::NoCode)
            }
        }
    }
}

/// Whether `code` has `fn name(` (with any spacing before the parenthesis or generics).
fn defines_fn(code: &str, name: &str) -> bool {
    let needle = format!("fn {name}");
    code.match_indices(&needle).any(|(i, _)| {
        let before_ok = i == 0 || !code[..i].ends_with(|c: char| c.is_alphanumeric() || c == '_');
        let rest = code[i + needle.len()..].trim_start();
        before_ok && (rest.starts_with('(') || rest.starts_with('<'))
    })
}

/// The fenced code blocks of `text` and the text outside them.
fn split_fences(text: &str) -> (Vec<String>, String) {
    let mut blocks = Vec::new();
    let mut prose = String::new();
    let mut current: Option<String> = None;
    for line in text.lines() {
        let fence = line.trim_start().starts_with("```");
        match (&mut current, fence) {
            (None, true) => current = Some(String::new()),
            (Some(block), true) => {
                blocks.push(std::mem::take(block));
                current = None;
            }
            (Some(block), false) => {
                block.push_str(line);
                block.push('\n');
            }
            (None, false) => {
                prose.push_str(line);
                prose.push('\n');
            }
        }
    }
    if let Some(block) = current {
        // An unclosed fence (a truncated reply): keep what there is.
        blocks.push(block);
    }
    (blocks, prose)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_block_defining_the_function_is_taken() {
        let reply = "The tiger is heard correctly 85% of the time.\n\n```rust\nuse guest_sdk::Rng;\nfn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {\n    Observation::None\n}\n```\nDone.";
        let p = extract_last_block(reply, ModelKind::Observation).unwrap();
        assert!(p.source.starts_with("fn observation_func("));
        assert!(!p.source.contains("use guest_sdk"));
        assert!(p.explanation.starts_with("The tiger is heard"));
        assert!(p.explanation.ends_with("Done."));
    }

    #[test]
    fn problems_are_named() {
        assert_eq!(
            extract_last_block("Here is my idea, no code.", ModelKind::Reward),
            Err(ReplyProblem::NoCode)
        );
        assert_eq!(
            extract_last_block("```rust\nfn transition_func() {}\n```", ModelKind::Reward),
            Err(ReplyProblem::WrongFunction("reward_func"))
        );
        assert_eq!(
            extract_last_block("I'm sorry, but I can't help with that.", ModelKind::Reward),
            Err(ReplyProblem::Refusal("reward_func"))
        );
        // `fn reward_func_helper` is not `fn reward_func`.
        assert_eq!(
            extract_last_block("```\nfn reward_func_helper() {}\n```", ModelKind::Reward),
            Err(ReplyProblem::WrongFunction("reward_func"))
        );
    }
}
