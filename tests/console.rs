//! The web console in a real browser: headless Chromium driven over WebDriver (`chromedriver`,
//! through the `fantoccini` client), against the real server on loopback with real SQLite, the
//! LLM a fake on loopback (`fake_llm`). Each test signs in (or uses local mode), works the pages
//! as a person would (clicks, keys), checks what the page shows against what the API answers,
//! and ends by checking that the browser logged no console error (a Content-Security-Policy
//! violation, a failed script, a failed request all log one). Each page is also worked by
//! keyboard alone: WebDriver key actions (Tab, Shift+Tab, Enter, Space, arrows) reach and operate
//! its controls, and every control reached shows a visible focus ring.
//!
//! The tests need Debian's `chromium` and `chromium-driver` packages; without them they fail,
//! saying what to install (`.ci/run` installs them).

use std::os::unix::process::CommandExt;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use fantoccini::actions::{InputSource, KeyAction, KeyActions};
use fantoccini::elements::Element;
use fantoccini::key::Key;
use fantoccini::{Client, ClientBuilder, Locator};
use pomdp_coder::edge::http::Options;
use pomdp_coder::llm::client::LlmConfig;
use serde_json::{json, Value};

use crate::fake_llm::{Behaviour, FakeLlm};
use crate::http::TestApp;
use crate::learning::{reply, RIGHT_OBSERVATION, WRONG_OBSERVATION};
use crate::support;

/// One browser at a time: the machine's cores are shared with the rest of the suite.
static ONE_BROWSER: tokio::sync::Mutex<()> = tokio::sync::Mutex::const_new(());

fn find_program(names: &[&str]) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|dir| names.iter().map(move |n| dir.join(n)))
        .find(|p| p.is_file())
}

/// A chromedriver child process and a headless Chromium session in it.
struct Browser {
    client: Client,
    driver: Child,
    driver_url: String,
    _turn: tokio::sync::MutexGuard<'static, ()>,
}

impl Drop for Browser {
    /// Kills chromedriver's whole process group: the browser it started too, which would
    /// otherwise outlive the test (no test closes its WebDriver session).
    fn drop(&mut self) {
        if let Ok(group) = libc::pid_t::try_from(self.driver.id()) {
            // SAFETY: signals the group this test made for its own chromedriver (see `start`).
            unsafe {
                libc::kill(-group, libc::SIGKILL);
            }
        }
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}

impl Browser {
    async fn start() -> Browser {
        let turn = ONE_BROWSER.lock().await;
        let chromium = find_program(&["chromium", "chromium-browser", "google-chrome"]).expect(
            "the console tests need a Chromium browser: install Debian's `chromium` and \
             `chromium-driver` packages (`apt-get install -y chromium chromium-driver`)",
        );
        let chromedriver = find_program(&["chromedriver"]).expect(
            "the console tests need `chromedriver`: install Debian's `chromium-driver` package \
             (`apt-get install -y chromium chromium-driver`)",
        );
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap()
            .port();
        let driver = Command::new(&chromedriver)
            .arg(format!("--port={port}"))
            // A group of its own, so that dropping the browser ends everything it started.
            .process_group(0)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|e| panic!("{} does not start: {e}", chromedriver.display()));
        let driver_url = format!("http://127.0.0.1:{port}");
        let deadline = Instant::now() + Duration::from_secs(30);
        while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
            assert!(Instant::now() < deadline, "chromedriver never listened");
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
        let mut capabilities = serde_json::Map::new();
        capabilities.insert(
            "goog:chromeOptions".into(),
            json!({
                "binary": chromium,
                "args": ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                         "--window-size=1400,1100", "--no-first-run", "--disable-extensions"],
            }),
        );
        capabilities.insert("goog:loggingPrefs".into(), json!({"browser": "ALL"}));
        let client = ClientBuilder::new(hyper_util::client::legacy::connect::HttpConnector::new())
            .capabilities(capabilities)
            .connect(&driver_url)
            .await
            .expect("a Chromium session over WebDriver");
        Browser {
            client,
            driver,
            driver_url,
            _turn: turn,
        }
    }

    /// Evaluates `expression` in the page.
    async fn eval(&self, expression: &str) -> Value {
        self.client
            .execute(&format!("return ({expression});"), vec![])
            .await
            .unwrap_or_else(|e| panic!("{expression}: {e}"))
    }

    /// Waits until `expression` is truthy in the page, failing with `what` after 90 s.
    async fn until(&self, expression: &str, what: &str) {
        let deadline = Instant::now() + Duration::from_secs(90);
        loop {
            let value = self
                .client
                .execute(&format!("return Boolean({expression});"), vec![])
                .await;
            if matches!(value, Ok(Value::Bool(true))) {
                return;
            }
            if Instant::now() > deadline {
                let text = self.eval("document.body.innerText").await;
                panic!("never {what} ({expression}); the page says:\n{text}");
            }
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
    }

    async fn find(&self, css: &str) -> Element {
        // A live update may redraw the page between the check and the find: look again.
        for _ in 0..50 {
            self.until(
                &format!("document.querySelector({css:?})"),
                &format!("found {css}"),
            )
            .await;
            match self.client.find(Locator::Css(css)).await {
                Ok(element) => return element,
                Err(_) => tokio::time::sleep(Duration::from_millis(100)).await,
            }
        }
        panic!("{css} was found in the page but never by WebDriver");
    }

    /// Clicks the element `css` names, again if the page redrew it in between (live updates
    /// replace nodes).
    async fn click(&self, css: &str) {
        self.act(css, None).await
    }

    /// Types `keys` into the element `css` names (again if the page redrew it in between).
    async fn keys(&self, css: &str, keys: &str) {
        self.act(css, Some(keys)).await
    }

    async fn act(&self, css: &str, keys: Option<&str>) {
        for _ in 0..20 {
            let element = self.find(css).await;
            let done = match keys {
                None => element.click().await,
                Some(keys) => element.send_keys(keys).await,
            };
            match done {
                Ok(()) => return,
                Err(fantoccini::error::CmdError::Standard(e))
                    if e.error == fantoccini::error::ErrorStatus::StaleElementReference =>
                {
                    tokio::time::sleep(Duration::from_millis(100)).await
                }
                Err(e) => panic!("{css}: {e}"),
            }
        }
        panic!("{css} kept being redrawn");
    }

    /// Presses `keys` together (e.g. Shift and Tab) as WebDriver key actions: they go to
    /// whatever has the focus, as a person's keyboard does.
    async fn press(&self, keys: &[Key]) {
        let mut actions = KeyActions::new("keyboard".to_string());
        for key in keys {
            actions = actions.then(KeyAction::Down {
                value: char::from(*key),
            });
        }
        for key in keys.iter().rev() {
            actions = actions.then(KeyAction::Up {
                value: char::from(*key),
            });
        }
        self.client.perform_actions(actions).await.unwrap();
    }

    /// Types `text` into whatever has the focus, a key action per character.
    async fn type_text(&self, text: &str) {
        let mut actions = KeyActions::new("keyboard".to_string());
        for c in text.chars() {
            actions = actions
                .then(KeyAction::Down { value: c })
                .then(KeyAction::Up { value: c });
        }
        self.client.perform_actions(actions).await.unwrap();
    }

    /// Whether the focused element matches `css`.
    async fn focused(&self, css: &str) -> bool {
        self.eval(&format!(
            "Boolean(document.activeElement && document.activeElement.matches({css:?}))"
        ))
        .await
            == json!(true)
    }

    /// Presses Tab (Shift+Tab when `back`) until the focus is on the element `css` names, and
    /// checks that the focus shows: the focused element draws an outline.
    async fn tab_to(&self, css: &str) {
        self.tab_towards(css, false).await
    }

    async fn shift_tab_to(&self, css: &str) {
        self.tab_towards(css, true).await
    }

    async fn tab_towards(&self, css: &str, back: bool) {
        self.find(css).await;
        for _ in 0..120 {
            if self.focused(css).await {
                let ring = self
                    .eval(
                        "(() => { const s = getComputedStyle(document.activeElement);                          return s.outlineStyle !== 'none' && parseFloat(s.outlineWidth) >= 2; })()",
                    )
                    .await;
                assert_eq!(
                    ring,
                    json!(true),
                    "{css} has the focus but shows no focus ring"
                );
                return;
            }
            if back {
                self.press(&[Key::Shift, Key::Tab]).await;
            } else {
                self.press(&[Key::Tab]).await;
            }
        }
        let at = self
            .eval("document.activeElement && document.activeElement.outerHTML.slice(0, 200)")
            .await;
        panic!("the Tab key never reached {css}; the focus is on {at}");
    }

    /// With a `<select>` focused, presses Home and then the down arrow until `value` is chosen.
    async fn choose_by_keys(&self, value: &str) {
        self.press(&[Key::Home]).await;
        for _ in 0..40 {
            if self.eval("document.activeElement.value").await == json!(value) {
                return;
            }
            self.press(&[Key::Down]).await;
        }
        panic!("the arrow keys never chose {value}");
    }

    /// Sets a form control's value from the test (for texts too long to type), as an `input`
    /// event tells the page.
    async fn set_value(&self, css: &str, value: &str) {
        self.find(css).await;
        self.eval(&format!(
            "(() => {{ const e = document.querySelector({css:?}); e.value = {};              e.dispatchEvent(new Event('input')); return true; }})()",
            serde_json::to_string(value).unwrap()
        ))
        .await;
    }

    /// The text `css`'s element shows, read in the page in one step: a handle found first could
    /// go stale if a live update redrew the element before its text was asked for.
    async fn text(&self, css: &str) -> String {
        loop {
            self.find(css).await;
            let text = self
                .eval(&format!(
                    "(() => {{ const e = document.querySelector({css:?}); return e ? e.innerText : null; }})()"
                ))
                .await;
            if let Value::String(text) = text {
                return text.trim().to_string();
            }
        }
    }

    /// The browser's console messages at level SEVERE (errors) since the last call.
    async fn console_errors(&self) -> Vec<String> {
        let session = self.client.session_id().await.unwrap().expect("a session");
        let answer: Value = reqwest::Client::new()
            .post(format!("{}/session/{session}/se/log", self.driver_url))
            .json(&json!({"type": "browser"}))
            .send()
            .await
            .expect("chromedriver answers")
            .json()
            .await
            .expect("a JSON answer");
        answer["value"]
            .as_array()
            .unwrap_or_else(|| panic!("chromedriver's log answer: {answer}"))
            .iter()
            .filter(|entry| entry["level"] == "SEVERE")
            .map(|entry| entry["message"].as_str().unwrap_or_default().to_string())
            .collect()
    }

    async fn assert_no_console_errors(&self) {
        self.assert_no_console_errors_but(&[]).await
    }

    /// As `assert_no_console_errors`, but for the errors that contain one of `expected` (the
    /// browser logs every error answer of a request, also one the test provoked on purpose).
    async fn assert_no_console_errors_but(&self, expected: &[&str]) {
        let errors: Vec<String> = self
            .console_errors()
            .await
            .into_iter()
            .filter(|e| !expected.iter().any(|x| e.contains(x)))
            .collect();
        assert!(errors.is_empty(), "the console logged errors: {errors:#?}");
    }

    async fn screenshot(&self, name: &str) -> PathBuf {
        let dir = support::project_dir().join("target/console");
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, self.client.screenshot().await.unwrap()).unwrap();
        path
    }
}

