//! `pomdp-coder-bench service`: the REST service under load, measured from outside. The server
//! runs as its own process (this binary's `serve`, on a free loopback port), so its resident
//! memory is its own; clients step Tiger sessions with the oracle model set over HTTP, then, on a
//! fresh server with the default limits, play MiniGrid Lava episodes as a lab's script would;
//! then, on another fresh server, time one user's first program compile behind another user's
//! forty.
//!
//! [`load`] is also what the integration test runs against an in-process server.

use std::io::BufRead;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{anyhow, Context};
use serde::Serialize;
use serde_json::{json, Value};

/// What a load run measured.
#[derive(Clone, Debug, Serialize)]
pub struct LoadReport {
    pub clients: usize,
    pub seconds: f64,
    pub steps: usize,
    pub errors: usize,
    /// The first few error answers, for people.
    pub error_samples: Vec<String>,
    pub steps_per_second: f64,
    pub p50_ms: f64,
    pub p99_ms: f64,
    pub max_ms: f64,
    pub sessions: usize,
}

pub(crate) fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() as f64 - 1.0) * q).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

/// `clients` concurrent clients, each creating a Tiger session with a simulated world
/// (`particles` particles) and stepping LISTEN until it ends, then the next, for `duration`.
pub async fn load(
    base: &str,
    token: &str,
    clients: usize,
    duration: Duration,
    particles: usize,
) -> LoadReport {
    let client = reqwest::Client::builder()
        .pool_max_idle_per_host(clients)
        .timeout(Duration::from_secs(60))
        .build()
        .expect("an HTTP client");
    let started = Instant::now();
    let deadline = started + duration;
    let mut tasks = Vec::new();
    for c in 0..clients {
        let (client, base, token) = (client.clone(), base.to_string(), token.to_string());
        tasks.push(tokio::spawn(async move {
            let mut latencies = Vec::new();
            let mut errors = Vec::new();
            let mut sessions = 0usize;
            let mut seed = c as u64 * 1_000_003;
            'outer: while Instant::now() < deadline {
                seed += 1;
                let created = client
                    .post(format!("{base}/v1/sessions"))
                    .bearer_auth(&token)
                    .json(&json!({"domain": "tiger", "world": {"seed": seed}, "seed": seed, "particles": particles}))
                    .send()
                    .await;
                let id = match created {
                    Ok(r) if r.status() == 201 => r.json::<Value>().await.ok().and_then(|v| v["id"].as_str().map(String::from)),
                    Ok(r) => {
                        errors.push(format!("create: {} {}", r.status(), r.text().await.unwrap_or_default()));
                        None
                    }
                    Err(e) => {
                        errors.push(format!("create: {e}"));
                        None
                    }
                };
                let Some(id) = id else { continue };
                sessions += 1;
                loop {
                    if Instant::now() >= deadline {
                        break 'outer;
                    }
                    let t = Instant::now();
                    let answer = client
                        .post(format!("{base}/v1/sessions/{id}/step"))
                        .bearer_auth(&token)
                        .json(&json!({"action": "LISTEN"}))
                        .send()
                        .await;
                    match answer {
                        Ok(r) if r.status() == 200 => {
                            let body: Value = r.json().await.unwrap_or(Value::Null);
                            latencies.push(t.elapsed().as_secs_f64() * 1000.0);
                            if body["ended"] == true {
                                break;
                            }
                        }
                        Ok(r) => {
                            errors.push(format!("step: {} {}", r.status(), r.text().await.unwrap_or_default()));
                            break;
                        }
                        Err(e) => {
                            errors.push(format!("step: {e}"));
                            break;
                        }
                    }
                }
                // Close it, so open sessions stay under the per-user cap.
                let _ = client.delete(format!("{base}/v1/sessions/{id}")).bearer_auth(&token).send().await;
            }
            (latencies, errors, sessions)
        }));
    }
    report(clients, started, tasks).await
}

