//! Who is calling: the [`Caller`] extractor reads `Authorization: Bearer <token>`, finds the
//! token's user (only hashes are stored) and applies that user's rate limit for the route's
//! class ([`RouteClass`]). In local mode (`serve --local`, loopback only) a request without a
//! token is the local user's.

use std::num::NonZeroU32;
use std::time::Duration;

use axum::extract::{FromRequestParts, MatchedPath};
use axum::http::request::Parts;
use axum::http::Method;
use governor::clock::{Clock, DefaultClock};
use governor::{DefaultKeyedRateLimiter, Quota, RateLimiter};

use super::error::ApiError;
use super::AppState;
use crate::edge::config::{Rate, Rates};
use crate::store::users::User;

/// The authenticated user of a request.
pub struct Caller(pub User);

/// The tokens presented lately, by hash, with their user (or none): for a couple of seconds a
/// token costs no database round trip, so a flood of requests (most of them answered 429) does
/// not reach the database. Revoking tokens on this server forgets them at once; another server
/// on a shared database sees a revocation within [`KnownTokens::TTL`].
#[derive(Default)]
pub struct KnownTokens {
    seen: parking_lot::Mutex<std::collections::HashMap<String, (Option<User>, std::time::Instant)>>,
}

impl KnownTokens {
    pub const TTL: Duration = Duration::from_secs(2);
    /// More than this many at once and the cache starts afresh.
    const MOST: usize = 10_000;

    fn get(&self, hash: &str) -> Option<Option<User>> {
        let seen = self.seen.lock();
        seen.get(hash)
            .filter(|(_, at)| at.elapsed() < Self::TTL)
            .map(|(user, _)| user.clone())
    }

    fn put(&self, hash: String, user: Option<User>) {
        let mut seen = self.seen.lock();
        if seen.len() >= Self::MOST {
            seen.clear();
        }
        seen.insert(hash, (user, std::time::Instant::now()));
    }

    /// Forgets every token (after a revocation).
    pub fn forget(&self) {
        self.seen.lock().clear();
    }
}

/// What a route costs, for its rate limit: each class has its own bucket per user.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RouteClass {
    Read,
    Sessions,
    Sandbox,
    Write,
}

impl RouteClass {
    /// The class of `method` on the matched `route`.
    pub fn of(method: &Method, route: &str) -> RouteClass {
        const SANDBOX: [&str; 6] = [
            "/v1/programs",
            "/v1/programs/{id}/distribution",
            "/v1/programs/{id}/fit",
            "/v1/programs/evidence",
            "/v1/domains",
            "/v1/datasets",
        ];
        if method == Method::GET || method == Method::HEAD {
            RouteClass::Read
        } else if route.starts_with("/v1/sessions") || route.starts_with("/v1/simulate") {
            RouteClass::Sessions
        } else if method == Method::POST && SANDBOX.contains(&route) {
            RouteClass::Sandbox
        } else {
            RouteClass::Write
        }
    }

    fn name(self) -> &'static str {
        match self {
            RouteClass::Read => "read",
            RouteClass::Sessions => "sessions",
            RouteClass::Sandbox => "sandbox",
            RouteClass::Write => "write",
        }
    }
}

/// Per-user request rates, one token bucket per user and route class.
pub struct RateLimits {
    read: DefaultKeyedRateLimiter<String>,
    sessions: DefaultKeyedRateLimiter<String>,
    sandbox: DefaultKeyedRateLimiter<String>,
    write: DefaultKeyedRateLimiter<String>,
}

fn limiter(rate: Rate) -> DefaultKeyedRateLimiter<String> {
    let quota = Quota::per_second(NonZeroU32::new(rate.per_second.max(1)).expect("positive"))
        .allow_burst(NonZeroU32::new(rate.burst.max(1)).expect("positive"));
    RateLimiter::keyed(quota)
}

impl RateLimits {
    pub fn new(rates: &Rates) -> RateLimits {
        RateLimits {
            read: limiter(rates.read),
            sessions: limiter(rates.sessions),
            sandbox: limiter(rates.sandbox),
            write: limiter(rates.write),
        }
    }

    /// Takes one request of `class` from `user_id`'s bucket, or answers 429 with the time to
    /// wait in `Retry-After`.
    pub fn check(&self, user_id: &str, class: RouteClass) -> Result<(), ApiError> {
        let limiter = match class {
            RouteClass::Read => &self.read,
            RouteClass::Sessions => &self.sessions,
            RouteClass::Sandbox => &self.sandbox,
            RouteClass::Write => &self.write,
        };
        limiter
            .check_key(&user_id.to_string())
            .map_err(|not_until| {
                let wait = not_until.wait_time_from(DefaultClock::default().now());
                ApiError::too_many(
                    "rate_limited",
                    format!(
                        "too many {} requests from this user; retry in {} ms",
                        class.name(),
                        wait.as_millis().max(1)
                    ),
                )
                .retry_after(wait.max(Duration::from_millis(1)))
            })
    }

    /// Forgets the buckets of users idle long enough to be full again (called now and then).
    pub fn shrink(&self) {
        for limiter in [&self.read, &self.sessions, &self.sandbox, &self.write] {
            limiter.retain_recent();
            limiter.shrink_to_fit();
        }
    }
}

impl FromRequestParts<AppState> for Caller {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &AppState) -> Result<Caller, ApiError> {
        let header = parts.headers.get(axum::http::header::AUTHORIZATION);
        let user = match header {
            None => match &state.local_user {
                Some(user) => user.clone(),
                None => {
                    return Err(ApiError::unauthorized(
                        "send `Authorization: Bearer <token>` (make one with `pomdp-coder admin create-user NAME`)",
                    ))
                }
            },
            Some(value) => {
                let token = value
                    .to_str()
                    .ok()
                    .and_then(|v| v.strip_prefix("Bearer "))
                    .map(str::trim)
                    .ok_or_else(|| ApiError::unauthorized("the Authorization header must be `Bearer <token>`"))?;
                let hash = crate::store::users::token_hash(token);
                let user = match state.known_tokens.get(&hash) {
                    Some(known) => known,
                    None => {
                        let found = state.store.authenticate(token).await?;
                        state.known_tokens.put(hash, found.clone());
                        found
                    }
                };
                user.ok_or_else(|| ApiError::unauthorized("unknown or revoked token"))?
            }
        };
        let route = parts
            .extensions
            .get::<MatchedPath>()
            .map_or("", |p| p.as_str());
        let class = RouteClass::of(&parts.method, route);
        state.rate_limits.check(&user.id, class)?;
        Ok(Caller(user))
    }
}

impl Caller {
    /// Refuses callers who are not admins.
    pub fn require_admin(&self) -> Result<(), ApiError> {
        if self.0.is_admin {
            Ok(())
        } else {
            Err(ApiError::forbidden("this needs an admin's token"))
        }
    }
}
