//! Attributes: only outer ones (a domain's `api.rs` may open with `//!` docs), with names and
//! arguments from the allow-lists (`derive`, `allow`, `inline`, `doc`, `must_use`, `repr`, and
//! `serde` in a domain's `api.rs`); the arguments are scanned for hidden macros as well.

use proc_macro2::Span;
use syn::punctuated::Punctuated;
use syn::visit::Visit;
use syn::{AttrStyle, Attribute, Expr, Lit, Meta, Path, Token};

use super::allow::{
    ALLOWED_ATTRIBUTES, ALLOWED_DERIVES, ALLOWED_REPRS, DOMAIN_API_DERIVES, DOMAIN_API_SERDE_KEYS,
    FORBIDDEN_ALLOWS,
};
use super::visitor::{path_to_string, single_ident, Checker};

impl Checker {
    /// Checks one attribute: style, name and arguments.
    pub(super) fn check_attribute(&mut self, attr: &Attribute) {
        // A domain API may open with `//!` docs (inner doc comments); nothing else inner.
        let inner_doc = self.domain_api && path_to_string(attr.meta.path()) == "doc";
        if let (AttrStyle::Inner(_), false) = (attr.style, inner_doc) {
            self.reject(
                attr.pound_token.span,
                "inner attribute",
                "inner attributes (`#![...]` and `//!` comments) are not allowed; use outer `#[...]` or `///`",
            );
        }
        self.check_meta(&attr.meta);
    }

    /// Checks an attribute's content against the allow-list.
    pub(super) fn check_meta(&mut self, meta: &Meta) {
        let span = meta
            .path()
            .segments
            .first()
            .map_or_else(Span::call_site, |s| s.ident.span());
        let name = path_to_string(meta.path());
        let verdict = match name.as_str() {
            "derive" => check_derive(meta, self.domain_api),
            "serde" if self.domain_api => check_serde(meta),
            "allow" => check_allow(meta),
            "inline" => check_inline(meta),
            "doc" => check_string_value(meta, "doc", false),
            "must_use" => check_string_value(meta, "must_use", true),
            "repr" => check_repr(meta),
            _ => Err(format!(
                "the attribute `#[{name}]` is not allowed (allowed: {})",
                ALLOWED_ATTRIBUTES.join(", ")
            )),
        };
        if let Err(reason) = verdict {
            self.reject(span, format!("attribute {name}"), reason);
        }
        // Defence in depth: look inside the arguments as well.
        match meta {
            Meta::Path(_) => {}
            Meta::List(list) => self.scan_tokens(list.tokens.clone()),
            Meta::NameValue(nv) => self.visit_expr(&nv.value),
        }
    }
}

/// `serde(...)` with keys from [`DOMAIN_API_SERDE_KEYS`] only (domain APIs).
fn check_serde(meta: &Meta) -> Result<(), String> {
    let Meta::List(list) = meta else {
        return Err("`#[serde]` needs a list".to_string());
    };
    let items = list
        .parse_args_with(Punctuated::<Meta, Token![,]>::parse_terminated)
        .map_err(|e| format!("the serde attribute could not be parsed: {e}"))?;
    for item in &items {
        let key = path_to_string(item.path());
        if !DOMAIN_API_SERDE_KEYS.contains(&key.as_str()) {
            return Err(format!(
                "`#[serde({key} ...)]` is not allowed (allowed: {})",
                DOMAIN_API_SERDE_KEYS.join(", ")
            ));
        }
        match item {
            Meta::Path(_) => {}
            Meta::NameValue(nv) if is_string_literal(&nv.value) => {}
            _ => return Err(format!("`#[serde({key} = ...)]` takes a string literal")),
        }
    }
    Ok(())
}

fn is_string_literal(expr: &Expr) -> bool {
    matches!(
        expr,
        Expr::Lit(syn::ExprLit {
            lit: Lit::Str(_),
            ..
        })
    )
}

