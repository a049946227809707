//! The OpenAI-compatible chat-completions client (hosted APIs, OpenRouter, vLLM, Ollama,
//! llama.cpp): `POST {LLM_BASE_URL}/chat/completions` with the model, the messages and a
//! temperature; a timeout per request, retries with exponential backoff on 429 and 5xx (waiting
//! what `Retry-After` says when it says it), a bound on requests in flight shared fairly
//! between users (`LLM_MAX_CONCURRENT` slots, granted as compile slots are: the waiting user
//! with the fewest requests out first, so one user's experiment cannot take every slot), and
//! the token usage and latency of every answer. The API key is sent as a bearer header only: it is
//! kept in an [`ApiKey`] whose `Debug` hides it, and no error message carries it.

use std::sync::{Arc, OnceLock};
use std::time::{Duration, Instant};

use prometheus_client::encoding::EncodeLabelSet;
use prometheus_client::metrics::counter::Counter;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::gauge::Gauge;
use serde::{Deserialize, Serialize};

use crate::guest::fair::FairSlots;

/// One chat message.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct Message {
    pub role: String,
    pub content: String,
}

impl Message {
    pub fn system(content: impl Into<String>) -> Message {
        Message {
            role: "system".into(),
            content: content.into(),
        }
    }
    pub fn user(content: impl Into<String>) -> Message {
        Message {
            role: "user".into(),
            content: content.into(),
        }
    }
    pub fn assistant(content: impl Into<String>) -> Message {
        Message {
            role: "assistant".into(),
            content: content.into(),
        }
    }
}

/// A secret API key: sent as a header, never printed.
#[derive(Clone)]
pub struct ApiKey(String);

impl ApiKey {
    pub fn new(key: impl Into<String>) -> ApiKey {
        ApiKey(key.into())
    }
}

impl std::fmt::Debug for ApiKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("ApiKey(<hidden>)")
    }
}

/// Where the LLM is and how to talk to it.
#[derive(Clone, Debug)]
pub struct LlmConfig {
    /// The part before `/chat/completions`, e.g. `http://127.0.0.1:11434/v1`.
    pub base_url: String,
    pub model: String,
    pub api_key: Option<ApiKey>,
    /// Wall-clock limit of one request (connect, send, whole answer).
    pub timeout: Duration,
    /// Retries after the first try, on 429, 5xx and transport errors (not on a timeout).
    pub retries: u32,
    /// First backoff; doubled on each retry, capped by `max_backoff`.
    pub backoff: Duration,
    pub max_backoff: Duration,
    /// Requests in flight at once, across every run of this process.
    pub max_concurrent: usize,
    pub temperature: f64,
}

impl LlmConfig {
    /// Defaults for an endpoint and a model.
    pub fn new(base_url: impl Into<String>, model: impl Into<String>) -> LlmConfig {
        LlmConfig {
            base_url: base_url.into(),
            model: model.into(),
            api_key: None,
            timeout: Duration::from_secs(300),
            retries: 5,
            backoff: Duration::from_secs(1),
            max_backoff: Duration::from_secs(60),
            max_concurrent: 4,
            temperature: 0.7,
        }
    }

    /// From `LLM_BASE_URL`, `LLM_MODEL`, `LLM_API_KEY` (optional), `LLM_TIMEOUT_SECS`
    /// (optional, default 300) and `LLM_MAX_CONCURRENT` (optional, default 4); `None` when the
    /// URL or the model is not set.
    pub fn from_env() -> Option<LlmConfig> {
        let var = |name: &str| std::env::var(name).ok().filter(|v| !v.trim().is_empty());
        let mut config = LlmConfig::new(var("LLM_BASE_URL")?, var("LLM_MODEL")?);
        config.api_key = var("LLM_API_KEY").map(ApiKey::new);
        if let Some(secs) = var("LLM_TIMEOUT_SECS").and_then(|s| s.parse::<f64>().ok()) {
            config.timeout = Duration::from_secs_f64(secs.max(0.001));
        }
        if let Some(n) = var("LLM_MAX_CONCURRENT").and_then(|s| s.parse::<usize>().ok()) {
            config.max_concurrent = n.max(1);
        }
        Some(config)
    }
}

/// What the endpoint charges, in some currency per million tokens (`LLM_PRICE_PROMPT`,
/// `LLM_PRICE_COMPLETION`); a price not set is not counted.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Prices {
    pub prompt: Option<f64>,
    pub completion: Option<f64>,
}