/// One HTTP call's status and JSON body (Null when it has none).
async fn call(
    client: &reqwest::Client,
    method: reqwest::Method,
    url: String,
    token: &str,
    body: Option<&Value>,
) -> Result<(u16, Value), String> {
    let mut request = client.request(method, url).bearer_auth(token);
    if let Some(body) = body {
        request = request.json(body);
    }
    let response = request.send().await.map_err(|e| e.to_string())?;
    let status = response.status().as_u16();
    let text = response.text().await.map_err(|e| e.to_string())?;
    Ok((
        status,
        serde_json::from_str(&text).unwrap_or(Value::String(text)),
    ))
}

/// `clients` concurrent clients playing MiniGrid Lava episodes the way a lab's script does: each
/// creates a session (oracle models, simulated world, the domain's planner settings), asks for a
/// plan and steps the planned action until the episode ends, then starts a new session without
/// deleting the ended one, for `duration`. The latencies are of plan-and-step pairs.
pub async fn load_lava(base: &str, token: &str, clients: usize, duration: Duration) -> LoadReport {
    let client = reqwest::Client::builder()
        .pool_max_idle_per_host(clients)
        .timeout(Duration::from_secs(60))
        .build()
        .expect("an HTTP client");
    let started = Instant::now();
    let deadline = started + duration;
    let mut tasks = Vec::new();
    for c in 0..clients {
        let (client, base, token) = (client.clone(), base.to_string(), token.to_string());
        tasks.push(tokio::spawn(async move {
            let (mut latencies, mut errors, mut sessions) = (Vec::new(), Vec::new(), 0usize);
            let mut seed = c as u64 * 1_000_003;
            'episodes: while Instant::now() < deadline {
                seed += 1;
                let create =
                    json!({"domain": "minigrid-lava", "world": {"seed": seed}, "seed": seed});
                let id = match call(
                    &client,
                    reqwest::Method::POST,
                    format!("{base}/v1/sessions"),
                    &token,
                    Some(&create),
                )
                .await
                {
                    Ok((201, v)) => v["id"].as_str().map(String::from),
                    Ok((status, v)) => {
                        errors.push(format!("create: {status} {v}"));
                        None
                    }
                    Err(e) => {
                        errors.push(format!("create: {e}"));
                        None
                    }
                };
                let Some(id) = id else {
                    // Do not spin on a refusal.
                    tokio::time::sleep(Duration::from_millis(50)).await;
                    continue;
                };
                sessions += 1;
                while Instant::now() < deadline {
                    let t = Instant::now();
                    let plan = match call(
                        &client,
                        reqwest::Method::POST,
                        format!("{base}/v1/sessions/{id}/plan"),
                        &token,
                        Some(&json!({})),
                    )
                    .await
                    {
                        Ok((200, plan)) => plan,
                        other => {
                            errors.push(format!("plan: {other:?}"));
                            continue 'episodes;
                        }
                    };
                    let step = json!({"action": plan["action"]});
                    match call(
                        &client,
                        reqwest::Method::POST,
                        format!("{base}/v1/sessions/{id}/step"),
                        &token,
                        Some(&step),
                    )
                    .await
                    {
                        Ok((200, answer)) => {
                            latencies.push(t.elapsed().as_secs_f64() * 1000.0);
                            if answer["ended"] == true {
                                continue 'episodes;
                            }
                        }
                        other => {
                            errors.push(format!("step: {other:?}"));
                            continue 'episodes;
                        }
                    }
                }
            }
            (latencies, errors, sessions)
        }));
    }
    report(clients, started, tasks).await
}

/// What a load client returns: each timed request's latency in ms, its errors, the sessions it
/// opened.
type ClientOutcome = (Vec<f64>, Vec<String>, usize);