/// `derive(...)` with derives from [`ALLOWED_DERIVES`] only (and serde's in a domain API).
fn check_derive(meta: &Meta, domain_api: bool) -> Result<(), String> {
    let Meta::List(list) = meta else {
        return Err("`#[derive]` needs a list of derives".to_string());
    };
    let paths = list
        .parse_args_with(Punctuated::<Path, Token![,]>::parse_terminated)
        .map_err(|e| format!("the derive list could not be parsed: {e}"))?;
    for path in &paths {
        let allowed = single_ident(path).is_some_and(|n| {
            ALLOWED_DERIVES.contains(&n.as_str())
                || (domain_api && DOMAIN_API_DERIVES.contains(&n.as_str()))
        });
        if !allowed {
            return Err(format!(
                "the derive `{}` is not allowed (allowed: {})",
                path_to_string(path),
                ALLOWED_DERIVES.join(", ")
            ));
        }
    }
    Ok(())
}

/// `allow(...)` with plain lint names, excluding [`FORBIDDEN_ALLOWS`].
fn check_allow(meta: &Meta) -> Result<(), String> {
    let Meta::List(list) = meta else {
        return Err("`#[allow]` needs a list of lint names".to_string());
    };
    let paths = list
        .parse_args_with(Punctuated::<Path, Token![,]>::parse_terminated)
        .map_err(|e| format!("`#[allow(...)]` may only list lint names: {e}"))?;
    for path in &paths {
        let lint = path.segments.last().map(|s| s.ident.to_string());
        if lint.is_some_and(|l| FORBIDDEN_ALLOWS.contains(&l.as_str())) {
            return Err(format!(
                "the lint `{}` may not be allowed",
                path_to_string(path)
            ));
        }
        if path.segments.iter().any(|s| !s.arguments.is_none()) {
            return Err("`#[allow(...)]` may only list lint names".to_string());
        }
    }
    Ok(())
}

/// `inline`, `inline(always)` or `inline(never)`.
fn check_inline(meta: &Meta) -> Result<(), String> {
    match meta {
        Meta::Path(_) => Ok(()),
        Meta::List(list) => {
            let hint: syn::Ident = list
                .parse_args()
                .map_err(|_| "`#[inline(...)]` takes `always` or `never`".to_string())?;
            if hint == "always" || hint == "never" {
                Ok(())
            } else {
                Err(format!("`#[inline({hint})]` is not allowed"))
            }
        }
        Meta::NameValue(_) => Err("`#[inline = ...]` is not allowed".to_string()),
    }
}

/// `name = "string literal"` (and, if `bare_ok`, plain `name`).
fn check_string_value(meta: &Meta, name: &str, bare_ok: bool) -> Result<(), String> {
    match meta {
        Meta::Path(_) if bare_ok => Ok(()),
        Meta::NameValue(nv) => match &nv.value {
            Expr::Lit(lit) if matches!(lit.lit, Lit::Str(_)) => Ok(()),
            _ => Err(format!(
                "the value of `#[{name} = ...]` must be a string literal"
            )),
        },
        _ => Err(format!(
            "`#[{name}]` must have the form `#[{name} = \"...\"]`"
        )),
    }
}

