//! The web console: plain HTML, CSS and JavaScript modules from `server/console/`, embedded in
//! the binary and served at `/` (the page) and `/console/…` (its assets). It has no build step;
//! its one library, Prism (syntax highlighting), is a pinned copy in `server/console/vendor/`
//! (`fetch.sh` there fetches and checks it again). It speaks only the public `/v1` API, with the
//! caller's token from the browser's `sessionStorage`.
//!
//! Every answer carries a strict Content-Security-Policy (scripts, styles and connections from
//! this server only, no inline script, no framing) and `X-Content-Type-Options: nosniff`. The
//! page learns whether the server runs in local mode (no token needed) from a `<meta>` tag filled
//! in here, so the console never has to provoke a 401 to find out.

use axum::extract::{Path, State};
use axum::http::header::{CACHE_CONTROL, CONTENT_TYPE, X_CONTENT_TYPE_OPTIONS};
use axum::http::{HeaderName, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::Router;

use super::error::ApiError;
use super::AppState;

/// The page's policy: everything from this server, nothing inline, never framed.
const CONTENT_SECURITY_POLICY: &str = "default-src 'self'; script-src 'self'; style-src 'self'; \
img-src 'self' data: blob:; connect-src 'self'; object-src 'none'; base-uri 'none'; \
form-action 'self'; frame-ancestors 'none'";

/// Where the page says whether tokens are needed; replaced on every answer.
const LOCAL_MARK: &str = "{{local}}";

const INDEX: &str = include_str!("../../../console/index.html");

/// The assets under `/console/`: name, content type, bytes.
const ASSETS: &[(&str, &str, &str)] = &[
    (
        "style.css",
        "text/css; charset=utf-8",
        include_str!("../../../console/style.css"),
    ),
    (
        "favicon.svg",
        "image/svg+xml",
        include_str!("../../../console/favicon.svg"),
    ),
    ("app.js", JS, include_str!("../../../console/app.js")),
    ("api.js", JS, include_str!("../../../console/api.js")),
    ("dom.js", JS, include_str!("../../../console/dom.js")),
    ("belief.js", JS, include_str!("../../../console/belief.js")),
    ("diff.js", JS, include_str!("../../../console/diff.js")),
    ("tree.js", JS, include_str!("../../../console/tree.js")),
    (
        "sessions.js",
        JS,
        include_str!("../../../console/sessions.js"),
    ),
    ("runs.js", JS, include_str!("../../../console/runs.js")),
    (
        "domains.js",
        JS,
        include_str!("../../../console/domains.js"),
    ),
    (
        "datasets.js",
        JS,
        include_str!("../../../console/datasets.js"),
    ),
    (
        "experiments.js",
        JS,
        include_str!("../../../console/experiments.js"),
    ),
    (
        "prism-core.js",
        JS,
        include_str!("../../../console/vendor/prism-core.js"),
    ),
    (
        "prism-rust.js",
        JS,
        include_str!("../../../console/vendor/prism-rust.js"),
    ),
];

const JS: &str = "text/javascript; charset=utf-8";

/// The console's routes (merged into the application's router).
pub fn routes() -> Router<AppState> {
    Router::new()
        .route("/", get(index))
        .route("/console/{name}", get(asset))
}

async fn index(State(state): State<AppState>) -> Response {
    let local = if state.local_user.is_some() {
        "true"
    } else {
        "false"
    };
    answer("text/html; charset=utf-8", INDEX.replace(LOCAL_MARK, local))
}

async fn asset(Path(name): Path<String>) -> Response {
    match ASSETS.iter().find(|(n, _, _)| *n == name) {
        Some((_, content_type, body)) => answer(content_type, body.to_string()),
        None => ApiError::new(
            StatusCode::NOT_FOUND,
            "not_found",
            format!("no console asset `{name}`"),
        )
        .into_response(),
    }
}

fn answer(content_type: &str, body: String) -> Response {
    let mut response = body.into_response();
    let headers = response.headers_mut();
    headers.insert(
        CONTENT_TYPE,
        HeaderValue::from_str(content_type).expect("a valid content type"),
    );
    headers.insert(
        HeaderName::from_static("content-security-policy"),
        HeaderValue::from_static(CONTENT_SECURITY_POLICY),
    );
    headers.insert(X_CONTENT_TYPE_OPTIONS, HeaderValue::from_static("nosniff"));
    headers.insert(
        HeaderName::from_static("referrer-policy"),
        HeaderValue::from_static("no-referrer"),
    );
    // The assets change with the binary; a stale copy would speak an older API.
    headers.insert(CACHE_CONTROL, HeaderValue::from_static("no-cache"));
    response
}
