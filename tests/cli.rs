//! The command line, run as a real process: JSON output, and one clear sentence for bad usage.

use crate::support;

fn tiger_dir() -> std::path::PathBuf {
    support::tiger().dir
}

/// `pomdp-coder coverage --json` of an observation program on Tiger's demos: it exits 0 and
/// prints one JSON object.
fn coverage_json(data: &std::path::Path, program: &std::path::Path) -> serde_json::Value {
    let out = support::cli(data)
        .args(["coverage", "--domain", "tiger", "--kind", "observation"])
        .arg("--json")
        .arg("--program")
        .arg(program)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

#[test]
fn coverage_json_for_the_oracle() {
    let config = support::config();
    let value = coverage_json(&config.data_dir, &tiger_dir().join("oracle.rs"));
    assert_eq!(value["outcome"], "ok");
    assert_eq!(value["coverage"], 1.0);
    assert_eq!(value["train_coverage"], 1.0);
    assert_eq!(value["test_coverage"], 1.0);
    assert_eq!(value["exact"], true);
    assert!(value["samples"].as_u64().unwrap() > 0);
    assert_eq!(value["uncovered"], serde_json::json!([]));
    assert_eq!(value["diagnostics"], "");

    // A failing candidate is a result with its outcome and diagnostics.
    let bad = config.data_dir.join("bad.rs");
    std::fs::write(
        &bad,
        "fn observation_func() { include_str!(\"/etc/passwd\"); }",
    )
    .unwrap();
    let value = coverage_json(&config.data_dir, &bad);
    assert_eq!(value["outcome"], "rejected");
    assert!(value["diagnostics"]
        .as_str()
        .unwrap()
        .contains("include_str!"));
}

/// `coverage --program` reads the file as an LLM's reply is read (the one reading of untrusted
/// source): an inherent `impl` on an API type is rewritten and a restated type dropped, each
/// change reported, and the program scores as the oracle does.
#[test]
fn coverage_reads_a_program_as_a_reply_and_reports_the_changes() {
    let config = support::config();
    let file = config.data_dir.join("llm-style.rs");
    std::fs::write(&file, support::LLM_STYLE_TIGER_OBSERVATION).unwrap();
    let value = coverage_json(&config.data_dir, &file);
    assert_eq!(value["outcome"], "ok", "{value}");
    assert_eq!(value["coverage"], 1.0, "{value}");
    assert!(
        support::reading_has(&value["reading"], "rewrote", "impl State"),
        "{value}"
    );
    assert!(
        support::reading_has(&value["reading"], "dropped", "struct State"),
        "{value}"
    );
}

#[test]
fn sample_json_gives_exact_probabilities() {
    let config = support::config();
    let out = support::cli(&config.data_dir)
        .args([
            "sample",
            "--domain",
            "tiger",
            "--kind",
            "observation",
            "--json",
        ])
        .args([
            "--condition",
            r#"{"next_state": {"tiger_location": 1}, "action": "LISTEN"}"#,
        ])
        .arg("--program")
        .arg(tiger_dir().join("oracle.rs"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let value: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(value["exact"], true);
    assert_eq!(value["outcomes"][0]["outcome"], "HEAR_RIGHT");
    assert!((value["outcomes"][0]["probability"].as_f64().unwrap() - 0.85).abs() < 1e-12);
}

fn fails_with(args: &[&str], mention: &str) {
    let config = support::config();
    let out = support::cli(&config.data_dir).args(args).output().unwrap();
    assert!(!out.status.success(), "{args:?} should fail");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains(mention),
        "{args:?}: expected `{mention}` in {stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!stderr.contains("RUST_BACKTRACE"), "{stderr}");
    assert!(
        stderr.lines().count() <= 3,
        "one clear sentence, got: {stderr}"
    );
}

#[test]
fn bad_usage_gets_one_clear_sentence_and_a_failing_status() {
    let oracle = tiger_dir().join("oracle.rs");
    let oracle = oracle.to_str().unwrap();
    fails_with(
        &[
            "coverage",
            "--domain",
            "no-such",
            "--kind",
            "observation",
            "--program",
            oracle,
        ],
        "unknown domain `no-such`",
    );
    fails_with(
        &[
            "coverage",
            "--domain",
            "tiger",
            "--kind",
            "belief",
            "--program",
            oracle,
        ],
        "unknown model kind `belief`",
    );
    fails_with(
        &[
            "coverage",
            "--domain",
            "tiger",
            "--kind",
            "reward",
            "--program",
            "/no/such/file.rs",
        ],
        "cannot read the program",
    );
    let empty = support::config().data_dir.join("empty.jsonl");
    std::fs::write(&empty, "\n").unwrap();
    fails_with(
        &[
            "coverage",
            "--domain",
            "tiger",
            "--kind",
            "reward",
            "--program",
            oracle,
            "--dataset",
            empty.to_str().unwrap(),
        ],
        "no episodes",
    );
    fails_with(
        &[
            "sample",
            "--domain",
            "tiger",
            "--kind",
            "reward",
            "--program",
            oracle,
            "--condition",
            "{\"state\": 1}",
        ],
        "field",
    );
}
