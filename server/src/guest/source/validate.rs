//! Validation of untrusted candidate source before it is compiled.
//!
//! Candidate "model programs" are written by an LLM and must be treated as
//! hostile. Sandboxing the compiled WebAssembly is not enough on its own:
//! Rust can touch the host *at compile time* (`include_str!`, `include_bytes!`,
//! `include!`, `env!`, `option_env!`, `#[path = ...]` and file modules read
//! arbitrary files or environment variables into the binary), and it can take
//! over the module's ABI (`#[no_mangle]`, `#[export_name]`, `extern` blocks and
//! `extern "C" fn`s) or clash with the generated glue (items named `pc_*` or
//! `__*`). This module parses the source with `syn`, walks every node, and
//! rejects anything outside small allow-lists: no `unsafe`, no `extern`, no
//! inner attributes, only a handful of harmless attributes and macros (whose
//! raw argument tokens are parsed or scanned recursively so that a forbidden
//! macro cannot hide inside an allowed one), no `async`, and no `static mut`.
//! It also checks that the functions the glue calls exist with the right
//! arity. Every problem is reported with its 1-based line so the author can
//! fix it.

use std::collections::HashSet;
use std::fmt;

use proc_macro2::{Delimiter, Spacing, Span, TokenStream, TokenTree};
use syn::ext::IdentExt;
use syn::parse::{ParseStream, Parser};
use syn::punctuated::Punctuated;
use syn::visit::{self, Visit};
use syn::{AttrStyle, Attribute, Expr, Lit, Meta, Pat, Path, Token};

/// Macros a candidate may invoke, by bare name.
const ALLOWED_MACROS: &[&str] = &[
    "vec",
    "matches",
    "assert",
    "assert_eq",
    "assert_ne",
    "debug_assert",
    "debug_assert_eq",
    "debug_assert_ne",
    "panic",
    "format",
    "unreachable",
    "todo",
    "unimplemented",
    "write",
    "writeln",
    "print",
    "println",
    "eprint",
    "eprintln",
];

/// Derives a candidate may use.
const ALLOWED_DERIVES: &[&str] = &[
    "Clone",
    "Copy",
    "Debug",
    "PartialEq",
    "Eq",
    "Hash",
    "PartialOrd",
    "Ord",
    "Default",
];

/// Attributes a candidate may use (their arguments are checked separately).
const ALLOWED_ATTRIBUTES: &[&str] = &["derive", "allow", "inline", "doc", "must_use", "repr"];

/// `repr` hints a candidate may use.
const ALLOWED_REPRS: &[&str] = &[
    "C",
    "Rust",
    "transparent",
    "packed",
    "align",
    "u8",
    "u16",
    "u32",
    "u64",
    "u128",
    "usize",
    "i8",
    "i16",
    "i32",
    "i64",
    "i128",
    "isize",
];

/// Lints that may not be silenced with `#[allow(...)]`.
const FORBIDDEN_ALLOWS: &[&str] = &["long_running_const_eval"];

/// Keywords that can be directly followed by `!` (unary not) and a group
/// without being a macro call. A non-raw keyword can never name a macro, so
/// listing every keyword is safe; raw identifiers (`r#if`) are still checked.
const KEYWORDS: &[&str] = &[
    "as", "async", "await", "box", "break", "const", "continue", "crate", "do", "dyn", "else",
    "enum", "extern", "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match",
    "mod", "move", "mut", "pub", "ref", "return", "self", "Self", "static", "struct", "super",
    "trait", "true", "try", "type", "unsafe", "use", "where", "while", "yield", "become",
    "abstract", "final", "override", "priv", "typeof", "unsized", "virtual", "macro",
];

/// Prefixes reserved for the generated glue code.
const RESERVED_PREFIXES: &[&str] = &["pc_", "__"];

/// Maximum number of rejections returned by [`validate`].
const MAX_REJECTIONS: usize = 20;

/// Deepest bracket nesting accepted.
const MAX_NESTING: usize = 128;

