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

pub mod baseline;

use std::collections::{BTreeSet, HashMap};
use std::fmt;
use std::ops::Range;

use guest_sdk::ModelKind;
use proc_macro2::LineColumn;
use serde::{Deserialize, Serialize};
use syn::spanned::Spanned;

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
    pub fn outcome(&self) -> &'static str {
        match self {
            ReplyProblem::NoCode => "no_code",
            ReplyProblem::WrongFunction(_) => "wrong_function",
            ReplyProblem::Refusal(_) => "refusal",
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

/// A fenced block of the reply.
struct Block {
    /// Its content, with the fence's indentation removed.
    code: String,
    /// The reply's line (1-based) of the content's first line.
    first_line: usize,
    /// Tagged `rust`/`rs` (any case), rather than bare.
    tagged: bool,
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

/// The Rust blocks of `text` and the text outside them (other languages' blocks stay in the
/// text, fences and all); `<think>` reasoning is skipped, with a change.
fn split_fences(text: &str, changes: &mut Vec<Change>) -> (Vec<Block>, String) {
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

/// Byte offsets of a block's spans.
struct Lines {
    starts: Vec<usize>,
}

impl Lines {
    fn new(code: &str) -> Lines {
        let mut starts = vec![0];
        starts.extend(code.match_indices('\n').map(|(i, _)| i + 1));
        Lines { starts }
    }

    /// The byte offset of `at` (proc-macro2 counts columns in characters).
    fn offset(&self, code: &str, at: LineColumn) -> usize {
        let start = self
            .starts
            .get(at.line.saturating_sub(1))
            .copied()
            .unwrap_or(code.len());
        code[start..]
            .char_indices()
            .nth(at.column)
            .map_or(code.len(), |(i, _)| start + i)
    }

    fn range(&self, code: &str, span: proc_macro2::Span) -> Range<usize> {
        self.offset(code, span.start())..self.offset(code, span.end())
    }
}

/// An item of a block, and what becomes of it.
struct Piece<'a> {
    block: &'a Block,
    /// Which kept block it is in.
    block_index: usize,
    /// Its text in the block: from the end of the item before it (so its comments come along)
    /// to its own end (the last piece of a block runs to the block's end).
    range: Range<usize>,
    item: &'a syn::Item,
    /// The reply's line of its name.
    line: usize,
    /// What names it for "the later definition wins".
    key: Option<String>,
    label: String,
    dropped: Option<String>,
    /// An inherent impl's items, by the same rule.
    methods: Vec<Method<'a>>,
}

/// An item of an inherent impl.
struct Method<'a> {
    item: &'a syn::ImplItem,
    range: Range<usize>,
    line: usize,
    key: Option<String>,
    label: String,
    dropped: Option<String>,
}

/// What reading may drop, and why.
const THE_API_DEFINES_IT: &str = "the API defines it";
const IN_SCOPE: &str = "the API's items and `Rng` are already in scope";

/// The kept blocks' items as one program; what reading changed goes to `changes`.
fn combine(
    kept: &[(&Block, &syn::File)],
    kind: ModelKind,
    api: &Api,
    changes: &mut Vec<Change>,
) -> String {
    let mut pieces = pieces_of(kept, kind.function_name(), api);
    later_definitions_win(&mut pieces);
    drop_imports_of_dropped(&mut pieces);
    assemble(&pieces, api, changes)
}

/// Every item of the kept blocks as a piece, with what reading drops on its own account.
fn pieces_of<'a>(kept: &[(&'a Block, &'a syn::File)], function: &str, api: &Api) -> Vec<Piece<'a>> {
    let mut pieces = Vec::new();
    for (block_index, (block, file)) in kept.iter().enumerate() {
        let lines = Lines::new(&block.code);
        let mut previous_end = 0;
        let count = file.items.len();
        for (index, item) in file.items.iter().enumerate() {
            let end = if index + 1 == count {
                block.code.len()
            } else {
                through_comment(&block.code, lines.offset(&block.code, item.span().end()))
            };
            let name_line = name_span(item).start().line;
            let mut piece = Piece {
                block,
                block_index,
                range: previous_end..end.max(previous_end),
                item,
                line: block.first_line + name_line.saturating_sub(1),
                key: key_of(item),
                label: label_of(item),
                dropped: drop_reason(item, function, api),
                methods: Vec::new(),
            };
            if let (syn::Item::Impl(imp), None) = (item, &piece.dropped) {
                if imp.trait_.is_none() {
                    piece.methods = methods_of(imp, block, &lines);
                }
            }
            previous_end = end;
            pieces.push(piece);
        }
    }
    pieces
}

/// Drops every definition of a name but the last (items by name, inherent impls' items by type
/// and name); an inherent impl left with nothing goes too.
fn later_definitions_win(pieces: &mut [Piece]) {
    let mut last: HashMap<String, usize> = HashMap::new();
    for (i, p) in pieces.iter().enumerate() {
        if let (Some(key), None) = (&p.key, &p.dropped) {
            last.insert(key.clone(), i);
        }
    }
    let lines: Vec<usize> = pieces.iter().map(|p| p.line).collect();
    for (i, p) in pieces.iter_mut().enumerate() {
        if let (Some(key), None) = (&p.key, &p.dropped) {
            let winner = last[key];
            if winner != i {
                p.dropped = Some(later_wins(key, lines[winner]));
            }
        }
    }
    // Items of inherent impls, by (piece, item) and with the winner's line.
    let mut last_item: HashMap<String, ((usize, usize), usize)> = HashMap::new();
    for (i, p) in pieces
        .iter()
        .enumerate()
        .filter(|(_, p)| p.dropped.is_none())
    {
        for (j, m) in p.methods.iter().enumerate() {
            if let Some(key) = &m.key {
                last_item.insert(key.clone(), ((i, j), m.line));
            }
        }
    }
    for (i, p) in pieces
        .iter_mut()
        .enumerate()
        .filter(|(_, p)| p.dropped.is_none())
    {
        for (j, m) in p.methods.iter_mut().enumerate() {
            if let Some(key) = &m.key {
                let (winner, line) = last_item[key];
                if winner != (i, j) {
                    m.dropped = Some(later_wins(key, line));
                }
            }
        }
        if !p.methods.is_empty() && p.methods.iter().all(|m| m.dropped.is_some()) {
            p.dropped = Some("every item in it is defined again later".into());
        }
    }
}

/// Drops an import from a crate the program cannot link (all but std, core and alloc) that only
/// dropped items use: it came with them (`use serde::...` for restated types' derives).
fn drop_imports_of_dropped(pieces: &mut [Piece]) {
    let (mut used, mut used_by_dropped) = (BTreeSet::new(), BTreeSet::new());
    for p in pieces.iter() {
        if !matches!(p.item, syn::Item::Use(_)) {
            let into = match p.dropped {
                None => &mut used,
                Some(_) => &mut used_by_dropped,
            };
            collect_idents(quote::ToTokens::to_token_stream(p.item), into);
        }
    }
    for p in pieces.iter_mut().filter(|p| p.dropped.is_none()) {
        if let syn::Item::Use(u) = p.item {
            if let Some(root) = import_of_dropped(&u.tree, &used, &used_by_dropped) {
                p.dropped = Some(format!(
                    "the crate `{root}` cannot be linked here, and only dropped items use it"
                ));
            }
        }
    }
}

/// The kept pieces' text, in order, with inherent impls on API types rewritten and their
/// traits declared after the last line; every drop and rewrite recorded in `changes`.
fn assemble(pieces: &[Piece], api: &Api, changes: &mut Vec<Change>) -> String {
    // Names taken, for the extension traits' names.
    let mut taken: BTreeSet<String> = api.types.union(&api.values).cloned().collect();
    taken.extend(pieces.iter().filter_map(|p| name_of(p.item)));
    let mut source = String::new();
    let mut declarations = String::new();
    let mut previous_block = None;
    for p in pieces {
        if let Some(reason) = &p.dropped {
            changes.push(Change {
                action: ChangeAction::Dropped,
                item: p.label.clone(),
                line: p.line,
                reason: reason.clone(),
            });
            continue;
        }
        let mut edits: Edits = Vec::new();
        for m in &p.methods {
            if let Some(reason) = &m.dropped {
                changes.push(Change {
                    action: ChangeAction::Dropped,
                    item: m.label.clone(),
                    line: m.line,
                    reason: reason.clone(),
                });
                edits.push((m.range.clone(), String::new()));
            }
        }
        if let syn::Item::Impl(imp) = p.item {
            if let Some(ty) = api_type_of_inherent(imp, api) {
                let name = free_name(&format!("{ty}Ext"), &taken);
                if let Some((rewrites, declaration)) = extension(imp, p, &name, &ty) {
                    taken.insert(name.clone());
                    edits.extend(rewrites);
                    declarations.push_str(&declaration);
                    changes.push(Change {
                        action: ChangeAction::Rewrote,
                        item: format!("impl {ty}"),
                        line: p.line,
                        reason: format!(
                            "`{ty}` is the API's, defined in another crate, where an inherent impl \
                             cannot compile (E0116); it became `impl {name} for {ty}` with the \
                             trait `{name}` declared after the program, so its methods, \
                             `{ty}::…` paths and constants work unchanged"
                        ),
                    });
                }
            }
        }
        if previous_block.is_some_and(|b| b != p.block_index) && !source.ends_with("\n\n") {
            source.push('\n');
        }
        previous_block = Some(p.block_index);
        source.push_str(&edited(&p.block.code, p.range.clone(), edits));
    }
    let mut source = source.trim_matches('\n').to_string();
    source.push('\n');
    if !declarations.is_empty() {
        source.push_str(
            "\n// Added when the reply was read: methods on the API's types go through local traits,\n\
             // since an inherent `impl` of a type from another crate cannot compile (E0116).\n",
        );
        source.push_str(&declarations);
    }
    source
}

/// `end`, moved past the rest of its line when that is only a comment (which goes with the
/// item before it).
fn through_comment(code: &str, end: usize) -> usize {
    let line = code[end..].split('\n').next().unwrap_or("");
    let rest = line.trim();
    if rest.is_empty() || rest.starts_with("//") {
        end + line.len()
    } else {
        end
    }
}

/// Replacements of byte ranges of a block's code.
type Edits = Vec<(Range<usize>, String)>;

/// The text of `range` of `code` with `edits` (ranges of `code`, inside `range`, disjoint)
/// applied.
fn edited(code: &str, range: Range<usize>, mut edits: Edits) -> String {
    edits.sort_by_key(|(r, _)| std::cmp::Reverse(r.start));
    let mut text = code[range.clone()].to_string();
    for (r, replacement) in edits {
        if r.start >= range.start && r.end <= range.end && r.start <= r.end {
            text.replace_range(r.start - range.start..r.end - range.start, &replacement);
        }
    }
    text
}

fn later_wins(key: &str, line: usize) -> String {
    if key.starts_with("use ") {
        format!("imported again at line {line}")
    } else {
        format!("defined again at line {line}; the later definition is kept")
    }
}

/// `wanted`, or `wanted2`, `wanted3`, ... if it is taken.
fn free_name(wanted: &str, taken: &BTreeSet<String>) -> String {
    let mut name = wanted.to_string();
    let mut n = 2;
    while taken.contains(&name) {
        name = format!("{wanted}{n}");
        n += 1;
    }
    name
}

/// The span to quote an item's line by: its name where it has one.
fn name_span(item: &syn::Item) -> proc_macro2::Span {
    match item {
        syn::Item::Fn(i) => i.sig.ident.span(),
        syn::Item::Struct(i) => i.ident.span(),
        syn::Item::Enum(i) => i.ident.span(),
        syn::Item::Union(i) => i.ident.span(),
        syn::Item::Type(i) => i.ident.span(),
        syn::Item::Trait(i) => i.ident.span(),
        syn::Item::Const(i) => i.ident.span(),
        syn::Item::Static(i) => i.ident.span(),
        syn::Item::Mod(i) => i.ident.span(),
        syn::Item::Impl(i) => i.impl_token.span,
        syn::Item::Use(i) => i.use_token.span,
        other => other.span(),
    }
}

fn name_of(item: &syn::Item) -> Option<String> {
    let ident = match item {
        syn::Item::Fn(i) => &i.sig.ident,
        syn::Item::Struct(i) => &i.ident,
        syn::Item::Enum(i) => &i.ident,
        syn::Item::Union(i) => &i.ident,
        syn::Item::Type(i) => &i.ident,
        syn::Item::Trait(i) => &i.ident,
        syn::Item::Const(i) => &i.ident,
        syn::Item::Static(i) => &i.ident,
        syn::Item::Mod(i) => &i.ident,
        _ => return None,
    };
    Some(ident.to_string())
}

fn tokens(t: &impl quote::ToTokens) -> String {
    t.to_token_stream()
        .to_string()
        .replace(" :: ", "::")
        .replace(" ,", ",")
        .replace("< ", "<")
        .replace(" >", ">")
        .replace(" <", "<")
        .replace("{ ", "{")
        .replace(" }", "}")
}

fn key_of(item: &syn::Item) -> Option<String> {
    match item {
        syn::Item::Use(u) => Some(format!("use {}", tokens(&u.tree))),
        syn::Item::Impl(i) => i
            .trait_
            .as_ref()
            .map(|(_, path, _)| format!("impl {} for {}", tokens(path), tokens(&i.self_ty))),
        _ => name_of(item),
    }
}

fn label_of(item: &syn::Item) -> String {
    let what = match item {
        syn::Item::Fn(_) => "fn",
        syn::Item::Struct(_) => "struct",
        syn::Item::Enum(_) => "enum",
        syn::Item::Union(_) => "union",
        syn::Item::Type(_) => "type",
        syn::Item::Trait(_) => "trait",
        syn::Item::Const(_) => "const",
        syn::Item::Static(_) => "static",
        syn::Item::Mod(_) => "mod",
        syn::Item::Use(u) => return format!("use {}", tokens(&u.tree)),
        syn::Item::Impl(i) => {
            return match &i.trait_ {
                Some((_, path, _)) => format!("impl {} for {}", tokens(path), tokens(&i.self_ty)),
                None => format!("impl {}", tokens(&i.self_ty)),
            }
        }
        _ => return "an item".into(),
    };
    format!("{what} {}", name_of(item).unwrap_or_default())
}

fn attrs_of(item: &syn::Item) -> &[syn::Attribute] {
    match item {
        syn::Item::Const(i) => &i.attrs,
        syn::Item::Enum(i) => &i.attrs,
        syn::Item::Fn(i) => &i.attrs,
        syn::Item::Impl(i) => &i.attrs,
        syn::Item::Mod(i) => &i.attrs,
        syn::Item::Static(i) => &i.attrs,
        syn::Item::Struct(i) => &i.attrs,
        syn::Item::Trait(i) => &i.attrs,
        syn::Item::Type(i) => &i.attrs,
        syn::Item::Union(i) => &i.attrs,
        syn::Item::Use(i) => &i.attrs,
        syn::Item::Macro(i) => &i.attrs,
        _ => &[],
    }
}

/// `#[cfg(...)]` naming `test`.
fn is_cfg_test(attrs: &[syn::Attribute]) -> bool {
    attrs.iter().any(|a| {
        a.path().is_ident("cfg")
            && matches!(&a.meta, syn::Meta::List(list)
                if list.tokens.clone().into_iter().any(|t| mentions_test(&t)))
    })
}

fn mentions_test(t: &proc_macro2::TokenTree) -> bool {
    match t {
        proc_macro2::TokenTree::Ident(i) => i == "test",
        proc_macro2::TokenTree::Group(g) => g.stream().into_iter().any(|t| mentions_test(&t)),
        _ => false,
    }
}

fn is_test_fn(item: &syn::Item) -> bool {
    matches!(item, syn::Item::Fn(f) if f.attrs.iter().any(|a| a.path().is_ident("test")))
}

/// Why reading leaves `item` out, if it does.
fn drop_reason(item: &syn::Item, function: &str, api: &Api) -> Option<String> {
    if is_cfg_test(attrs_of(item)) {
        return Some("`#[cfg(test)]` code is never part of the model".into());
    }
    if is_test_fn(item) {
        return Some("a `#[test]` function never runs in the model".into());
    }
    match item {
        syn::Item::Mod(m) => {
            let tests = m
                .content
                .as_ref()
                .is_some_and(|(_, items)| items.iter().any(is_test_fn));
            tests.then(|| "a module of `#[test]` functions never runs in the model".into())
        }
        syn::Item::Fn(f) if f.sig.ident == "main" && function != "main" => {
            Some("`main` is example usage; the model's functions are called directly".into())
        }
        syn::Item::Use(u) => provided_import(&u.tree, api).then(|| IN_SCOPE.into()),
        syn::Item::Struct(_)
        | syn::Item::Enum(_)
        | syn::Item::Union(_)
        | syn::Item::Type(_)
        | syn::Item::Trait(_)
        | syn::Item::Const(_)
        | syn::Item::Static(_)
        | syn::Item::Fn(_) => name_of(item)
            .filter(|n| api.defines(n))
            .map(|_| THE_API_DEFINES_IT.into()),
        _ => None,
    }
}

/// Whether a `use` only imports what is in scope already: the API's items, `Rng`, or globs and
/// items of the crate root, the domain or the SDK.
fn provided_import(tree: &syn::UseTree, api: &Api) -> bool {
    if tokens(tree).contains(" as ") {
        // A rename (`use guest_sdk::Rng as R`) gives a name the program may use.
        return false;
    }
    let mut leaves = Vec::new();
    collect_leaves(tree, Vec::new(), &mut leaves);
    !leaves.is_empty()
        && leaves.iter().all(|(path, leaf)| {
            let root = path.first().map(String::as_str).unwrap_or("");
            let provided_leaf = leaf
                .as_deref()
                .is_some_and(|l| l == "Rng" || api.defines(l));
            matches!(root, "domain" | "guest_sdk")
                || provided_leaf
                || (matches!(root, "crate" | "self" | "super")
                    && (leaf.is_none() || path.len() == 1))
        })
}

/// The crate a `use` imports from, when it is neither std, core nor alloc nor this crate, none
/// of its names is `used` and some are `used_by_dropped`.
fn import_of_dropped(
    tree: &syn::UseTree,
    used: &BTreeSet<String>,
    used_by_dropped: &BTreeSet<String>,
) -> Option<String> {
    let mut leaves = Vec::new();
    collect_leaves(tree, Vec::new(), &mut leaves);
    let root = leaves.first()?.0.first()?.clone();
    let foreign = !matches!(
        root.as_str(),
        "std" | "core" | "alloc" | "crate" | "self" | "super"
    );
    let renamed = tokens(tree).contains(" as ");
    let unused = !renamed
        && leaves.iter().all(|(path, leaf)| {
            path.first() == Some(&root) && leaf.as_ref().is_some_and(|l| !used.contains(l))
        });
    let by_dropped = leaves
        .iter()
        .any(|(_, leaf)| leaf.as_ref().is_some_and(|l| used_by_dropped.contains(l)));
    (foreign && unused && by_dropped).then_some(root)
}

fn collect_idents(stream: proc_macro2::TokenStream, out: &mut BTreeSet<String>) {
    for tree in stream {
        match tree {
            proc_macro2::TokenTree::Ident(i) => {
                out.insert(i.to_string());
            }
            proc_macro2::TokenTree::Group(g) => collect_idents(g.stream(), out),
            _ => {}
        }
    }
}

/// The paths of a use tree's leaves, with the leaf's name (`None` for a glob).
fn collect_leaves(
    tree: &syn::UseTree,
    mut path: Vec<String>,
    out: &mut Vec<(Vec<String>, Option<String>)>,
) {
    match tree {
        syn::UseTree::Path(p) => {
            path.push(p.ident.to_string());
            collect_leaves(&p.tree, path, out);
        }
        syn::UseTree::Name(n) => out.push((path, Some(n.ident.to_string()))),
        syn::UseTree::Rename(r) => out.push((path, Some(r.ident.to_string()))),
        syn::UseTree::Glob(_) => out.push((path, None)),
        syn::UseTree::Group(g) => {
            for t in &g.items {
                collect_leaves(t, path.clone(), out);
            }
        }
    }
}

fn methods_of<'a>(imp: &'a syn::ItemImpl, block: &Block, lines: &Lines) -> Vec<Method<'a>> {
    let ty = tokens(&imp.self_ty);
    let mut previous_end = lines.offset(&block.code, imp.brace_token.span.open().end());
    imp.items
        .iter()
        .map(|item| {
            let end = through_comment(&block.code, lines.offset(&block.code, item.span().end()));
            let (ident, what) = match item {
                syn::ImplItem::Fn(f) => (Some(&f.sig.ident), "fn"),
                syn::ImplItem::Const(c) => (Some(&c.ident), "const"),
                syn::ImplItem::Type(t) => (Some(&t.ident), "type"),
                _ => (None, "item"),
            };
            let line = ident.map_or_else(|| item.span().start().line, |i| i.span().start().line);
            let method = Method {
                item,
                range: previous_end..end.max(previous_end),
                line: block.first_line + line.saturating_sub(1),
                key: ident.map(|i| format!("{ty}::{i}")),
                label: match ident {
                    Some(i) => format!("{what} {ty}::{i}"),
                    None => format!("an item of impl {ty}"),
                },
                dropped: None,
            };
            previous_end = end;
            method
        })
        .collect()
}

