//! The one error type of the HTTP edge: every failure answers JSON `{code, message}` (and
//! `field` when one field of the request is at fault) with the right status. 5xx bodies say
//! nothing of the cause, which is logged once, inside the request's span.
//!
//! [`ApiJson`] is axum's `Json` with its rejections in the same shape: malformed JSON is 400,
//! a well-formed body of the wrong shape is 422 naming the path of the bad field, a body over the
//! limit is 413.

use axum::extract::rejection::JsonRejection;
use axum::extract::{FromRequest, Request};
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use axum::Json;
use serde::de::DeserializeOwned;
use serde::Serialize;
use utoipa::ToSchema;

use crate::app::deletes::DeleteError;
use crate::app::evidence::AskError;
use crate::app::sessions::SessionError;
use crate::domain::dataset::DataError;
use crate::domain::DomainError;
use crate::guest::pool::Interrupted;
use crate::store::deletes::Dependents;
use crate::store::StoreError;

/// An error answer.
#[derive(Debug)]
pub struct ApiError {
    pub status: StatusCode,
    pub code: &'static str,
    pub message: String,
    pub field: Option<String>,
    /// How long to wait before trying again (a rate limit), sent as `Retry-After`.
    pub retry_after: Option<std::time::Duration>,
    /// What refers to a resource a delete was refused for (boxed: most errors have none).
    pub dependents: Option<Box<Dependents>>,
}

/// The body of every error answer.
#[derive(Serialize, ToSchema)]
pub struct ErrorBody {
    /// Stable, snake_case: branch on this.
    pub code: String,
    /// For people.
    pub message: String,
    /// The request field at fault, when there is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
    /// A refused delete's dependents: the stored work that refers to the resource (what
    /// `?cascade=true` would delete too), by kind.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dependents: Option<Dependents>,
}

impl ApiError {
    pub fn new(status: StatusCode, code: &'static str, message: impl Into<String>) -> ApiError {
        ApiError {
            status,
            code,
            message: message.into(),
            field: None,
            retry_after: None,
            dependents: None,
        }
    }

    /// The same error, telling the client to wait `wait` before trying again.
    pub fn retry_after(self, wait: std::time::Duration) -> ApiError {
        ApiError {
            retry_after: Some(wait),
            ..self
        }
    }

    pub fn not_found(what: &str, id: &str) -> ApiError {
        ApiError::new(
            StatusCode::NOT_FOUND,
            "not_found",
            format!("no {what} `{id}`"),
        )
    }

    /// 422: the request is well-formed but `field` cannot be accepted.
    pub fn invalid(field: &str, message: impl Into<String>) -> ApiError {
        ApiError {
            field: Some(field.to_string()),
            ..ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, "invalid_field", message)
        }
    }

    pub fn conflict(message: impl Into<String>) -> ApiError {
        ApiError::new(StatusCode::CONFLICT, "conflict", message)
    }

    pub fn too_many(code: &'static str, message: impl Into<String>) -> ApiError {
        ApiError::new(StatusCode::TOO_MANY_REQUESTS, code, message)
    }

    pub fn unauthorized(message: impl Into<String>) -> ApiError {
        ApiError::new(StatusCode::UNAUTHORIZED, "unauthorized", message)
    }

    pub fn forbidden(message: impl Into<String>) -> ApiError {
        ApiError::new(StatusCode::FORBIDDEN, "forbidden", message)
    }

    /// 500: the service failed. The cause is logged here, not sent.
    pub fn internal(cause: impl std::fmt::Display) -> ApiError {
        tracing::error!(%cause, "internal error");
        ApiError::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            "internal",
            "the service failed; the cause is in its log",
        )
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let body = ErrorBody {
            code: self.code.to_string(),
            message: self.message,
            field: self.field,
            dependents: self.dependents.map(|d| *d),
        };
        let mut response = (self.status, Json(body)).into_response();
        if let Some(wait) = self.retry_after {
            // Whole seconds, rounded up, as the header's grammar has it.
            let seconds = wait.as_secs() + u64::from(wait.subsec_nanos() > 0);
            response.headers_mut().insert(
                axum::http::header::RETRY_AFTER,
                axum::http::HeaderValue::from(seconds.max(1)),
            );
        }
        if self.status == StatusCode::UNAUTHORIZED {
            response.headers_mut().insert(
                "www-authenticate",
                axum::http::HeaderValue::from_static("Bearer"),
            );
        }
        response
    }
}

impl From<StoreError> for ApiError {
    fn from(e: StoreError) -> ApiError {
        match e {
            StoreError::Conflict(m) => ApiError::conflict(m),
            other => ApiError::internal(other),
        }
    }
}

impl From<DomainError> for ApiError {
    fn from(e: DomainError) -> ApiError {
        match e {
            DomainError::Unknown { .. } => ApiError {
                field: Some("domain".into()),
                ..ApiError::new(StatusCode::NOT_FOUND, "unknown_domain", e.to_string())
            },
            other => ApiError::internal(other),
        }
    }
}

impl From<SessionError> for ApiError {
    fn from(e: SessionError) -> ApiError {
        match e {
            SessionError::NotFound(id) => ApiError::not_found("session", &id),
            e @ SessionError::NoStep(..) => {
                ApiError::new(StatusCode::NOT_FOUND, "step_not_found", e.to_string())
            }
            e @ SessionError::BeliefNotKept(..) => {
                ApiError::new(StatusCode::NOT_FOUND, "belief_not_kept", e.to_string())
            }
            SessionError::Invalid(field, message) => ApiError::invalid(field, message),
            SessionError::Setting(e) => ApiError::invalid(&e.field, e.message),
            SessionError::Conflict(m) => ApiError::conflict(m),
            SessionError::Model(m) => {
                ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, "model_failed", m)
            }
            SessionError::Store(StoreError::LimitReached(m)) => {
                ApiError::too_many("too_many_sessions", m)
            }
            SessionError::Store(s) => s.into(),
            SessionError::Internal(m) => ApiError::internal(m),
            SessionError::Interrupted(i) => i.into(),
        }
    }
}