/// Most nesting tokens (see [`check_nesting`]) accepted along one path.
const MAX_NESTING_TOKENS: usize = 1024;

/// Stack size for the validation thread: deeply nested (but small) inputs
/// make `syn` and the visitor recurse deeply, and a stack overflow would
/// abort the whole service.
const VALIDATION_STACK_BYTES: usize = 512 * 1024 * 1024;

/// A function the generated glue calls, which the candidate must define at
/// the top level.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RequiredFn {
    /// The function's name, e.g. `observation_func`.
    pub name: String,
    /// The number of parameters it must take.
    pub arity: usize,
    /// The expected signature, quoted in messages, e.g. `fn f(x: f64) -> f64`.
    pub signature: String,
}

/// Limits applied before parsing.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Limits {
    /// Largest accepted source, in bytes.
    pub max_bytes: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_bytes: 256 * 1024,
        }
    }
}

/// One reason the candidate source was rejected.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Rejection {
    /// 1-based line of the offending construct, if it has one.
    pub line: Option<usize>,
    /// Short, stable name of the construct, e.g. `unsafe`,
    /// `macro include_str!`, `attribute no_mangle`, `missing function`.
    pub construct: String,
    /// One sentence naming the construct and its line.
    pub message: String,
}

impl fmt::Display for Rejection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Rejection {}

/// Validates untrusted candidate `source` against the allow-lists and the
/// `required` functions.
///
/// Returns every rejection found (deduplicated, in line order, at most 20),
/// or `Ok(())` if the source may be compiled.
pub fn validate(
    source: &str,
    required: &[RequiredFn],
    limits: &Limits,
) -> Result<(), Vec<Rejection>> {
    if source.len() > limits.max_bytes {
        return Err(vec![too_large(source, limits)]);
    }
    let rejections = run_with_large_stack(|| check_source(source, required, false));
    let rejections = tidy(rejections);
    if rejections.is_empty() {
        Ok(())
    } else {
        Err(rejections)
    }
}

/// Validates a user domain's untrusted `api.rs`: the same allow-lists as a model program, plus
/// serde's `Serialize`/`Deserialize` derives and `#[serde(rename | rename_all | alias | default |
/// transparent)]`, which the API types need for their JSON and wire forms.
pub fn validate_domain_api(source: &str, limits: &Limits) -> Result<(), Vec<Rejection>> {
    if source.len() > limits.max_bytes {
        return Err(vec![too_large(source, limits)]);
    }
    let rejections = tidy(run_with_large_stack(|| check_source(source, &[], true)));
    if rejections.is_empty() {
        Ok(())
    } else {
        Err(rejections)
    }
}

fn too_large(source: &str, limits: &Limits) -> Rejection {
    Rejection {
        line: None,
        construct: "too large".to_string(),
        message: format!(
            "the source is {} bytes, over the limit of {} bytes",
            source.len(),
            limits.max_bytes
        ),
    }
}

/// Runs `check` on a thread with a large stack (falling back to the current
/// thread if one cannot be spawned); a panic becomes a rejection.
///
/// Running on a fresh thread also frees `proc_macro2`'s thread-local source
/// map, which otherwise grows with every parsed source.
fn run_with_large_stack<F>(check: F) -> Vec<Rejection>
where
    F: FnOnce() -> Vec<Rejection> + Send,
{
    on_large_stack(check).unwrap_or_else(|| {
        vec![Rejection {
            line: None,
            construct: "internal error".to_string(),
            message: "the validator failed on this source".to_string(),
        }]
    })
}

/// Runs `work` (which parses untrusted source) on a fresh thread with a
/// large stack, for the reasons [`run_with_large_stack`] gives; `None` when it
/// panicked or no thread could be started.
pub(crate) fn on_large_stack<T, F>(work: F) -> Option<T>
where
    T: Send,
    F: FnOnce() -> T + Send,
{
    std::thread::scope(|scope| {
        std::thread::Builder::new()
            .name("validate".to_string())
            .stack_size(VALIDATION_STACK_BYTES)
            .spawn_scoped(scope, work)
            .ok()?
            .join()
            .ok()
    })
}