fn llm(fake: &FakeLlm) -> Options {
    let mut config = LlmConfig::new(&fake.base_url, "fake-model");
    config.backoff = Duration::from_millis(50);
    Options {
        local: false,
        llm: Some(config),
        ..Default::default()
    }
}

/// Signs in on the console's sign-in form with `token`, by keyboard (Enter submits).
async fn sign_in(browser: &Browser, app: &TestApp, token: &str) {
    browser.client.goto(&app.base).await.unwrap();
    let input = browser.find("#token").await;
    input.send_keys(&format!("{token}\u{E007}")).await.unwrap();
    browser
        .until("document.querySelector('#new-session')", "signed in")
        .await;
}

/// Signs in with `token` and opens session `id`'s page.
async fn open_session(browser: &Browser, app: &TestApp, token: &str, id: &str) {
    sign_in(browser, app, token).await;
    browser
        .client
        .goto(&format!("{}/#/sessions/{id}", app.base))
        .await
        .unwrap();
}

#[tokio::test]
async fn the_console_is_served_with_a_strict_content_security_policy() {
    let app = TestApp::start().await;
    for (path, content_type) in [
        ("/", "text/html; charset=utf-8"),
        ("/console/app.js", "text/javascript; charset=utf-8"),
        ("/console/style.css", "text/css; charset=utf-8"),
    ] {
        let response = app
            .client
            .get(format!("{}{path}", app.base))
            .send()
            .await
            .unwrap();
        assert_eq!(response.status(), 200, "{path}");
        let headers = response.headers();
        assert_eq!(headers["content-type"], content_type, "{path}");
        assert_eq!(headers["x-content-type-options"], "nosniff", "{path}");
        let policy = headers["content-security-policy"].to_str().unwrap();
        assert!(policy.contains("default-src 'self'"), "{policy}");
        assert!(policy.contains("script-src 'self'"), "{policy}");
        assert!(policy.contains("frame-ancestors 'none'"), "{policy}");
        assert!(!policy.contains("unsafe-inline"), "{policy}");
    }
    let page = app
        .client
        .get(format!("{}/", app.base))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    assert!(
        page.contains(r#"content="false""#),
        "not local mode: {page}"
    );
    let missing = app
        .client
        .get(format!("{}/console/nothing.js", app.base))
        .send()
        .await
        .unwrap();
    assert_eq!(missing.status(), 404);
}

/// Sign in with a token made for a user, create a Tiger session, press Plan and Step until the
/// episode ends: the reward and the history show what the API stored.
#[tokio::test]
async fn signing_in_and_pressing_plan_and_step_plays_a_tiger_episode_to_its_end() {
    let app = TestApp::start().await;
    let token = app.user("ada").await;
    let browser = Browser::start().await;
    sign_in(&browser, &app, &token).await;
    assert!(
        !browser
            .client
            .current_url()
            .await
            .unwrap()
            .as_str()
            .contains(&token),
        "the token is in the URL"
    );
    assert_eq!(
        browser
            .eval("sessionStorage.getItem('pomdp-coder-token')")
            .await,
        json!(token)
    );

    browser
        .find("#session-domain")
        .await
        .select_by_value("tiger")
        .await
        .unwrap();
    let seed = browser.find("#session-world-seed").await;
    seed.clear().await.unwrap();
    seed.send_keys("1").await.unwrap();
    browser.click("#create-session").await;
    browser.find("#plan").await;
    let mut steps = 0;
    while browser.text("#session-state").await == "open" {
        assert!(steps < 40, "no end after {steps} steps");
        browser
            .until("!document.querySelector('#plan').disabled", "enabled Plan")
            .await;
        browser.click("#plan").await;
        browser.find("#planned-action").await;
        browser
            .until("!document.querySelector('#step').disabled", "enabled Step")
            .await;
        browser.click("#step").await;
        steps += 1;
        browser
            .until(
                &format!("document.querySelectorAll('.timeline li').length === {steps} && !document.querySelector('#planned-action')"),
                "showed the step",
            )
            .await;
    }
    assert_eq!(browser.text("#session-state").await, "episode done");

    let hash = browser.eval("location.hash").await;
    let id = hash.as_str().unwrap().trim_start_matches("#/sessions/");
    let (_, session) = app.get(&token, &format!("/v1/sessions/{id}")).await;
    let history = session["history"].as_array().unwrap();
    assert_eq!(history.len(), steps, "{session}");
    assert_eq!(session["done"], true);
    let total: f64 = history.iter().filter_map(|s| s["reward"].as_f64()).sum();
    assert_eq!(browser.text("#total-reward").await, format!("{total:.2}"));
    let items = browser
        .eval("[...document.querySelectorAll('.timeline li')].map(li => li.textContent)")
        .await;
    for (item, step) in items.as_array().unwrap().iter().zip(history) {
        let action = step["action"].as_str().unwrap();
        assert!(
            item.as_str().unwrap().contains(action),
            "{item} shows {action}"
        );
    }
    assert!(
        browser
            .eval("document.querySelector('#plan').disabled")
            .await
            == json!(true),
        "Plan is still enabled after the end"
    );
    // Tiger's states have no grid shape: bars, no heat map.
    assert!(browser.eval("document.querySelector('.bars li')").await != Value::Null);
    assert_eq!(
        browser.eval("document.querySelector('svg.heatmap')").await,
        Value::Null
    );
    // Scrubbing the history to the first step shows that step.
    browser
        .eval("(() => { const s = document.querySelector('#scrub'); s.value = '0'; s.dispatchEvent(new Event('input')); return true; })()")
        .await;
    assert!(browser.text("#history-detail").await.contains("Step 0"));
    browser.screenshot("tiger-session.png").await;
    browser.assert_no_console_errors().await;
}

/// A learning run against the fake LLM (a wrong observation model, then the right one): the
/// runs page follows it live to the end; the run's tree shows every stored node, and choosing
/// the refined node shows its diff against its parent and the counterexamples it was asked to
/// fix.
#[tokio::test]
async fn a_learning_run_updates_live_and_its_refined_node_shows_the_diff_and_counterexamples() {
    let fake = FakeLlm::start(
        vec![
            Behaviour::Reply {
                text: reply("Listening reveals the tiger.", WRONG_OBSERVATION),
                delay: Duration::from_secs(3),
            },
            Behaviour::Reply {
                text: reply("Listening is right 85% of the time.", RIGHT_OBSERVATION),
                delay: Duration::from_secs(3),
            },
        ],
        None,
    );
    let app = TestApp::start_with_options(support::config(), llm(&fake)).await;
    let token = app.user("grace").await;
    let (_, dataset) = app
        .post(
            &token,
            "/v1/datasets",
            json!({"domain": "tiger", "demos": true}),
        )
        .await;
    let browser = Browser::start().await;
    sign_in(&browser, &app, &token).await;
    let (status, run) = app
        .post(
            &token,
            "/v1/learning-runs",
            json!({"dataset_id": dataset["id"], "kinds": ["observation"], "proposer": "openai", "budget": 3}),
        )
        .await;
    assert_eq!(status, 201, "{run}");
    let id = run["id"].as_str().unwrap().to_string();
    // Each reply takes 3 s: the list shows the run unfinished, then follows it to its end.
    browser.eval("(location.hash = '#/runs', true)").await;
    let row = format!("tr[data-run='{id}']");
    let first = browser.text(&format!("{row} .run-state")).await;
    assert!(first == "queued" || first == "running", "{first}");
    browser.eval("(window.__stayed = true)").await;
    browser
        .until(
            &format!("document.querySelector(\"{row} .run-state\").textContent === 'succeeded'"),
            "showed the run succeed",
        )
        .await;
    assert_eq!(
        browser.eval("window.__stayed").await,
        json!(true),
        "the page reloaded"
    );
    assert!(browser
        .text(&format!("{row} .kind-coverage"))
        .await
        .contains("100.0%"));

    browser.click(&format!("{row} a")).await;
    let (_, nodes) = app
        .get(&token, &format!("/v1/learning-runs/{id}/nodes"))
        .await;
    let nodes = nodes["nodes"].as_array().unwrap();
    assert_eq!(nodes.len(), 2, "{nodes:?}");
    browser
        .until(
            &format!(
                "document.querySelectorAll('[data-kind=observation] .node').length === {}",
                nodes.len()
            ),
            "drew every node",
        )
        .await;
    assert_eq!(
        browser
            .eval("document.querySelectorAll('[data-kind=observation] .node.best').length")
            .await,
        json!(1)
    );
    assert_eq!(
        browser
            .eval("document.querySelector('.node.best').dataset.sequence")
            .await,
        json!("1")
    );
    browser
        .click("[data-kind=observation] .node[data-sequence='1']")
        .await;
    browser.find("#node-detail .diff").await;
    let added = browser
        .eval("[...document.querySelectorAll('.diff .diff-add')].map(n => n.textContent).join('')")
        .await;
    let removed = browser
        .eval("[...document.querySelectorAll('.diff .diff-del')].map(n => n.textContent).join('')")
        .await;
    assert!(
        added.as_str().unwrap().contains("rng.bernoulli(0.85)"),
        "{added}"
    );
    assert!(
        removed
            .as_str()
            .unwrap()
            .contains("Listening always hears the tiger's true side."),
        "{removed}"
    );
    let parent = &nodes[0];
    let counterexamples = parent["counterexamples"].as_array().unwrap();
    assert!(!counterexamples.is_empty(), "{parent}");
    assert_eq!(
        browser
            .eval("document.querySelectorAll('#refined-from tbody tr').length")
            .await,
        json!(counterexamples.len())
    );
    let first = browser.text("#refined-from tbody tr td code").await;
    assert_eq!(
        serde_json::from_str::<Value>(&first).unwrap(),
        counterexamples[0]["condition"]
    );
    // The exchange that gave it: the refinement prompt and the reply.
    let exchange = browser.text("#node-detail details.exchange summary").await;
    assert!(exchange.contains("refine"), "{exchange}");
    browser.screenshot("run-tree.png").await;
    // Keyboard alone: focus the root and press Enter.
    browser
        .keys(
            "[data-kind=observation] .node[data-sequence='0']",
            "\u{E007}",
        )
        .await;
    browser
        .until(
            "document.querySelector('#node-detail h2').textContent === 'observation node 0'",
            "chose the root by keyboard",
        )
        .await;
    browser.assert_no_console_errors().await;
}

/// A MiniGrid Lava session's belief is drawn as a grid heat map, a cell per grid cell, with the
/// agent's possible positions over it; a screenshot is kept under `target/console/`.
#[tokio::test]
async fn a_minigrid_lava_sessions_belief_is_drawn_as_a_heat_map() {
    let app = TestApp::start().await;
    let token = app.user("ida").await;
    let (status, session) = app
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "minigrid-lava", "models": "oracle", "world": {"seed": 1}, "seed": 1}),
        )
        .await;
    assert_eq!(status, 201, "{session}");
    let id = session["id"].as_str().unwrap();
    let browser = Browser::start().await;
    open_session(&browser, &app, &token, id).await;
    browser.find("svg.heatmap").await;
    let (_, belief) = app
        .get(&token, &format!("/v1/sessions/{id}/belief?top=50"))
        .await;
    let grid = belief["top"][0]["state"]["grid"].as_array().unwrap();
    let (width, height) = (grid.len(), grid[0].as_array().unwrap().len());
    assert_eq!(
        browser
            .eval("document.querySelectorAll('svg.heatmap g.cell').length")
            .await,
        json!(width * height)
    );
    assert!(
        browser
            .eval("document.querySelectorAll('svg.heatmap .mark').length")
            .await
            .as_u64()
            .unwrap()
            >= 1,
        "the agent is not drawn"
    );
    // One step later the picture is drawn again from the new belief.
    browser
        .until("!document.querySelector('#plan').disabled", "enabled Plan")
        .await;
    browser.click("#plan").await;
    browser.find("#planned-action").await;
    browser
        .until("!document.querySelector('#step').disabled", "enabled Step")
        .await;
    browser.click("#step").await;
    browser
        .until(
            "document.querySelectorAll('.timeline li').length === 1 && document.querySelector('svg.heatmap')",
            "stepped",
        )
        .await;
    let shot = browser.screenshot("minigrid-lava-belief.png").await;
    assert!(std::fs::metadata(&shot).unwrap().len() > 1000);
    browser.assert_no_console_errors().await;
}

