//! Middleware that guards the whole service: a time limit on every request that is not an
//! event stream ([`time_limit`]), the loopback checks of local mode ([`local_only`]), and the
//! metrics token ([`require_metrics_token`]).

use axum::extract::{MatchedPath, Request, State};
use axum::http::{header, HeaderMap, Method, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

use super::error::ApiError;
use crate::edge::config::{Secret, ServiceLimits};

/// Ends a request that takes longer than its limit with 408 `request_timeout` (its body read
/// included, so a client that trickles a body is cut off too). Event streams are exempt; a
/// domain registration, which builds the domain's library with rustc, has a longer limit.
pub async fn time_limit(
    State(limits): State<ServiceLimits>,
    request: Request,
    next: Next,
) -> Response {
    let route = request
        .extensions()
        .get::<MatchedPath>()
        .map(|p| p.as_str().to_string())
        .unwrap_or_default();
    if route.ends_with("/events") {
        return next.run(request).await;
    }
    let limit = if request.method() == Method::POST && route == "/v1/domains" {
        limits.registration_timeout
    } else {
        limits.request_timeout
    };
    match tokio::time::timeout(limit, next.run(request)).await {
        Ok(response) => response,
        Err(_) => ApiError::new(
            StatusCode::REQUEST_TIMEOUT,
            "request_timeout",
            format!(
                "the request took longer than the server's limit of {} s",
                limit.as_secs()
            ),
        )
        .into_response(),
    }
}

/// Whether `host` (a `Host` header's value, or an origin's authority) names this machine's
/// loopback interface, with or without a port.
fn is_loopback_host(host: &str) -> bool {
    let name = match host.strip_prefix('[') {
        // [::1] or [::1]:8080
        Some(rest) => match rest.split_once(']') {
            Some((inside, after)) if after.is_empty() || after.starts_with(':') => inside,
            _ => return false,
        },
        None => host.rsplit_once(':').map_or(host, |(name, port)| {
            if port.chars().all(|c| c.is_ascii_digit()) {
                name
            } else {
                host
            }
        }),
    };
    let name = name.trim_end_matches('.').to_ascii_lowercase();
    name == "localhost"
        || name.ends_with(".localhost")
        || name
            .parse::<std::net::IpAddr>()
            .is_ok_and(|ip| ip.is_loopback())
}

/// In local mode (requests without a token are the local user's) a request must name a
/// loopback host, and one that comes from a web page must come from a loopback origin: a page
/// elsewhere, or one whose name was rebound to 127.0.0.1, gets 403 and never the local user's
/// data.
pub async fn local_only(State(local): State<bool>, request: Request, next: Next) -> Response {
    if local {
        if let Err(e) = check_local(request.headers()) {
            return e.into_response();
        }
    }
    next.run(request).await
}

fn check_local(headers: &HeaderMap) -> Result<(), ApiError> {
    let host = headers
        .get(header::HOST)
        .and_then(|v| v.to_str().ok())
        .unwrap_or("");
    if !is_loopback_host(host) {
        return Err(ApiError::new(
            StatusCode::FORBIDDEN,
            "not_loopback",
            format!(
                "in local mode the server answers only requests to a loopback host, not `{host}`"
            ),
        ));
    }
    if let Some(origin) = headers.get(header::ORIGIN) {
        let origin = origin.to_str().unwrap_or("");
        let authority = origin
            .strip_prefix("http://")
            .or_else(|| origin.strip_prefix("https://"))
            .unwrap_or("");
        if !is_loopback_host(authority) {
            return Err(ApiError::new(
                StatusCode::FORBIDDEN,
                "cross_origin",
                format!("in local mode the server refuses requests from the web origin `{origin}`"),
            ));
        }
    }
    Ok(())
}

/// Refuses a `/metrics` request that does not carry the metrics token (401).
pub fn require_metrics_token(headers: &HeaderMap, token: &Secret) -> Result<(), ApiError> {
    let sent = headers
        .get(header::AUTHORIZATION)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.strip_prefix("Bearer "))
        .map(str::trim)
        .unwrap_or("");
    // Compared in time that does not depend on where the two first differ.
    let (a, b) = (sent.as_bytes(), token.0.as_bytes());
    let same = a.len() == b.len() && a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0;
    if same {
        Ok(())
    } else {
        Err(ApiError::unauthorized(
            "/metrics needs `Authorization: Bearer <metrics token>` on this server",
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loopback_hosts_are_told_from_others() {
        for host in [
            "localhost",
            "localhost:8080",
            "127.0.0.1",
            "127.0.0.1:3000",
            "127.1.2.3:80",
            "[::1]",
            "[::1]:8080",
            "app.localhost:1",
            "LOCALHOST.",
        ] {
            assert!(is_loopback_host(host), "{host}");
        }
        for host in [
            "",
            "example.com",
            "127.0.0.1.nip.io",
            "evil.com:8080",
            "10.0.0.1",
            "[::2]:80",
            "[::1]x",
            "localhost.evil.com",
        ] {
            assert!(!is_loopback_host(host), "{host}");
        }
    }

    #[test]
    fn local_mode_refuses_foreign_hosts_and_origins() {
        let headers = |pairs: &[(header::HeaderName, &str)]| {
            let mut map = HeaderMap::new();
            for (name, value) in pairs {
                map.insert(name.clone(), value.parse().unwrap());
            }
            map
        };
        assert!(check_local(&headers(&[(header::HOST, "127.0.0.1:8080")])).is_ok());
        assert!(check_local(&headers(&[
            (header::HOST, "localhost:8080"),
            (header::ORIGIN, "http://localhost:8080")
        ]))
        .is_ok());
        let rebound = check_local(&headers(&[(header::HOST, "attacker.example:8080")]));
        assert_eq!(rebound.unwrap_err().code, "not_loopback");
        let page = check_local(&headers(&[
            (header::HOST, "127.0.0.1:8080"),
            (header::ORIGIN, "https://attacker.example"),
        ]));
        assert_eq!(page.unwrap_err().code, "cross_origin");
        let opaque = check_local(&headers(&[
            (header::HOST, "127.0.0.1:8080"),
            (header::ORIGIN, "null"),
        ]));
        assert_eq!(opaque.unwrap_err().code, "cross_origin");
    }

    #[test]
    fn the_metrics_token_must_match() {
        let token = Secret("s3cret".into());
        let mut headers = HeaderMap::new();
        assert!(require_metrics_token(&headers, &token).is_err());
        headers.insert(header::AUTHORIZATION, "Bearer s3cre".parse().unwrap());
        assert!(require_metrics_token(&headers, &token).is_err());
        headers.insert(header::AUTHORIZATION, "Bearer s3cret".parse().unwrap());
        assert!(require_metrics_token(&headers, &token).is_ok());
    }
}
