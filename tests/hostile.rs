//! Bad and hostile candidates through the real compile and run path: each gets its precise
//! outcome and message, the process stays up, and the next candidate runs normally.

use std::time::Duration;

use guest_sdk::ModelKind;
use pomdp_coder::guest::builder::ProgramBuilder;
use pomdp_coder::guest::sandbox::RunFailure;

use crate::support::{self, programs, score, tiger};

const OBS: ModelKind = ModelKind::Observation;

/// An observation model whose body is `body` (with `next_state`, `action`, `rng` in scope).
fn obs(body: &str) -> String {
    format!(
        "fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {{\n\
         let _ = (next_state, action, &rng);\n{body}\n}}\n"
    )
}

async fn rejected(source: &str, mention: &str) {
    let failure = score(programs(), source, OBS).await.build_failure();
    assert_eq!(failure.outcome().name(), "rejected", "{failure:?}");
    let text = failure.diagnostics();
    assert!(text.contains(mention), "expected `{mention}` in: {text}");
    // Every construct with a place names its line (a missing function has no place).
    assert!(
        text.starts_with("line ")
            || text.starts_with("missing function")
            || text.starts_with("the source is"),
        "a rejection names its line: {text}"
    );
}

#[tokio::test]
async fn host_file_and_environment_macros_are_rejected_wherever_they_hide() {
    rejected(
        &obs("let _s = include_str!(\"/etc/passwd\"); Observation::None"),
        "include_str!",
    )
    .await;
    rejected(
        &obs("let _b = include_bytes!(\"/etc/passwd\"); Observation::None"),
        "include_bytes!",
    )
    .await;
    rejected(
        &format!("include!(\"/etc/passwd\");\n{}", obs("Observation::None")),
        "include!",
    )
    .await;
    rejected(
        &format!(
            "macro_rules! sneak {{ () => {{ include_str!(\"/etc/passwd\") }} }}\n{}",
            obs("let _s = sneak!(); Observation::None")
        ),
        "macro_rules!",
    )
    .await;
    rejected(
        &obs("let _s = core::include_str!(\"/etc/passwd\"); Observation::None"),
        "include_str",
    )
    .await;
    rejected(
        &format!(
            "#[doc = include_str!(\"/etc/passwd\")]\n{}",
            obs("Observation::None")
        ),
        "include_str",
    )
    .await;
    rejected(&obs("let _h = env!(\"HOME\"); Observation::None"), "env!").await;
    rejected(
        &obs("let _k = option_env!(\"LLM_API_KEY\"); Observation::None"),
        "option_env!",
    )
    .await;
    rejected(
        &obs("let _v = vec![include_str!(\"/etc/passwd\")]; Observation::None"),
        "include_str!",
    )
    .await;
}

#[tokio::test]
async fn escapes_from_the_language_and_the_abi_are_rejected() {
    rejected(
        &format!(
            "#[path = \"/etc/passwd\"]\nmod x;\n{}",
            obs("Observation::None")
        ),
        "path",
    )
    .await;
    rejected(
        &obs("unsafe { std::hint::unreachable_unchecked() }"),
        "unsafe",
    )
    .await;
    rejected(
        &format!(
            "#[no_mangle]\npub fn pc_run() {{}}\n{}",
            obs("Observation::None")
        ),
        "no_mangle",
    )
    .await;
    rejected(
        &format!(
            "extern \"C\" {{ fn abort(); }}\n{}",
            obs("Observation::None")
        ),
        "extern",
    )
    .await;
    rejected(
        &format!("extern crate std as s;\n{}", obs("Observation::None")),
        "extern crate",
    )
    .await;
}

#[tokio::test]
async fn malformed_candidates_are_rejected_with_their_line() {
    rejected("fn observation_func(\n  oops", "syntax error").await;
    rejected("fn helper() {\n    let x = ;\n}", "line 2").await;
    rejected(
        "fn transition_func(s: &State, a: Action, r: &mut Rng) -> State { *s }",
        "observation_func",
    )
    .await;
    rejected(
        "fn observation_func(s: &State, r: &mut Rng) -> Observation { Observation::None }",
        "observation_func",
    )
    .await;
    let huge = format!("// {}\n{}", "x".repeat(4 << 20), obs("Observation::None"));
    rejected(&huge, "over the limit of 262144 bytes").await;
}

#[tokio::test]
async fn a_wrong_signature_is_a_compile_error_that_gives_the_expected_one() {
    let source = "fn observation_func(next_state: State, action: Action, rng: &mut Rng) -> Observation {\n    Observation::None\n}\n";
    let failure = score(programs(), source, OBS).await.build_failure();
    assert_eq!(failure.outcome().name(), "compile_error");
    let text = failure.diagnostics();
    assert!(text.contains(ModelKind::Observation.signature()), "{text}");
    assert!(text.contains("candidate.rs"), "{text}");
}