const PAYLOADS: &str =
    "<script>window.__pwned = 1</script> <img src=x onerror=\"window.__pwned = 2\">";

/// A domain whose description and goal, and a program whose source and explanation, carry
/// `<script>` and `<img onerror=…>` payloads: the console shows them as text and none runs.
#[tokio::test]
async fn payloads_in_a_description_and_a_program_show_literally_and_never_run() {
    let code = format!("// {PAYLOADS}\n{RIGHT_OBSERVATION}");
    let fake = FakeLlm::start(
        vec![Behaviour::reply(reply(
            &format!("Explained: {PAYLOADS}"),
            &code,
        ))],
        None,
    );
    let app = TestApp::start_with_options(support::config(), llm(&fake)).await;
    let token = app.user("mallory").await;
    let rover = support::project_dir().join("tests/domains/rover");
    let toml = std::fs::read_to_string(rover.join("domain.toml")).unwrap();
    let escaped = PAYLOADS.replace('"', "\\\"");
    let toml = toml
        .replacen("name = \"rover\"", "name = \"rover-payload\"", 1)
        .replacen(
            "description = \"\"\"\n",
            &format!("description = \"\"\"\n{escaped} "),
            1,
        )
        .replace("goal = \"Reach", &format!("goal = \"{escaped} Reach"));
    let (status, domain) = app
        .post(
            &token,
            "/v1/domains",
            json!({"domain_toml": toml, "api": std::fs::read_to_string(rover.join("api.rs")).unwrap()}),
        )
        .await;
    assert_eq!(status, 201, "{domain}");
    assert!(domain["description"].as_str().unwrap().contains(PAYLOADS));
    let (_, dataset) = app
        .post(
            &token,
            "/v1/datasets",
            json!({"domain": "tiger", "demos": true}),
        )
        .await;
    let (_, run) = app
        .post(
            &token,
            "/v1/learning-runs",
            json!({"dataset_id": dataset["id"], "kinds": ["observation"], "proposer": "openai", "budget": 0}),
        )
        .await;
    let run_id = run["id"].as_str().unwrap().to_string();

    let browser = Browser::start().await;
    sign_in(&browser, &app, &token).await;
    browser
        .client
        .goto(&format!("{}/#/domains/rover-payload", app.base))
        .await
        .unwrap();
    let description = browser.text("#domain-description").await;
    assert!(description.contains(PAYLOADS), "{description}");
    assert!(browser.text("#domain-goal").await.contains(PAYLOADS));
    browser.screenshot("domain.png").await;
    // The domains list shows the description too.
    browser.eval("(location.hash = '#/domains', true)").await;
    browser.find("#domains").await;
    browser
        .until(
            "[...document.querySelectorAll('#domains td.description')].some(td => td.textContent.includes('<script>'))",
            "listed the payload as text",
        )
        .await;

    browser
        .client
        .goto(&format!("{}/#/runs/{run_id}", app.base))
        .await
        .unwrap();
    browser
        .until(
            "document.querySelector('#run-state') && document.querySelector('#run-state').textContent === 'succeeded'",
            "showed the run's end",
        )
        .await;
    browser
        .click("[data-kind=observation] .node[data-sequence='0']")
        .await;
    let source = browser.text("#node-detail pre.source").await;
    assert!(source.contains(PAYLOADS), "{source}");
    // Open the exchange so its reply is rendered visibly too.
    browser.click("#node-detail details.exchange summary").await;
    assert!(browser
        .text("#node-detail pre.reply")
        .await
        .contains(PAYLOADS));
    assert!(browser
        .text("#node-detail pre.explanation")
        .await
        .contains(PAYLOADS));
    // Give an image's onerror time to fire, had any image been made.
    tokio::time::sleep(Duration::from_millis(500)).await;
    assert_eq!(
        browser.eval("typeof window.__pwned").await,
        json!("undefined")
    );
    assert_eq!(
        browser
            .eval("document.querySelectorAll('main img, main script').length")
            .await,
        json!(0)
    );
    browser.assert_no_console_errors().await;
}

