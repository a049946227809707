//! The HTTP edge (axum): the REST API under `/v1`, `/healthz`, `/metrics`, the web console at
//! `/` ([`console`]), and the service's start-up and graceful shutdown.
//!
//! Handlers are thin: they authenticate the caller ([`auth::Caller`]), parse the body
//! ([`error::ApiJson`]), call a use case (sessions, datasets, programs, learning, experiments) and map its
//! typed errors to `{code, message}` answers ([`error::ApiError`]). Every route is declared with
//! its OpenAPI description next to it (utoipa), so `/v1/openapi.json` lists exactly the routes
//! the router serves.

pub mod admin;
pub mod auth;
pub mod connections;
pub mod console;
pub mod datasets;
pub mod domains;
pub mod error;
pub mod events;
pub mod experiments;
pub mod fit;
pub mod guards;
pub mod learning;
pub mod programs;
pub mod sessions;
pub mod simulate;

use std::net::SocketAddr;
use std::sync::Arc;
use std::time::Instant;

use axum::extract::{DefaultBodyLimit, MatchedPath, Request, State};
use axum::http::{HeaderName, StatusCode};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::{Json, Router};
use serde_json::json;
use tower_http::request_id::{MakeRequestUuid, PropagateRequestIdLayer, SetRequestIdLayer};
use tower_http::trace::TraceLayer;
use utoipa::OpenApi;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::app::domains::SharedDomains;
use crate::app::experiments::work::{work_until_stopped, WorkSettings};
use crate::app::experiments::Experiments;
use crate::app::learn::{Learner, RunState};
use crate::app::sessions::Sessions;
use crate::domain::registry::Registry;
use crate::edge::config::{Config, ServiceLimits};
use crate::edge::telemetry::{metrics, RequestLabels, RouteLabels};
use crate::guest::builder::ProgramBuilder;
use crate::llm::client::{ChatClient, LlmConfig};
use crate::store::users::User;
use crate::store::Store;
use error::ApiError;

/// What every handler shares.
#[derive(Clone)]
pub struct AppState {
    pub config: Config,
    pub store: Store,
    pub programs: Arc<ProgramBuilder>,
    pub registry: Arc<Registry>,
    pub sessions: Arc<Sessions>,
    pub learner: Learner,
    pub experiments: Experiments,
    /// The users' domains, kept in step with the database.
    pub domains: Arc<SharedDomains>,
    pub limits: ServiceLimits,
    pub rate_limits: Arc<auth::RateLimits>,
    /// Tokens presented lately, with their users.
    pub known_tokens: Arc<auth::KnownTokens>,
    /// The event streams open, per user; they end at shutdown.
    pub streams: Arc<events::Streams>,
    /// Cancelled when the server shuts down.
    pub shutdown: tokio_util::sync::CancellationToken,
    /// In local mode, the user of requests that carry no token.
    pub local_user: Option<User>,
}

impl AppState {
    /// Runs `user_id`'s blocking work (guest calls, parsing untrusted source) on the sandbox
    /// pool, in the user's fair share of it and within the request's budget; dropped with the
    /// request (its client went away), the work stops at its next guest call.
    pub async fn sandboxed<T: Send + 'static>(
        &self,
        user_id: &str,
        f: impl FnOnce() -> T + Send + 'static,
    ) -> Result<T, ApiError> {
        let budget = Some(self.limits.request_budget);
        Ok(self.programs.pool.run_for(user_id, budget, f).await?)
    }
}

#[derive(OpenApi)]
#[openapi(
    info(title = "POMDP Coder", description = "Learns POMDP models as LLM-written probabilistic programs, runs them sandboxed, and plans with them. Every /v1 route takes `Authorization: Bearer <token>`; errors are `{code, message, field?}`."),
    tags(
        (name = "domains"), (name = "datasets"), (name = "programs"), (name = "learning"), (name = "experiments"), (name = "sessions"), (name = "simulate"), (name = "admin")
    ),
    modifiers(&BearerAuth),
    security(("bearer" = []))
)]
struct ApiDoc;

struct BearerAuth;

impl utoipa::Modify for BearerAuth {
    fn modify(&self, openapi: &mut utoipa::openapi::OpenApi) {
        use utoipa::openapi::security::{HttpAuthScheme, HttpBuilder, SecurityScheme};
        let components = openapi.components.get_or_insert_with(Default::default);
        components.add_security_scheme(
            "bearer",
            SecurityScheme::Http(HttpBuilder::new().scheme(HttpAuthScheme::Bearer).build()),
        );
    }
}

