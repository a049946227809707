//! The visitor: `Checker` walks the syntax tree and refuses what is outside the allow-lists
//! (`unsafe`, `extern`, file modules, `static mut`, `async`, reserved names, syntax `syn` keeps
//! as raw tokens), handing attributes and macros to `attributes` and `macros`.

use std::fmt;

use proc_macro2::{Span, TokenStream};
use syn::ext::IdentExt;
use syn::visit::{self, Visit};
use syn::{Attribute, Expr, Pat, Path};

use super::allow::{ALLOWED_ATTRIBUTES, ALLOWED_DERIVES, ALLOWED_MACROS, RESERVED_PREFIXES};
use super::{line_of, Rejection};

/// `a::b::c` form of a path (without generic arguments).
pub(super) fn path_to_string(path: &Path) -> String {
    let segments: Vec<String> = path
        .segments
        .iter()
        .map(|s| s.ident.unraw().to_string())
        .collect();
    let joined = segments.join("::");
    if path.leading_colon.is_some() {
        format!("::{joined}")
    } else {
        joined
    }
}

/// The name of a single-identifier path, or `None` for anything longer.
pub(super) fn single_ident(path: &Path) -> Option<String> {
    if path.leading_colon.is_none() && path.segments.len() == 1 {
        path.segments
            .first()
            .filter(|s| s.arguments.is_none())
            .map(|s| s.ident.unraw().to_string())
    } else {
        None
    }
}

/// Walks the syntax tree and collects rejections.
#[derive(Default)]
pub(super) struct Checker {
    pub(super) rejections: Vec<Rejection>,
    /// Checking a domain's `api.rs`: serde's derives and a few `#[serde(...)]` forms are allowed.
    pub(super) domain_api: bool,
}

impl Checker {
    /// Records a rejection at `span`; `what` completes "line N: ...".
    pub(super) fn reject(
        &mut self,
        span: Span,
        construct: impl Into<String>,
        what: impl fmt::Display,
    ) {
        let line = line_of(span);
        self.rejections.push(Rejection {
            line: Some(line),
            construct: construct.into(),
            message: format!("line {line}: {what}"),
        });
    }

    /// Rejects `unsafe` in the given role (block, fn, impl, ...).
    pub(super) fn reject_unsafe(&mut self, span: Span, role: &str) {
        self.reject(span, "unsafe", format!("`unsafe` {role} is not allowed"));
    }

    /// Rejects item names that could collide with the generated glue.
    fn check_name(&mut self, ident: &syn::Ident) {
        let name = ident.unraw().to_string();
        if RESERVED_PREFIXES.iter().any(|p| name.starts_with(p)) {
            self.reject(
                ident.span(),
                "reserved name",
                format!(
                    "the name `{name}` is reserved for generated code (names may not start with `pc_` or `__`)"
                ),
            );
        }
    }
}

impl<'ast> Visit<'ast> for Checker {
    fn visit_attribute(&mut self, attr: &'ast Attribute) {
        self.check_attribute(attr);
    }

    fn visit_macro(&mut self, mac: &'ast syn::Macro) {
        self.check_macro(mac);
    }

    fn visit_item(&mut self, item: &'ast syn::Item) {
        if let Some(ident) = item_ident(item) {
            self.check_name(ident);
        }
        if let syn::Item::Verbatim(tokens) = item {
            self.reject_unsupported(tokens, "item");
        }
        visit::visit_item(self, item);
    }

    fn visit_item_mod(&mut self, item: &'ast syn::ItemMod) {
        if item.unsafety.is_some() {
            self.reject_unsafe(item.ident.span(), "module");
        }
        if item.content.is_none() {
            self.reject(
                item.mod_token.span,
                "file module",
                format!(
                    "the file module `mod {};` is not allowed; write it inline as `mod {} {{ ... }}`",
                    item.ident, item.ident
                ),
            );
        }
        visit::visit_item_mod(self, item);
    }

    fn visit_item_foreign_mod(&mut self, item: &'ast syn::ItemForeignMod) {
        self.reject(
            item.abi.extern_token.span,
            "extern block",
            "`extern` blocks are not allowed",
        );
        if let Some(token) = &item.unsafety {
            self.reject_unsafe(token.span, "extern block");
        }
        visit::visit_item_foreign_mod(self, item);
    }

    fn visit_item_extern_crate(&mut self, item: &'ast syn::ItemExternCrate) {
        self.reject(
            item.extern_token.span,
            "extern crate",
            format!("`extern crate {}` is not allowed", item.ident),
        );
        visit::visit_item_extern_crate(self, item);
    }