/// A dataset's episode read step by step, each state drawn with the domain's text picture.
#[tokio::test]
async fn a_datasets_episode_reads_step_by_step_with_its_pictures() {
    let app = TestApp::start().await;
    let token = app.user("emmy").await;
    let browser = Browser::start().await;
    sign_in(&browser, &app, &token).await;
    browser
        .client
        .goto(&format!("{}/#/datasets", app.base))
        .await
        .unwrap();
    browser
        .find("#dataset-domain")
        .await
        .select_by_value("minigrid-lava")
        .await
        .unwrap();
    browser.click("#new-dataset button").await;
    browser.find("#episode-step pre.picture").await;
    let hash = browser.eval("location.hash").await;
    let id = hash
        .as_str()
        .unwrap()
        .trim_start_matches("#/datasets/")
        .to_string();
    let (status, episode) = app
        .get(&token, &format!("/v1/datasets/{id}/episodes/0"))
        .await;
    assert_eq!(status, 200, "{episode}");
    let first = episode["steps"][0]["state_picture"].as_str().unwrap();
    assert!(first.contains('#') && first.contains('>'), "{first}");
    assert_eq!(
        browser
            .eval("document.querySelector('#episode-step pre.picture').textContent")
            .await,
        json!(first)
    );
    browser
        .eval("(() => { const s = document.querySelector('#episode-scrub'); s.value = '1'; s.dispatchEvent(new Event('input')); return true; })()")
        .await;
    let second = episode["steps"][1]["state_picture"].as_str().unwrap();
    browser
        .until(
            &format!(
                "document.querySelector('#episode-step pre.picture').textContent === {}",
                serde_json::to_string(second).unwrap()
            ),
            "showed step 1",
        )
        .await;
    browser.screenshot("dataset-episode.png").await;
    let (status, _) = app
        .get(&token, &format!("/v1/datasets/{id}/episodes/99"))
        .await;
    assert_eq!(status, 404);
    browser.assert_no_console_errors().await;
}

/// Under local mode the console needs no token: it opens on the sessions page.
#[tokio::test]
async fn in_local_mode_the_console_opens_without_a_token() {
    let app = TestApp::start_with_options(
        support::config(),
        Options {
            local: true,
            ..Default::default()
        },
    )
    .await;
    let browser = Browser::start().await;
    browser.client.goto(&app.base).await.unwrap();
    browser.find("#new-session").await;
    // The browser's log is read for real: an error logged on purpose shows up, once.
    browser
        .eval("(console.error('probe of the log'), true)")
        .await;
    let probe = browser.console_errors().await;
    assert!(
        probe.iter().any(|m| m.contains("probe of the log")),
        "{probe:?}"
    );
    assert_eq!(browser.text("#who").await, "local mode");
    assert_eq!(
        browser.eval("document.querySelector('#token')").await,
        Value::Null
    );
    browser.assert_no_console_errors().await;
}

/// A run with 1000 nodes in one tree (the fake LLM answers every request with the same wrong
/// model, so every refinement fails alike until the budget of 999 is spent): the tree page draws
/// every node. It prints the browser's own timing of the page (fetching the run and its nodes,
/// building the tree, until the frame after it is painted); the README reports the figures. No
/// time is asserted.
#[tokio::test]
async fn a_tree_of_1000_nodes_is_drawn_whole_and_its_drawing_time_is_printed() {
    let fake = FakeLlm::start(
        vec![],
        Some(Behaviour::reply(reply(
            "Listening reveals the tiger.",
            WRONG_OBSERVATION,
        ))),
    );
    let app = TestApp::start_with_options(support::config(), llm(&fake)).await;
    let token = app.user("tess").await;
    let (_, dataset) = app
        .post(
            &token,
            "/v1/datasets",
            json!({"domain": "tiger", "demos": true}),
        )
        .await;
    let (status, run) = app
        .post(
            &token,
            "/v1/learning-runs",
            json!({"dataset_id": dataset["id"], "kinds": ["observation"], "proposer": "openai", "budget": 999}),
        )
        .await;
    assert_eq!(status, 201, "{run}");
    let id = run["id"].as_str().unwrap().to_string();
    let deadline = Instant::now() + Duration::from_secs(900);
    loop {
        let (_, summary) = app.get(&token, &format!("/v1/learning-runs/{id}")).await;
        if summary["state"] != "queued" && summary["state"] != "running" {
            assert_eq!(summary["state"], "succeeded", "{summary}");
            assert_eq!(summary["kinds"]["observation"]["nodes"], 1000, "{summary}");
            break;
        }
        assert!(
            Instant::now() < deadline,
            "the run did not finish: {summary}"
        );
        tokio::time::sleep(Duration::from_millis(500)).await;
    }
    let browser = Browser::start().await;
    sign_in(&browser, &app, &token).await;
    let mut figures = Vec::new();
    for _ in 0..3 {
        browser.eval("(location.hash = '#/runs', true)").await;
        browser.find("#runs").await;
        browser
            .eval(&format!("(location.hash = '#/runs/{id}', true)"))
            .await;
        browser
            .until(
                "performance.getEntriesByName('console:run-paint').length === 1",
                "drew the tree",
            )
            .await;
        assert_eq!(
            browser
                .eval("document.querySelectorAll('[data-kind=observation] .node').length")
                .await,
            json!(1000)
        );
        let timing = browser
            .eval("['console:run-fetch', 'console:run-draw', 'console:run-paint'].map(n => performance.getEntriesByName(n)[0].duration)")
            .await;
        figures.push(timing);
    }
    eprintln!(
        "the tree page of a run with 1000 nodes, three loads, [fetch, build, until painted] in ms: {figures:?}"
    );
    browser.screenshot("tree-1000.png").await;
    browser.assert_no_console_errors().await;
}

/// A small experiment (Tiger, the random and the oracle methods, one seed, two episodes): its
/// page shows every cell done, the results figure (fetched with the token, shown from a blob)
/// and the report.
#[tokio::test]
async fn an_experiments_page_shows_its_cells_figure_and_report() {
    let app = TestApp::start().await;
    let token = app.user("marie").await;
    let (status, created) = app
        .post(
            &token,
            "/v1/experiments",
            json!({"domains": ["tiger"], "methods": ["random", "oracle"], "seeds": 1, "episodes": 2}),
        )
        .await;
    assert_eq!(status, 201, "{created}");
    let id = created["id"].as_str().unwrap().to_string();
    let browser = Browser::start().await;
    sign_in(&browser, &app, &token).await;
    browser
        .client
        .goto(&format!("{}/#/experiments", app.base))
        .await
        .unwrap();
    browser
        .click(&format!("tr[data-experiment='{id}'] a"))
        .await;
    browser
        .until(
            "document.querySelector('#experiment-figure') && document.querySelector('#experiment-figure').complete && document.querySelector('#experiment-figure').naturalWidth > 0",
            "showed the figure",
        )
        .await;
    assert_eq!(browser.text("#experiment-state").await, "succeeded");
    let (_, experiment) = app.get(&token, &format!("/v1/experiments/{id}")).await;
    let cells = experiment["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 2, "{experiment}");
    assert_eq!(
        browser
            .eval("document.querySelectorAll('#cells tbody tr.cell-done').length")
            .await,
        json!(cells.len())
    );
    let report = browser.text("#experiment-report").await;
    assert!(
        report.contains("oracle") && report.contains("random"),
        "{report}"
    );
    browser.screenshot("experiment.png").await;
    browser.assert_no_console_errors().await;
}

/// The world cells a MiniGrid observation's 3×3 view shows, by the geometry its `api.rs`
/// documents (`image[i][j]` is `agent_pos + f * (2 - j) + r * (i - 1)`), inside the grid.
fn seen_cells(observation: &Value, width: i64, height: i64) -> Vec<(i64, i64)> {
    const DIRECTIONS: [(i64, i64); 4] = [(1, 0), (0, 1), (-1, 0), (0, -1)];
    let d = observation["agent_dir"].as_u64().unwrap() as usize;
    let (px, py) = (
        observation["agent_pos"][0].as_i64().unwrap(),
        observation["agent_pos"][1].as_i64().unwrap(),
    );
    let (f, r) = (DIRECTIONS[d], DIRECTIONS[(d + 1) % 4]);
    let mut cells = Vec::new();
    for i in 0..3 {
        for j in 0..3 {
            let (x, y) = (
                px + f.0 * (2 - j) + r.0 * (i - 1),
                py + f.1 * (2 - j) + r.1 * (i - 1),
            );
            if (0..width).contains(&x) && (0..height).contains(&y) {
                cells.push((x, y));
            }
        }
    }
    cells.sort();
    cells
}

/// What the heat map draws over the belief: the seen cells (sorted) and the agent's triangle
/// (its cell and direction).
async fn drawn_view(browser: &Browser) -> (Vec<(i64, i64)>, Value) {
    let cells = browser
        .eval("[...document.querySelectorAll('svg.heatmap rect.seen')].map(r => [Number(r.dataset.x), Number(r.dataset.y)])")
        .await;
    let mut cells: Vec<(i64, i64)> = cells
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (c[0].as_i64().unwrap(), c[1].as_i64().unwrap()))
        .collect();
    cells.sort();
    let agent = browser
        .eval("(() => { const a = document.querySelector('svg.heatmap polygon.agent'); return a && [a.dataset.x, a.dataset.y, a.dataset.dx, a.dataset.dy].map(Number); })()")
        .await;
    (cells, agent)
}

