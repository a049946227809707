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
//!
//! The seams, one file each: `allow` (the allow-lists), `guard` (the nesting check and the
//! large-stack thread every parse runs on), `visitor` (the walk over the syntax tree),
//! `attributes` and `macros` (what the walk hands them, arguments included) and `required` (the
//! functions the glue calls). This file holds the public API: [`validate`],
//! [`validate_domain_api`], [`Limits`], [`Rejection`] and [`RequiredFn`].

mod allow;
mod attributes;
mod guard;
mod macros;
mod required;
mod visitor;

use std::collections::HashSet;
use std::fmt;

use proc_macro2::Span;
use syn::visit::Visit;

use self::guard::run_with_large_stack;
pub(crate) use self::guard::{check_nesting, on_large_stack};
use self::required::check_required;
use self::visitor::Checker;

/// Maximum number of rejections returned by [`validate`].
const MAX_REJECTIONS: usize = 20;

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

#[cfg(test)]
mod tests {
    use super::*;

    pub(super) fn required() -> Vec<RequiredFn> {
        vec![RequiredFn {
            name: "observation_func".to_string(),
            arity: 2,
            signature: "fn observation_func(state: &State, t: f64) -> f64".to_string(),
        }]
    }

    pub(super) const PRELUDE: &str = "fn observation_func(a: u32, b: u32) -> u32 { a + b }\n";

    /// Validates `body` (after a valid required function on line 1).
    pub(super) fn check(body: &str) -> Result<(), Vec<Rejection>> {
        validate(&format!("{PRELUDE}{body}"), &required(), &Limits::default())
    }

    /// Asserts `body` is rejected with `construct` on `line` (counting the
    /// prelude's line 1).
    #[track_caller]
    pub(super) fn assert_rejected(body: &str, construct: &str, line: usize) {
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
}
