//! `pomdp-coder-bench workers`: one LLM-free experiment grid played by one process on SQLite,
//! by one process on PostgreSQL, and by 1, 2, 3… worker processes on PostgreSQL (one job each),
//! each PostgreSQL run in a fresh database of its own on the server named, every run on the same
//! data folder (so after the untimed warm-up every run finds the compiled guests cached). It prints each run's wall
//! time, the speed-up of N workers against one, PostgreSQL's against SQLite's for one process,
//! and whether every run's `results.csv` equals the SQLite run's.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

use anyhow::{anyhow, ensure};
use serde_json::json;

use pomdp_coder::store::Store;

/// What the bench runs.
pub struct Grid {
    pub domains: String,
    pub seeds: usize,
    pub episodes: usize,
    pub workers: Vec<usize>,
}

/// One timed run.
struct Run {
    label: String,
    processes: usize,
    seconds: f64,
    same_results: bool,
}

pub fn bench_workers(
    data: &Path,
    postgres: &str,
    grid: Grid,
    json_out: bool,
) -> anyhow::Result<()> {
    std::fs::create_dir_all(data)?;
    let data = std::path::absolute(data)?;
    let exe = crate::product_binary()?;
    let rt = tokio::runtime::Runtime::new()?;
    let database = |label: &str| -> anyhow::Result<String> {
        let name = format!("bench_{label}_{}", uuid::Uuid::new_v4().simple());
        Ok(rt.block_on(Store::create_postgres_database(postgres, &name))?)
    };
    let grid_args = |episodes: usize, seeds: usize| -> Vec<String> {
        vec![
            "experiment".into(),
            "--domains".into(),
            grid.domains.clone(),
            "--methods".into(),
            "llm-free".into(),
            "--seeds".into(),
            seeds.to_string(),
            "--episodes".into(),
            episodes.to_string(),
            "--jobs".into(),
            "1".into(),
        ]
    };
    let experiment = |url: Option<&str>, args: &[String]| -> anyhow::Result<String> {
        let mut command = Command::new(&exe);
        command
            .args(args)
            .arg("--data")
            .arg(&data)
            .stderr(Stdio::piped());
        match url {
            Some(url) => command.env("POMDP_CODER_DATABASE_URL", url),
            None => command.env_remove("POMDP_CODER_DATABASE_URL"),
        };
        let out = command.output()?;
        ensure!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        Ok(String::from_utf8(out.stdout)?)
    };
    let results = |out: &Path| std::fs::read_to_string(out.join("results.csv"));

    // Untimed: compiles every domain's oracle and libraries into the shared caches.
    let out_of = |label: &str| data.join(format!("bench-workers-{label}-{}", std::process::id()));
    let mut args = grid_args(1, 1);
    args.extend(["--out".into(), out_of("warm-up").display().to_string()]);
    experiment(None, &args)?;

    let mut runs = Vec::new();
    let alone = out_of("sqlite");
    let mut args = grid_args(grid.episodes, grid.seeds);
    args.extend(["--out".into(), alone.display().to_string()]);
    let start = Instant::now();
    experiment(None, &args)?;
    let reference = results(&alone)?;
    runs.push(Run {
        label: "one process, SQLite".into(),
        processes: 1,
        seconds: start.elapsed().as_secs_f64(),
        same_results: true,
    });

    let out = out_of("postgres");
    let url = database("one")?;
    let mut args = grid_args(grid.episodes, grid.seeds);
    args.extend(["--out".into(), out.display().to_string()]);
    let start = Instant::now();
    experiment(Some(&url), &args)?;
    runs.push(Run {
        label: "one process, PostgreSQL".into(),
        processes: 1,
        seconds: start.elapsed().as_secs_f64(),
        same_results: results(&out)? == reference,
    });

    for &n in &grid.workers {
        let url = database(&format!("w{n}"))?;
        let mut args = grid_args(grid.episodes, grid.seeds);
        args.push("--queue-only".into());
        let id = experiment(Some(&url), &args)?.trim().to_string();
        let start = Instant::now();
        let mut children = Vec::new();
        for i in 0..n {
            children.push(
                Command::new(&exe)
                    .args(["worker", "--jobs", "1", "--until-idle", "--poll-ms", "100"])
                    .args(["--name", &format!("bench-{i}")])
                    .arg("--data")
                    .arg(&data)
                    .env("POMDP_CODER_DATABASE_URL", &url)
                    .stdout(Stdio::null())
                    .stderr(Stdio::null())
                    .spawn()?,
            );
        }
        for mut child in children {
            let status = child.wait()?;
            ensure!(status.success(), "a worker exited with {status}");
        }
        let seconds = start.elapsed().as_secs_f64();
        let out = out_of(&format!("workers-{n}"));
        experiment(
            Some(&url),
            &[
                "experiment".into(),
                "--resume".into(),
                id.clone(),
                "--out".into(),
                out.display().to_string(),
            ],
        )
        .map_err(|e| anyhow!("experiment {id} after the workers: {e}"))?;
        runs.push(Run {
            label: format!("{n} worker{}, PostgreSQL", if n == 1 { "" } else { "s" }),
            processes: n,
            seconds,
            same_results: results(&out)? == reference,
        });
    }

    let one_worker = runs.iter().find(|r| r.label.starts_with("1 worker"));
    if json_out {
        let rows: Vec<_> = runs
            .iter()
            .map(|r| {
                json!({
                    "run": r.label,
                    "processes": r.processes,
                    "seconds": r.seconds,
                    "speedup_over_one_worker": one_worker.map(|o| o.seconds / r.seconds),
                    "same_results_as_sqlite": r.same_results,
                })
            })
            .collect();
        println!(
            "{}",
            json!({
                "domains": grid.domains,
                "seeds": grid.seeds,
                "episodes": grid.episodes,
                "runs": rows,
                "postgres_over_sqlite_wall": runs[1].seconds / runs[0].seconds,
            })
        );
    } else {
        println!(
            "LLM-free grid: {} × {} seeds × {} episodes, one job a process:",
            grid.domains, grid.seeds, grid.episodes
        );
        for r in &runs {
            let speedup = one_worker
                .filter(|_| r.label.contains("worker"))
                .map(|o| format!("   {:.2}× one worker", o.seconds / r.seconds))
                .unwrap_or_default();
            println!(
                "  {:<26} {:>7.1} s{speedup}   results.csv {}",
                r.label,
                r.seconds,
                if r.same_results {
                    "= SQLite's"
                } else {
                    "DIFFERS from SQLite's"
                }
            );
        }
        println!(
            "  PostgreSQL against SQLite, one process: {:.2}× the wall time",
            runs[1].seconds / runs[0].seconds
        );
    }
    ensure!(
        runs.iter().all(|r| r.same_results),
        "a run's results.csv differs from the single SQLite process's"
    );
    Ok(())
}
