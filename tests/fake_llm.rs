//! A fake LLM: a real HTTP server on loopback speaking the chat-completions protocol
//! (`POST /v1/chat/completions`), serving scripted behaviours in order (or computing each answer
//! from the request, `Behaviour::Respond`), recording every request and the most it held at
//! once ([`FakeLlm::peak`]). It runs on its own thread and runtime, so it keeps answering while a
//! test blocks on a child process.

use std::sync::{Arc, Mutex};
use std::time::Duration;

use axum::extract::State;
use axum::http::{HeaderMap, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::post;
use axum::{Json, Router};

/// What the fake does for one request.
#[derive(Clone, Debug)]
pub enum Behaviour {
    /// Answer with this content (after an optional delay), reporting 100 prompt and 50
    /// completion tokens.
    Reply { text: String, delay: Duration },
    /// As `Reply`, reporting tokens as an endpoint whose tokenizer makes a token of every 4
    /// characters would: of the messages' contents, and of the reply.
    Measured { text: String, delay: Duration },
    /// Answer with an HTTP error status and optional `Retry-After` seconds.
    Status {
        status: u16,
        retry_after: Option<u64>,
    },
    /// Never answer (hold the connection open).
    Hang,
    /// Decide from the request itself (e.g. answer learning prompts with programs and
    /// direct-LLM prompts with actions).
    Respond(Responder),
    /// Answer with the reply of the first `(needle, reply)` whose needle the last message
    /// contains (500 when none does): one script for questions asked concurrently.
    ByPrompt(Vec<(String, String)>),
}

/// A behaviour computed from each request the fake sees.
#[derive(Clone)]
pub struct Responder(pub Arc<dyn Fn(&Seen) -> Behaviour + Send + Sync>);

impl Responder {
    pub fn new(f: impl Fn(&Seen) -> Behaviour + Send + Sync + 'static) -> Responder {
        Responder(Arc::new(f))
    }
}

impl std::fmt::Debug for Responder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Responder(..)")
    }
}

impl Behaviour {
    pub fn reply(text: impl Into<String>) -> Behaviour {
        Behaviour::Reply {
            text: text.into(),
            delay: Duration::ZERO,
        }
    }
}

/// One request as the fake saw it.
#[derive(Clone, Debug)]
pub struct Seen {
    pub body: serde_json::Value,
    pub authorization: Option<String>,
}

impl Seen {
    /// The content of the last message (the user's prompt).
    pub fn last_message(&self) -> String {
        self.body["messages"]
            .as_array()
            .and_then(|m| m.last())
            .and_then(|m| m["content"].as_str())
            .unwrap_or_default()
            .to_string()
    }

    pub fn messages(&self) -> usize {
        self.body["messages"].as_array().map_or(0, Vec::len)
    }
}

#[derive(Default)]
struct Shared {
    script: Vec<Behaviour>,
    then: Option<Behaviour>,
    seen: Vec<Seen>,
    /// Requests being answered now, and the most at once.
    in_flight: usize,
    peak: usize,
}

/// Counts a request in flight until it is answered (or its client goes away).
struct InFlight(Arc<Mutex<Shared>>);

impl InFlight {
    fn new(shared: &Arc<Mutex<Shared>>) -> InFlight {
        let mut s = shared.lock().unwrap();
        s.in_flight += 1;
        s.peak = s.peak.max(s.in_flight);
        InFlight(shared.clone())
    }
}

impl Drop for InFlight {
    fn drop(&mut self) {
        self.0.lock().unwrap().in_flight -= 1;
    }
}

/// The running fake.
pub struct FakeLlm {
    /// What `LLM_BASE_URL` should be: `http://127.0.0.1:PORT/v1`.
    pub base_url: String,
    shared: Arc<Mutex<Shared>>,
}

