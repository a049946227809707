//! The drop rules: what a person reading a reply skips. Items that restate the domain's API,
//! imports of what is in scope (the API, `Rng`, the crate root) and of unlinkable crates that only
//! dropped items use, `#[cfg(test)]` items, `#[test]` functions and their modules, and `fn main`.

use std::collections::BTreeSet;

use super::items::{name_of, tokens, Piece};
use super::Api;

/// What reading may drop, and why.
const THE_API_DEFINES_IT: &str = "the API defines it";
const IN_SCOPE: &str = "the API's items and `Rng` are already in scope";

/// Drops an import from a crate the program cannot link (all but std, core and alloc) that only
/// dropped items use: it came with them (`use serde::...` for restated types' derives).
pub(super) fn drop_imports_of_dropped(pieces: &mut [Piece]) {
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
pub(super) fn drop_reason(item: &syn::Item, function: &str, api: &Api) -> Option<String> {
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

#[cfg(test)]
mod tests {
    use super::super::tests::{read_obs, said, source};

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
}
