//! Shared test setup: configs, the built-in Tiger domain, programs, and helpers to score.

use std::path::PathBuf;
use std::sync::{Arc, OnceLock};

use guest_sdk::ModelKind;
use pomdp_coder::app::evaluate;
use pomdp_coder::domain::dataset::{self, Episode, WireStep};
use pomdp_coder::domain::Domain;
use pomdp_coder::edge::config::Config;
use pomdp_coder::guest::builder::{ProgramBuilder, ProgramFailure};
use pomdp_coder::guest::outcomes::Effort;
use pomdp_coder::guest::sandbox::RunFailure;
use pomdp_coder::logic::coverage::CoverageReport;

/// Where every test (and every test run) shares the guest SDK's cargo build.
pub fn guest_target_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("guest-target")
}

/// A fresh data folder for this test process; the guest SDK's cargo build is shared.
pub fn config() -> Config {
    let data = tempfile::Builder::new()
        .prefix("pomdp-coder-test-")
        .tempdir_in(env!("CARGO_TARGET_TMPDIR"))
        .expect("temp data folder")
        .keep();
    let mut config = Config::new(data);
    config.guest_target_dir = guest_target_dir();
    config.database_url = test_database();
    config
}

/// The variable naming a PostgreSQL server for the tests (a URL to any database on it, e.g.
/// `postgres://postgres:secret@localhost:5432/postgres`): when set, every test [`config`] runs
/// on PostgreSQL, in a database of its own made fresh on that server; when unset, on SQLite.
pub const TEST_POSTGRES: &str = "POMDP_CODER_TEST_POSTGRES";

/// A fresh, empty PostgreSQL database's URL on the [`TEST_POSTGRES`] server, when one is set.
pub fn test_database() -> Option<String> {
    let server = std::env::var(TEST_POSTGRES)
        .ok()
        .filter(|s| !s.is_empty())?;
    let name = format!("test_{}", uuid::Uuid::new_v4().simple());
    // On a thread of its own: callers may be inside a runtime already, or outside any.
    let url = std::thread::spawn(move || {
        tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .unwrap()
            .block_on(pomdp_coder::store::Store::create_postgres_database(
                &server, &name,
            ))
            .unwrap_or_else(|e| panic!("{TEST_POSTGRES}={server}: {e}"))
    })
    .join()
    .expect("the test database is made");
    Some(url)
}

/// The `pomdp-coder` binary as a command, with `data` as its data folder.
pub fn cli(data: &std::path::Path) -> std::process::Command {
    let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_pomdp-coder"));
    command.env("POMDP_CODER_DATA", data);
    command.env("POMDP_CODER_GUEST_TARGET", guest_target_dir());
    command
}

/// The `pomdp-coder` binary as a command on `config`'s data folder and database (its
/// PostgreSQL database, when the tests run on one).
pub fn cli_on(config: &Config) -> std::process::Command {
    let mut command = cli(&config.data_dir);
    if let Some(url) = &config.database_url {
        command.env("POMDP_CODER_DATABASE_URL", url);
    }
    command
}

/// The programs every sandbox test shares (one engine, one compiler, one cache).
pub fn programs() -> &'static ProgramBuilder {
    static PROGRAMS: OnceLock<ProgramBuilder> = OnceLock::new();
    PROGRAMS.get_or_init(|| ProgramBuilder::new(&config().guest()).expect("programs"))
}

/// The repository's root (prompts/, domains/).
pub fn project_dir() -> PathBuf {
    config_dirs().project_dir
}

pub fn tiger() -> Domain {
    builtin("tiger")
}

/// A built-in domain, found through the registry as every command and route finds it.
pub fn builtin(name: &str) -> Domain {
    let config = config_dirs();
    let registry = pomdp_coder::domain::registry::Registry::new(
        config.domains_dir(),
        config.data_dir.join("no-user-domains"),
    );
    (*registry
        .builtin(name)
        .unwrap_or_else(|e| panic!("{name}: {e}")))
    .clone()
}

fn config_dirs() -> Config {
    Config::new(std::env::temp_dir())
}

pub fn oracle_source(domain: &Domain) -> String {
    std::fs::read_to_string(domain.oracle_path()).expect("oracle.rs")
}

/// The domain's demonstrations, parsed and encoded.
pub async fn demos(domain: &Domain) -> (Vec<Episode>, Vec<Vec<WireStep>>) {
    let text = std::fs::read_to_string(domain.demos_path()).expect("demos.jsonl");
    let episodes = dataset::parse_jsonl(&text).expect("demos parse");
    let codec = programs().codec(&domain.api).await.expect("codec");
    let mut codec = codec.instantiate(0).expect("codec instance");
    let wire = dataset::encode(&mut codec, &episodes, &[]).expect("demos encode");
    (episodes, wire)
}

/// What scoring a candidate gave.
#[derive(Debug)]
pub enum Scored {
    Built(Result<CoverageReport, RunFailure>),
    Failed(ProgramFailure),
}