/// The `/v1` routes with their OpenAPI document.
fn api() -> (Router<AppState>, utoipa::openapi::OpenApi) {
    OpenApiRouter::with_openapi(ApiDoc::openapi())
        .routes(routes!(domains::list, domains::register))
        .routes(routes!(domains::show, domains::delete))
        .routes(routes!(datasets::create, datasets::list))
        .routes(routes!(datasets::show, datasets::delete))
        .routes(routes!(datasets::add_episodes))
        .routes(routes!(datasets::episode))
        .routes(routes!(programs::submit, programs::list))
        .routes(routes!(programs::show, programs::delete))
        .routes(routes!(programs::distribution))
        .routes(routes!(programs::evidence))
        .routes(routes!(fit::fit_program))
        .routes(routes!(learning::create, learning::list))
        .routes(routes!(learning::show, learning::delete_run))
        .routes(routes!(learning::nodes))
        .routes(routes!(learning::exchanges))
        .routes(routes!(learning::cancel))
        .routes(routes!(learning::resume))
        .routes(routes!(learning::events))
        .routes(routes!(learning::assemble, learning::model_sets))
        .routes(routes!(learning::model_set, learning::delete_model_set))
        .routes(routes!(experiments::create, experiments::list))
        .routes(routes!(experiments::show, experiments::delete))
        .routes(routes!(experiments::events))
        .routes(routes!(experiments::results))
        .routes(routes!(experiments::summary_csv))
        .routes(routes!(experiments::figure_svg))
        .routes(routes!(experiments::report_md))
        .routes(routes!(experiments::cancel))
        .routes(routes!(experiments::resume))
        .routes(routes!(sessions::create, sessions::list))
        .routes(routes!(sessions::show, sessions::close))
        .routes(routes!(sessions::plan))
        .routes(routes!(sessions::step))
        .routes(routes!(sessions::belief))
        .routes(routes!(sessions::step_belief))
        .routes(routes!(simulate::reset))
        .routes(routes!(simulate::step))
        .routes(routes!(admin::users))
        .routes(routes!(admin::revoke))
        .split_for_parts()
}

/// The OpenAPI document of the `/v1` routes.
pub fn openapi() -> utoipa::openapi::OpenApi {
    api().1
}

/// The routes, without a socket (tests call it directly).
pub fn router(state: AppState) -> Router {
    let (v1, doc) = api();
    let doc = Arc::new(doc);
    let request_id = HeaderName::from_static("x-request-id");
    v1.route(
        "/v1/openapi.json",
        get(move || async move { Json(doc.as_ref().clone()) }),
    )
    .route("/healthz", get(healthz))
    .merge(console::routes())
    .route("/metrics", get(metrics_text))
    .fallback(not_found)
    .method_not_allowed_fallback(method_not_allowed)
    .layer(DefaultBodyLimit::max(state.limits.max_body_bytes))
    .layer(middleware::from_fn_with_state(
        state.limits.clone(),
        guards::time_limit,
    ))
    .layer(middleware::from_fn_with_state(
        state.local_user.is_some(),
        guards::local_only,
    ))
    .layer(middleware::from_fn(record_metrics))
    .layer(
        TraceLayer::new_for_http().make_span_with(|request: &Request| {
            let route = request
                .extensions()
                .get::<MatchedPath>()
                .map(|p| p.as_str().to_string())
                .unwrap_or_default();
            let id = request
                .headers()
                .get("x-request-id")
                .and_then(|v| v.to_str().ok())
                .unwrap_or("");
            tracing::info_span!("request", method = %request.method(), route, request_id = id)
        }),
    )
    .layer(PropagateRequestIdLayer::new(request_id.clone()))
    .layer(SetRequestIdLayer::new(request_id, MakeRequestUuid))
    .with_state(state)
}

async fn healthz(State(state): State<AppState>) -> Response {
    match state.store.ping().await {
        Ok(_) => Json(json!({"status": "ok"})).into_response(),
        Err(e) => ApiError::new(
            StatusCode::SERVICE_UNAVAILABLE,
            "unavailable",
            format!("the database does not answer: {e}"),
        )
        .into_response(),
    }
}

