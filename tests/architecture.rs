//! Architecture invariants, checked on the source tree.

use std::path::Path;

/// The pure core does no IO: no web, database, sandbox, HTTP client or async runtime crates.
#[test]
fn the_pure_core_names_no_io_crates() {
    for folder in ["src/coverage", "src/plan", "src/learn/tree"] {
        check_names_no_io_crates(folder);
    }
}

fn check_names_no_io_crates(folder: &str) {
    let core = Path::new(env!("CARGO_MANIFEST_DIR")).join(folder);
    let forbidden = ["axum", "sqlx", "wasmtime", "reqwest", "tokio"];
    let mut checked = 0;
    for entry in std::fs::read_dir(&core).expect("the pure core's folder exists") {
        let path = entry.expect("entry").path();
        let text = std::fs::read_to_string(&path).expect("readable");
        for word in forbidden {
            assert!(
                !text.contains(word),
                "{} mentions `{word}`: the pure core must stay free of IO crates",
                path.display()
            );
        }
        checked += 1;
    }
    assert!(checked >= 2, "expected the files of {folder}");
}

/// Every module starts with a `//!` paragraph saying what lives there. (`tests/domains/` holds
/// domain folders, data whose programs may not have inner attributes.)
#[test]
fn every_module_has_a_doc_paragraph() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut stack = vec![
        root.join("server/src"),
        root.join("guest-sdk/src"),
        root.join("tests"),
    ];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("dir") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                if path != root.join("tests/domains") {
                    stack.push(path);
                }
            } else if path.extension().is_some_and(|e| e == "rs") {
                let text = std::fs::read_to_string(&path).expect("readable");
                assert!(
                    text.trim_start().starts_with("//!"),
                    "{} does not start with a //! paragraph",
                    path.display()
                );
            }
        }
    }
}
