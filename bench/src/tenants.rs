//! `pomdp-coder-bench tenants`: one user cannot take the server down for the others. A victim
//! user plays Tiger sessions (a plan and a step per turn) against a server process of this
//! binary, first alone, then while an attacker, at once: keeps distribution requests of a
//! program that spins through its fuel at the sample limit in flight, registers domains with
//! distinct `api.rs` (each a rustc build), opens connections that never finish their headers,
//! and asks for the distribution of a program whose every output is a large distinct value (an
//! output-size bomb). Printed: the victim's rate and p99 alone and under attack, the server's
//! peak memory, the CPU it spends once the attacker has gone, and what each abusive request got
//! back. The server's request budget is set short (`--budget`) so the budget's errors are seen
//! within the run.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

use parking_lot::Mutex;
use serde::Serialize;
use serde_json::{json, Value};
use tokio::io::AsyncWriteExt;

use crate::service::{create_user, percentile, start_server_with, Server};

/// A Tiger observation program that spins on every call (about as long as its fuel allows) and
/// makes a continuous draw, so its distributions are sampled call after call.
const SPINNER: &str = r#"
fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {
    let mut x = (rng.uniform(0.0, 1.0) * 1.0e9) as u64 | 1;
    for _ in 0..2_000_000u32 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
    }
    match (action, x % 2) {
        (Action::Listen, 0) if next_state.tiger_location == 0 => Observation::HearLeft,
        (Action::Listen, _) => Observation::HearRight,
        _ => Observation::None,
    }
}
"#;

/// An initial program of the `blob` test domain whose every state is 512 KiB of bytes with a
/// random prefix: every sample a new, large outcome.
const BOMB: &str = r#"
fn initial_func(_empty_state: &State, rng: &mut Rng) -> State {
    let x = rng.uniform(0.0, 1.0);
    let mut data = x.to_le_bytes().to_vec();
    data.resize(524288, 7);
    State { data }
}
"#;

/// The victim's turns: latencies (ms) of plan-and-step pairs, and failures.
#[derive(Default)]
struct Turns {
    latencies: Vec<f64>,
    failures: Vec<String>,
}

/// What the victim saw in one phase.
#[derive(Clone, Debug, Serialize)]
pub struct VictimReport {
    pub pairs: usize,
    pub pairs_per_second: f64,
    pub p50_ms: f64,
    pub p99_ms: f64,
    pub failures: usize,
    pub failure_samples: Vec<String>,
}

/// The whole run.
#[derive(Clone, Debug, Serialize)]
pub struct TenantsReport {
    pub budget_seconds: u64,
    pub alone: VictimReport,
    pub attacked: VictimReport,
    pub p99_ratio: f64,
    pub rate_ratio: f64,
    pub peak_memory_mib: f64,
    /// The server's CPU (percent of one core) in the first and the second two seconds after
    /// the attacker went away.
    pub cpu_after_percent: [f64; 2],
    /// Each abusive request kind → its answers (status and code) with counts.
    pub abusive: BTreeMap<String, BTreeMap<String, usize>>,
}

/// `clients` victim clients playing Tiger for `duration`: each session planned and stepped
/// until it ends, then closed.
async fn victim(base: &str, token: &str, clients: usize, duration: Duration) -> VictimReport {
    let client = reqwest::Client::new();
    let turns = Arc::new(Mutex::new(Turns::default()));
    let deadline = Instant::now() + duration;
    let started = Instant::now();
    let tasks: Vec<_> = (0..clients)
        .map(|c| {
            let (client, base, token, turns) = (
                client.clone(),
                base.to_string(),
                token.to_string(),
                turns.clone(),
            );
            tokio::spawn(async move {
                let mut seed = c as u64 * 1_000_003;
                while Instant::now() < deadline {
                    seed += 1;
                    if let Err(e) = play(&client, &base, &token, seed, deadline, &turns).await {
                        turns.lock().failures.push(e);
                    }
                }
            })
        })
        .collect();
    for task in tasks {
        let _ = task.await;
    }
    let seconds = started.elapsed().as_secs_f64();
    let turns = std::mem::take(&mut *turns.lock());
    let mut sorted = turns.latencies.clone();
    sorted.sort_by(f64::total_cmp);
    VictimReport {
        pairs: sorted.len(),
        pairs_per_second: sorted.len() as f64 / seconds,
        p50_ms: percentile(&sorted, 0.5),
        p99_ms: percentile(&sorted, 0.99),
        failures: turns.failures.len(),
        failure_samples: turns.failures.into_iter().take(5).collect(),
    }
}

