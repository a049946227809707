//! The corpus of LLM replies kept under `tests/replies/`: replies written in the shapes chat
//! models give to the paper's prompts (explanation then code, several blocks, restated API
//! types, tests modules, `use` lines, helper structs, a function repeated with a fix, an
//! inherent `impl` on an API type, and broken ones), for several domains. Each file is a TOML
//! header between `+++` lines, then the reply as the LLM wrote it:
//!
//! ```text
//! +++
//! domain = "tiger"
//! kind = "observation"
//! shape = "helpers in one block, the function in the next"
//! expect = "scores"              # or "fix" (a bug-fix prompt follows) or "reask"
//! coverage = 1.0                 # with "scores": its coverage of the domain's demos
//! prompt_names = ["E0425"]       # with "fix" or "reask": what the next prompt must say
//! reading = ["dropped `struct State`"]   # optional: what reading it must report
//! +++
//! The tiger is heard correctly 85% of the time...
//! ```
//!
//! The integration test runs every reply through the learning loop; `bench replies` counts LLM
//! round trips per usable candidate over it with the current and the baseline reading.

use std::path::Path;

use guest_sdk::ModelKind;
use serde::Deserialize;

/// What a reply of the corpus must come to.
#[derive(Clone, Debug, PartialEq)]
pub enum Expect {
    /// It compiles and scores on its first try, with this coverage of the demos.
    Scores { coverage: f64 },
    /// It gets the bug-fix prompt, which names each of these.
    Fix { names: Vec<String> },
    /// It gets the re-ask prompt, which names each of these.
    Reask { names: Vec<String> },
}

/// One reply of the corpus.
#[derive(Clone, Debug, PartialEq)]
pub struct CorpusReply {
    /// The file's name without `.md`.
    pub name: String,
    pub domain: String,
    pub kind: ModelKind,
    /// The shape it was written in, for people.
    pub shape: String,
    pub expect: Expect,
    /// Texts that what reading it changed must contain, one each.
    pub reading: Vec<String>,
    /// The reply, as the LLM wrote it.
    pub text: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Header {
    domain: String,
    kind: ModelKind,
    shape: String,
    expect: String,
    coverage: Option<f64>,
    #[serde(default)]
    prompt_names: Vec<String>,
    #[serde(default)]
    reading: Vec<String>,
}

/// A corpus file that cannot be read.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {message}")]
pub struct CorpusError {
    pub file: String,
    pub message: String,
}

/// Every `*.md` reply in `dir`, by file name.
pub fn load(dir: &Path) -> Result<Vec<CorpusReply>, CorpusError> {
    let error = |file: &Path, message: String| CorpusError {
        file: file.display().to_string(),
        message,
    };
    let entries = std::fs::read_dir(dir).map_err(|e| error(dir, e.to_string()))?;
    let mut paths: Vec<_> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    paths.sort();
    let mut replies = Vec::new();
    for path in paths {
        let text = std::fs::read_to_string(&path).map_err(|e| error(&path, e.to_string()))?;
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        replies.push(parse(&name, &text).map_err(|m| error(&path, m))?);
    }
    if replies.is_empty() {
        return Err(error(dir, "no `*.md` replies".into()));
    }
    Ok(replies)
}

/// One corpus file's text.
pub fn parse(name: &str, text: &str) -> Result<CorpusReply, String> {
    let rest = text
        .strip_prefix("+++\n")
        .ok_or("a corpus file starts with a `+++` line")?;
    let (header, reply) = rest
        .split_once("\n+++\n")
        .ok_or("the header has no closing `+++` line")?;
    let header: Header = toml::from_str(header).map_err(|e| format!("header: {e}"))?;
    let names = header.prompt_names;
    let expect = match (header.expect.as_str(), header.coverage) {
        ("scores", Some(coverage)) if names.is_empty() => Expect::Scores { coverage },
        ("scores", _) => {
            return Err("`expect = \"scores\"` takes a `coverage` and no `prompt_names`".into())
        }
        ("fix", None) if !names.is_empty() => Expect::Fix { names },
        ("reask", None) if !names.is_empty() => Expect::Reask { names },
        ("fix" | "reask", _) => {
            return Err("`fix` and `reask` take `prompt_names` and no `coverage`".into())
        }
        (other, _) => return Err(format!("`expect = \"{other}\"`: scores, fix or reask")),
    };
    // `bench replies` serves the replies through the scripted proposer, whose format starts a
    // reply at a line `=== KIND`.
    if reply.lines().any(|l| l.starts_with("===")) {
        return Err("a reply may not have a line starting with `===`".into());
    }
    Ok(CorpusReply {
        name: name.to_string(),
        domain: header.domain,
        kind: header.kind,
        shape: header.shape,
        expect,
        reading: header.reading,
        text: reply.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_corpus_file_is_a_header_and_a_reply() {
        let r = parse(
            "x",
            "+++\ndomain = \"tiger\"\nkind = \"reward\"\nshape = \"plain\"\nexpect = \"fix\"\nprompt_names = [\"E0425\"]\n+++\nSome text.\n",
        )
        .unwrap();
        assert_eq!(r.kind, ModelKind::Reward);
        assert_eq!(
            r.expect,
            Expect::Fix {
                names: vec!["E0425".into()]
            }
        );
        assert_eq!(r.text, "Some text.\n");
        assert!(parse("x", "no header").is_err());
        assert!(parse(
            "x",
            "+++\ndomain = \"tiger\"\nkind = \"reward\"\nshape = \"s\"\nexpect = \"scores\"\n+++\n"
        )
        .unwrap_err()
        .contains("coverage"));
    }

    #[test]
    fn the_corpus_of_the_repository_reads() {
        let checkout = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let replies = load(&checkout.join("tests/replies")).unwrap();
        assert!(replies.len() >= 20, "{} replies", replies.len());
    }
}
