//! `pomdp-coder-bench workers`: one LLM-free experiment grid played by one process on SQLite,
//! by one process on PostgreSQL, and by 1, 2, 3… worker processes on PostgreSQL (one job each),
//! each PostgreSQL run in a fresh database of its own on the server named, every run on the same
//! data folder (so after the untimed warm-up every run finds the compiled guests cached). It prints each run's wall
//! time, the speed-up of N workers against one, PostgreSQL's against SQLite's for one process,
//! and whether every run's `results.csv` equals the SQLite run's.

use std::path::{Path, PathBuf};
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

/// What every run of the workers benchmark works with.
struct Bench<'a> {
    /// The data folder every run shares (absolute).
    data: PathBuf,
    /// The product binary.
    exe: PathBuf,
    rt: tokio::runtime::Runtime,
    postgres: &'a str,
    grid: &'a Grid,
}

impl Bench<'_> {
    /// A fresh PostgreSQL database for the run `label`: its URL.
    fn database(&self, label: &str) -> anyhow::Result<String> {
        let name = format!("bench_{label}_{}", uuid::Uuid::new_v4().simple());
        Ok(self
            .rt
            .block_on(Store::create_postgres_database(self.postgres, &name))?)
    }

    /// `experiment` with the grid's domains and LLM-free methods, `seeds` × `episodes`, one
    /// job.
    fn grid_args(&self, episodes: usize, seeds: usize) -> Vec<String> {
        vec![
            "experiment".into(),
            "--domains".into(),
            self.grid.domains.clone(),
            "--methods".into(),
            "llm-free".into(),
            "--seeds".into(),
            seeds.to_string(),
            "--episodes".into(),
            episodes.to_string(),
            "--jobs".into(),
            "1".into(),
        ]
    }

    /// Runs the product binary with `args` on the data folder, on the database at `url` (none:
    /// SQLite): its stdout.
    fn experiment(&self, url: Option<&str>, args: &[String]) -> anyhow::Result<String> {
        let mut command = Command::new(&self.exe);
        command
            .args(args)
            .arg("--data")
            .arg(&self.data)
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
    }

    /// The output folder of the run `label`.
    fn out_of(&self, label: &str) -> PathBuf {
        self.data
            .join(format!("bench-workers-{label}-{}", std::process::id()))
    }

    /// The grid by one process (`--out` into the run `label`'s folder) on the database at
    /// `url` (none: SQLite), timed.
    fn one_process(&self, url: Option<&str>, label: &str) -> anyhow::Result<(PathBuf, f64)> {
        let out = self.out_of(label);
        let mut args = self.grid_args(self.grid.episodes, self.grid.seeds);
        args.extend(["--out".into(), out.display().to_string()]);
        let start = Instant::now();
        self.experiment(url, &args)?;
        Ok((out, start.elapsed().as_secs_f64()))
    }

    /// The grid queued on a fresh database and played by `n` worker processes, timed until the
    /// last exits; then its outputs written. The output folder and the seconds.
    fn workers(&self, n: usize) -> anyhow::Result<(PathBuf, f64)> {
        let url = self.database(&format!("w{n}"))?;
        let mut args = self.grid_args(self.grid.episodes, self.grid.seeds);
        args.push("--queue-only".into());
        let id = self.experiment(Some(&url), &args)?.trim().to_string();
        let start = Instant::now();
        let mut children = Vec::new();
        for i in 0..n {
            children.push(
                Command::new(&self.exe)
                    .args(["worker", "--jobs", "1", "--until-idle", "--poll-ms", "100"])
                    .args(["--name", &format!("bench-{i}")])
                    .arg("--data")
                    .arg(&self.data)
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
        let out = self.out_of(&format!("workers-{n}"));
        self.experiment(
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
        Ok((out, seconds))
    }
}

/// A run's `results.csv`.
fn results(out: &Path) -> std::io::Result<String> {
    std::fs::read_to_string(out.join("results.csv"))
}

/// Runs the workers benchmark: an untimed warm-up, the grid by one process on SQLite and on
/// PostgreSQL, then by each number of workers; fails if any run's results differ from SQLite's.
pub fn bench_workers(
    data: &Path,
    postgres: &str,
    grid: Grid,
    json_out: bool,
) -> anyhow::Result<()> {
    std::fs::create_dir_all(data)?;
    let bench = Bench {
        data: std::path::absolute(data)?,
        exe: crate::product_binary()?,
        rt: tokio::runtime::Runtime::new()?,
        postgres,
        grid: &grid,
    };

    // Untimed: compiles every domain's oracle and libraries into the shared caches.
    let mut args = bench.grid_args(1, 1);
    args.extend([
        "--out".into(),
        bench.out_of("warm-up").display().to_string(),
    ]);
    bench.experiment(None, &args)?;

    let mut runs = Vec::new();
    let (alone, seconds) = bench.one_process(None, "sqlite")?;
    let reference = results(&alone)?;
    runs.push(Run {
        label: "one process, SQLite".into(),
        processes: 1,
        seconds,
        same_results: true,
    });
    let url = bench.database("one")?;
    let (out, seconds) = bench.one_process(Some(&url), "postgres")?;
    runs.push(Run {
        label: "one process, PostgreSQL".into(),
        processes: 1,
        seconds,
        same_results: results(&out)? == reference,
    });
    for &n in &grid.workers {
        let (out, seconds) = bench.workers(n)?;
        runs.push(Run {
            label: format!("{n} worker{}, PostgreSQL", if n == 1 { "" } else { "s" }),
            processes: n,
            seconds,
            same_results: results(&out)? == reference,
        });
    }
    print_runs(&grid, &runs, json_out);
    ensure!(
        runs.iter().all(|r| r.same_results),
        "a run's results.csv differs from the single SQLite process's"
    );
    Ok(())
}

/// Prints the runs: each one's wall time, speed-up against one worker and whether its results
/// equal SQLite's, and PostgreSQL's wall time against SQLite's (one JSON object with
/// `json_out`).
fn print_runs(grid: &Grid, runs: &[Run], json_out: bool) {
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
        for r in runs {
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
}