/// The API type an inherent, non-generic impl is for.
fn api_type_of_inherent(imp: &syn::ItemImpl, api: &Api) -> Option<String> {
    if imp.trait_.is_some() || !imp.generics.params.is_empty() || imp.unsafety.is_some() {
        return None;
    }
    let syn::Type::Path(path) = &*imp.self_ty else {
        return None;
    };
    let ident = path.path.get_ident()?.to_string();
    (path.qself.is_none() && api.is_type(&ident)).then_some(ident)
}

/// The edits that make `impl Ty { ... }` into `impl Name for Ty { ... }` (the header, the items'
/// visibility and `const fn`), and the trait's declaration; `None` for an impl with items a
/// trait cannot declare (associated types, macros).
fn extension(imp: &syn::ItemImpl, piece: &Piece, name: &str, ty: &str) -> Option<(Edits, String)> {
    let code = &piece.block.code;
    let lines = &Lines::new(code);
    let mut edits = Vec::new();
    let header_start = lines.offset(code, imp.impl_token.span.start());
    let brace = lines.offset(code, imp.brace_token.span.open().start());
    edits.push((header_start..brace, format!("impl {name} for {ty} ")));
    let mut declaration = format!("trait {name} {{\n");
    for method in piece.methods.iter().filter(|m| m.dropped.is_none()) {
        match method.item {
            syn::ImplItem::Fn(f)
                if f.sig.abi.is_none() && f.sig.unsafety.is_none() && f.sig.asyncness.is_none() =>
            {
                let fn_start = lines.offset(code, f.sig.fn_token.span.start());
                let vis_start = match &f.vis {
                    syn::Visibility::Inherited => None,
                    vis => Some(lines.offset(code, vis.span().start())),
                };
                let qualifiers = vis_start
                    .or_else(|| f.sig.constness.map(|c| lines.offset(code, c.span.start())));
                if let Some(start) = qualifiers {
                    // `pub`, `pub(crate)` and `const` cannot be said of a trait's items (an
                    // `async`, `unsafe` or `extern` fn is never rewritten: the validator sees it).
                    edits.push((start..fn_start, String::new()));
                }
                declaration.push_str("    ");
                declaration.push_str(&signature_declaration(&f.sig, code, lines));
                declaration.push_str(";\n");
            }
            syn::ImplItem::Const(c) => {
                if !matches!(c.vis, syn::Visibility::Inherited) {
                    let start = lines.offset(code, c.vis.span().start());
                    let const_start = lines.offset(code, c.const_token.span.start());
                    edits.push((start..const_start, String::new()));
                }
                let ty_range = lines.range(code, c.ty.span());
                declaration.push_str(&format!("    const {}: {};\n", c.ident, &code[ty_range]));
            }
            _ => return None,
        }
    }
    declaration.push_str("}\n");
    Some((edits, declaration))
}