impl Prices {
    /// This process's prices, read from the environment once.
    pub fn from_env() -> Prices {
        static PRICES: OnceLock<Prices> = OnceLock::new();
        *PRICES.get_or_init(|| {
            let price = |name: &str| {
                std::env::var(name)
                    .ok()
                    .and_then(|v| v.trim().parse::<f64>().ok())
                    .filter(|p| p.is_finite() && *p >= 0.0)
            };
            Prices {
                prompt: price("LLM_PRICE_PROMPT"),
                completion: price("LLM_PRICE_COMPLETION"),
            }
        })
    }

    /// The cost of `prompt` and `completion` tokens; `None` when neither price is set.
    pub fn cost(&self, prompt: i64, completion: i64) -> Option<f64> {
        if self.prompt.is_none() && self.completion.is_none() {
            return None;
        }
        let per = |tokens: i64, price: Option<f64>| tokens as f64 * price.unwrap_or(0.0) / 1e6;
        Some(per(prompt, self.prompt) + per(completion, self.completion))
    }
}

/// Why a chat request failed for good (after its retries).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LlmError {
    #[error("the LLM did not answer within {0:?}")]
    Timeout(Duration),
    #[error("the LLM answered HTTP {status} after {attempts} attempts: {body}")]
    Status {
        status: u16,
        attempts: u32,
        body: String,
    },
    #[error("cannot reach the LLM after {attempts} attempts: {message}")]
    Transport { attempts: u32, message: String },
    #[error("the LLM's answer is not a chat completion: {0}")]
    BadResponse(String),
}

/// An answer with its accounting.
#[derive(Clone, Debug, PartialEq)]
pub struct Completion {
    pub content: String,
    /// The model that answered (as the server reports it, else the one asked for).
    pub model: String,
    pub prompt_tokens: Option<i64>,
    pub completion_tokens: Option<i64>,
    /// Wall clock from the first try to the answer, retries and waits included.
    pub latency: Duration,
    pub attempts: u32,
}

#[derive(Serialize)]
struct ChatRequest<'a> {
    model: &'a str,
    messages: &'a [Message],
    temperature: f64,
}

#[derive(Deserialize)]
struct ChatResponse {
    model: Option<String>,
    choices: Vec<Choice>,
    usage: Option<Usage>,
}

#[derive(Deserialize)]
struct Choice {
    message: ChoiceMessage,
}

#[derive(Deserialize)]
struct ChoiceMessage {
    content: Option<String>,
}

#[derive(Deserialize)]
struct Usage {
    prompt_tokens: Option<i64>,
    completion_tokens: Option<i64>,
}

/// The chat client: one HTTP connection pool, one bound on requests in flight.
#[derive(Clone)]
pub struct ChatClient {
    config: LlmConfig,
    http: reqwest::Client,
    /// Requests in flight, granted fairly between the users asking (the task's user, as
    /// `fair::as_user` set it).
    slots: Arc<FairSlots>,
}

impl std::fmt::Debug for ChatClient {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ChatClient")
            .field("config", &self.config)
            .finish_non_exhaustive()
    }
}

/// The longest body excerpt kept in an error.
const ERROR_BODY: usize = 300;

impl ChatClient {
    pub fn new(config: LlmConfig) -> Result<ChatClient, LlmError> {
        let http = reqwest::Client::builder()
            .timeout(config.timeout)
            .connect_timeout(config.timeout.min(Duration::from_secs(30)))
            .build()
            .map_err(|e| LlmError::Transport {
                attempts: 0,
                message: e.to_string(),
            })?;
        let slots = Arc::new(FairSlots::new(config.max_concurrent.max(1)));
        Ok(ChatClient {
            config,
            http,
            slots,
        })
    }

    pub fn model(&self) -> &str {
        &self.config.model
    }

    fn url(&self) -> String {
        format!(
            "{}/chat/completions",
            self.config.base_url.trim_end_matches('/')
        )
    }