/// The clients' outcomes gathered into one report, timed from `started`.
async fn report(
    clients: usize,
    started: Instant,
    tasks: Vec<tokio::task::JoinHandle<ClientOutcome>>,
) -> LoadReport {
    let mut latencies = Vec::new();
    let mut errors = Vec::new();
    let mut sessions = 0;
    for task in tasks {
        let (l, e, s) = task.await.expect("a load client");
        latencies.extend(l);
        errors.extend(e);
        sessions += s;
    }
    let seconds = started.elapsed().as_secs_f64();
    latencies.sort_by(|a, b| a.total_cmp(b));
    LoadReport {
        clients,
        seconds,
        steps: latencies.len(),
        errors: errors.len(),
        error_samples: errors.into_iter().take(5).collect(),
        steps_per_second: latencies.len() as f64 / seconds,
        p50_ms: percentile(&latencies, 0.50),
        p99_ms: percentile(&latencies, 0.99),
        max_ms: latencies.last().copied().unwrap_or(f64::NAN),
        sessions,
    }
}

/// Memory of the Lava scenario: `live` sessions created and each planned and stepped once, then
/// every session of the user (these and any others) deleted. Returns the resident MiB of `pid`
/// with them live.
async fn lava_sessions(base: &str, token: &str, pid: u32, live: usize) -> anyhow::Result<f64> {
    let client = reqwest::Client::new();
    for i in 0..live {
        let create =
            json!({"domain": "minigrid-lava", "world": {"seed": 5000 + i}, "seed": 5000 + i});
        let (status, session) = call(
            &client,
            reqwest::Method::POST,
            format!("{base}/v1/sessions"),
            token,
            Some(&create),
        )
        .await
        .map_err(|e| anyhow!(e))?;
        anyhow::ensure!(status == 201, "a Lava session: {status} {session}");
        let id = session["id"].as_str().unwrap_or_default();
        let (_, plan) = call(
            &client,
            reqwest::Method::POST,
            format!("{base}/v1/sessions/{id}/plan"),
            token,
            Some(&json!({})),
        )
        .await
        .map_err(|e| anyhow!(e))?;
        call(
            &client,
            reqwest::Method::POST,
            format!("{base}/v1/sessions/{id}/step"),
            token,
            Some(&json!({"action": plan["action"]})),
        )
        .await
        .map_err(|e| anyhow!(e))?;
    }
    Ok(rss_of(pid))
}