    fn visit_item_static(&mut self, item: &'ast syn::ItemStatic) {
        if let syn::StaticMutability::Mut(token) = &item.mutability {
            self.reject(
                token.span,
                "static mut",
                format!("`static mut {}` is not allowed", item.ident),
            );
        }
        visit::visit_item_static(self, item);
    }

    fn visit_item_impl(&mut self, item: &'ast syn::ItemImpl) {
        if let Some(token) = &item.unsafety {
            self.reject_unsafe(token.span, "impl");
        }
        visit::visit_item_impl(self, item);
    }

    fn visit_item_trait(&mut self, item: &'ast syn::ItemTrait) {
        if let Some(token) = &item.unsafety {
            self.reject_unsafe(token.span, "trait");
        }
        visit::visit_item_trait(self, item);
    }

    fn visit_signature(&mut self, sig: &'ast syn::Signature) {
        if let Some(token) = &sig.unsafety {
            self.reject_unsafe(token.span, "fn");
        }
        if let Some(abi) = &sig.abi {
            self.reject(
                abi.extern_token.span,
                "extern fn",
                format!(
                    "the function `{}` has an explicit ABI (`extern fn`), which is not allowed",
                    sig.ident
                ),
            );
        }
        if let Some(token) = &sig.asyncness {
            self.reject(
                token.span,
                "async fn",
                format!(
                    "`async fn {}` is not allowed (there is no executor)",
                    sig.ident
                ),
            );
        }
        if let Some(variadic) = &sig.variadic {
            self.reject(
                variadic.dots.spans[0],
                "variadic",
                "variadic functions are not allowed",
            );
        }
        visit::visit_signature(self, sig);
    }

    fn visit_type_bare_fn(&mut self, ty: &'ast syn::TypeBareFn) {
        if let Some(token) = &ty.unsafety {
            self.reject_unsafe(token.span, "fn pointer type");
        }
        visit::visit_type_bare_fn(self, ty);
    }

    fn visit_expr_unsafe(&mut self, expr: &'ast syn::ExprUnsafe) {
        self.reject_unsafe(expr.unsafe_token.span, "block");
        visit::visit_expr_unsafe(self, expr);
    }

    fn visit_expr_async(&mut self, expr: &'ast syn::ExprAsync) {
        self.reject(
            expr.async_token.span,
            "async block",
            "`async` blocks are not allowed (there is no executor)",
        );
        visit::visit_expr_async(self, expr);
    }

    fn visit_expr_await(&mut self, expr: &'ast syn::ExprAwait) {
        self.reject(
            expr.await_token.span,
            "await",
            "`.await` is not allowed (there is no executor)",
        );
        visit::visit_expr_await(self, expr);
    }

    fn visit_expr_closure(&mut self, expr: &'ast syn::ExprClosure) {
        if let Some(token) = &expr.asyncness {
            self.reject(
                token.span,
                "async closure",
                "`async` closures are not allowed (there is no executor)",
            );
        }
        visit::visit_expr_closure(self, expr);
    }

    fn visit_expr(&mut self, expr: &'ast Expr) {
        if let Expr::Verbatim(tokens) = expr {
            self.reject_unsupported(tokens, "expression");
        }
        visit::visit_expr(self, expr);
    }

    fn visit_type(&mut self, ty: &'ast syn::Type) {
        if let syn::Type::Verbatim(tokens) = ty {
            self.reject_unsupported(tokens, "type");
        }
        visit::visit_type(self, ty);
    }

    fn visit_pat(&mut self, pat: &'ast Pat) {
        if let Pat::Verbatim(tokens) = pat {
            self.reject_unsupported(tokens, "pattern");
        }
        visit::visit_pat(self, pat);
    }

    fn visit_impl_item(&mut self, item: &'ast syn::ImplItem) {
        if let syn::ImplItem::Verbatim(tokens) = item {
            self.reject_unsupported(tokens, "impl item");
        }
        visit::visit_impl_item(self, item);
    }

    fn visit_trait_item(&mut self, item: &'ast syn::TraitItem) {
        if let syn::TraitItem::Verbatim(tokens) = item {
            self.reject_unsupported(tokens, "trait item");
        }
        visit::visit_trait_item(self, item);
    }

