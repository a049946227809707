//! The items of a reply's blocks as reading handles them: each cut from its block's text (from the
//! end of the item before it, so its comments come along), named for "the later definition
//! wins" and for the changes (`struct State`, `impl State`, `fn State::f`), and its text edited
//! by byte ranges, never re-printed.

use std::ops::Range;

use proc_macro2::LineColumn;
use syn::spanned::Spanned;

use super::fences::Block;

/// Byte offsets of a block's spans.
pub(super) struct Lines {
    starts: Vec<usize>,
}

impl Lines {
    pub(super) fn new(code: &str) -> Lines {
        let mut starts = vec![0];
        starts.extend(code.match_indices('\n').map(|(i, _)| i + 1));
        Lines { starts }
    }

    /// The byte offset of `at` (proc-macro2 counts columns in characters).
    pub(super) fn offset(&self, code: &str, at: LineColumn) -> usize {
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

    pub(super) fn range(&self, code: &str, span: proc_macro2::Span) -> Range<usize> {
        self.offset(code, span.start())..self.offset(code, span.end())
    }
}

/// An item of a block, and what becomes of it.
pub(super) struct Piece<'a> {
    pub(super) block: &'a Block,
    /// Which kept block it is in.
    pub(super) block_index: usize,
    /// Its text in the block: from the end of the item before it (so its comments come along)
    /// to its own end (the last piece of a block runs to the block's end).
    pub(super) range: Range<usize>,
    pub(super) item: &'a syn::Item,
    /// The reply's line of its name.
    pub(super) line: usize,
    /// What names it for "the later definition wins".
    pub(super) key: Option<String>,
    pub(super) label: String,
    pub(super) dropped: Option<String>,
    /// An inherent impl's items, by the same rule.
    pub(super) methods: Vec<Method<'a>>,
}

/// An item of an inherent impl.
pub(super) struct Method<'a> {
    pub(super) item: &'a syn::ImplItem,
    pub(super) range: Range<usize>,
    pub(super) line: usize,
    pub(super) key: Option<String>,
    pub(super) label: String,
    pub(super) dropped: Option<String>,
}

/// `end`, moved past the rest of its line when that is only a comment (which goes with the
/// item before it).
pub(super) fn through_comment(code: &str, end: usize) -> usize {
    let line = code[end..].split('\n').next().unwrap_or("");
    let rest = line.trim();
    if rest.is_empty() || rest.starts_with("//") {
        end + line.len()
    } else {
        end
    }
}

/// Replacements of byte ranges of a block's code.
pub(super) type Edits = Vec<(Range<usize>, String)>;

/// The text of `range` of `code` with `edits` (ranges of `code`, inside `range`, disjoint)
/// applied.
pub(super) fn edited(code: &str, range: Range<usize>, mut edits: Edits) -> String {
    edits.sort_by_key(|(r, _)| std::cmp::Reverse(r.start));
    let mut text = code[range.clone()].to_string();
    for (r, replacement) in edits {
        if r.start >= range.start && r.end <= range.end && r.start <= r.end {
            text.replace_range(r.start - range.start..r.end - range.start, &replacement);
        }
    }
    text
}

/// The span to quote an item's line by: its name where it has one.
pub(super) fn name_span(item: &syn::Item) -> proc_macro2::Span {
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

pub(super) fn name_of(item: &syn::Item) -> Option<String> {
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

pub(super) fn tokens(t: &impl quote::ToTokens) -> String {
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

pub(super) fn key_of(item: &syn::Item) -> Option<String> {
    match item {
        syn::Item::Use(u) => Some(format!("use {}", tokens(&u.tree))),
        syn::Item::Impl(i) => i
            .trait_
            .as_ref()
            .map(|(_, path, _)| format!("impl {} for {}", tokens(path), tokens(&i.self_ty))),
        _ => name_of(item),
    }
}

pub(super) fn label_of(item: &syn::Item) -> String {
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

pub(super) fn methods_of<'a>(
    imp: &'a syn::ItemImpl,
    block: &Block,
    lines: &Lines,
) -> Vec<Method<'a>> {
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
