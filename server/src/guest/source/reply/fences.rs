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
    let mut split = Split {
        blocks: Vec::new(),
        prose: String::new(),
        open: None,
        thinking: None,
        changes,
    };
    for (index, line) in text.lines().enumerate() {
        split.line(index + 1, line);
    }
    split.finish()
}

/// A fenced block not closed yet.
struct OpenBlock {
    fence: char,
    length: usize,
    indent: usize,
    /// Tagged Rust or bare (else another language's, which stays in the prose).
    rust: bool,
    tagged: bool,
    code: String,
    first_line: usize,
    /// The opening fence's line as written.
    opening: String,
}

/// A reply being split, line by line.
struct Split<'a> {
    blocks: Vec<Block>,
    prose: String,
    open: Option<OpenBlock>,
    /// The line where an unclosed `<think>` opened.
    thinking: Option<usize>,
    changes: &'a mut Vec<Change>,
}

impl Split<'_> {
    /// Line `number` of the reply: reasoning, a fence, a block's content or prose.
    fn line(&mut self, number: usize, line: &str) {
        if let Some(start) = self.thinking {
            self.in_reasoning(start, number, line);
            return;
        }
        let trimmed = line.trim_start();
        let indent = line.len() - trimmed.len();
        if self.open.is_none() && trimmed.starts_with("<think>") {
            self.reasoning_opens(number, trimmed);
            return;
        }
        self.fenced(number, line, indent, fence_of(trimmed));
    }

    /// A line of the reasoning opened at line `start`: skipped, unless it closes it (what
    /// follows `</think>` is prose).
    fn in_reasoning(&mut self, start: usize, number: usize, line: &str) {
        if let Some(at) = line.find("</think>") {
            self.thinking = None;
            self.changes.push(Change {
                action: ChangeAction::Ignored,
                item: "the reasoning between `<think>` and `</think>`".into(),
                line: start,
                reason: format!("lines {start} to {number} are the model thinking aloud"),
            });
            self.prose_after(&line[at + "</think>".len()..]);
        }
    }

    /// A line opening reasoning with `<think>`: skipped to its `</think>` (on this line or a
    /// later one).
    fn reasoning_opens(&mut self, number: usize, trimmed: &str) {
        if let Some(at) = trimmed.find("</think>") {
            self.changes.push(Change {
                action: ChangeAction::Ignored,
                item: "the reasoning between `<think>` and `</think>`".into(),
                line: number,
                reason: "it is the model thinking aloud".into(),
            });
            self.prose_after(&trimmed[at + "</think>".len()..]);
        } else {
            self.thinking = Some(number);
        }
    }

    /// The rest of a line after `</think>`, as prose if it says anything.
    fn prose_after(&mut self, rest: &str) {
        if !rest.trim().is_empty() {
            self.prose.push_str(rest);
            self.prose.push('\n');
        }
    }

    /// A line outside reasoning, with its fence if it is one: it opens a block, closes the
    /// open one, is the open one's content, or is prose.
    fn fenced(
        &mut self,
        number: usize,
        line: &str,
        indent: usize,
        fence: Option<(char, usize, &str)>,
    ) {
        match (&mut self.open, fence) {
            (None, Some((fence, length, info))) => {
                let language = info
                    .split(|c: char| c == ',' || c == '{' || c.is_whitespace())
                    .next()
                    .unwrap_or("")
                    .to_lowercase();
                let tagged = language == "rust" || language == "rs";
                self.open = Some(OpenBlock {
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
                let o = self.open.take().expect("open block");
                self.close(o, Some(line));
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
                self.prose.push_str(line);
                self.prose.push('\n');
            }
        }
    }

    /// Ends block `o` at its `closing` fence line (none: the reply ended first): a Rust block is
    /// kept, any other goes back into the prose, fences and all.
    fn close(&mut self, o: OpenBlock, closing: Option<&str>) {
        if o.rust {
            self.blocks.push(Block {
                code: o.code,
                first_line: o.first_line,
                tagged: o.tagged,
            });
        } else {
            self.prose.push_str(&o.opening);
            self.prose.push('\n');
            self.prose.push_str(&o.code);
            if let Some(line) = closing {
                self.prose.push_str(line);
                self.prose.push('\n');
            }
        }
    }

    /// The blocks and the prose, an unclosed fence (a truncated reply) keeping what there is.
    fn finish(mut self) -> (Vec<Block>, String) {
        if let Some(o) = self.open.take() {
            self.close(o, None);
        }
        (self.blocks, self.prose)
    }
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