    fn visit_use_rename(&mut self, rename: &'ast syn::UseRename) {
        self.check_name(&rename.rename);
        let new_name = rename.rename.unraw().to_string();
        let shadows = ALLOWED_MACROS
            .iter()
            .chain(ALLOWED_DERIVES)
            .chain(ALLOWED_ATTRIBUTES)
            .any(|n| *n == new_name);
        if shadows {
            self.reject(
                rename.rename.span(),
                "use rename",
                format!("renaming an import to `{new_name}` (an allowed macro, derive or attribute name) is not allowed"),
            );
        }
        visit::visit_use_rename(self, rename);
    }
}

impl Checker {
    /// Rejects syntax `syn` accepts but does not model (kept as raw tokens).
    fn reject_unsupported(&mut self, tokens: &TokenStream, kind: &str) {
        let span = tokens
            .clone()
            .into_iter()
            .next()
            .map_or_else(Span::call_site, |t| t.span());
        self.reject(
            span,
            "unsupported syntax",
            format!("this {kind} uses syntax that is not supported"),
        );
        self.scan_tokens(tokens.clone());
    }
}

/// The name an item introduces, if any.
fn item_ident(item: &syn::Item) -> Option<&syn::Ident> {
    match item {
        syn::Item::Const(i) => Some(&i.ident),
        syn::Item::Enum(i) => Some(&i.ident),
        syn::Item::ExternCrate(i) => i.rename.as_ref().map_or(Some(&i.ident), |(_, r)| Some(r)),
        syn::Item::Fn(i) => Some(&i.sig.ident),
        syn::Item::Macro(i) => i.ident.as_ref(),
        syn::Item::Mod(i) => Some(&i.ident),
        syn::Item::Static(i) => Some(&i.ident),
        syn::Item::Struct(i) => Some(&i.ident),
        syn::Item::Trait(i) => Some(&i.ident),
        syn::Item::TraitAlias(i) => Some(&i.ident),
        syn::Item::Type(i) => Some(&i.ident),
        syn::Item::Union(i) => Some(&i.ident),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::assert_rejected;

    #[test]
    fn modules_and_paths_rejected() {
        assert_rejected("#[path = \"/etc/passwd\"]\nmod x;", "attribute path", 2);
        assert_rejected("#[path = \"/etc/passwd\"]\nmod x;", "file module", 3);
        assert_rejected("mod x;", "file module", 2);
        assert_rejected("mod outer {\n    mod x;\n}", "file module", 3);
    }
    #[test]
    fn unsafe_rejected() {
        assert_rejected("fn f() {\n    unsafe { }\n}", "unsafe", 3);
        assert_rejected("unsafe fn f() {}", "unsafe", 2);
        assert_rejected("struct S;\nunsafe impl Send for S {}", "unsafe", 3);
        assert_rejected("unsafe trait T {}", "unsafe", 2);
        assert_rejected("fn f() { let v = vec![unsafe { 1 }]; }", "unsafe", 2);
        assert_rejected(
            "fn f() { todo!(\"{}\", unsafe { 1 } as u8 +) }",
            "unsafe",
            2,
        );
    }
    #[test]
    fn abi_takeover_rejected() {
        let body = "#[no_mangle]\npub extern \"C\" fn f() {}";
        assert_rejected(body, "attribute no_mangle", 2);
        assert_rejected(body, "extern fn", 3);
        assert_rejected(
            "#[export_name = \"x\"]\nfn f() {}",
            "attribute export_name",
            2,
        );
        let body = "#[link(name = \"c\")]\nextern \"C\" {}";
        assert_rejected(body, "attribute link", 2);
        assert_rejected(body, "extern block", 3);
        assert_rejected("extern crate std;", "extern crate", 2);
        assert_rejected("unsafe extern \"C\" { fn f(); }", "extern block", 2);
    }
    #[test]
    fn static_mut_async_rejected() {
        assert_rejected("static mut X: i32 = 0;", "static mut", 2);
        assert_rejected("async fn f() {}", "async fn", 2);
        assert_rejected("fn f() { let _ = async { 1 }; }", "async block", 2);
        assert_rejected("fn f(x: u8) {\n    x.await;\n}", "await", 3);
    }
    #[test]
    fn reserved_names_rejected() {
        assert_rejected("fn pc_run() {}", "reserved name", 2);
        assert_rejected("static __X: u8 = 0;", "reserved name", 2);
        assert_rejected("use std::vec::Vec as pc_vec;", "reserved name", 2);
        assert_rejected("use core::include_str as vec;", "use rename", 2);
    }
}