/// A MiniGrid Lava session three turns in: the heat map draws the agent (a triangle facing its
/// direction) and the cells its last observation saw over the current belief. Worked by keyboard
/// alone, the timeline's slider scrubbed back to step 0 and forward to step 1 shows the belief
/// each step left (as `GET /v1/sessions/{id}/steps/{k}/belief` answers it) with that step's
/// view; then Plan (Enter) and Step (Space) take a fourth step.
#[tokio::test]
async fn scrubbing_a_sessions_timeline_by_keyboard_shows_each_steps_belief_and_view() {
    let app = TestApp::start().await;
    let token = app.user("hedy").await;
    let (status, session) = app
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "minigrid-lava", "models": "oracle", "world": {"seed": 3}, "seed": 3}),
        )
        .await;
    assert_eq!(status, 201, "{session}");
    let id = session["id"].as_str().unwrap().to_string();
    // Turning never ends the episode: left (facing -y), left (-x), right (-y).
    let mut observations = Vec::new();
    for action in ["LEFT", "LEFT", "RIGHT"] {
        let (status, step) = app
            .post(
                &token,
                &format!("/v1/sessions/{id}/step"),
                json!({"action": action}),
            )
            .await;
        assert_eq!(status, 200, "{step}");
        observations.push(step["observation"].clone());
    }
    let (_, now) = app
        .get(&token, &format!("/v1/sessions/{id}/belief?top=1"))
        .await;
    let grid = now["top"][0]["state"]["grid"].as_array().unwrap();
    let (width, height) = (grid.len() as i64, grid[0].as_array().unwrap().len() as i64);
    let expect_view = |k: usize| {
        let o = &observations[k];
        const DIRECTIONS: [(i64, i64); 4] = [(1, 0), (0, 1), (-1, 0), (0, -1)];
        let (dx, dy) = DIRECTIONS[o["agent_dir"].as_u64().unwrap() as usize];
        (
            seen_cells(o, width, height),
            json!([o["agent_pos"][0], o["agent_pos"][1], dx, dy]),
        )
    };

    let browser = Browser::start().await;
    open_session(&browser, &app, &token, &id).await;
    browser
        .until(
            "document.querySelectorAll('.timeline li').length === 3 && document.querySelector('svg.heatmap polygon.agent')",
            "drew the current belief with the agent",
        )
        .await;
    assert_eq!(
        browser
            .eval("document.querySelector('#belief-when').dataset.step")
            .await,
        json!("current")
    );
    let (cells, agent) = drawn_view(&browser).await;
    let (want_cells, want_agent) = expect_view(2);
    assert!(want_cells.len() >= 3, "{want_cells:?}");
    assert_eq!(cells, want_cells, "the cells seen at step 2");
    assert_eq!(agent, want_agent, "the agent at step 2");
    browser.screenshot("minigrid-lava-view.png").await;

    // Keyboard alone: Tab to the slider, Home to the first step, the right arrow to the next.
    browser.tab_to("#scrub").await;
    for (key, k) in [(Key::Home, 0usize), (Key::Right, 1)] {
        browser.press(&[key]).await;
        browser
            .until(
                &format!("document.querySelector('#belief-when') && document.querySelector('#belief-when').dataset.step === '{k}' && document.querySelector('svg.heatmap')"),
                &format!("showed the belief after step {k}"),
            )
            .await;
        assert!(browser
            .text("#history-detail h3")
            .await
            .contains(&format!("Step {k}")));
        let (_, past) = app
            .get(
                &token,
                &format!("/v1/sessions/{id}/steps/{k}/belief?top=50"),
            )
            .await;
        let stats = browser.text("#belief-stats").await;
        assert!(
            stats.contains(&format!("{} distinct states", past["distinct"])),
            "{stats} vs {past}"
        );
        assert_eq!(
            browser
                .eval("document.querySelectorAll('.bars li').length")
                .await,
            json!(past["top"].as_array().unwrap().len().min(12))
        );
        let (cells, agent) = drawn_view(&browser).await;
        let (want_cells, want_agent) = expect_view(k);
        assert_eq!(cells, want_cells, "the cells seen at step {k}");
        assert_eq!(agent, want_agent, "the agent at step {k}");
    }
    // The slider kept the focus while the belief was redrawn.
    assert!(browser.focused("#scrub").await);

    browser.tab_to("#plan").await;
    browser.press(&[Key::Enter]).await;
    browser.find("#planned-action").await;
    browser
        .until("!document.querySelector('#step').disabled", "enabled Step")
        .await;
    browser.tab_to("#step").await;
    browser.press(&[Key::Space]).await;
    browser
        .until(
            "document.querySelectorAll('.timeline li').length === 4",
            "took the fourth step",
        )
        .await;
    let (_, view) = app.get(&token, &format!("/v1/sessions/{id}")).await;
    assert_eq!(view["steps"], 4, "{view}");
    browser.assert_no_console_errors().await;
}

/// The sessions page by keyboard: the domain and the planner chosen with the arrow keys, the
/// form submitted with Enter; the session the API shows runs the planner chosen, and its page
/// names it when Plan is pressed.
#[tokio::test]
async fn a_session_is_created_by_keyboard_with_the_planner_chosen() {
    let app = TestApp::start().await;
    let token = app.user("lise").await;
    let browser = Browser::start().await;
    sign_in(&browser, &app, &token).await;
    browser.tab_to("#session-domain").await;
    browser.choose_by_keys("tiger").await;
    browser.tab_to("#session-planner").await;
    browser.choose_by_keys("pomcp").await;
    browser.tab_to("#create-session").await;
    browser.press(&[Key::Enter]).await;
    browser.find("#plan").await;
    let hash = browser.eval("location.hash").await;
    let id = hash
        .as_str()
        .unwrap()
        .trim_start_matches("#/sessions/")
        .to_string();
    let (status, session) = app.get(&token, &format!("/v1/sessions/{id}")).await;
    assert_eq!(status, 200, "{session}");
    assert_eq!(session["domain"], "tiger");
    assert_eq!(session["settings"]["planner"]["kind"], "pomcp", "{session}");
    browser
        .until("!document.querySelector('#plan').disabled", "enabled Plan")
        .await;
    browser.tab_to("#plan").await;
    browser.press(&[Key::Space]).await;
    browser.find("#planned-action").await;
    assert!(browser.text("#planned").await.contains("pomcp"));
    // Back to the list by keyboard: the new session is listed.
    browser.shift_tab_to("main a[href='#/sessions']").await;
    browser.press(&[Key::Enter]).await;
    browser
        .find(&format!("#sessions a[href='#/sessions/{id}']"))
        .await;
    browser.assert_no_console_errors().await;
}

/// An object-search session's belief is a heat map of where the apple may be: a cell per room
/// cell, the apple's possible cells marked, as many as the belief's distinct apple positions,
/// and the robot's one cell.
#[tokio::test]
async fn an_object_search_sessions_belief_is_a_heat_map_of_where_the_object_may_be() {
    let app = TestApp::start().await;
    let token = app.user("rosalind").await;
    let (status, session) = app
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "object-search-small", "models": "oracle", "world": {"seed": 2}, "seed": 2}),
        )
        .await;
    assert_eq!(status, 201, "{session}");
    let id = session["id"].as_str().unwrap();
    let browser = Browser::start().await;
    open_session(&browser, &app, &token, id).await;
    browser.find("svg.heatmap").await;
    let (_, belief) = app
        .get(&token, &format!("/v1/sessions/{id}/belief?top=50"))
        .await;
    let top = belief["top"].as_array().unwrap();
    let state = &top[0]["state"];
    let (width, height) = (
        state["width"].as_u64().unwrap(),
        state["height"].as_u64().unwrap(),
    );
    assert_eq!(
        browser
            .eval("document.querySelectorAll('svg.heatmap g.cell').length")
            .await,
        json!(width * height)
    );
    let apples: std::collections::BTreeSet<String> = top
        .iter()
        .map(|t| t["state"]["apple"].to_string())
        .collect();
    assert!(
        apples.len() > 1,
        "the apple's place is known already: {apples:?}"
    );
    assert_eq!(
        browser
            .eval("document.querySelectorAll('svg.heatmap circle.mark[data-key=apple]').length")
            .await,
        json!(apples.len())
    );
    assert_eq!(
        browser
            .eval("document.querySelectorAll('svg.heatmap circle.mark[data-key=robot]').length")
            .await,
        json!(1)
    );
    // A marked cell's title gives the probability the belief puts there.
    let title = browser
        .eval("document.querySelector('svg.heatmap circle.mark[data-key=apple]').parentNode.querySelector('title').textContent")
        .await;
    assert!(title.as_str().unwrap().contains("apple: "), "{title}");
    browser.screenshot("object-search-belief.png").await;
    browser.assert_no_console_errors().await;
}

