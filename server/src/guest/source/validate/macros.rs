//! Macros: only allowed ones, called by a bare name; their arguments are parsed (`vec!`,
//! `matches!`, comma-separated expressions) and visited, or, when they do not parse, scanned as
//! raw tokens for macro calls, attributes and `unsafe`, so that a forbidden macro cannot hide
//! inside an allowed one.

use proc_macro2::{Delimiter, Spacing, Span, TokenStream, TokenTree};
use syn::ext::IdentExt;
use syn::parse::{ParseStream, Parser};
use syn::punctuated::Punctuated;
use syn::visit::Visit;
use syn::{Expr, Meta, Pat, Token};

use super::allow::{allowed_macros_list, ALLOWED_MACROS, KEYWORDS};
use super::visitor::{path_to_string, single_ident, Checker};

/// The parsed arguments of an allowed macro.
enum MacroArgs {
    /// Comma- (or, for `vec!`, semicolon-) separated expressions.
    Exprs(Vec<Expr>),
    /// `matches!(expr, pattern if guard)`.
    Matches {
        expr: Box<Expr>,
        pat: Box<Pat>,
        guard: Option<Box<Expr>>,
    },
}

/// Parses the arguments of the allowed macro `name`.
fn parse_macro_args(name: &str, tokens: TokenStream) -> syn::Result<MacroArgs> {
    match name {
        "vec" => parse_vec_args.parse2(tokens).map(MacroArgs::Exprs),
        "matches" => parse_matches_args.parse2(tokens),
        _ => Punctuated::<Expr, Token![,]>::parse_terminated
            .parse2(tokens)
            .map(|list| MacroArgs::Exprs(list.into_iter().collect())),
    }
}

/// `vec![]`, `vec![a, b, c]` or `vec![value; count]`.
fn parse_vec_args(input: ParseStream) -> syn::Result<Vec<Expr>> {
    let mut exprs = Vec::new();
    if input.is_empty() {
        return Ok(exprs);
    }
    exprs.push(input.parse()?);
    if input.peek(Token![;]) {
        input.parse::<Token![;]>()?;
        exprs.push(input.parse()?);
        return Ok(exprs);
    }
    while !input.is_empty() {
        input.parse::<Token![,]>()?;
        if input.is_empty() {
            break;
        }
        exprs.push(input.parse()?);
    }
    Ok(exprs)
}

/// `matches!(expr, pattern)` with an optional `if` guard and trailing comma.
fn parse_matches_args(input: ParseStream) -> syn::Result<MacroArgs> {
    let expr: Box<Expr> = input.parse()?;
    input.parse::<Token![,]>()?;
    let pat = Box::new(Pat::parse_multi_with_leading_vert(input)?);
    let guard = if input.peek(Token![if]) {
        input.parse::<Token![if]>()?;
        Some(input.parse()?)
    } else {
        None
    };
    if input.peek(Token![,]) {
        input.parse::<Token![,]>()?;
    }
    Ok(MacroArgs::Matches { expr, pat, guard })
}

impl Checker {
    /// Checks a macro invocation and whatever its arguments contain.
    pub(super) fn check_macro(&mut self, mac: &syn::Macro) {
        let span = mac
            .path
            .segments
            .first()
            .map_or_else(|| mac.bang_token.span, |s| s.ident.span());
        let Some(name) = single_ident(&mac.path) else {
            let path = path_to_string(&mac.path);
            self.reject_qualified_macro(span, &path);
            self.scan_tokens(mac.tokens.clone());
            return;
        };
        if !ALLOWED_MACROS.contains(&name.as_str()) {
            self.reject_macro(span, &name);
            self.scan_tokens(mac.tokens.clone());
            return;
        }
        match parse_macro_args(&name, mac.tokens.clone()) {
            Ok(MacroArgs::Exprs(exprs)) => exprs.iter().for_each(|e| self.visit_expr(e)),
            Ok(MacroArgs::Matches { expr, pat, guard }) => {
                self.visit_expr(&expr);
                self.visit_pat(&pat);
                if let Some(guard) = &guard {
                    self.visit_expr(guard);
                }
            }
            Err(error) => {
                self.reject(
                    error.span(),
                    "macro arguments",
                    format!("the arguments of `{name}!` could not be parsed: {error}"),
                );
                self.scan_tokens(mac.tokens.clone());
            }
        }
    }