async fn metrics_text(
    State(state): State<AppState>,
    headers: axum::http::HeaderMap,
) -> Result<impl IntoResponse, ApiError> {
    if let Some(token) = &state.limits.metrics_token {
        guards::require_metrics_token(&headers, token)?;
    }
    let shared = state.sessions.shared_answer_bytes();
    let app = crate::app::metrics::metrics();
    app.shared_answer_bytes
        .set(i64::try_from(shared).unwrap_or(i64::MAX));
    if state.store.postgres_url().is_some() {
        match state.store.work_totals().await {
            Ok(totals) => app.show_work(&totals),
            Err(e) => tracing::warn!(error = %e, "the work items were not counted"),
        }
    }
    Ok((
        [(
            axum::http::header::CONTENT_TYPE,
            "text/plain; version=0.0.4; charset=utf-8",
        )],
        metrics().encode(),
    ))
}

async fn not_found(request: Request) -> ApiError {
    ApiError::new(
        StatusCode::NOT_FOUND,
        "not_found",
        format!("no route {} {}", request.method(), request.uri().path()),
    )
}

async fn method_not_allowed(request: Request) -> ApiError {
    ApiError::new(
        StatusCode::METHOD_NOT_ALLOWED,
        "method_not_allowed",
        format!(
            "{} is not allowed on {}",
            request.method(),
            request.uri().path()
        ),
    )
}

/// Counts each request by matched route, method and status, and times it.
async fn record_metrics(request: Request, next: Next) -> Response {
    let route = request
        .extensions()
        .get::<MatchedPath>()
        .map(|p| p.as_str().to_string())
        .unwrap_or_else(|| "unmatched".to_string());
    let method = request.method().to_string();
    let start = Instant::now();
    let response = next.run(request).await;
    let m = metrics();
    m.requests
        .get_or_create(&RequestLabels {
            route: route.clone(),
            method,
            status: response.status().as_u16(),
        })
        .inc();
    m.request_seconds
        .get_or_create(&RouteLabels { route })
        .observe(start.elapsed().as_secs_f64());
    response
}

/// A bound, not yet serving, application: `main` and the tests both use it.
pub struct Application {
    listener: tokio::net::TcpListener,
    state: AppState,
    /// Whether this process plays queued work items (on a shared database).
    works: bool,
}

/// How the service is started.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Requests without a token are the local user's (only on a loopback address).
    pub local: bool,
    /// The LLM endpoint of `openai` runs; from the environment (`LLM_BASE_URL`, ...) when
    /// absent.
    pub llm: Option<LlmConfig>,
    /// On a shared database, only answer requests: claim no experiment's work items (other
    /// processes, `pomdp-coder worker`, do).
    pub no_work: bool,
}

impl Application {
    /// Opens the store (applying migrations) and binds `addr` (port 0 picks a free port).
    pub async fn build(
        config: Config,
        addr: &str,
        options: Options,
    ) -> anyhow::Result<Application> {
        std::fs::create_dir_all(&config.data_dir)?;
        let store = config.open_store().await?;
        let programs = Arc::new(ProgramBuilder::new(&config.guest())?);
        let registry = Arc::new(config.registry());
        let sessions = Arc::new(Sessions::new(
            store.clone(),
            programs.clone(),
            registry.clone(),
            config.service.session_cache_bytes,
            Some(config.service.request_budget),
        ));
        let llm = match options.llm.clone().or_else(LlmConfig::from_env) {
            Some(c) => Some(Arc::new(ChatClient::new(c)?)),
            None => None,
        };
        let learner = Learner::new(
            store.clone(),
            programs.clone(),
            registry.clone(),
            llm.clone(),
        );
        let experiments = Experiments::new(
            store.clone(),
            programs.clone(),
            learner.clone(),
            registry.clone(),
            llm,
            config.project_dir.clone(),
        );
        // A drive here waits for the items; this process's own worker (below) plays them.
        experiments.set_work_settings(WorkSettings {
            in_drive: false,
            ..WorkSettings::default()
        });
        let listener = tokio::net::TcpListener::bind(addr).await?;
        let local_user = if options.local {
            let bound = listener.local_addr()?;
            anyhow::ensure!(
                bound.ip().is_loopback(),
                "local mode (no tokens) only listens on a loopback address, not {bound}"
            );
            Some(store.ensure_user(crate::store::users::LOCAL_USER).await?)
        } else {
            None
        };
        let limits = config.service.clone();
        let domains = Arc::new(SharedDomains::new(
            store.clone(),
            registry.clone(),
            programs.clone(),
        ));
        // A registration or deletion a stopped process left half done is finished or undone
        // before the first request.
        domains.repair().await?;
        let shutdown = tokio_util::sync::CancellationToken::new();
        Ok(Application {
            listener,
            state: AppState {
                rate_limits: Arc::new(auth::RateLimits::new(&limits.rates)),
                known_tokens: Arc::default(),
                streams: Arc::new(events::Streams::new(
                    limits.max_streams_per_user,
                    shutdown.clone(),
                )),
                shutdown,
                limits,
                config,
                store,
                programs,
                registry,
                sessions,
                learner,
                experiments,
                domains,
                local_user,
            },
            works: !options.no_work,
        })
    }