/// The legend and the heat map read what the cells are from the domain's own folder (its
/// `[picture]` table, as `GET /v1/domains/{name}` answers it), never from codes wired into the
/// console: a MiniGrid Lava belief's legend names its cells ("wall", "lava", "goal", ...) and
/// colours them as the description says; the test domain `rover` (registered from
/// `tests/domains/rover/`, a five-cell track) is drawn from its description alone: a board of one
/// row, its charger a fixed place named and coloured by it, the rover a mark with its own letter,
/// the bars labelled by its category's names. A name in a description is shown as text.
#[tokio::test]
async fn the_legend_and_the_heat_map_are_drawn_from_the_domains_picture_description() {
    let app = TestApp::start().await;
    let token = app.user("emmy").await;
    let (status, session) = app
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "minigrid-lava", "models": "oracle", "world": {"seed": 2}, "seed": 2}),
        )
        .await;
    assert_eq!(status, 201, "{session}");
    let lava = session["id"].as_str().unwrap().to_string();
    let (_, domain) = app.get(&token, "/v1/domains/minigrid-lava").await;
    let codes = domain["picture"]["codes"].as_array().unwrap().clone();
    let look = |code: u64| {
        let entry = codes
            .iter()
            .find(|c| c["code"] == code)
            .unwrap_or_else(|| panic!("code {code} is described"));
        (
            entry["name"].as_str().unwrap().to_string(),
            entry["colour"].as_str().unwrap().to_string(),
        )
    };
    let (_, belief) = app
        .get(&token, &format!("/v1/sessions/{lava}/belief?top=50"))
        .await;
    let mut present: Vec<u64> = belief["top"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|t| t["state"]["grid"].as_array().unwrap().clone())
        .flat_map(|column| column.as_array().unwrap().clone())
        .map(|code| code.as_u64().unwrap())
        .collect();
    present.sort();
    present.dedup();
    let names: Vec<String> = present.iter().map(|&c| look(c).0).collect();
    for name in ["wall", "lava", "goal", "empty"] {
        assert!(names.iter().any(|n| n == name), "{name} in {names:?}");
    }

    let browser = Browser::start().await;
    open_session(&browser, &app, &token, &lava).await;
    browser.find("svg.heatmap").await;
    let legend = browser
        .eval("[...document.querySelectorAll('.legend .swatch-item[data-content]')].map(n => n.textContent)")
        .await;
    assert_eq!(
        legend,
        json!(names),
        "the legend names the cells in code order"
    );
    let all = browser
        .eval("document.querySelector('.legend').textContent")
        .await;
    assert!(!all.as_str().unwrap().contains("grid "), "{all}");
    // A wall cell and a goal cell are coloured and titled as the description says.
    let grid = belief["top"][0]["state"]["grid"].as_array().unwrap();
    for code in [2, 10] {
        let (x, y) = grid
            .iter()
            .enumerate()
            .find_map(|(x, column)| {
                let column = column.as_array().unwrap();
                let y = column.iter().position(|c| c == code)?;
                Some((x, y))
            })
            .unwrap();
        let (name, colour) = look(code);
        let cell = format!("svg.heatmap g.cell[data-x='{x}'][data-y='{y}']");
        assert_eq!(
            browser
                .eval(&format!(
                    "document.querySelector(\"{cell} rect.content\").getAttribute('fill')"
                ))
                .await,
            json!(colour),
            "{name} at ({x}, {y})"
        );
        let title = browser
            .eval(&format!(
                "document.querySelector(\"{cell} title\").textContent"
            ))
            .await;
        assert!(
            title.as_str().unwrap().contains(&format!("{name}: 100.0%")),
            "{title}"
        );
    }
    browser.screenshot("minigrid-lava-legend.png").await;
    browser.assert_no_console_errors().await;

    // The test domain, registered with its own description (its charger's name carrying HTML).
    let rover = support::project_dir().join("tests/domains/rover");
    let read = |file: &str| std::fs::read_to_string(rover.join(file)).unwrap();
    let charger = format!("charger {PAYLOADS}");
    let toml = read("domain.toml").replace(
        "name = \"charger\"",
        &format!("name = {}", toml_literal(&charger)),
    );
    assert!(toml.contains(&toml_literal(&charger)));
    let (status, registered) = app
        .post(
            &token,
            "/v1/domains",
            json!({"domain_toml": toml, "api": read("api.rs"), "oracle": read("oracle.rs")}),
        )
        .await;
    assert_eq!(status, 201, "{registered}");
    let picture = &registered["picture"];
    assert_eq!(picture["codes"][0]["name"], json!(charger), "{picture}");
    let (status, session) = app
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "rover", "models": "oracle", "world": {"seed": 1}, "seed": 1}),
        )
        .await;
    assert_eq!(status, 201, "{session}");
    let id = session["id"].as_str().unwrap().to_string();
    let (_, belief) = app
        .get(&token, &format!("/v1/sessions/{id}/belief?top=50"))
        .await;
    let cells: std::collections::BTreeSet<u64> = belief["top"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["state"]["cell"].as_u64().unwrap())
        .collect();
    assert!(
        cells.len() > 1,
        "the rover's cell is known already: {cells:?}"
    );
    // The text picture is drawn from the description too.
    let text = belief["picture"].as_str().unwrap();
    assert!(
        text.ends_with(
            "C\nP(charge empty) = 1.000, P(charge half) = 0.000, P(charge full) = 0.000\n"
        ),
        "{text}"
    );

    // Signed in already: straight to the session's page.
    browser
        .client
        .goto(&format!("{}/#/sessions/{id}", app.base))
        .await
        .unwrap();
    // (The Lava page's heat map may still be up: wait for the rover's board of one row.)
    browser.find("svg.heatmap[data-height='1']").await;
    assert_eq!(
        browser
            .eval("[document.querySelector('svg.heatmap').dataset.width, document.querySelector('svg.heatmap').dataset.height, document.querySelectorAll('svg.heatmap g.cell').length]")
            .await,
        json!(["5", "1", 5])
    );
    let charger_cell = "svg.heatmap g.cell[data-x='4'][data-y='0'] rect.content";
    assert_eq!(
        browser
            .eval(&format!("[document.querySelector(\"{charger_cell}\").dataset.content, document.querySelector(\"{charger_cell}\").getAttribute('fill')]"))
            .await,
        json!([charger, picture["codes"][0]["colour"]])
    );
    assert_eq!(
        browser
            .eval("[...document.querySelectorAll('.legend .swatch-item')].map(n => n.textContent)")
            .await,
        json!([charger, "rover (opacity: probability)"])
    );
    assert_eq!(
        browser
            .eval("[...document.querySelectorAll('svg.heatmap circle.mark[data-key=rover]')].map(c => c.parentNode.dataset.x)")
            .await,
        json!(cells.iter().map(|c| c.to_string()).collect::<Vec<_>>())
    );
    assert_eq!(
        browser
            .eval("[...new Set([...document.querySelectorAll('svg.heatmap text.mark-label')].map(t => t.textContent))]")
            .await,
        json!(["R"])
    );
    // The payload in the charger's name is text: nothing ran, no element was made of it.
    assert_eq!(
        browser.eval("window.__pwned === undefined").await,
        json!(true)
    );
    assert_eq!(
        browser
            .eval("document.querySelectorAll('#belief img, #belief script').length")
            .await,
        json!(0)
    );
    // The text picture the console shows is the API's.
    assert_eq!(
        browser
            .eval("document.querySelector('#belief pre.picture').textContent")
            .await,
        belief["picture"]
    );
    browser.screenshot("rover-belief.png").await;
    browser.assert_no_console_errors().await;
}

/// `text` as a TOML basic string.
fn toml_literal(text: &str) -> String {
    format!("\"{}\"", text.replace('\\', "\\\\").replace('"', "\\\""))
}

/// The domains page by keyboard: a domain opened with Enter shows its `api.rs` highlighted
/// (Prism's tokens as classed spans, the text exactly the API's); back on the list, the
/// register form, submitted with Enter, shows each error next to the field the API names in
/// `field`: a broken `domain.toml` next to it, then a broken `api.rs` next to that one.
#[tokio::test]
async fn the_domains_page_works_by_keyboard_and_a_bad_registration_shows_its_error_by_its_field() {
    let app = TestApp::start().await;
    let token = app.user("barbara").await;
    let browser = Browser::start().await;
    sign_in(&browser, &app, &token).await;
    browser.eval("(location.hash = '#/domains', true)").await;
    browser.tab_to("#domains a[href='#/domains/tiger']").await;
    browser.press(&[Key::Enter]).await;
    browser.find("#domain-api").await;
    let (_, tiger) = app.get(&token, "/v1/domains/tiger").await;
    assert_eq!(
        browser
            .eval("document.querySelector('#domain-api').textContent")
            .await,
        tiger["api"]
    );
    let keywords = browser
        .eval(
            "[...document.querySelectorAll('#domain-api .token.keyword')].map(n => n.textContent)",
        )
        .await;
    let keywords: Vec<&str> = keywords
        .as_array()
        .unwrap()
        .iter()
        .map(|k| k.as_str().unwrap())
        .collect();
    assert!(
        keywords.contains(&"pub") && keywords.contains(&"enum"),
        "{keywords:?}"
    );
    assert!(
        browser
            .eval("document.querySelectorAll('#domain-api .token.comment').length")
            .await
            .as_u64()
            .unwrap()
            > 0
    );
    browser.screenshot("domain-api.png").await;
    browser.shift_tab_to("main a[href='#/domains']").await;
    browser.press(&[Key::Enter]).await;
    browser.find("#register").await;

    let error_of = |name: &str| {
        format!("document.querySelector('#register-{name}').parentElement.querySelector('.field-error').textContent")
    };
    browser.tab_to("#register-domain_toml").await;
    browser.type_text("name = ").await;
    browser.tab_to("#register-submit").await;
    browser.press(&[Key::Enter]).await;
    browser
        .until(
            &format!("{} !== ''", error_of("domain_toml")),
            "showed the domain.toml error",
        )
        .await;
    let message = browser.eval(&error_of("domain_toml")).await;
    assert!(
        message.as_str().unwrap().contains("domain.toml"),
        "{message}"
    );
    assert_eq!(browser.eval(&error_of("api")).await, json!(""));

    // A good domain.toml with an api.rs that does not build: the error moves to api.rs.
    let rover = support::project_dir().join("tests/domains/rover");
    let toml = std::fs::read_to_string(rover.join("domain.toml"))
        .unwrap()
        .replacen("name = \"rover\"", "name = \"rover-broken\"", 1);
    browser.set_value("#register-domain_toml", &toml).await;
    browser.tab_to("#register-api").await;
    browser.type_text("pub struct State {").await;
    browser.tab_to("#register-submit").await;
    browser.press(&[Key::Space]).await;
    browser
        .until(
            &format!("{} !== ''", error_of("api")),
            "showed the api.rs error",
        )
        .await;
    assert!(browser
        .eval(&error_of("api"))
        .await
        .as_str()
        .unwrap()
        .contains("api.rs"));
    assert_eq!(browser.eval(&error_of("domain_toml")).await, json!(""));
    browser.screenshot("register-errors.png").await;
    let (_, domains) = app.get(&token, "/v1/domains").await;
    assert!(!domains.to_string().contains("rover-broken"));
    browser
        .assert_no_console_errors_but(&[
            "/v1/domains - Failed to load resource: the server responded with a status of 422",
        ])
        .await;
}