    /// Rejects a macro whose bare name is not on the allow-list.
    fn reject_macro(&mut self, span: Span, name: &str) {
        self.reject(
            span,
            format!("macro {name}!"),
            format!(
                "the macro `{name}!` is not allowed (allowed: {})",
                allowed_macros_list()
            ),
        );
    }

    /// Rejects a macro invoked through a path such as `core::include_str!`.
    fn reject_qualified_macro(&mut self, span: Span, path: &str) {
        self.reject(
            span,
            format!("macro {path}!"),
            format!(
                "the macro `{path}!` is not allowed: macros must be called by a bare name (allowed: {})",
                allowed_macros_list()
            ),
        );
    }

    /// Scans raw tokens (macro or attribute arguments) for macro calls,
    /// attributes and `unsafe`.
    pub(super) fn scan_tokens(&mut self, tokens: TokenStream) {
        let trees: Vec<TokenTree> = tokens.into_iter().collect();
        for (index, tree) in trees.iter().enumerate() {
            match tree {
                TokenTree::Group(group) => self.scan_tokens(group.stream()),
                TokenTree::Ident(ident) => {
                    let text = ident.to_string();
                    if text == "unsafe" {
                        self.reject_unsafe(ident.span(), "code inside macro arguments");
                    }
                    if is_macro_call(&trees, index) && !KEYWORDS.contains(&text.as_str()) {
                        self.check_token_macro(&trees, index, ident);
                    }
                }
                TokenTree::Punct(punct) if punct.as_char() == '#' => {
                    self.check_token_attribute(&trees, index, punct.span());
                }
                _ => {}
            }
        }
    }

    /// Checks a macro call found in raw tokens at `trees[index]`.
    fn check_token_macro(&mut self, trees: &[TokenTree], index: usize, ident: &proc_macro2::Ident) {
        let name = ident.unraw().to_string();
        match qualified_path(trees, index) {
            Some(path) => self.reject_qualified_macro(ident.span(), &path),
            None if ALLOWED_MACROS.contains(&name.as_str()) => {}
            None => self.reject_macro(ident.span(), &name),
        }
    }

    /// Checks an attribute (`#[...]` or `#![...]`) found in raw tokens.
    fn check_token_attribute(&mut self, trees: &[TokenTree], index: usize, span: Span) {
        let (inner, group) = match (trees.get(index + 1), trees.get(index + 2)) {
            (Some(TokenTree::Group(group)), _) => (false, group),
            (Some(TokenTree::Punct(bang)), Some(TokenTree::Group(group)))
                if bang.as_char() == '!' =>
            {
                (true, group)
            }
            _ => return,
        };
        if group.delimiter() != Delimiter::Bracket {
            return;
        }
        if inner {
            self.reject(
                span,
                "inner attribute",
                "inner attributes (`#![...]` and `//!` comments) are not allowed; use outer `#[...]` or `///`",
            );
        }
        match syn::parse2::<Meta>(group.stream()) {
            Ok(meta) => self.check_meta(&meta),
            Err(_) => self.reject(
                span,
                "attribute",
                "an attribute inside macro arguments could not be parsed",
            ),
        }
    }
}

