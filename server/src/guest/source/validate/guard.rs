//! The guards that keep parsing untrusted source from taking the service down: a bound on bracket
//! nesting and on right-nested operators, checked on the (iterative) token stream before `syn`
//! recurses, and a fresh thread with a large stack for every parse, a panic on it a value.

use proc_macro2::{Span, TokenStream, TokenTree};

use super::{line_of, Rejection};

/// Deepest bracket nesting accepted.
const MAX_NESTING: usize = 128;

/// Most nesting tokens (see [`check_nesting`]) accepted along one path.
const MAX_NESTING_TOKENS: usize = 1024;

/// Stack size for the validation thread: deeply nested (but small) inputs
/// make `syn` and the visitor recurse deeply, and a stack overflow would
/// abort the whole service.
const VALIDATION_STACK_BYTES: usize = 512 * 1024 * 1024;

/// Runs `check` on a thread with a large stack (falling back to the current
/// thread if one cannot be spawned); a panic becomes a rejection.
///
/// Running on a fresh thread also frees `proc_macro2`'s thread-local source
/// map, which otherwise grows with every parsed source.
pub(super) fn run_with_large_stack<F>(check: F) -> Vec<Rejection>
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

#[cfg(test)]
mod tests {
    use super::super::tests::{required, PRELUDE};
    use super::super::{validate, Limits};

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
}