impl Scored {
    pub fn report(self) -> CoverageReport {
        match self {
            Scored::Built(Ok(r)) => r,
            other => panic!("expected a coverage report, got {other:?}"),
        }
    }

    pub fn run_failure(self) -> RunFailure {
        match self {
            Scored::Built(Err(f)) => f,
            other => panic!("expected a run failure, got {other:?}"),
        }
    }

    pub fn build_failure(self) -> ProgramFailure {
        match self {
            Scored::Failed(f) => f,
            other => panic!("expected a build failure, got {other:?}"),
        }
    }
}

/// Builds `source` as a `kind` program of Tiger and scores it on Tiger's demonstrations.
pub async fn score(programs: &ProgramBuilder, source: &str, kind: ModelKind) -> Scored {
    let domain = tiger();
    let (_, wire) = demos(&domain).await;
    let built = programs
        .build(&domain.api, source, &[kind])
        .await
        .expect("the compiler itself works");
    match built.program {
        Err(f) => Scored::Failed(f),
        Ok(program) => {
            let effort = Effort {
                paths: 4096,
                samples: domain.samples_for(kind) as u32,
                seed: 7,
            };
            let wire = Arc::new(wire);
            let result = tokio::task::spawn_blocking(move || {
                evaluate::coverage(&program, kind, &wire, effort)
            })
            .await
            .expect("scoring thread");
            Scored::Built(result)
        }
    }
}

/// The Python of the tests' virtual environment (`openapi-spec-validator` and the generated
/// client's dependencies, from `clients/python/test-requirements.txt`): `POMDP_CODER_TEST_VENV`,
/// else `target/tmp/python-venv`, created on first use (`.ci/run` makes it before the tests).
pub fn python() -> PathBuf {
    static VENV: OnceLock<PathBuf> = OnceLock::new();
    VENV.get_or_init(|| {
        let dir = std::env::var_os("POMDP_CODER_TEST_VENV")
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("python-venv"));
        let python = dir.join("bin/python");
        let requirements = project_dir().join("clients/python/test-requirements.txt");
        let ready = dir.join(".requirements");
        let wanted = std::fs::read_to_string(&requirements).expect("test-requirements.txt");
        if std::fs::read_to_string(&ready).ok().as_deref() != Some(wanted.as_str()) {
            let run = |command: &mut std::process::Command| {
                let out = command.output().expect("python3 runs");
                assert!(
                    out.status.success(),
                    "{command:?}: {}",
                    String::from_utf8_lossy(&out.stderr)
                );
            };
            run(std::process::Command::new("python3")
                .args(["-m", "venv"])
                .arg(&dir));
            run(std::process::Command::new(&python)
                .args(["-m", "pip", "install", "-q", "-r"])
                .arg(&requirements));
            std::fs::write(&ready, wanted).expect("mark the venv ready");
        }
        python
    })
    .clone()
}

/// The tests' Python with this checkout's generated client and `pomdp-coder-gym` installed
/// (without dependencies: the environment has them), once per test process, so that tests
/// running at once do not reinstall them under each other.
pub fn python_with_clients() -> PathBuf {
    static INSTALLED: OnceLock<PathBuf> = OnceLock::new();
    INSTALLED
        .get_or_init(|| {
            let python = python();
            let clients = project_dir().join("clients/python");
            let out = std::process::Command::new(&python)
                .args([
                    "-m",
                    "pip",
                    "install",
                    "-q",
                    "--no-deps",
                    "--no-build-isolation",
                ])
                .arg("--force-reinstall")
                .arg(clients.join("pomdp-coder-client"))
                .arg(clients.join("pomdp-coder-gym"))
                .output()
                .expect("pip runs");
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            python
        })
        .clone()
}

/// A Tiger observation program as an LLM writes one: prose, the API's `State` restated and a
/// method on it (an inherent `impl` on an API type, which cannot compile as written), in
/// fences. Every entry of untrusted source reads it as a reply is read.
pub const LLM_STYLE_TIGER_OBSERVATION: &str = r#"Listening is right 85% of the time.

```rust
pub struct State {
    pub tiger_location: u8,
}

impl State {
    fn is_left(&self) -> bool {
        self.tiger_location == 0
    }
}

fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {
    match action {
        Action::Listen => {
            if next_state.is_left() == rng.bernoulli(0.85) {
                Observation::HearLeft
            } else {
                Observation::HearRight
            }
        }
        _ => Observation::None,
    }
}
```
"#;

/// Whether `reading` (a JSON array of changes) holds `action` on `item`.
pub fn reading_has(reading: &serde_json::Value, action: &str, item: &str) -> bool {
    reading
        .as_array()
        .is_some_and(|r| r.iter().any(|c| c["action"] == action && c["item"] == item))
}

/// A learning run's settings for a row stored directly (the smallest that read back).
pub fn run_settings() -> pomdp_coder::store::run_settings::RunSettings {
    serde_json::from_value(serde_json::json!({
        "budget": 1, "smoothing": 1.0, "seed": 0, "proposer": "tabular"
    }))
    .unwrap()
}