impl From<DeleteError> for ApiError {
    fn from(e: DeleteError) -> ApiError {
        match e {
            DeleteError::NotFound(what, id) => ApiError::not_found(what, &id),
            DeleteError::Referenced(message, dependents) => ApiError {
                dependents: Some(dependents),
                ..ApiError::new(StatusCode::CONFLICT, "referenced", message)
            },
            DeleteError::Live(message, dependents) => ApiError {
                dependents: Some(dependents),
                ..ApiError::new(StatusCode::CONFLICT, "in_use", message)
            },
            DeleteError::Store(e) => e.into(),
        }
    }
}

impl From<AskError> for ApiError {
    fn from(e: AskError) -> ApiError {
        let unprocessable = |code, e: &AskError| {
            ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, code, e.to_string())
        };
        match e {
            AskError::Invalid(field, message) => ApiError::invalid(&field, message),
            AskError::Episodes(DataError::Field {
                line,
                step,
                field,
                message,
            }) => ApiError::invalid(
                "episodes",
                format!("episode {line}, step {step}, field `{field}`: {message}"),
            ),
            AskError::Episodes(other) => ApiError::internal(other),
            AskError::DoesNotBuild(..) => unprocessable("model_set_does_not_build", &e),
            AskError::ModelFailed(_) => unprocessable("model_failed", &e),
            AskError::NotEnumerable(_) => unprocessable("not_enumerable", &e),
            AskError::Interrupted(i) => i.into(),
            AskError::Service(m) => ApiError::internal(m),
        }
    }
}

impl From<Interrupted> for ApiError {
    fn from(i: Interrupted) -> ApiError {
        match i {
            Interrupted::OverBudget(_) => ApiError::new(
                StatusCode::UNPROCESSABLE_ENTITY,
                "budget_exceeded",
                format!(
                    "{i}; nothing was stored. Ask for less (fewer samples, particles, episodes) or \
                     ask the server's administrator for a larger --request-budget"
                ),
            ),
            // Its client went away: nobody reads this answer.
            Interrupted::Cancelled => {
                ApiError::new(StatusCode::SERVICE_UNAVAILABLE, "cancelled", i.to_string())
            }
            Interrupted::Failed(m) => ApiError::internal(m),
        }
    }
}

/// A query string whose rejections answer in the `{code, message}` shape (400 `bad_query`).
pub struct ApiQuery<T>(pub T);

impl<T: DeserializeOwned, S: Send + Sync> axum::extract::FromRequestParts<S> for ApiQuery<T> {
    type Rejection = ApiError;

    async fn from_request_parts(
        parts: &mut axum::http::request::Parts,
        state: &S,
    ) -> Result<Self, ApiError> {
        match axum::extract::Query::<T>::from_request_parts(parts, state).await {
            Ok(axum::extract::Query(value)) => Ok(ApiQuery(value)),
            Err(rejection) => Err(ApiError::new(
                StatusCode::BAD_REQUEST,
                "bad_query",
                rejection.body_text(),
            )),
        }
    }
}

/// `?cascade=true` on a delete.
#[derive(Debug, Default, serde::Deserialize, utoipa::IntoParams)]
#[into_params(parameter_in = Query)]
pub struct DeleteQuery {
    /// Delete the stored work that refers to the resource too (what a refused delete's 409
    /// names in `dependents`); without it a resource anything refers to is not deleted.
    #[serde(default)]
    #[param(required = false)]
    pub cascade: bool,
}

/// A JSON body whose rejections answer in the `{code, message}` shape.
pub struct ApiJson<T>(pub T);

impl<T: DeserializeOwned, S: Send + Sync> FromRequest<S> for ApiJson<T> {
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &S) -> Result<Self, ApiError> {
        match Json::<T>::from_request(req, state).await {
            Ok(Json(value)) => Ok(ApiJson(value)),
            Err(rejection) => Err(json_rejection(rejection)),
        }
    }
}

fn json_rejection(rejection: JsonRejection) -> ApiError {
    let status = rejection.status();
    let text = rejection.body_text();
    match rejection {
        JsonRejection::JsonDataError(_) => {
            // "Failed to deserialize the JSON body into the target type: path: message".
            let detail = text
                .strip_prefix("Failed to deserialize the JSON body into the target type: ")
                .unwrap_or(&text)
                .to_string();
            let field = detail
                .split_once(": ")
                .map(|(path, _)| path.to_string())
                .filter(|p| !p.contains(' '));
            ApiError {
                field,
                ..ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, "invalid_body", detail)
            }
        }
        JsonRejection::JsonSyntaxError(_) => {
            ApiError::new(StatusCode::BAD_REQUEST, "malformed_json", text)
        }
        JsonRejection::MissingJsonContentType(_) => ApiError::new(
            StatusCode::UNSUPPORTED_MEDIA_TYPE,
            "unsupported_media_type",
            "send the body as JSON with `Content-Type: application/json`",
        ),
        _ if status == StatusCode::PAYLOAD_TOO_LARGE => ApiError::new(
            StatusCode::PAYLOAD_TOO_LARGE,
            "body_too_large",
            "the request body is over the size limit",
        ),
        _ => ApiError::new(StatusCode::BAD_REQUEST, "bad_body", text),
    }
}