    pub fn local_addr(&self) -> std::io::Result<SocketAddr> {
        self.listener.local_addr()
    }

    /// Whether requests without a token are accepted (local mode).
    pub fn is_local(&self) -> bool {
        self.state.local_user.is_some()
    }

    /// Serves until ctrl-c or SIGTERM, letting in-flight requests finish. Learning runs and
    /// experiments left unfinished by an earlier process are resumed first (on a shared
    /// database, queued: their items' leases hand them on); on shutdown, running ones simply
    /// stop (every node is stored as it is made) and resume at the next start.
    pub async fn run(self) -> anyhow::Result<()> {
        let shared = self.state.store.postgres_url().is_some();
        if shared {
            let restored = self.state.domains.follow().await?;
            tracing::info!(
                restored,
                "following the users' domains on the shared database"
            );
            // Events of jobs other processes drive stream from here too.
            self.state.learner.relay_events();
            self.state.experiments.relay_events();
        }
        for id in self.state.learner.resumable_runs().await? {
            if !shared {
                tracing::info!(run_id = %id, "resuming learning run");
                learning::spawn_drive(self.state.learner.clone(), id);
                continue;
            }
            // On a shared database a lapsed lease hands a run on; only a run a server created
            // and stopped before queuing is queued here (a `learn` command drives its own).
            let run = self.state.store.run_any(&id).await?;
            if run.is_some_and(|r| r.state == RunState::Queued)
                && self.state.store.run_work(&id).await?.is_none()
            {
                tracing::info!(run_id = %id, "queuing learning run");
                learning::start(&self.state, id, false);
            }
        }
        for id in self.state.experiments.resumable().await? {
            tracing::info!(experiment_id = %id, "resuming experiment");
            experiments::spawn_drive(self.state.experiments.clone(), id);
        }
        let stop = tokio_util::sync::CancellationToken::new();
        let mut worker = None;
        if self.works && shared {
            let (experiments, stop) = (self.state.experiments.clone(), stop.clone());
            worker = Some(tokio::spawn(async move {
                let settings = experiments.work_settings();
                work_until_stopped(&experiments, &settings, stop).await;
            }));
        }
        let settings = connections::ConnectionSettings {
            header_read_timeout: self.state.limits.header_read_timeout,
            max_connections: self.state.limits.max_connections,
            grace: std::time::Duration::from_secs(10),
        };
        let (closing, rates) = (self.state.shutdown.clone(), self.state.rate_limits.clone());
        // Idle users' rate buckets are forgotten now and then.
        let forgetting = tokio::spawn(async move {
            loop {
                tokio::time::sleep(std::time::Duration::from_secs(60)).await;
                rates.shrink();
            }
        });
        let app = router(self.state);
        let signalled = async move {
            shutdown_signal().await;
            // Event streams end now, so they do not hold the graceful shutdown open.
            closing.cancel();
        };
        connections::serve(self.listener, app, settings, signalled).await?;
        forgetting.abort();
        // The items playing here stop at their next episode and go back to the queue, for
        // another process or the next start; a cell slower than that loses its lease instead.
        stop.cancel();
        if let Some(worker) = worker {
            let _ = tokio::time::timeout(std::time::Duration::from_secs(10), worker).await;
        }
        Ok(())
    }
}

/// Ctrl-c or SIGTERM: what stops a server, and a worker.
pub(crate) async fn shutdown_signal() {
    let ctrl_c = tokio::signal::ctrl_c();
    let mut term = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate())
        .expect("SIGTERM handler");
    tokio::select! {
        _ = ctrl_c => {},
        _ = term.recv() => {},
    }
}