/// Deletes every open session of the user.
async fn delete_all(base: &str, token: &str) -> anyhow::Result<usize> {
    let client = reqwest::Client::new();
    let (_, list) = call(
        &client,
        reqwest::Method::GET,
        format!("{base}/v1/sessions"),
        token,
        None,
    )
    .await
    .map_err(|e| anyhow!(e))?;
    let ids: Vec<String> = list["sessions"]
        .as_array()
        .map(|s| {
            s.iter()
                .filter_map(|v| v["id"].as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    for id in &ids {
        call(
            &client,
            reqwest::Method::DELETE,
            format!("{base}/v1/sessions/{id}"),
            token,
            None,
        )
        .await
        .map_err(|e| anyhow!(e))?;
    }
    Ok(ids.len())
}

/// What the Lava scenario measured.
#[derive(Clone, Debug, Serialize)]
pub struct LavaReport {
    pub load: LoadReport,
    pub idle_rss_mib: f64,
    pub rss_mib_with_live_sessions: f64,
    pub live_sessions: usize,
    pub rss_mib_at_the_end: f64,
    pub rss_mib_after_deleting_all: f64,
    pub sessions_deleted: usize,
}

/// The Lava scenario on a fresh server (default limits but the session cap of the bench user).
fn lava(data: &Path, token: &str, clients: usize, seconds: u64) -> anyhow::Result<LavaReport> {
    let server = start_server_with(data, &[])?;
    let pid = server.child.id();
    let rt = tokio::runtime::Runtime::new()?;
    let report = rt.block_on(async {
        let base = &server.base;
        // Warm up: the oracle is compiled once per data folder.
        let client = reqwest::Client::new();
        let (status, warm) = call(
            &client,
            reqwest::Method::POST,
            format!("{base}/v1/sessions"),
            token,
            Some(&json!({"domain": "minigrid-lava", "world": {"seed": 0}})),
        )
        .await
        .map_err(|e| anyhow!(e))?;
        anyhow::ensure!(status == 201, "warm-up Lava session: {warm}");
        delete_all(base, token).await?;
        tokio::time::sleep(Duration::from_millis(500)).await;
        let idle = rss_of(pid);
        let live = 60;
        let with_live = lava_sessions(base, token, pid, live).await?;
        delete_all(base, token).await?;
        let load = load_lava(base, token, clients, Duration::from_secs(seconds)).await;
        let at_end = rss_of(pid);
        let deleted = delete_all(base, token).await?;
        // Memory is given back after a close at most once a second.
        tokio::time::sleep(Duration::from_millis(1500)).await;
        Ok::<_, anyhow::Error>(LavaReport {
            load,
            idle_rss_mib: idle,
            rss_mib_with_live_sessions: with_live,
            live_sessions: live,
            rss_mib_at_the_end: at_end,
            rss_mib_after_deleting_all: rss_of(pid),
            sessions_deleted: deleted,
        })
    })?;
    drop(server);
    Ok(report)
}

/// What the compile-fairness scenario measured: one user's first program compile answered
/// alone, and again while another user has `heavy` compiles in flight.
#[derive(Clone, Debug, Serialize)]
pub struct CompileReport {
    pub heavy_submissions: usize,
    /// The other user's single submission on an otherwise idle server (compile and score).
    pub alone_ms: f64,
    /// The same kind of submission sent while the heavy user's are queued.
    pub behind_heavy_ms: f64,
    /// How long the heavy user's submissions took, all of them.
    pub heavy_total_ms: f64,
    pub heavy_errors: usize,
}

/// A Tiger observation program that no other submission shares (so it misses the artifact
/// cache and is compiled): the oracle's source with a distinct comment.
fn distinct_program(oracle: &str, tag: &str) -> Value {
    json!({"domain": "tiger", "kind": "observation", "source": format!("{oracle}\n// {tag}\n")})
}

/// The compile-fairness scenario on a fresh server with the default limits (2 compile slots):
/// `heavy` submissions from one user in flight at once, and a second user's first submission
/// sent half a second later; that one's answer time against the same submission alone.
fn compiles(
    data: &Path,
    token: &str,
    other_token: &str,
    heavy: usize,
) -> anyhow::Result<CompileReport> {
    let oracle = std::fs::read_to_string(
        pomdp_coder::edge::config::Config::new(data)
            .project_dir
            .join("domains/tiger/oracle.rs"),
    )?;
    let server = start_server_with(data, &[])?;
    let rt = tokio::runtime::Runtime::new()?;
    let report = rt.block_on(async {
        let base = server.base.clone();
        let client = reqwest::Client::new();
        let url = format!("{base}/v1/programs");
        let submit = |token: String, body: Value| {
            let (client, url) = (client.clone(), url.clone());
            async move {
                let t = Instant::now();
                let answer = call(&client, reqwest::Method::POST, url, &token, Some(&body)).await;
                (answer, t.elapsed().as_secs_f64() * 1000.0)
            }
        };
        // Warm up: the SDK and Tiger's library are built once per data folder.
        let nonce = std::process::id();
        for (who, t) in [("warm-a", token), ("warm-b", other_token)] {
            let (answer, _) = submit(
                t.to_string(),
                distinct_program(&oracle, &format!("{who} {nonce}")),
            )
            .await;
            match answer {
                Ok((201, _)) => {}
                other => anyhow::bail!("warm-up submission: {other:?}"),
            }
        }
        let (answer, alone_ms) = submit(
            other_token.to_string(),
            distinct_program(&oracle, &format!("alone {nonce}")),
        )
        .await;
        anyhow::ensure!(
            matches!(answer, Ok((201, _))),
            "a submission alone: {answer:?}"
        );
        let started = Instant::now();
        let heavy_tasks: Vec<_> = (0..heavy)
            .map(|i| {
                tokio::spawn(submit(
                    token.to_string(),
                    distinct_program(&oracle, &format!("heavy {i} {nonce}")),
                ))
            })
            .collect();
        tokio::time::sleep(Duration::from_millis(500)).await;
        let (answer, behind_heavy_ms) = submit(
            other_token.to_string(),
            distinct_program(&oracle, &format!("behind {nonce}")),
        )
        .await;
        anyhow::ensure!(
            matches!(answer, Ok((201, _))),
            "a submission behind the heavy user's: {answer:?}"
        );
        let mut heavy_errors = 0;
        for task in heavy_tasks {
            if !matches!(task.await?.0, Ok((201, _))) {
                heavy_errors += 1;
            }
        }
        Ok::<_, anyhow::Error>(CompileReport {
            heavy_submissions: heavy,
            alone_ms,
            behind_heavy_ms,
            heavy_total_ms: started.elapsed().as_secs_f64() * 1000.0,
            heavy_errors,
        })
    })?;
    drop(server);
    Ok(report)
}

/// The resident memory of process `pid`, in MiB.
fn rss_of(pid: u32) -> f64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        .map(|kb| kb / 1024.0)
        .unwrap_or(f64::NAN)
}

pub(super) struct Server {
    pub(super) child: Child,
    pub(super) base: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start_server(data: &Path) -> anyhow::Result<Server> {
    start_server_with(data, &["--max-sessions", "1000"])
}

/// Tiger steps per second and latency under `clients` clients, through a server on SQLite in
/// `data`, then through one on the PostgreSQL database `postgres`; the ratio of the two.
pub fn compare_stores(
    data: &Path,
    postgres: &str,
    clients: usize,
    seconds: u64,
    json_out: bool,
) -> anyhow::Result<()> {
    std::fs::create_dir_all(data)?;
    let data = std::path::absolute(data)?;
    let url = format!("--database={postgres}");
    let mut reports = Vec::new();
    for (backend, extra) in [("sqlite", None), ("postgres", Some(url.as_str()))] {
        let extra: Vec<&str> = extra.into_iter().collect();
        let token = create_user_with(&data, "bench", &extra)?;
        let server = start_server_with(&data, &[&["--max-sessions", "1000"], &extra[..]].concat())?;
        let rt = tokio::runtime::Runtime::new()?;
        let report = rt.block_on(async {
            // Warm up: the oracle is compiled once per data folder.
            let warm = reqwest::Client::new()
                .post(format!("{}/v1/sessions", server.base))
                .bearer_auth(&token)
                .json(&json!({"domain": "tiger", "world": {"seed": 0}}))
                .send()
                .await?;
            anyhow::ensure!(
                warm.status() == 201,
                "warm-up session: {}",
                warm.text().await?
            );
            Ok(load(
                &server.base,
                &token,
                clients,
                Duration::from_secs(seconds),
                3000,
            )
            .await)
        })?;
        anyhow::ensure!(
            report.errors == 0,
            "{backend}: {} errors, e.g. {:?}",
            report.errors,
            report.error_samples
        );
        reports.push((backend, report));
    }
    let ratio = reports[1].1.steps_per_second / reports[0].1.steps_per_second;
    if json_out {
        let rows: Vec<Value> = reports
            .iter()
            .map(|(backend, r)| json!({"backend": backend, "load": r}))
            .collect();
        println!(
            "{}",
            json!({"backends": rows, "postgres_over_sqlite": ratio})
        );
    } else {
        println!(
            "Tiger sessions, {clients} clients, {seconds} s on each backend (one server process):"
        );
        for (backend, r) in &reports {
            println!(
                "  {backend:<8} {:>7.0} steps/s   p50 {:>6.1} ms   p99 {:>6.1} ms   {} sessions",
                r.steps_per_second, r.p50_ms, r.p99_ms, r.sessions
            );
        }
        println!("  PostgreSQL against SQLite: {ratio:.2}× the steps per second");
    }
    Ok(())
}

/// The server with `args` beyond its address and data folder (the defaults otherwise).
pub(crate) fn start_server_with(data: &Path, args: &[&str]) -> anyhow::Result<Server> {
    let exe = crate::product_binary()?;
    let mut child = Command::new(exe)
        .args(["serve", "--addr", "127.0.0.1:0"])
        .args(args)
        .arg("--data")
        .arg(data)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .context("starting the server")?;
    let mut line = String::new();
    std::io::BufReader::new(child.stdout.take().expect("piped")).read_line(&mut line)?;
    let base = line
        .trim()
        .strip_prefix("listening on ")
        .ok_or_else(|| anyhow!("the server printed {line:?}"))?
        .to_string();
    Ok(Server { child, base })
}

/// The benchmark: idle memory, steps per second and latency under `clients` clients, memory with
/// `open` sessions open and a learning run going.
pub fn run(
    data: &Path,
    clients: usize,
    seconds: u64,
    open: usize,
    json_out: bool,
) -> anyhow::Result<()> {
    std::fs::create_dir_all(data)?;
    let data = std::path::absolute(data)?;
    let token = create_user(&data, "bench")?;
    let server = start_server(&data)?;
    let rt = tokio::runtime::Runtime::new()?;
    let tiger = rt.block_on(tiger_sessions(
        &server, &token, clients, seconds, open, json_out,
    ))?;
    drop(server);
    let lava = lava(&data, &token, clients, seconds)?;
    let other_token = create_user(&data, "bench-other")?;
    let compiles = compiles(&data, &token, &other_token, HEAVY_COMPILES)?;
    if json_out {
        println!(
            "{}",
            serde_json::to_string_pretty(
                &json!({"tiger": tiger, "minigrid_lava": lava, "compiles": compiles})
            )?
        );
    } else {
        print_lava(&lava, clients, seconds);
        print_compiles(&compiles);
    }
    Ok(())
}

/// Tiger on `server`: idle memory, steps per second and latency under `clients` clients for
/// `seconds`, then memory with `open` sessions open and a (tabular) learning run going. The
/// figures (printed too, without `json_out`).
async fn tiger_sessions(
    server: &Server,
    token: &str,
    clients: usize,
    seconds: u64,
    open: usize,
    json_out: bool,
) -> anyhow::Result<Value> {
    let pid = server.child.id();
    let client = reqwest::Client::new();
    let auth = format!("Bearer {token}");
    // Warm up: the oracle is compiled once per data folder.
    let warm = client
        .post(format!("{}/v1/sessions", server.base))
        .header("authorization", &auth)
        .json(&json!({"domain": "tiger", "world": {"seed": 0}}))
        .send()
        .await?;
    anyhow::ensure!(
        warm.status() == 201,
        "warm-up session: {}",
        warm.text().await?
    );
    tokio::time::sleep(Duration::from_millis(500)).await;
    let idle = rss_of(pid);
    let report = load(
        &server.base,
        token,
        clients,
        Duration::from_secs(seconds),
        3000,
    )
    .await;
    // Memory with `open` sessions open and a (tabular) learning run going.
    let dataset: Value = client
        .post(format!("{}/v1/datasets", server.base))
        .header("authorization", &auth)
        .json(&json!({"domain": "minigrid-empty", "demos": true}))
        .send()
        .await?
        .json()
        .await?;
    let run = client
        .post(format!("{}/v1/learning-runs", server.base))
        .header("authorization", &auth)
        .json(&json!({"dataset_id": dataset["id"], "proposer": "tabular"}))
        .send()
        .await?;
    let learning = run.status().as_u16();
    for i in 0..open {
        client
            .post(format!("{}/v1/sessions", server.base))
            .header("authorization", &auth)
            .json(&json!({"domain": "tiger", "world": {"seed": i}}))
            .send()
            .await?;
    }
    let loaded = rss_of(pid);
    let value = json!({
        "load": report,
        "idle_rss_mib": idle,
        "rss_mib_with_open_sessions_and_a_learning_run": loaded,
        "open_sessions": open,
        "learning_run_started": learning == 201,
    });
    if !json_out {
        println!("service benchmark: {clients} clients stepping Tiger sessions (3000 particles, oracle models, simulated world) for {seconds} s");
        println!(
            "  steps: {} in {:.1} s = {:.0} steps/s; errors: {}",
            report.steps, report.seconds, report.steps_per_second, report.errors
        );
        println!(
            "  step latency: p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms",
            report.p50_ms, report.p99_ms, report.max_ms
        );
        println!("  sessions played: {}", report.sessions);
        println!("  server resident memory: idle {idle:.1} MiB; with {open} open sessions and a learning run going {loaded:.1} MiB");
        for e in &report.error_samples {
            println!("  error: {e}");
        }
    }
    Ok(value)
}

/// Prints the MiniGrid Lava figures.
fn print_lava(lava: &LavaReport, clients: usize, seconds: u64) {
    let l = &lava.load;
    println!("MiniGrid Lava: {clients} clients playing episodes (plan, then step the planned action, to the end; a new session per episode, ended ones not deleted; oracle models, simulated world, the domain's planner settings; default server limits) for {seconds} s");
    println!(
        "  plan-and-step pairs: {} in {:.1} s = {:.0} pairs/s; errors: {}; sessions played: {}",
        l.steps, l.seconds, l.steps_per_second, l.errors, l.sessions
    );
    println!(
        "  pair latency: p50 {:.1} ms, p99 {:.1} ms, max {:.1} ms",
        l.p50_ms, l.p99_ms, l.max_ms
    );
    println!(
        "  server resident memory: idle {:.1} MiB; with {} live sessions (each planned and stepped once) {:.1} MiB; at the end of the run {:.1} MiB; after deleting all {} sessions {:.1} MiB",
        lava.idle_rss_mib, lava.live_sessions, lava.rss_mib_with_live_sessions, lava.rss_mib_at_the_end, lava.sessions_deleted, lava.rss_mib_after_deleting_all
    );
    for e in &l.error_samples {
        println!("  error: {e}");
    }
}

/// Prints the compile scenario's figures.
fn print_compiles(c: &CompileReport) {
    println!("Compiles: one user's {} program submissions in flight at once, another user's first submission sent 0.5 s later (default limits: 2 compile slots)", c.heavy_submissions);
    println!(
        "  the other user's submission: {:.0} ms behind them, {:.0} ms alone ({:.2}x); the {} took {:.1} s, {} failed",
        c.behind_heavy_ms,
        c.alone_ms,
        c.behind_heavy_ms / c.alone_ms,
        c.heavy_submissions,
        c.heavy_total_ms / 1000.0,
        c.heavy_errors
    );
}

/// Submissions the heavy user of the compile scenario has in flight at once.
const HEAVY_COMPILES: usize = 40;

/// A new user `prefix-PID` in the data folder, by the `admin create-user` command; its token.
pub(crate) fn create_user(data: &Path, prefix: &str) -> anyhow::Result<String> {
    create_user_with(data, prefix, &[])
}

/// [`create_user`] with more arguments (a `--database`).
fn create_user_with(data: &Path, prefix: &str, args: &[&str]) -> anyhow::Result<String> {
    let out = Command::new(crate::product_binary()?)
        .args(["admin", "create-user"])
        .arg(format!("{prefix}-{}", std::process::id()))
        .arg("--data")
        .arg(data)
        .args(args)
        .output()?;
    anyhow::ensure!(
        out.status.success(),
        "creating the bench user failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    Ok(String::from_utf8(out.stdout)?.trim().to_string())
}