/// One Tiger session played to its end (or the deadline), its pairs timed into `turns`.
async fn play(
    client: &reqwest::Client,
    base: &str,
    token: &str,
    seed: u64,
    deadline: Instant,
    turns: &Mutex<Turns>,
) -> Result<(), String> {
    let body = json!({"domain": "tiger", "world": {"seed": seed}, "seed": seed, "particles": 1000});
    let session = send(
        client,
        reqwest::Method::POST,
        &format!("{base}/v1/sessions"),
        token,
        Some(body),
    )
    .await?;
    let id = session["id"].as_str().ok_or("no session id")?.to_string();
    let played = async {
        while Instant::now() < deadline {
            let t = Instant::now();
            let plan = format!("{base}/v1/sessions/{id}/plan");
            let plan = send(client, reqwest::Method::POST, &plan, token, Some(json!({}))).await?;
            let step = json!({"action": plan["action"]});
            let url = format!("{base}/v1/sessions/{id}/step");
            let answer = send(client, reqwest::Method::POST, &url, token, Some(step)).await?;
            turns
                .lock()
                .latencies
                .push(t.elapsed().as_secs_f64() * 1000.0);
            if answer["ended"] == true {
                break;
            }
        }
        Ok::<_, String>(())
    }
    .await;
    // Closed however the episode went, so the victim's open sessions stay few.
    let url = format!("{base}/v1/sessions/{id}");
    let _ = client.delete(url).bearer_auth(token).send().await;
    if played.is_err() {
        // A client that failed waits a moment before its next session, as a script would.
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    played
}

/// A request that must succeed: its JSON, or what went wrong.
async fn send(
    client: &reqwest::Client,
    method: reqwest::Method,
    url: &str,
    token: &str,
    body: Option<Value>,
) -> Result<Value, String> {
    let mut request = client.request(method, url).bearer_auth(token);
    if let Some(body) = body {
        request = request.json(&body);
    }
    let response = request.send().await.map_err(|e| format!("{url}: {e}"))?;
    let status = response.status();
    let text = response.text().await.map_err(|e| e.to_string())?;
    if !status.is_success() {
        return Err(format!("{url}: {status} {text}"));
    }
    serde_json::from_str(&text).map_err(|e| format!("{url}: {e}"))
}

/// Counts one answer of an abusive request kind.
fn tally(abusive: &Mutex<BTreeMap<String, BTreeMap<String, usize>>>, kind: &str, answer: String) {
    *abusive
        .lock()
        .entry(kind.to_string())
        .or_default()
        .entry(answer)
        .or_default() += 1;
}

/// An answer as "STATUS code" (or the transport error).
async fn answer_of(response: Result<reqwest::Response, reqwest::Error>) -> String {
    match response {
        Ok(r) => {
            let status = r.status().as_u16();
            let body: Value = r.json().await.unwrap_or(Value::Null);
            let code = body["code"]
                .as_str()
                .or(body["outcome"].as_str())
                .unwrap_or("");
            format!("{status} {code}").trim().to_string()
        }
        Err(e) if e.is_timeout() => "client timeout".to_string(),
        Err(_) => "connection error".to_string(),
    }
}

type Abusive = Arc<Mutex<BTreeMap<String, BTreeMap<String, usize>>>>;

/// The attacker's programs and domain, made before the attack.
struct Arms {
    spinner: String,
    bomb: String,
}

async fn arm(base: &str, token: &str, project: &Path) -> anyhow::Result<Arms> {
    let client = reqwest::Client::new();
    let program = |domain: &str, kind: &str, source: &str, dataset: Option<&str>| json!({"domain": domain, "kind": kind, "source": source, "dataset": dataset});
    let url = format!("{base}/v1/programs");
    let spinner = send(
        &client,
        reqwest::Method::POST,
        &url,
        token,
        Some(program("tiger", "observation", SPINNER, None)),
    )
    .await
    .map_err(anyhow::Error::msg)?;
    let blob = project.join("tests/domains/blob");
    let read = |file: &str| std::fs::read_to_string(blob.join(file));
    let files = json!({"domain_toml": read("domain.toml")?, "api": read("api.rs")?, "oracle": read("oracle.rs")?});
    send(
        &client,
        reqwest::Method::POST,
        &format!("{base}/v1/domains"),
        token,
        Some(files),
    )
    .await
    .map_err(anyhow::Error::msg)?;
    let step = json!({"state": {"data": [1]}, "action": "WAIT", "observation": {"size": 1},
                      "reward": 0.0, "done": true, "next_state": {"data": [1]}});
    let dataset = send(
        &client,
        reqwest::Method::POST,
        &format!("{base}/v1/datasets"),
        token,
        Some(json!({"domain": "blob", "episodes": [[step]]})),
    )
    .await
    .map_err(anyhow::Error::msg)?;
    let bomb = send(
        &client,
        reqwest::Method::POST,
        &url,
        token,
        Some(program("blob", "initial", BOMB, dataset["id"].as_str())),
    )
    .await
    .map_err(anyhow::Error::msg)?;
    let id = |v: &Value| v["id"].as_str().unwrap_or_default().to_string();
    Ok(Arms {
        spinner: id(&spinner),
        bomb: id(&bomb),
    })
}

/// The attack, until `stop`: six spinning distributions in flight, domain registrations with
/// distinct APIs, connections that trickle their headers, and the output-size bomb.
fn attack(
    kinds: &[String],
    base: &str,
    token: &str,
    arms: &Arms,
    project: &Path,
    abusive: &Abusive,
) -> Vec<tokio::task::JoinHandle<()>> {
    let client = reqwest::Client::new();
    let mut tasks = Vec::new();
    let spin = json!({"condition": {"next_state": {"tiger_location": 0}, "action": "LISTEN"}, "samples": 100000});
    let on = |kind: &str| kinds.iter().any(|k| k == kind || k == "all");
    for _ in 0..if on("spin") { 6 } else { 0 } {
        let (client, url, token, body, abusive) = (
            client.clone(),
            format!("{base}/v1/programs/{}/distribution", arms.spinner),
            token.to_string(),
            spin.clone(),
            abusive.clone(),
        );
        tasks.push(tokio::spawn(async move {
            loop {
                let answer = answer_of(
                    client
                        .post(&url)
                        .bearer_auth(&token)
                        .json(&body)
                        .send()
                        .await,
                )
                .await;
                tally(&abusive, "spinning distribution, 100000 samples", answer);
            }
        }));
    }
    let api =
        std::fs::read_to_string(project.join("tests/domains/blob/api.rs")).unwrap_or_default();
    let toml =
        std::fs::read_to_string(project.join("tests/domains/blob/domain.toml")).unwrap_or_default();
    for n in 0..if on("register") { 4 } else { 0 } {
        let (client, url, token, abusive) = (
            client.clone(),
            format!("{base}/v1/domains"),
            token.to_string(),
            abusive.clone(),
        );
        let (api, toml) = (api.clone(), toml.clone());
        tasks.push(tokio::spawn(async move {
            for round in 0.. {
                // A distinct api.rs each time: a library rustc has to build.
                let name = format!("blob{n}x{round}");
                let files = json!({
                    "domain_toml": toml.replacen("name = \"blob\"", &format!("name = \"{name}\""), 1),
                    "api": format!("{api}\npub const TAG: u32 = {};\n", n * 1000 + round),
                });
                let answer = answer_of(client.post(&url).bearer_auth(&token).json(&files).send().await).await;
                tally(&abusive, "domain registration, distinct api.rs", answer);
            }
        }));
    }
    let address = base.trim_start_matches("http://").to_string();
    for _ in 0..if on("trickle") { 50 } else { 0 } {
        let (address, abusive) = (address.clone(), abusive.clone());
        tasks.push(tokio::spawn(async move {
            loop {
                let answer = trickle(&address).await;
                tally(&abusive, "connection trickling its headers", answer);
            }
        }));
    }
    if !on("bomb") {
        return tasks;
    }
    let (url, token, abusive) = (
        format!("{base}/v1/programs/{}/distribution", arms.bomb),
        token.to_string(),
        abusive.clone(),
    );
    tasks.push(tokio::spawn(async move {
        loop {
            let body = json!({"condition": {}, "samples": 100000});
            let answer = answer_of(
                client
                    .post(&url)
                    .bearer_auth(&token)
                    .json(&body)
                    .send()
                    .await,
            )
            .await;
            tally(
                &abusive,
                "output-size bomb, 512 KiB distinct outputs, 100000 samples",
                answer,
            );
        }
    }));
    tasks
}

/// A connection that sends its headers a byte a second: how it ended and after how long.
async fn trickle(address: &str) -> String {
    let Ok(mut stream) = tokio::net::TcpStream::connect(address).await else {
        return "connect refused".to_string();
    };
    let start = Instant::now();
    for byte in b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-Slow: "
        .iter()
        .cycle()
    {
        if stream.write_all(&[*byte]).await.is_err() {
            return format!("closed by the server after {} s", start.elapsed().as_secs());
        }
        tokio::time::sleep(Duration::from_secs(1)).await;
    }
    unreachable!("the cycle never ends")
}

/// The CPU time (user + system) of process `pid` so far.
fn cpu_of(pid: u32) -> Duration {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
    let fields: Vec<&str> = stat
        .rsplit(')')
        .next()
        .unwrap_or("")
        .split_whitespace()
        .collect();
    let ticks = |i: usize| {
        fields
            .get(i)
            .and_then(|v| v.parse::<u64>().ok())
            .unwrap_or(0)
    };
    // After the command's name: state is field 0, utime 11, stime 12 (in clock ticks).
    let hz = 100.0; // sysconf(_SC_CLK_TCK) on Linux
    Duration::from_secs_f64((ticks(11) + ticks(12)) as f64 / hz)
}

/// The peak resident memory of process `pid` (VmHWM), in MiB.
fn peak_of(pid: u32) -> f64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

/// Runs the benchmark: `seconds` alone and `seconds` under attack, `clients` victim clients.
pub fn run(
    attacks: &[String],
    data: &Path,
    project: &Path,
    clients: usize,
    seconds: u64,
    budget: u64,
    json_out: bool,
) -> anyhow::Result<()> {
    std::fs::create_dir_all(data)?;
    let data = std::path::absolute(data)?;
    let (victim_token, attacker_token) = (
        create_user(&data, "victim")?,
        create_user(&data, "attacker")?,
    );
    let budget_arg = budget.to_string();
    let server: Server = start_server_with(
        &data,
        &[
            "--max-sessions",
            "1000",
            "--request-budget",
            &budget_arg,
            "--max-domains",
            "1000",
        ],
    )?;
    let rt = tokio::runtime::Runtime::new()?;
    let report = rt.block_on(async {
        let base = server.base.clone();
        let arms = arm(&base, &attacker_token, project).await?;
        // Warm up: the oracle is compiled once per data folder.
        let _ = victim(&base, &victim_token, 1, Duration::from_secs(2)).await;
        let alone = victim(&base, &victim_token, clients, Duration::from_secs(seconds)).await;
        let abusive: Abusive = Arc::default();
        let attackers = attack(attacks, &base, &attacker_token, &arms, project, &abusive);
        // Let the attack build up before the victim measures.
        tokio::time::sleep(Duration::from_secs(2)).await;
        let attacked = victim(&base, &victim_token, clients, Duration::from_secs(seconds)).await;
        // The attacker goes away: every one of its connections is dropped.
        for task in &attackers {
            task.abort();
        }
        for task in attackers {
            let _ = task.await;
        }
        let pid = server.child.id();
        let (c0, t0) = (cpu_of(pid), Instant::now());
        tokio::time::sleep(Duration::from_secs(2)).await;
        let (c1, t1) = (cpu_of(pid), Instant::now());
        tokio::time::sleep(Duration::from_secs(2)).await;
        let (c2, t2) = (cpu_of(pid), Instant::now());
        let percent =
            |a: Duration, b: Duration, t: Duration| 100.0 * (b - a).as_secs_f64() / t.as_secs_f64();
        let abusive = std::mem::take(&mut *abusive.lock());
        Ok::<_, anyhow::Error>(TenantsReport {
            budget_seconds: budget,
            p99_ratio: attacked.p99_ms / alone.p99_ms,
            rate_ratio: attacked.pairs_per_second / alone.pairs_per_second,
            alone,
            attacked,
            peak_memory_mib: peak_of(pid),
            cpu_after_percent: [percent(c0, c1, t1 - t0), percent(c1, c2, t2 - t1)],
            abusive,
        })
    })?;
    drop(server);
    print(&report, clients, seconds, json_out);
    Ok(())
}

fn print(report: &TenantsReport, clients: usize, seconds: u64, json_out: bool) {
    if json_out {
        println!(
            "{}",
            serde_json::to_string(report).expect("a report serializes")
        );
        return;
    }
    let phase = |name: &str, r: &VictimReport| {
        println!(
            "  {name:<13} {:>6.1} pairs/s   p50 {:>6.1} ms   p99 {:>6.1} ms   {} failures {:?}",
            r.pairs_per_second, r.p50_ms, r.p99_ms, r.failures, r.failure_samples
        );
    };
    println!("Victim: {clients} clients playing Tiger (plan + step), {seconds} s alone, {seconds} s under attack (server budget {} s):", report.budget_seconds);
    phase("alone", &report.alone);
    phase("under attack", &report.attacked);
    println!(
        "  p99 under attack / alone: {:.2}× (at most 3×)   rate under attack / alone: {:.2} (at least 0.5)",
        report.p99_ratio, report.rate_ratio
    );
    println!(
        "  server peak memory: {:.0} MiB (under 1024)",
        report.peak_memory_mib
    );
    println!(
        "  server CPU after the attacker left: {:.0} % in the first 2 s, {:.0} % in the next 2 s",
        report.cpu_after_percent[0], report.cpu_after_percent[1]
    );
    println!("What the abusive requests got back:");
    for (kind, answers) in &report.abusive {
        let shown: Vec<String> = answers.iter().map(|(a, n)| format!("{a} ×{n}")).collect();
        println!("  {kind}: {}", shown.join(", "));
    }
}
