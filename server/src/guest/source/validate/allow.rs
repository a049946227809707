//! The allow-lists: the macros, derives, attributes, `repr` hints and lint names a candidate may
//! use, the names reserved for the generated glue, and what a domain's `api.rs` may use besides
//! (serde's derives and a few `#[serde(...)]` keys). Everything else is refused.

/// Macros a candidate may invoke, by bare name.
pub(super) const ALLOWED_MACROS: &[&str] = &[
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
pub(super) const ALLOWED_DERIVES: &[&str] = &[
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
pub(super) const ALLOWED_ATTRIBUTES: &[&str] =
    &["derive", "allow", "inline", "doc", "must_use", "repr"];

/// `repr` hints a candidate may use.
pub(super) const ALLOWED_REPRS: &[&str] = &[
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
pub(super) const FORBIDDEN_ALLOWS: &[&str] = &["long_running_const_eval"];

/// Keywords that can be directly followed by `!` (unary not) and a group
/// without being a macro call. A non-raw keyword can never name a macro, so
/// listing every keyword is safe; raw identifiers (`r#if`) are still checked.
pub(super) const KEYWORDS: &[&str] = &[
    "as", "async", "await", "box", "break", "const", "continue", "crate", "do", "dyn", "else",
    "enum", "extern", "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match",
    "mod", "move", "mut", "pub", "ref", "return", "self", "Self", "static", "struct", "super",
    "trait", "true", "try", "type", "unsafe", "use", "where", "while", "yield", "become",
    "abstract", "final", "override", "priv", "typeof", "unsized", "virtual", "macro",
];

/// Prefixes reserved for the generated glue code.
pub(super) const RESERVED_PREFIXES: &[&str] = &["pc_", "__"];

/// Derives a domain's `api.rs` may use besides [`ALLOWED_DERIVES`].
pub(super) const DOMAIN_API_DERIVES: &[&str] = &["Serialize", "Deserialize"];

/// `#[serde(...)]` keys a domain's `api.rs` may use, each with a string literal or nothing.
pub(super) const DOMAIN_API_SERDE_KEYS: &[&str] =
    &["rename", "rename_all", "alias", "default", "transparent"];

/// Comma-separated list of allowed macros, for messages.
pub(super) fn allowed_macros_list() -> String {
    ALLOWED_MACROS
        .iter()
        .map(|m| format!("{m}!"))
        .collect::<Vec<_>>()
        .join(", ")
}
