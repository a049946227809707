//! The impl rewrite: an inherent, non-generic `impl T` on an API type (E0116 here: `T` lives in
//! the prebuilt domain library) becomes `impl TExt for T` in place, its items' visibility and
//! `const` removed, with `trait TExt` declared after the candidate's last line, so that method
//! calls, `T::f()` paths and associated constants resolve through the trait and rustc's line
//! numbers stay the reply's.

use std::collections::BTreeSet;

use syn::spanned::Spanned;

use super::items::{edited, Edits, Lines, Piece};
use super::Api;

/// `wanted`, or `wanted2`, `wanted3`, ... if it is taken.
pub(super) fn free_name(wanted: &str, taken: &BTreeSet<String>) -> String {
    let mut name = wanted.to_string();
    let mut n = 2;
    while taken.contains(&name) {
        name = format!("{wanted}{n}");
        n += 1;
    }
    name
}

/// The API type an inherent, non-generic impl is for.
pub(super) fn api_type_of_inherent(imp: &syn::ItemImpl, api: &Api) -> Option<String> {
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
pub(super) fn extension(
    imp: &syn::ItemImpl,
    piece: &Piece,
    name: &str,
    ty: &str,
) -> Option<(Edits, String)> {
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
    use super::super::tests::{read_obs, said, source};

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
}
