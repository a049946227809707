//! Fences: the Rust blocks of a reply (```` ```rust ````, ```` ```Rust ````, ```` ```rs ````, bare
//! ```` ``` ```` and `~~~`, indented or unclosed), the text outside them as the explanation (other
//! languages' blocks stay in it, fences and all), and `<think>` reasoning skipped, with a change.

use super::{Change, ChangeAction};

/// A fenced block of the reply.
pub(super) struct Block {
    /// Its content, with the fence's indentation removed.
    pub(super) code: String,
    /// The reply's line (1-based) of the content's first line.
    pub(super) first_line: usize,
    /// Tagged `rust`/`rs` (any case), rather than bare.
    pub(super) tagged: bool,
}

/// The Rust blocks of `text` and the text outside them (other languages' blocks stay in the
/// text, fences and all); `<think>` reasoning is skipped, with a change.
pub(super) fn split_fences(text: &str, changes: &mut Vec<Change>) -> (Vec<Block>, String) {
    struct Open {
        fence: char,
        length: usize,
        indent: usize,
        rust: bool,
        tagged: bool,
        code: String,
        first_line: usize,
        opening: String,
    }
    let mut blocks = Vec::new();
    let mut prose = String::new();
    let mut open: Option<Open> = None;
    let mut thinking: Option<usize> = None;
    for (index, line) in text.lines().enumerate() {
        let number = index + 1;
        if let Some(start) = thinking {
            if let Some(at) = line.find("</think>") {
                thinking = None;
                changes.push(Change {
                    action: ChangeAction::Ignored,
                    item: "the reasoning between `<think>` and `</think>`".into(),
                    line: start,
                    reason: format!("lines {start} to {number} are the model thinking aloud"),
                });
                let rest = &line[at + "</think>".len()..];
                if !rest.trim().is_empty() {
                    prose.push_str(rest);
                    prose.push('\n');
                }
            }
            continue;
        }
        let trimmed = line.trim_start();
        let indent = line.len() - trimmed.len();
        if open.is_none() && trimmed.starts_with("<think>") {
            if let Some(at) = trimmed.find("</think>") {
                changes.push(Change {
                    action: ChangeAction::Ignored,
                    item: "the reasoning between `<think>` and `</think>`".into(),
                    line: number,
                    reason: "it is the model thinking aloud".into(),
                });
                let rest = &trimmed[at + "</think>".len()..];
                if !rest.trim().is_empty() {
                    prose.push_str(rest);
                    prose.push('\n');
                }
            } else {
                thinking = Some(number);
            }
            continue;
        }
        let fence = fence_of(trimmed);
        match (&mut open, fence) {
            (None, Some((fence, length, info))) => {
                let language = info
                    .split(|c: char| c == ',' || c == '{' || c.is_whitespace())
                    .next()
                    .unwrap_or("")
                    .to_lowercase();
                let tagged = language == "rust" || language == "rs";
                open = Some(Open {
                    fence,
                    length,
                    indent,
                    rust: tagged || language.is_empty(),
                    tagged,
                    code: String::new(),
                    first_line: number + 1,
                    opening: line.to_string(),
                });
            }
            (Some(o), Some((fence, length, info)))
                if fence == o.fence && length >= o.length && info.is_empty() =>
            {
                let o = open.take().expect("open block");
                if o.rust {
                    blocks.push(Block {
                        code: o.code,
                        first_line: o.first_line,
                        tagged: o.tagged,
                    });
                } else {
                    prose.push_str(&o.opening);
                    prose.push('\n');
                    prose.push_str(&o.code);
                    prose.push_str(line);
                    prose.push('\n');
                }
            }
            (Some(o), _) => {
                // Content lines lose the fence's indentation (a block inside a list item).
                let strip = line
                    .char_indices()
                    .take_while(|(i, c)| *i < o.indent && *c == ' ')
                    .count();
                o.code.push_str(&line[strip..]);
                o.code.push('\n');
            }
            (None, None) => {
                prose.push_str(line);
                prose.push('\n');
            }
        }
    }
    if let Some(o) = open {
        // An unclosed fence (a truncated reply): keep what there is.
        if o.rust {
            blocks.push(Block {
                code: o.code,
                first_line: o.first_line,
                tagged: o.tagged,
            });
        } else {
            prose.push_str(&o.opening);
            prose.push('\n');
            prose.push_str(&o.code);
        }
    }
    (blocks, prose)
}

/// A fence line: its character, its length and its info string.
fn fence_of(trimmed: &str) -> Option<(char, usize, &str)> {
    let fence = trimmed.chars().next().filter(|c| *c == '`' || *c == '~')?;
    let length = trimmed.chars().take_while(|c| *c == fence).count();
    if length < 3 {
        return None;
    }
    let info = trimmed[length..].trim();
    if fence == '`' && info.contains('`') {
        return None;
    }
    Some((fence, length, info))
}

#[cfg(test)]
mod tests {
    use super::super::tests::{read_obs, said};

    #[test]
    fn other_blocks_think_and_usage_are_set_aside() {
        let reply = "<think>\nMaybe\n```rust\nfn observation_func() {}\n```\n</think>\nThe samples:\n```json\n{\"a\": 1}\n```\n```\nHEAR_LEFT 85%\n```\n```rust\nfn observation_func(s: &State, a: Action, rng: &mut Rng) -> Observation { Observation::None }\n```\nUsage:\n```rust\nlet o = observation_func(&s, Action::Listen, &mut rng);\n```\n";
        let r = read_obs(reply);
        let p = r.proposal.as_ref().unwrap();
        assert!(
            p.source.starts_with("fn observation_func(s: &State"),
            "{}",
            p.source
        );
        assert!(
            p.explanation.contains("```json\n{\"a\": 1}\n```"),
            "{}",
            p.explanation
        );
        assert!(!p.explanation.contains("Maybe"));
        assert_eq!(
            said(&r),
            [
                "ignored the reasoning between `<think>` and `</think>` (line 1): lines 1 to 6 are the model thinking aloud",
                "ignored a code block (line 12): it is not Rust",
                "ignored a block of statements (line 19): statements outside any function are example usage, never run",
            ]
        );
    }
}