    /// Sends `messages` and returns the first choice's content, retrying what may pass.
    pub async fn complete(&self, messages: &[Message]) -> Result<Completion, LlmError> {
        let _slot = self.slots.acquire().await;
        let _out = Out::new();
        let start = Instant::now();
        let body = ChatRequest {
            model: &self.config.model,
            messages,
            temperature: self.config.temperature,
        };
        let mut attempts = 0;
        loop {
            attempts += 1;
            let mut request = self.http.post(self.url()).json(&body);
            if let Some(key) = &self.config.api_key {
                request = request.bearer_auth(&key.0);
            }
            let wait = match request.send().await {
                Err(e) if e.is_timeout() => return Err(LlmError::Timeout(self.config.timeout)),
                Err(e) => {
                    if attempts > self.config.retries {
                        return Err(LlmError::Transport {
                            attempts,
                            message: transport_message(&e),
                        });
                    }
                    None
                }
                Ok(response) => {
                    let status = response.status();
                    if status.is_success() {
                        let text = match response.text().await {
                            Ok(t) => t,
                            Err(e) if e.is_timeout() => {
                                return Err(LlmError::Timeout(self.config.timeout))
                            }
                            Err(e) => {
                                return Err(LlmError::BadResponse(transport_message(&e)));
                            }
                        };
                        return self.parse(&text, start, attempts);
                    }
                    let retry_after = retry_after(response.headers());
                    let retryable = status.as_u16() == 429 || status.is_server_error();
                    if !retryable || attempts > self.config.retries {
                        let text = response.text().await.unwrap_or_default();
                        return Err(LlmError::Status {
                            status: status.as_u16(),
                            attempts,
                            body: excerpt(&text),
                        });
                    }
                    retry_after
                }
            };
            let backoff = self
                .config
                .backoff
                .saturating_mul(1 << (attempts - 1).min(16))
                .min(self.config.max_backoff);
            let delay = wait.unwrap_or(backoff).min(self.config.max_backoff);
            tracing::info!(
                attempt = attempts,
                delay_ms = delay.as_millis() as u64,
                "LLM request retried"
            );
            tokio::time::sleep(delay).await;
        }
    }

    fn parse(&self, text: &str, start: Instant, attempts: u32) -> Result<Completion, LlmError> {
        let response: ChatResponse =
            serde_json::from_str(text).map_err(|e| LlmError::BadResponse(e.to_string()))?;
        let content = response
            .choices
            .into_iter()
            .next()
            .and_then(|c| c.message.content)
            .ok_or_else(|| LlmError::BadResponse("no choice with content".into()))?;
        let prompt_tokens = response.usage.as_ref().and_then(|u| u.prompt_tokens);
        let completion_tokens = response.usage.as_ref().and_then(|u| u.completion_tokens);
        count_tokens(prompt_tokens, completion_tokens);
        Ok(Completion {
            content,
            model: response.model.unwrap_or_else(|| self.config.model.clone()),
            prompt_tokens,
            completion_tokens,
            latency: start.elapsed(),
            attempts,
        })
    }
}

/// `Retry-After` in seconds (fractions allowed); HTTP dates are not honoured (backoff instead).
fn retry_after(headers: &reqwest::header::HeaderMap) -> Option<Duration> {
    let value = headers.get(reqwest::header::RETRY_AFTER)?.to_str().ok()?;
    let secs: f64 = value.trim().parse().ok()?;
    (secs.is_finite() && secs >= 0.0).then(|| Duration::from_secs_f64(secs))
}

/// A transport error's text, with the endpoint's URL left out (reqwest never prints headers,
/// so the key cannot appear).
fn transport_message(e: &reqwest::Error) -> String {
    let mut text = e.to_string();
    if let Some(url) = e.url() {
        text = text.replace(url.as_str(), "the LLM endpoint");
    }
    text
}

fn excerpt(text: &str) -> String {
    let mut end = text.len().min(ERROR_BODY);
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    text[..end].to_string()
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct TokenLabels {
    pub direction: String,
}

/// LLM tokens this process used, by direction (`prompt`, `completion`), as the endpoint reported
/// them (the telemetry edge serves them at `/metrics`).
pub fn token_counter() -> &'static Family<TokenLabels, Counter> {
    static TOKENS: OnceLock<Family<TokenLabels, Counter>> = OnceLock::new();
    TOKENS.get_or_init(Family::default)
}

/// LLM requests this process has out now (holding a slot: sent, retrying or waiting out a
/// `Retry-After`), served at `/metrics`.
pub fn in_flight_gauge() -> &'static Gauge {
    static IN_FLIGHT: OnceLock<Gauge> = OnceLock::new();
    IN_FLIGHT.get_or_init(Gauge::default)
}

/// One request counted in [`in_flight_gauge`] while it holds its slot.
struct Out;

impl Out {
    fn new() -> Out {
        in_flight_gauge().inc();
        Out
    }
}

impl Drop for Out {
    fn drop(&mut self) {
        in_flight_gauge().dec();
    }
}

/// Counts the tokens an answer reports having used.
fn count_tokens(prompt: Option<i64>, completion: Option<i64>) {
    for (direction, tokens) in [("prompt", prompt), ("completion", completion)] {
        if let Some(tokens) = tokens.filter(|t| *t > 0) {
            token_counter()
                .get_or_create(&TokenLabels {
                    direction: direction.to_string(),
                })
                .inc_by(tokens as u64);
        }
    }
}