/// The runs page by keyboard: the start-a-run form (the dataset, a kind typed, a budget of one
/// refinement) submitted with Enter starts a run against the fake LLM; its page follows it to its
/// end, and its tree is worked with Tab, Shift+Tab, Space and Enter.
#[tokio::test]
async fn a_learning_run_started_from_the_form_by_keyboard_and_its_tree_worked_by_keyboard() {
    let fake = FakeLlm::start(
        vec![
            Behaviour::reply(reply("Listening reveals the tiger.", WRONG_OBSERVATION)),
            Behaviour::reply(reply(
                "Listening is right 85% of the time.",
                RIGHT_OBSERVATION,
            )),
        ],
        None,
    );
    let app = TestApp::start_with_options(support::config(), llm(&fake)).await;
    let token = app.user("katherine").await;
    let (_, dataset) = app
        .post(
            &token,
            "/v1/datasets",
            json!({"domain": "tiger", "demos": true}),
        )
        .await;
    let browser = Browser::start().await;
    sign_in(&browser, &app, &token).await;
    browser.eval("(location.hash = '#/runs', true)").await;
    browser.tab_to("#run-dataset").await;
    browser
        .choose_by_keys(dataset["id"].as_str().unwrap())
        .await;
    browser.tab_to("#run-kinds").await;
    browser.type_text("observation").await;
    browser.tab_to("#run-budget").await;
    browser.press(&[Key::End]).await;
    browser.press(&[Key::Backspace]).await;
    browser.press(&[Key::Backspace]).await;
    browser.type_text("1").await;
    assert_eq!(
        browser
            .eval("document.querySelector('#run-budget').value")
            .await,
        json!("1")
    );
    browser.tab_to("#new-run button[type=submit]").await;
    browser.press(&[Key::Enter]).await;
    browser
        .until(
            "document.querySelector('#run-state') && document.querySelector('#run-state').textContent === 'succeeded'",
            "followed the run to its end",
        )
        .await;
    let hash = browser.eval("location.hash").await;
    let id = hash
        .as_str()
        .unwrap()
        .trim_start_matches("#/runs/")
        .to_string();
    let (_, run) = app.get(&token, &format!("/v1/learning-runs/{id}")).await;
    assert_eq!(run["settings"]["budget"], 1, "{run}");
    // The run page shows what its exchanges spent, as the API counts it.
    let usage = browser.text("#run-usage").await;
    let tokens = run["usage"]["tokens"].as_i64().unwrap();
    assert!(usage.starts_with(&format!("{tokens} tokens")), "{usage}");
    assert_eq!(
        run["kinds"].as_object().unwrap().keys().collect::<Vec<_>>(),
        vec!["observation"]
    );
    browser
        .until(
            "document.querySelectorAll('[data-kind=observation] .node').length === 2",
            "drew both nodes",
        )
        .await;
    browser
        .tab_to("[data-kind=observation] .node[data-sequence='1']")
        .await;
    browser.press(&[Key::Space]).await;
    browser.find("#node-detail .diff").await;
    browser
        .shift_tab_to("[data-kind=observation] .node[data-sequence='0']")
        .await;
    browser.press(&[Key::Enter]).await;
    browser
        .until(
            "document.querySelector('#node-detail h2').textContent === 'observation node 0'",
            "chose the root by keyboard",
        )
        .await;
    // The node's source is highlighted as Rust, its text the program's.
    let (_, nodes) = app
        .get(&token, &format!("/v1/learning-runs/{id}/nodes"))
        .await;
    assert_eq!(
        browser
            .eval("document.querySelector('#node-detail pre.source').textContent")
            .await,
        nodes["nodes"][0]["source"]
    );
    assert!(
        browser
            .eval("document.querySelectorAll('#node-detail pre.source .token').length")
            .await
            .as_u64()
            .unwrap()
            > 0
    );
    // An exchange opens from the keyboard too (a <summary> takes Enter).
    browser
        .tab_to("#node-detail details.exchange summary")
        .await;
    browser.press(&[Key::Enter]).await;
    browser
        .find("#node-detail details.exchange[open] pre.reply")
        .await;
    browser.assert_no_console_errors().await;
}

/// The datasets page by keyboard: a dataset made from a domain chosen with the arrow keys, its
/// episode stepped with the slider's arrow keys and another episode chosen the same way.
#[tokio::test]
async fn a_dataset_is_made_and_read_by_keyboard() {
    let app = TestApp::start().await;
    let token = app.user("chien-shiung").await;
    let browser = Browser::start().await;
    sign_in(&browser, &app, &token).await;
    browser.eval("(location.hash = '#/datasets', true)").await;
    browser.tab_to("#dataset-domain").await;
    browser.choose_by_keys("tiger").await;
    browser.tab_to("#new-dataset button").await;
    browser.press(&[Key::Enter]).await;
    browser.find("#episode-step h3").await;
    assert!(browser
        .text("#episode-step h3")
        .await
        .starts_with("Step 0 of"));
    browser.tab_to("#episode-scrub").await;
    browser.press(&[Key::Right]).await;
    browser
        .until(
            "document.querySelector('#episode-step h3').textContent.startsWith('Step 1 of')",
            "stepped with the arrow key",
        )
        .await;
    browser.shift_tab_to("#episode-pick").await;
    // Choosing another episode opens its page (the list is drawn anew).
    browser.press(&[Key::Down]).await;
    browser
        .until("location.hash.endsWith('/1')", "opened episode 1")
        .await;
    browser.find("#episode-step h3").await;
    browser.assert_no_console_errors().await;
}

/// The experiments page's form, by keyboard: submitted with no domain, the API's error shows
/// next to the domains; with Tiger ticked (Space) it starts the experiment (the methods ticked by
/// default: oracle and random), whose page shows it to its end with its figure.
#[tokio::test]
async fn an_experiment_started_from_the_form_by_keyboard_runs_to_its_figure() {
    let app = TestApp::start().await;
    let token = app.user("dorothy").await;
    let browser = Browser::start().await;
    sign_in(&browser, &app, &token).await;
    browser
        .eval("(location.hash = '#/experiments', true)")
        .await;
    browser.find("#new-experiment").await;
    let ticked = browser
        .eval(
            "[...document.querySelectorAll('#experiment-methods input:checked')].map(i => i.value)",
        )
        .await;
    assert_eq!(ticked, json!(["oracle", "random"]));
    // The methods offered are the API's own.
    let (_, document) = app.get(&token, "/v1/openapi.json").await;
    assert_eq!(
        browser
            .eval("[...document.querySelectorAll('#experiment-methods input')].map(i => i.value)")
            .await,
        document["components"]["schemas"]["Method"]["enum"]
    );
    browser.tab_to("#start-experiment").await;
    browser.press(&[Key::Enter]).await;
    let error = "document.querySelector('[data-error-for=domains]').textContent";
    browser
        .until(&format!("{error} !== ''"), "showed the domains error")
        .await;
    assert_eq!(browser.text("#experiment-error").await, "");
    browser
        .shift_tab_to("#experiment-domains input[value=tiger]")
        .await;
    browser.press(&[Key::Space]).await;
    browser.tab_to("#experiment-episodes").await;
    browser.press(&[Key::End]).await;
    browser.press(&[Key::Backspace]).await;
    browser.type_text("1").await;
    browser.tab_to("#start-experiment").await;
    browser.press(&[Key::Enter]).await;
    browser
        .until(
            "document.querySelector('#experiment-figure') && document.querySelector('#experiment-figure').complete && document.querySelector('#experiment-figure').naturalWidth > 0",
            "showed the figure",
        )
        .await;
    let hash = browser.eval("location.hash").await;
    let id = hash
        .as_str()
        .unwrap()
        .trim_start_matches("#/experiments/")
        .to_string();
    let (_, experiment) = app.get(&token, &format!("/v1/experiments/{id}")).await;
    assert_eq!(experiment["state"], "succeeded", "{experiment}");
    assert_eq!(experiment["seeds"], 1);
    assert_eq!(experiment["episodes"], 1);
    assert_eq!(
        experiment["grid"],
        json!([{"domain": "tiger", "methods": ["oracle", "random"]}])
    );
    browser.shift_tab_to("main a[href='#/experiments']").await;
    browser.press(&[Key::Enter]).await;
    browser.find(&format!("tr[data-experiment='{id}'] a")).await;
    browser.screenshot("experiment-form.png").await;
    browser
        .assert_no_console_errors_but(&[
            "/v1/experiments - Failed to load resource: the server responded with a status of 422",
        ])
        .await;
}