/// `repr(...)` with hints from [`ALLOWED_REPRS`].
fn check_repr(meta: &Meta) -> Result<(), String> {
    let Meta::List(list) = meta else {
        return Err("`#[repr]` needs a list of hints".to_string());
    };
    let hints = list
        .parse_args_with(Punctuated::<Meta, Token![,]>::parse_terminated)
        .map_err(|e| format!("the repr hints could not be parsed: {e}"))?;
    for hint in &hints {
        let name = single_ident(hint.path()).unwrap_or_default();
        if !ALLOWED_REPRS.contains(&name.as_str()) {
            return Err(format!(
                "the repr hint `{}` is not allowed",
                path_to_string(hint.path())
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::tests::{assert_rejected, required, PRELUDE};
    use super::super::{validate, validate_domain_api, Limits};

    #[test]
    fn doc_attribute_must_be_literal() {
        assert_rejected(
            "#[doc = include_str!(\"x\")]\nfn f() {}",
            "attribute doc",
            2,
        );
        assert_rejected(
            "#[doc = include_str!(\"x\")]\nfn f() {}",
            "macro include_str!",
            2,
        );
    }
    #[test]
    fn inner_attributes_rejected() {
        let rejections = validate(
            &format!("#![allow(unused)]\n{PRELUDE}"),
            &required(),
            &Limits::default(),
        )
        .expect_err("inner attribute");
        assert_eq!(rejections[0].construct, "inner attribute");
        assert_eq!(rejections[0].line, Some(1));
        let rejections = validate(
            &format!("//! doc\n{PRELUDE}"),
            &required(),
            &Limits::default(),
        )
        .expect_err("inner doc comment");
        assert_eq!(rejections[0].construct, "inner attribute");
        assert_eq!(rejections[0].line, Some(1));
        assert_rejected("fn f() {\n    #![allow(unused)]\n}", "inner attribute", 3);
        assert_rejected("mod m {\n    //! inner doc\n}", "inner attribute", 3);
    }
    #[test]
    fn other_attributes_rejected() {
        assert_rejected("#[cfg(test)]\nfn f() {}", "attribute cfg", 2);
        assert_rejected(
            "#[cfg_attr(all(), path = \"x\")]\nmod m {}",
            "attribute cfg_attr",
            2,
        );
        assert_rejected("#[test]\nfn f() {}", "attribute test", 2);
        assert_rejected("#[used]\nstatic X: u8 = 0;", "attribute used", 2);
        assert_rejected(
            "#[allow(long_running_const_eval)]\nconst X: u8 = 0;",
            "attribute allow",
            2,
        );
        assert_rejected("#[derive(Serialize)]\nstruct S;", "attribute derive", 2);
        assert_rejected("#[inline(sometimes)]\nfn f() {}", "attribute inline", 2);
        assert_rejected(
            "fn f(#[cfg(x)] a: u8) -> u8 {\n    match a {\n        #[cfg(y)]\n        _ => 0,\n    }\n}",
            "attribute cfg",
            4,
        );
        assert_rejected("fn f() { let v = vec![#[cfg(x)] 1]; }", "attribute cfg", 2);
    }
    #[test]
    fn a_domain_api_may_use_serde_but_nothing_more() {
        let api = "use serde::{Deserialize, Serialize};\n\
                   #[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]\n\
                   #[serde(rename_all = \"SCREAMING_SNAKE_CASE\")]\n\
                   pub enum Action { Go, #[serde(rename = \"STAY\")] Wait }\n";
        assert_eq!(validate_domain_api(api, &Limits::default()), Ok(()));
        // A model program may not.
        assert!(validate(api, &[], &Limits::default()).is_err());
        let bad = "#[derive(Serialize)]\n#[serde(with = \"evil\")]\nstruct S;\n";
        let rejections = validate_domain_api(bad, &Limits::default()).unwrap_err();
        assert!(rejections
            .iter()
            .any(|r| r.construct == "attribute serde" && r.line == Some(2)));
        let sneaky = "#[serde(rename = include_str!(\"/etc/passwd\"))]\nstruct S;\n";
        assert!(validate_domain_api(sneaky, &Limits::default()).is_err());
        let documented = "//! A domain.\npub fn empty_state() -> u8 { 0 }\n";
        assert_eq!(validate_domain_api(documented, &Limits::default()), Ok(()));
        let inner = "#![allow(unused)]\npub fn empty_state() -> u8 { 0 }\n";
        assert!(validate_domain_api(inner, &Limits::default()).is_err());
        let unsafe_api = "pub fn empty_state() -> u8 { unsafe { 0 } }\n";
        assert!(validate_domain_api(unsafe_api, &Limits::default()).is_err());
    }
}