/// A method's signature as a trait declares it: from `fn` on, as written, with each parameter
/// pattern that is not a plain name made `_` (patterns are not allowed without a body).
fn signature_declaration(sig: &syn::Signature, code: &str, lines: &Lines) -> String {
    let start = lines.offset(code, sig.fn_token.span.start());
    let end = lines.offset(code, sig.span().end());
    let mut edits = Vec::new();
    for input in &sig.inputs {
        if let syn::FnArg::Typed(typed) = input {
            let replacement = match &*typed.pat {
                syn::Pat::Ident(p) if p.by_ref.is_none() && p.subpat.is_none() => {
                    p.ident.to_string()
                }
                _ => "_".to_string(),
            };
            edits.push((lines.range(code, typed.pat.span()), replacement));
        }
        if let syn::FnArg::Receiver(r) = input {
            if r.mutability.is_some() && r.reference.is_none() {
                // `mut self` binds a pattern: the declaration says `self`.
                edits.push((lines.range(code, r.span()), "self".to_string()));
            }
        }
    }
    let text = edited(code, start..end.max(start), edits);
    text.split_whitespace().collect::<Vec<_>>().join(" ")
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

    fn api() -> Api {
        Api::of(TIGER_API)
    }

    fn read_obs(reply: &str) -> Reading {
        read(reply, ModelKind::Observation, &api())
    }

    fn source(reading: &Reading) -> &str {
        &reading.proposal.as_ref().expect("a proposal").source
    }

    fn said(reading: &Reading) -> Vec<String> {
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
    fn blocks_combine_by_name_and_the_later_definition_wins() {
        let reply = "Helpers first.\n\n```rust\nconst P: f64 = 0.8;\n\n// Flips a coin.\nfn flip(rng: &mut Rng) -> bool {\n    rng.bernoulli(P)\n}\n```\n\nThen the model:\n\n```rust\nfn observation_func(s: &State, a: Action, rng: &mut Rng) -> Observation {\n    if flip(rng) { Observation::HearLeft } else { Observation::HearRight }\n}\n```\n\nOops, the accuracy is 0.85:\n\n~~~rs\nconst P: f64 = 0.85;\n~~~\n";
        let r = read_obs(reply);
        let s = source(&r);
        assert!(s.contains("// Flips a coin.\nfn flip"), "{s}");
        assert!(s.contains("const P: f64 = 0.85;"), "{s}");
        assert!(!s.contains("0.8;"), "{s}");
        assert!(s.find("fn flip").unwrap() < s.find("fn observation_func").unwrap());
        assert_eq!(
            said(&r),
            ["dropped `const P` (line 4): defined again at line 23; the later definition is kept"]
        );
        assert!(r
            .proposal
            .unwrap()
            .explanation
            .contains("Oops, the accuracy"));
    }

    #[test]
    fn restated_api_items_tests_and_main_are_dropped_with_their_lines() {
        let reply = "```rust\n#[derive(Clone, Copy)]\npub struct State {\n    pub tiger_location: u8,\n}\nenum Action { OpenLeft, OpenRight, Listen }\nconst ACCURACY: f64 = 0.85;\nfn empty_state() -> State { State { tiger_location: 0 } }\n\nfn observation_func(s: &State, a: Action, rng: &mut Rng) -> Observation {\n    Observation::None\n}\n\nfn main() {\n    let mut rng = Rng::new(1);\n}\n\n#[test]\nfn listens() {}\n\n#[cfg(test)]\nmod tests {\n    use super::*;\n    #[test]\n    fn t() { assert!(true); }\n}\n```\n";
        let r = read_obs(reply);
        assert_eq!(
            source(&r),
            "fn observation_func(s: &State, a: Action, rng: &mut Rng) -> Observation {\n    Observation::None\n}\n"
        );
        assert_eq!(
            said(&r),
            [
                "dropped `struct State` (line 3): the API defines it",
                "dropped `enum Action` (line 6): the API defines it",
                "dropped `const ACCURACY` (line 7): the API defines it",
                "dropped `fn empty_state` (line 8): the API defines it",
                "dropped `fn main` (line 14): `main` is example usage; the model's functions are called directly",
                "dropped `fn listens` (line 19): a `#[test]` function never runs in the model",
                "dropped `mod tests` (line 22): `#[cfg(test)]` code is never part of the model",
            ]
        );
    }

    #[test]
    fn imports_of_what_is_in_scope_are_dropped_and_others_kept() {
        let reply = "```rust\nuse super::{State, Action};\nuse crate::*;\nuse rand::Rng;\nuse domain::Observation;\nuse std::collections::HashMap;\nuse rand::distributions::Uniform;\nuse guest_sdk::Rng as R;\nfn observation_func(s: &State, a: Action, rng: &mut Rng) -> Observation { Observation::None }\n```";
        let r = read_obs(reply);
        let s = source(&r);
        assert!(s.starts_with("use std::collections::HashMap;\nuse rand::distributions::Uniform;\nuse guest_sdk::Rng as R;\nfn observation_func"), "{s}");
        assert_eq!(r.changes.len(), 4, "{:?}", said(&r));
    }

    #[test]
    fn text_that_is_not_ascii_keeps_items_whole() {
        let reply = "Voilà: « le tigre » — 85 %.\n\n```rust\n// The 3×3 view, µ-precise: é\nconst NAME: &str = \"écoute → gauche\";\npub struct State { pub tiger_location: u8 } // ← the API's\nfn observation_func(s: &State, a: Action, rng: &mut Rng) -> Observation {\n    let _ = \"ü\"; Observation::None\n}\n```";
        let r = read_obs(reply);
        assert_eq!(
            source(&r),
            "// The 3×3 view, µ-precise: é\nconst NAME: &str = \"écoute → gauche\";\nfn observation_func(s: &State, a: Action, rng: &mut Rng) -> Observation {\n    let _ = \"ü\"; Observation::None\n}\n"
        );
        assert_eq!(
            said(&r),
            ["dropped `struct State` (line 6): the API defines it"]
        );
    }

    #[test]
    fn an_import_only_dropped_items_use_goes_with_them() {
        let reply = "```rust\nuse serde::{Deserialize, Serialize};\nuse itertools::Itertools;\n#[derive(Serialize, Deserialize)]\npub struct State { pub tiger_location: u8 }\nfn observation_func(s: &State, a: Action, rng: &mut Rng) -> Observation { Observation::None }\n```";
        let r = read_obs(reply);
        // `itertools` stays, for rustc to say that it is not there.
        assert!(
            source(&r).starts_with("use itertools::Itertools;\nfn observation_func"),
            "{}",
            source(&r)
        );
        assert_eq!(
            said(&r),
            [
                "dropped `use serde::{Deserialize, Serialize}` (line 2): the crate `serde` cannot be linked here, and only dropped items use it",
                "dropped `struct State` (line 5): the API defines it",
            ]
        );
    }

    #[test]
    fn an_inherent_impl_on_an_api_type_becomes_a_local_trait() {
        let reply = "```rust\nimpl State {\n    /// Whether the tiger is left.\n    pub fn is_left(&self) -> bool { self.tiger_location == 0 }\n    pub const LEFT: u8 = 0;\n    fn pick(&self, (a, b): (Observation, Observation), mut n: u8) -> Observation { if self.is_left() { a } else { b } }\n    pub(crate) const fn side(self) -> u8 { self.tiger_location }\n}\n\nfn observation_func(s: &State, a: Action, rng: &mut Rng) -> Observation {\n    s.pick((Observation::HearLeft, Observation::HearRight), State::LEFT)\n}\n```";
        let r = read_obs(reply);
        let s = source(&r);
        assert!(s.starts_with("impl StateExt for State {\n    /// Whether the tiger is left.\n    fn is_left(&self)"), "{s}");
        assert!(s.contains("\n    const LEFT: u8 = 0;"), "{s}");
        assert!(s.contains("\n    fn side(self) -> u8"), "{s}");
        assert!(s.ends_with(
            "trait StateExt {\n    fn is_left(&self) -> bool;\n    const LEFT: u8;\n    fn pick(&self, _: (Observation, Observation), n: u8) -> Observation;\n    fn side(self) -> u8;\n}\n"
        ), "{s}");
        // The reply's lines keep their numbers: the function is still on line 9.
        assert_eq!(
            s.lines().position(|l| l.starts_with("fn observation_func")),
            Some(8)
        );
        assert_eq!(r.changes.len(), 1);
        assert!(said(&r)[0].starts_with("rewrote `impl State` (line 2): `State` is the API's"));
        // A generic impl, or one on a local type, is left as written.
        let local = "```rust\nstruct Grid;\nimpl Grid { fn f(&self) {} }\nfn observation_func(s: &State, a: Action, rng: &mut Rng) -> Observation { Observation::None }\n```";
        assert!(read_obs(local).changes.is_empty());
    }

    #[test]
    fn methods_are_combined_by_name_too() {
        let reply = "```rust\nimpl State {\n    fn a(&self) -> u8 { 1 }\n    fn b(&self) -> u8 { 2 }\n}\n```\n\n```rust\nimpl State {\n    fn b(&self) -> u8 { 3 }\n}\nfn observation_func(s: &State, a: Action, rng: &mut Rng) -> Observation { Observation::None }\n```";
        let r = read_obs(reply);
        let s = source(&r);
        assert!(
            s.contains("fn a(&self) -> u8 { 1 }") && s.contains("{ 3 }"),
            "{s}"
        );
        assert!(!s.contains("{ 2 }"), "{s}");
        assert!(
            s.contains("trait StateExt {") && s.contains("trait StateExt2 {"),
            "{s}"
        );
        assert!(
            said(&r)[0].starts_with("dropped `fn State::b` (line 4): defined again at line 10"),
            "{:?}",
            said(&r)
        );
    }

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