/// Sorts by line (line-less rejections last), removes duplicates and caps
/// the count.
fn tidy(mut rejections: Vec<Rejection>) -> Vec<Rejection> {
    rejections.sort_by_key(|r| r.line.unwrap_or(usize::MAX));
    let mut seen = HashSet::new();
    rejections.retain(|r| seen.insert((r.line, r.construct.clone(), r.message.clone())));
    rejections.truncate(MAX_REJECTIONS);
    rejections
}

/// Parses and checks the source; returns all rejections, unsorted.
fn check_source(source: &str, required: &[RequiredFn], domain_api: bool) -> Vec<Rejection> {
    if let Some(rejection) = check_nesting(source) {
        return vec![rejection];
    }
    let file = match syn::parse_file(source) {
        Ok(file) => file,
        Err(error) => return vec![syntax_error(&error)],
    };
    let mut checker = Checker {
        domain_api,
        ..Checker::default()
    };
    checker.visit_file(&file);
    let mut rejections = checker.rejections;
    rejections.extend(check_required(&file, required));
    rejections
}

/// Rejects sources nested so deeply that parsing them could exhaust the
/// stack.
///
/// `syn` and the visitor recurse once per bracket level and once per
/// right-nested construct (`!!!!x`, `|| || x`, `&&&T`, `Vec<Vec<T>>`,
/// `return return x`). The lexer is iterative, so this walks the tokens with
/// an explicit stack and bounds both the bracket depth and the number of
/// "nesting" tokens along any path (counted per `,`/`;` separated segment,
/// plus those inherited from enclosing segments).
pub(crate) fn check_nesting(source: &str) -> Option<Rejection> {
    let tokens: TokenStream = source.parse().ok()?;
    // Each entry: remaining tokens, count inherited at entry, current count.
    let mut stack = vec![(tokens.into_iter(), 0usize, 0usize)];
    loop {
        let depth = stack.len();
        let (iter, base, count) = stack.last_mut()?;
        let Some(tree) = iter.next() else {
            stack.pop();
            continue;
        };
        match &tree {
            TokenTree::Group(group) if depth >= MAX_NESTING => {
                return Some(nesting_rejection(group.span(), "brackets are nested"));
            }
            TokenTree::Group(group) => {
                let inherited = *count;
                stack.push((group.stream().into_iter(), inherited, inherited));
            }
            TokenTree::Punct(p) if matches!(p.as_char(), ';' | ',') => *count = *base,
            _ if is_nesting_token(&tree) => {
                *count += 1;
                if *count > MAX_NESTING_TOKENS {
                    return Some(nesting_rejection(tree.span(), "operators are nested"));
                }
            }
            _ => {}
        }
    }
}

/// Tokens that can start a right-nested construct.
fn is_nesting_token(tree: &TokenTree) -> bool {
    match tree {
        TokenTree::Punct(p) => matches!(p.as_char(), '!' | '-' | '*' | '&' | '|' | '<'),
        TokenTree::Ident(ident) => matches!(
            ident.to_string().as_str(),
            "return"
                | "break"
                | "move"
                | "yield"
                | "box"
                | "dyn"
                | "impl"
                | "fn"
                | "const"
                | "mut"
                | "ref"
                | "static"
                | "async"
                | "in"
        ),
        _ => false,
    }
}

/// A "too deeply nested" rejection at `span`.
fn nesting_rejection(span: Span, what: &str) -> Rejection {
    let line = line_of(span);
    Rejection {
        line: Some(line),
        construct: "too deeply nested".to_string(),
        message: format!("line {line}: {what} too deeply for the validator"),
    }
}

/// Converts a `syn` parse error into a rejection with line and column.
fn syntax_error(error: &syn::Error) -> Rejection {
    let start = error.span().start();
    Rejection {
        line: Some(start.line),
        construct: "syntax error".to_string(),
        message: format!(
            "line {}, column {}: syntax error: {}",
            start.line,
            start.column + 1,
            error
        ),
    }
}