/// The results figure, rendered by the headless browser as a reader sees it: on three grids
/// (the nine built-in domains with bars far below the axis's floor, far above the oracle and
/// with wide whiskers; one domain; a long domain name first) every domain label lies below the
/// plot area and overlaps no bar, no cut-off value and no other label, every text lies inside
/// the picture, the picture's height is fitted to its content (no more than 30 px empty below
/// it), and the caption names the proposer and the seeds.
#[tokio::test]
async fn the_results_figure_keeps_its_labels_outside_the_plot_and_fits_its_height() {
    use pomdp_coder::app::experiments::figure;
    use pomdp_coder::app::experiments::results::ResultsDocument;

    let nine = [
        "tiger",
        "rocksample",
        "minigrid-empty",
        "minigrid-corners",
        "minigrid-lava",
        "minigrid-unlock",
        "minigrid-rooms",
        "object-search-small",
        "object-search-large",
    ];
    let methods = [
        "oracle",
        "uniform-prior",
        "tabular",
        "behavior-cloning",
        "random",
    ];
    // (domain, method) → (mean, standard error): extremes on every domain.
    let value = |d: usize, m: usize| match (d + m) % 5 {
        0 => (1.0, 0.02),
        1 => (-3.5, 0.4),
        2 => (1.6, 0.3),
        3 => (-0.9, 0.35),
        _ => (0.0, 0.0),
    };
    let grids: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (nine.to_vec(), methods.to_vec()),
        (vec!["tiger"], vec!["oracle", "random"]),
        (
            vec!["a-domain-of-a-lab-with-a-long-name", "tiger", "rocksample"],
            vec!["oracle", "tabular", "random"],
        ),
    ];
    let browser = Browser::start().await;
    for (n, (domains, methods)) in grids.iter().enumerate() {
        let mut summary = Vec::new();
        for (d, domain) in domains.iter().enumerate() {
            for (m, method) in methods.iter().enumerate() {
                let (mean, se) = if *method == "oracle" {
                    (1.0, 0.05)
                } else {
                    value(d, m)
                };
                summary.push(json!({
                    "domain": domain, "method": method, "mean_normalized_return": mean,
                    "standard_error": se, "success_rate": 0.5, "episodes": 50,
                    "mean_discounted_return": mean, "random_actions": 0, "failures": 0,
                }));
            }
        }
        let doc: ResultsDocument = serde_json::from_value(json!({
            "experiment_id": "e", "state": "succeeded", "proposer": "none",
            "proposer_label": "none (no method asks a proposer)",
            "grid": domains.iter().map(|d| json!({"domain": d, "methods": methods})).collect::<Vec<_>>(),
            "seeds": 5, "episodes_per_seed": 10, "normalizers": [], "model_sets": {},
            "episodes": [], "summary": summary, "nodes": [], "coverage": [], "tables": [],
            "episode_time": [], "learning_time": [],
        }))
        .unwrap();
        let dir = support::project_dir().join("target/console");
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(format!("figure-{n}.svg"));
        std::fs::write(&path, figure::render(&doc)).unwrap();
        browser
            .client
            .goto(&format!("file://{}", path.display()))
            .await
            .unwrap();
        browser
            .until("document.querySelector('.plot-area')", "drew the figure")
            .await;
        let drawn = browser
            .eval(
                "(() => {
                    const box = e => { const r = e.getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom]; };
                    const all = css => [...document.querySelectorAll(css)].map(box);
                    // A shape's four corners as drawn (its own box through its transform): a
                    // rotated label's bounding box would overlap its neighbours' when it does not.
                    const corners = e => {
                        const b = e.getBBox(), m = e.getCTM();
                        return [[b.x, b.y], [b.x + b.width, b.y], [b.x + b.width, b.y + b.height], [b.x, b.y + b.height]]
                            .map(([x, y]) => [m.a * x + m.c * y + m.e, m.b * x + m.d * y + m.f]);
                    };
                    const shapes = css => [...document.querySelectorAll(css)].map(corners);
                    const svg = document.documentElement;
                    return {
                        width: svg.width.baseVal.value, height: svg.height.baseVal.value,
                        plot: box(document.querySelector('.plot-area')),
                        bars: shapes('.bar'), cuts: shapes('.cut'), labels: shapes('.x-label'),
                        texts: all('text'), legend: all('.legend-entry'),
                        caption: [...document.querySelectorAll('.caption')].map(e => e.textContent),
                    };
                })()",
            )
            .await;
        let boxes = |key: &str| -> Vec<[f64; 4]> {
            drawn[key]
                .as_array()
                .unwrap()
                .iter()
                .map(|b| serde_json::from_value(b.clone()).unwrap())
                .collect()
        };
        let shapes = |key: &str| -> Vec<Quad> {
            drawn[key]
                .as_array()
                .unwrap()
                .iter()
                .map(|b| serde_json::from_value(b.clone()).unwrap())
                .collect()
        };
        let plot: [f64; 4] = serde_json::from_value(drawn["plot"].clone()).unwrap();
        let (width, height) = (
            drawn["width"].as_f64().unwrap(),
            drawn["height"].as_f64().unwrap(),
        );
        let labels = shapes("labels");
        assert_eq!(labels.len(), domains.len(), "figure {n}: {drawn}");
        let obstacles: Vec<Quad> = shapes("bars").into_iter().chain(shapes("cuts")).collect();
        assert_eq!(
            shapes("bars").len(),
            domains.len() * methods.len(),
            "figure {n}"
        );
        for (i, label) in labels.iter().enumerate() {
            assert!(
                label.iter().all(|corner| corner[1] >= plot[3]),
                "figure {n}: label {i} {label:?} reaches into the plot area {plot:?}"
            );
            for o in &obstacles {
                assert!(
                    !overlap(label, o),
                    "figure {n}: label {i} {label:?} overlaps {o:?}"
                );
            }
            for (j, other) in labels.iter().enumerate().filter(|(j, _)| *j != i) {
                assert!(
                    !overlap(label, other),
                    "figure {n}: labels {i} and {j} overlap"
                );
            }
        }
        let texts = boxes("texts");
        for t in &texts {
            assert!(
                t[0] >= 0.0 && t[1] >= 0.0 && t[2] <= width && t[3] <= height,
                "figure {n}: a text {t:?} leaves the {width}×{height} picture"
            );
        }
        let content_bottom = texts
            .iter()
            .chain(&boxes("legend"))
            .map(|t| t[3])
            .fold(0.0, f64::max);
        assert!(
            height - content_bottom <= 30.0,
            "figure {n}: {:.0} px empty below the content ({content_bottom:.0} of {height})",
            height - content_bottom
        );
        let caption = drawn["caption"].to_string();
        assert!(
            caption.contains("proposer: none (no method asks a proposer)")
                && caption.contains("learning seeds 0–4, 10 episodes each"),
            "figure {n}: {caption}"
        );
        browser.screenshot(&format!("figure-{n}.png")).await;
    }
    browser.assert_no_console_errors().await;
}

/// A convex quadrilateral's corners, in order.
type Quad = [[f64; 2]; 4];

/// Whether two convex quadrilaterals share interior points (no axis of either's edges separates
/// them: the separating-axis test).
fn overlap(a: &Quad, b: &Quad) -> bool {
    let separates = |shape: &Quad| {
        (0..4).any(|i| {
            let (p, q) = (shape[i], shape[(i + 1) % 4]);
            let axis = [q[1] - p[1], p[0] - q[0]];
            let project = |s: &Quad| {
                s.iter()
                    .map(|c| c[0] * axis[0] + c[1] * axis[1])
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                        (lo.min(v), hi.max(v))
                    })
            };
            let ((alo, ahi), (blo, bhi)) = (project(a), project(b));
            ahi <= blo || bhi <= alo
        })
    };
    !separates(a) && !separates(b)
}

/// A run stopped at its token budget shows what it spent of it, and its page resumes it with a
/// larger one; the new-run form offers the candidates in flight and the budget.
#[tokio::test]
async fn a_run_stopped_at_its_token_budget_is_resumed_from_its_page() {
    let app = TestApp::start().await;
    let token = app.user("lena").await;
    let (_, dataset) = app
        .post(
            &token,
            "/v1/datasets",
            json!({"domain": "tiger", "demos": true}),
        )
        .await;
    // Hand-written (scripted) replies: they report no tokens, so the budget counts characters.
    let script: String = (0..6)
        .map(|_| {
            format!(
                "=== observation\n{}",
                reply("Listening reveals the tiger.", WRONG_OBSERVATION)
            )
        })
        .collect();
    let (status, run) = app
        .post(
            &token,
            "/v1/learning-runs",
            json!({"dataset_id": dataset["id"], "kinds": ["observation"], "proposer": {"scripted": script},
                   "budget": 5, "parallel": 2, "max_tokens": 3000}),
        )
        .await;
    assert_eq!(status, 201, "{run}");
    let id = run["id"].as_str().unwrap().to_string();
    let browser = Browser::start().await;
    sign_in(&browser, &app, &token).await;
    browser.eval("(location.hash = '#/runs', true)").await;
    // The form is drawn once the page has its datasets.
    browser.find("#run-max-tokens").await;
    assert_eq!(
        browser
            .eval("document.querySelector('#run-parallel').value")
            .await,
        json!("1")
    );
    browser
        .client
        .goto(&format!("{}/#/runs/{id}", app.base))
        .await
        .unwrap();
    browser
        .until(
            "document.querySelector('#run-state') && document.querySelector('#run-state').textContent === 'budget_exhausted'",
            "showed the run stopped at its budget",
        )
        .await;
    let usage = browser.text("#run-usage").await;
    assert!(
        usage.contains("of 3000 tokens") && usage.contains("2 in flight per kind"),
        "{usage}"
    );
    browser.click("#resume-max-tokens").await;
    browser.type_text("1000000").await;
    browser.click("#resume-run button[type=submit]").await;
    browser
        .until(
            "document.querySelector('#run-state') && document.querySelector('#run-state').textContent === 'succeeded'",
            "followed the resumed run to its end",
        )
        .await;
    let (_, run) = app.get(&token, &format!("/v1/learning-runs/{id}")).await;
    assert_eq!(run["settings"]["max_tokens"], 1_000_000, "{run}");
    assert_eq!(run["kinds"]["observation"]["nodes"], 6, "{run}");
    browser.assert_no_console_errors().await;
}
