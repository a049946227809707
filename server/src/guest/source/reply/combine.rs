//! Combining items: every item of the kept blocks as a piece, the later definition of a name
//! winning (inherent impls' items by type and name), and the kept pieces put together again in
//! order, each drop and rewrite recorded as a change. What is dropped is decided in `drops`; how
//! an impl is rewritten, in `rewrite`.

use std::collections::{BTreeSet, HashMap};

use guest_sdk::ModelKind;
use syn::spanned::Spanned;

use super::drops::{drop_imports_of_dropped, drop_reason};
use super::fences::Block;
use super::items::{
    edited, key_of, label_of, methods_of, name_of, name_span, through_comment, Edits, Lines, Piece,
};
use super::rewrite::{api_type_of_inherent, extension, free_name};
use super::{Api, Change, ChangeAction};

/// The kept blocks' items as one program; what reading changed goes to `changes`.
pub(super) fn combine(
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

fn later_wins(key: &str, line: usize) -> String {
    if key.starts_with("use ") {
        format!("imported again at line {line}")
    } else {
        format!("defined again at line {line}; the later definition is kept")
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{read_obs, said, source};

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
}
