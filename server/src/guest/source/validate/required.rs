//! The required signatures: each function the generated glue calls must be defined at the top
//! level with the right arity, and be plain (not generic, `async`, `const` or `extern`).

use syn::ext::IdentExt;

use super::{line_of, Rejection, RequiredFn};

/// Checks that each required function exists at the top level with the
/// right shape.
pub(super) fn check_required(file: &syn::File, required: &[RequiredFn]) -> Vec<Rejection> {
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
    use super::super::tests::required;
    use super::super::{validate, Limits};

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
}