/// 1-based line on which `span` starts.
fn line_of(span: Span) -> usize {
    span.start().line
}

/// `a::b::c` form of a path (without generic arguments).
fn path_to_string(path: &Path) -> String {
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
fn single_ident(path: &Path) -> Option<String> {
    if path.leading_colon.is_none() && path.segments.len() == 1 {
        path.segments
            .first()
            .filter(|s| s.arguments.is_none())
            .map(|s| s.ident.unraw().to_string())
    } else {
        None
    }
}

/// Comma-separated list of allowed macros, for messages.
fn allowed_macros_list() -> String {
    ALLOWED_MACROS
        .iter()
        .map(|m| format!("{m}!"))
        .collect::<Vec<_>>()
        .join(", ")
}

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

/// Walks the syntax tree and collects rejections.
#[derive(Default)]
struct Checker {
    rejections: Vec<Rejection>,
    /// Checking a domain's `api.rs`: serde's derives and a few `#[serde(...)]` forms are allowed.
    domain_api: bool,
}

impl Checker {
    /// Records a rejection at `span`; `what` completes "line N: ...".
    fn reject(&mut self, span: Span, construct: impl Into<String>, what: impl fmt::Display) {
        let line = line_of(span);
        self.rejections.push(Rejection {
            line: Some(line),
            construct: construct.into(),
            message: format!("line {line}: {what}"),
        });
    }

    /// Rejects `unsafe` in the given role (block, fn, impl, ...).
    fn reject_unsafe(&mut self, span: Span, role: &str) {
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

    /// Checks one attribute: style, name and arguments.
    fn check_attribute(&mut self, attr: &Attribute) {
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
    fn check_meta(&mut self, meta: &Meta) {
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

    /// Checks a macro invocation and whatever its arguments contain.
    fn check_macro(&mut self, mac: &syn::Macro) {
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
    fn scan_tokens(&mut self, tokens: TokenStream) {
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

/// Derives a domain's `api.rs` may use besides [`ALLOWED_DERIVES`].
const DOMAIN_API_DERIVES: &[&str] = &["Serialize", "Deserialize"];

/// `#[serde(...)]` keys a domain's `api.rs` may use, each with a string literal or nothing.
const DOMAIN_API_SERDE_KEYS: &[&str] = &["rename", "rename_all", "alias", "default", "transparent"];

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

/// Checks that each required function exists at the top level with the
/// right shape.
fn check_required(file: &syn::File, required: &[RequiredFn]) -> Vec<Rejection> {
    let mut rejections = Vec::new();
    for req in required {
        let found = file.items.iter().find_map(|item| match item {
            syn::Item::Fn(f) if f.sig.ident.unraw() == req.name => Some(f),
            _ => None,
        });
        match found {
            None => rejections.push(Rejection {
                line: None,
                construct: "missing function".to_string(),
                message: format!(
                    "missing function `{}` (expected `{}`)",
                    req.name, req.signature
                ),
            }),
            Some(f) => rejections.extend(check_required_signature(&f.sig, req)),
        }
    }
    rejections
}

/// Checks arity and plainness (not generic, async, const or `extern`) of a
/// required function's signature.
fn check_required_signature(sig: &syn::Signature, req: &RequiredFn) -> Vec<Rejection> {
    let line = line_of(sig.ident.span());
    let mut rejections = Vec::new();
    let mut push = |construct: &str, what: String| {
        rejections.push(Rejection {
            line: Some(line),
            construct: construct.to_string(),
            message: format!("line {line}: {what} (expected `{}`)", req.signature),
        });
    };
    let count = sig.inputs.len();
    if count != req.arity {
        push(
            "wrong arity",
            format!(
                "function `{}` takes {count} parameter{} but {} {} expected",
                req.name,
                if count == 1 { "" } else { "s" },
                req.arity,
                if req.arity == 1 { "is" } else { "are" }
            ),
        );
    }
    let generic = sig
        .generics
        .params
        .iter()
        .any(|p| !matches!(p, syn::GenericParam::Lifetime(_)))
        || sig.inputs.iter().any(
            |arg| matches!(arg, syn::FnArg::Typed(t) if matches!(*t.ty, syn::Type::ImplTrait(_))),
        );
    let problems = [
        (generic, "generic"),
        (sig.asyncness.is_some(), "async"),
        (sig.constness.is_some(), "const"),
        (sig.abi.is_some(), "extern"),
    ];
    for (present, what) in problems {
        if present {
            push(
                "required function signature",
                format!("the required function `{}` must not be {what}", req.name),
            );
        }
    }
    rejections
}

#[cfg(test)]
mod tests {
    use super::*;

    fn required() -> Vec<RequiredFn> {
        vec![RequiredFn {
            name: "observation_func".to_string(),
            arity: 2,
            signature: "fn observation_func(state: &State, t: f64) -> f64".to_string(),
        }]
    }

    const PRELUDE: &str = "fn observation_func(a: u32, b: u32) -> u32 { a + b }\n";

    /// Validates `body` (after a valid required function on line 1).
    fn check(body: &str) -> Result<(), Vec<Rejection>> {
        validate(&format!("{PRELUDE}{body}"), &required(), &Limits::default())
    }

    /// Asserts `body` is rejected with `construct` on `line` (counting the
    /// prelude's line 1).
    #[track_caller]
    fn assert_rejected(body: &str, construct: &str, line: usize) {
        let rejections = check(body).expect_err("expected a rejection");
        assert!(
            rejections
                .iter()
                .any(|r| r.construct == construct && r.line == Some(line)),
            "expected `{construct}` on line {line}, got {rejections:#?}"
        );
        for r in &rejections {
            if let Some(l) = r.line {
                assert!(r.message.starts_with(&format!("line {l}")), "{r:?}");
            }
        }
    }

    const GOOD: &str = r#"
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// A state.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct State {
    /// Position.
    pub x: f64,
    #[allow(dead_code)]
    flags: Vec<bool>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u8)]
enum Mode { A, B }

const LIMIT: usize = 10;

impl State {
    /// Makes a state.
    #[inline]
    #[must_use]
    pub fn new() -> Self {
        State { x: 0.0, flags: vec![false; LIMIT] }
    }

    #[inline(always)]
    fn both(&self, a: bool, b: bool) -> bool {
        return !(a && b);
    }
}

#[allow(clippy::too_many_arguments, unused)]
fn helper(flag: bool, x: i32, y: i32, mode: Mode) -> String {
    let mut map: BTreeMap<i32, &'static str> = BTreeMap::new();
    map.insert(x, "x");
    let negated = !flag;
    let differs = x != y;
    let add = |a: i32, b: i32| a + b;
    assert!(add(1, 2) == 3, "math is broken: {}", add(1, 2));
    assert_eq!(add(x, y), x + y);
    debug_assert!(matches!(mode, Mode::A | Mode::B));
    let is_some = matches!(map.get(&x), Some(v) if v.len() == 1);
    let r = match mode {
        Mode::A => format!("{negated} {differs} {is_some} {}", x),
        Mode::B => format!("{x:>5}", x = y),
    };
    let mut out = String::new();
    let _ = write!(out, "{}", r);
    let _ = writeln!(out);
    if !flag && !(x > y) { println!("{}", vec![1, 2, 3].len()); }
    if x == 99 { unreachable!("never") }
    out
}

mod inner {
    /// Inline modules are fine.
    pub fn twice(x: f64) -> f64 { 2.0 * x }
}
"#;

    #[test]
    fn good_program_passes() {
        assert_eq!(check(GOOD), Ok(()));
    }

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
    fn env_macros_rejected() {
        assert_rejected("const H: &str = env!(\"HOME\");", "macro env!", 2);
        assert_rejected(
            "const H: Option<&str> = option_env!(\"HOME\");",
            "macro option_env!",
            2,
        );
    }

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
    fn asm_and_other_macros_rejected() {
        assert_rejected("fn f() { asm!(\"nop\"); }", "macro asm!", 2);
        assert_rejected(
            "fn f() { let _ = r#vec![1]; let _ = dbg!(1); }",
            "macro dbg!",
            2,
        );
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

    #[test]
    fn syntax_error_reported_with_line() {
        let rejections = check("fn f() {\n    let = 3;\n}").expect_err("syntax error");
        assert_eq!(rejections.len(), 1);
        assert_eq!(rejections[0].construct, "syntax error");
        assert_eq!(rejections[0].line, Some(3));
        assert!(rejections[0].message.starts_with("line 3, column"));
    }

    #[test]
    fn too_large_rejected() {
        let source = "x".repeat(200);
        let rejections = validate(&source, &[], &Limits { max_bytes: 100 }).expect_err("large");
        assert_eq!(rejections[0].construct, "too large");
        assert!(rejections[0].message.contains("200"));
        assert!(rejections[0].message.contains("100"));
    }

    #[test]
    fn missing_and_malformed_required_functions() {
        let rejections =
            validate("fn other() {}", &required(), &Limits::default()).expect_err("missing");
        assert_eq!(rejections[0].construct, "missing function");
        assert!(rejections[0]
            .message
            .starts_with("missing function `observation_func` (expected `fn observation_func"));

        let source = "\nfn observation_func(a: u8) {}";
        let rejections = validate(source, &required(), &Limits::default()).expect_err("arity");
        assert_eq!(rejections[0].construct, "wrong arity");
        assert_eq!(rejections[0].line, Some(2));
        assert!(rejections[0]
            .message
            .contains("takes 1 parameter but 2 are expected"));

        let source = "const fn observation_func<T>(a: T, b: u8) {}";
        let rejections = validate(source, &required(), &Limits::default()).expect_err("shape");
        let constructs: Vec<_> = rejections.iter().map(|r| r.construct.as_str()).collect();
        assert_eq!(constructs, ["required function signature"; 2]);

        let nested = "mod m { pub fn observation_func(a: u8, b: u8) {} }";
        let rejections = validate(nested, &required(), &Limits::default()).expect_err("nested");
        assert_eq!(rejections[0].construct, "missing function");
    }

    #[test]
    fn rejections_sorted_deduplicated_and_capped() {
        let body: String = (0..30)
            .map(|i| format!("fn pc_{i}() {{ unsafe {{}} }}\n"))
            .collect();
        let rejections = check(&body).expect_err("many");
        assert_eq!(rejections.len(), MAX_REJECTIONS);
        let lines: Vec<_> = rejections.iter().map(|r| r.line).collect();
        let mut sorted = lines.clone();
        sorted.sort();
        assert_eq!(lines, sorted);

        let rejections = check("fn f() { let _ = (env!(\"A\"), env!(\"A\")); }").expect_err("dup");
        assert_eq!(rejections.len(), 1, "{rejections:#?}");
    }

    #[test]
    fn deep_nesting_rejected_without_crashing() {
        let limits = Limits { max_bytes: 1 << 20 };
        let depth = 100_000;
        let source = format!(
            "{PRELUDE}const X: u8 = {}1{};",
            "(".repeat(depth),
            ")".repeat(depth)
        );
        let rejections = validate(&source, &required(), &limits).expect_err("deep");
        assert_eq!(rejections[0].construct, "too deeply nested");
        let source = format!("{PRELUDE}const X: bool = {}true;", "!".repeat(200_000));
        let rejections = validate(&source, &required(), &limits).expect_err("prefix");
        assert_eq!(rejections[0].construct, "too deeply nested");
        let source = format!("{PRELUDE}fn f() {{ let _ = {}1; }}", "-".repeat(200_000));
        let rejections = validate(&source, &required(), &limits).expect_err("prefix");
        assert_eq!(rejections[0].construct, "too deeply nested");
        let ok = format!(
            "{PRELUDE}const X: u8 = {}1{};",
            "(".repeat(100),
            ")".repeat(100)
        );
        assert_eq!(validate(&ok, &required(), &limits), Ok(()));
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