/// Whether `trees[index]` (an identifier) starts a macro call `name!(...)`.
fn is_macro_call(trees: &[TokenTree], index: usize) -> bool {
    let bang = matches!(
        trees.get(index + 1),
        Some(TokenTree::Punct(p)) if p.as_char() == '!' && p.spacing() == Spacing::Alone
    );
    let group = matches!(trees.get(index + 2), Some(TokenTree::Group(_)));
    let lifetime =
        index > 0 && matches!(&trees[index - 1], TokenTree::Punct(p) if p.as_char() == '\'');
    bang && group && !lifetime
}

/// If the identifier at `trees[index]` is the last segment of a path
/// (`a::b::name`), returns the path as written.
fn qualified_path(trees: &[TokenTree], index: usize) -> Option<String> {
    let is_colon =
        |i: usize| matches!(trees.get(i), Some(TokenTree::Punct(p)) if p.as_char() == ':');
    let mut segments = vec![trees[index].to_string()];
    let mut at = index;
    let mut leading = false;
    while at >= 2 && is_colon(at - 1) && is_colon(at - 2) {
        match at.checked_sub(3).and_then(|i| trees.get(i)) {
            Some(TokenTree::Ident(ident)) => {
                segments.push(ident.to_string());
                at -= 3;
            }
            _ => {
                leading = true;
                break;
            }
        }
    }
    if segments.len() == 1 && !leading {
        return None;
    }
    segments.reverse();
    let joined = segments.join("::");
    Some(if leading {
        format!("::{joined}")
    } else {
        joined
    })
}

#[cfg(test)]
mod tests {
    use super::super::tests::assert_rejected;

    #[test]
    fn include_macros_rejected() {
        assert_rejected(
            "const S: &str = include_str!(\"/etc/passwd\");",
            "macro include_str!",
            2,
        );
        assert_rejected(
            "const B: &[u8] = include_bytes!(\"/etc/passwd\");",
            "macro include_bytes!",
            2,
        );
        assert_rejected("include!(\"/etc/passwd\");", "macro include!", 2);
    }
    #[test]
    fn include_inside_allowed_macros_rejected() {
        assert_rejected(
            "fn f() -> Vec<&'static str> {\n    vec![include_str!(\"/etc/passwd\")]\n}",
            "macro include_str!",
            3,
        );
        assert_rejected(
            "fn f() -> String { format!(\"{}\", env!(\"HOME\")) }",
            "macro env!",
            2,
        );
        assert_rejected(
            "fn f() { assert!(true, \"{}\", vec![1, option_env!(\"X\").len()].len()); }",
            "macro option_env!",
            2,
        );
    }
    #[test]
    fn include_behind_macro_rules_rejected() {
        let body = "macro_rules! m {\n    () => { include_str!(\"/etc/passwd\") }\n}";
        assert_rejected(body, "macro macro_rules!", 2);
        assert_rejected(body, "macro include_str!", 3);
    }
    #[test]
    fn qualified_macros_rejected() {
        assert_rejected(
            "const S: &str = core::include_str!(\"x\");",
            "macro core::include_str!",
            2,
        );
        assert_rejected(
            "const S: &str = std::include_str!(\"x\");",
            "macro std::include_str!",
            2,
        );
        assert_rejected(
            "fn f() { let v: Vec<u8> = std::vec![]; }",
            "macro std::vec!",
            2,
        );
        assert_rejected(
            "fn f() { let v = vec![::core::include_str!(\"x\")]; }",
            "macro ::core::include_str!",
            2,
        );
    }
    #[test]
    fn env_macros_rejected() {
        assert_rejected("const H: &str = env!(\"HOME\");", "macro env!", 2);
        assert_rejected(
            "const H: Option<&str> = option_env!(\"HOME\");",
            "macro option_env!",
            2,
        );
    }
    #[test]
    fn asm_and_other_macros_rejected() {
        assert_rejected("fn f() { asm!(\"nop\"); }", "macro asm!", 2);
        assert_rejected(
            "fn f() { let _ = r#vec![1]; let _ = dbg!(1); }",
            "macro dbg!",
            2,
        );
    }
}
