//! `pomdp-coder bench service`: the REST service under load, measured from outside. The server
//! runs as its own process (this binary's `serve`, on a free loopback port), so its resident
//! memory is its own; clients step Tiger sessions with the oracle model set over HTTP.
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

fn percentile(sorted: &[f64], q: f64) -> f64 {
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

struct Server {
    child: Child,
    base: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start_server(data: &Path) -> anyhow::Result<Server> {
    let exe = std::env::current_exe()?;
    let mut child = Command::new(exe)
        .args(["serve", "--addr", "127.0.0.1:0", "--max-sessions", "1000"])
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
    let exe = std::env::current_exe()?;
    let out = Command::new(&exe)
        .args(["admin", "create-user"])
        .arg(format!("bench-{}", std::process::id()))
        .arg("--data")
        .arg(&data)
        .output()?;
    anyhow::ensure!(
        out.status.success(),
        "creating the bench user failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let token = String::from_utf8(out.stdout)?.trim().to_string();
    let server = start_server(&data)?;
    let pid = server.child.id();
    let rt = tokio::runtime::Runtime::new()?;
    rt.block_on(async {
        let client = reqwest::Client::new();
        let auth = format!("Bearer {token}");
        // Warm up: the oracle is compiled once per data folder.
        let warm = client
            .post(format!("{}/v1/sessions", server.base))
            .header("authorization", &auth)
            .json(&json!({"domain": "tiger", "world": {"seed": 0}}))
            .send()
            .await?;
        anyhow::ensure!(warm.status() == 201, "warm-up session: {}", warm.text().await?);
        tokio::time::sleep(Duration::from_millis(500)).await;
        let idle = rss_of(pid);
        let report = load(&server.base, &token, clients, Duration::from_secs(seconds), 3000).await;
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
        if json_out {
            println!("{}", serde_json::to_string_pretty(&value)?);
        } else {
            println!("service benchmark: {clients} clients stepping Tiger sessions (3000 particles, oracle models, simulated world) for {seconds} s");
            println!("  steps: {} in {:.1} s = {:.0} steps/s; errors: {}", report.steps, report.seconds, report.steps_per_second, report.errors);
            println!("  step latency: p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms", report.p50_ms, report.p99_ms, report.max_ms);
            println!("  sessions played: {}", report.sessions);
            println!("  server resident memory: idle {idle:.1} MiB; with {open} open sessions and a learning run going {loaded:.1} MiB");
            for e in &report.error_samples {
                println!("  error: {e}");
            }
        }
        Ok::<_, anyhow::Error>(())
    })?;
    drop(server);
    Ok(())
}