impl FakeLlm {
    /// Serves `script` in order, then `then` for every later request (500 when `None`).
    pub fn start(script: Vec<Behaviour>, then: Option<Behaviour>) -> FakeLlm {
        let shared = Arc::new(Mutex::new(Shared {
            script: script.into_iter().rev().collect(),
            then,
            ..Shared::default()
        }));
        let app = Router::new()
            .route("/v1/chat/completions", post(answer))
            .with_state(shared.clone());
        let listener = std::net::TcpListener::bind("127.0.0.1:0").expect("bind loopback");
        listener.set_nonblocking(true).expect("nonblocking");
        let port = listener.local_addr().expect("addr").port();
        std::thread::spawn(move || {
            let rt = tokio::runtime::Builder::new_current_thread()
                .enable_all()
                .build()
                .expect("runtime");
            rt.block_on(async move {
                let listener = tokio::net::TcpListener::from_std(listener).expect("listener");
                axum::serve(listener, app).await.expect("fake LLM serves");
            });
        });
        FakeLlm {
            base_url: format!("http://127.0.0.1:{port}/v1"),
            shared,
        }
    }

    /// The requests seen so far.
    pub fn seen(&self) -> Vec<Seen> {
        self.shared.lock().unwrap().seen.clone()
    }

    /// The most requests the fake was answering at once.
    pub fn peak(&self) -> usize {
        self.shared.lock().unwrap().peak
    }
}

async fn answer(
    State(shared): State<Arc<Mutex<Shared>>>,
    headers: HeaderMap,
    Json(body): Json<serde_json::Value>,
) -> Response {
    let _in_flight = InFlight::new(&shared);
    let behaviour = {
        let mut s = shared.lock().unwrap();
        let seen = Seen {
            body: body.clone(),
            authorization: headers
                .get("authorization")
                .and_then(|v| v.to_str().ok())
                .map(str::to_string),
        };
        s.seen.push(seen.clone());
        match s.script.pop().or_else(|| s.then.clone()) {
            Some(Behaviour::Respond(Responder(f))) => Some(f(&seen)),
            other => other,
        }
    };
    let behaviour = match behaviour {
        Some(Behaviour::ByPrompt(routes)) => {
            let prompt = body["messages"]
                .as_array()
                .and_then(|m| m.last())
                .and_then(|m| m["content"].as_str())
                .unwrap_or_default();
            routes
                .into_iter()
                .find(|(needle, _)| prompt.contains(needle.as_str()))
                .map(|(_, text)| Behaviour::reply(text))
        }
        other => other,
    };
    let completion = |text: String, prompt: usize, completion: usize| {
        Json(serde_json::json!({
            "id": "chatcmpl-fake",
            "object": "chat.completion",
            "model": "fake-model",
            "choices": [{"index": 0, "message": {"role": "assistant", "content": text}, "finish_reason": "stop"}],
            "usage": {"prompt_tokens": prompt, "completion_tokens": completion, "total_tokens": prompt + completion},
        }))
        .into_response()
    };
    match behaviour {
        Some(Behaviour::Reply { text, delay }) => {
            tokio::time::sleep(delay).await;
            completion(text, 100, 50)
        }
        Some(Behaviour::Measured { text, delay }) => {
            tokio::time::sleep(delay).await;
            let chars: usize = body["messages"]
                .as_array()
                .map(|m| {
                    m.iter()
                        .map(|m| m["content"].as_str().map_or(0, str::len))
                        .sum()
                })
                .unwrap_or(0);
            let reply = text.len().div_ceil(4);
            completion(text, chars.div_ceil(4), reply)
        }
        Some(Behaviour::Status {
            status,
            retry_after,
        }) => {
            let mut response = (
                StatusCode::from_u16(status).unwrap(),
                Json(serde_json::json!({"error": {"message": "fake status"}})),
            )
                .into_response();
            if let Some(secs) = retry_after {
                response
                    .headers_mut()
                    .insert("retry-after", secs.to_string().parse().unwrap());
            }
            response
        }
        Some(Behaviour::Respond(_)) => (
            StatusCode::INTERNAL_SERVER_ERROR,
            "a responder answered with another responder",
        )
            .into_response(),
        Some(Behaviour::Hang) => {
            tokio::time::sleep(Duration::from_secs(3600)).await;
            StatusCode::GATEWAY_TIMEOUT.into_response()
        }
        Some(Behaviour::ByPrompt(_)) | None => (
            StatusCode::INTERNAL_SERVER_ERROR,
            "the fake's script is exhausted",
        )
            .into_response(),
    }
}