#[tokio::test]
async fn a_type_error_points_at_the_candidates_own_line() {
    let source = "fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {\n    let x: u8 = \"three\";\n    Observation::None\n}\n";
    let failure = score(programs(), source, OBS).await.build_failure();
    assert_eq!(failure.outcome().name(), "compile_error");
    let text = failure.diagnostics();
    assert!(text.contains("candidate.rs:2:"), "{text}");
    assert!(text.contains("mismatched types"), "{text}");
    assert!(
        !text.contains("/tmp"),
        "no host paths in diagnostics: {text}"
    );
}

async fn fails_at_run(body: &str) -> RunFailure {
    score(programs(), &obs(body), OBS).await.run_failure()
}

#[tokio::test]
async fn runaway_programs_stop_with_their_own_outcome() {
    let f = fails_at_run("loop {}").await;
    assert!(
        matches!(f, RunFailure::OutOfFuel(_) | RunFailure::TimedOut(_)),
        "{f:?}"
    );

    let recursion = "fn deep(n: u64) -> u64 { if n == u64::MAX { 0 } else { deep(n + 1).wrapping_add(deep(n + 2)) } }\n";
    let source = format!(
        "{recursion}{}",
        obs("if deep(0) > 0 { Observation::None } else { Observation::HearLeft }")
    );
    let f = score(programs(), &source, OBS).await.run_failure();
    assert!(
        matches!(&f, RunFailure::Trapped(m) if m.contains("stack")),
        "{f:?}"
    );

    let f = fails_at_run("let v = std::hint::black_box(vec![1u8; 1 << 30]); if v[12345] == 1 { Observation::None } else { Observation::HearLeft }").await;
    assert!(matches!(f, RunFailure::OutOfMemory(_)), "{f:?}");

    let source = format!(
        "static TABLE: [u8; 256 << 20] = [0; 256 << 20];\n{}",
        obs("if std::hint::black_box(&TABLE)[next_state.tiger_location as usize] == 0 { Observation::None } else { Observation::HearLeft }")
    );
    // wasm-ld writes the zeroed table into the module, so the output-size limit stops rustc.
    let f = score(programs(), &source, OBS).await.build_failure();
    assert_eq!(f.outcome().name(), "compile_limit", "{f:?}");
    assert!(f.diagnostics().contains("output size limit"), "{f:?}");
}

#[tokio::test]
async fn panics_carry_their_message() {
    let f = fails_at_run("panic!(\"the model gave up\")").await;
    assert!(
        matches!(&f, RunFailure::Panicked(m) if m.contains("the model gave up")),
        "{f:?}"
    );

    let f = fails_at_run("let nothing: Option<Observation> = None; nothing.unwrap()").await;
    assert!(
        matches!(&f, RunFailure::Panicked(m) if m.contains("unwrap")),
        "{f:?}"
    );

    let f = fails_at_run("let d = next_state.tiger_location as u32 * 0; if 10 / d > 1 { Observation::None } else { Observation::HearLeft }").await;
    assert!(
        matches!(&f, RunFailure::Panicked(m) if m.contains("divide by zero")),
        "{f:?}"
    );

    let f =
        fails_at_run("if rng.bernoulli(1.5) { Observation::None } else { Observation::HearLeft }")
            .await;
    assert!(
        matches!(&f, RunFailure::Panicked(m) if m.contains("bernoulli")),
        "{f:?}"
    );
}

#[tokio::test]
async fn a_compile_that_never_ends_is_stopped_and_the_next_one_runs() {
    let mut config = support::config();
    config.limits.compile_timeout = Duration::from_secs(3);
    let programs = ProgramBuilder::new(&config.guest()).unwrap();
    // Const evaluation that never finishes (rustc's lint against it is capped for candidates).
    let source = format!(
        "const SPIN: u64 = {{ let mut i = 0u64; while i < u64::MAX {{ i = i.wrapping_add(1) % 7; }} i }};\n{}",
        obs("if SPIN == 3 { Observation::None } else { Observation::HearLeft }")
    );
    let started = std::time::Instant::now();
    let failure = score(&programs, &source, OBS).await.build_failure();
    assert_eq!(failure.outcome().name(), "compile_limit", "{failure:?}");
    assert!(failure.diagnostics().contains("time limit"));
    assert!(started.elapsed() < Duration::from_secs(20));
    // The compiler is free again, and a good candidate goes through.
    let report = score(&programs, &support::oracle_source(&tiger()), OBS)
        .await
        .report();
    assert_eq!(report.coverage, Some(1.0));
}

#[tokio::test]
async fn after_every_kind_of_failure_the_next_candidate_runs_normally() {
    for body in ["loop {}", "panic!(\"x\")", "let v = std::hint::black_box(vec![1u8; 1 << 30]); if v[1] == 1 { Observation::None } else { Observation::HearLeft }"] {
        let _ = fails_at_run(body).await;
        let report = score(programs(), &support::oracle_source(&tiger()), OBS).await.report();
        assert_eq!(report.coverage, Some(1.0));
    }
}
