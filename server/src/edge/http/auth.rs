//! Who is calling: the [`Caller`] extractor reads `Authorization: Bearer <token>`, finds the
//! token's user (only hashes are stored) and applies that user's rate limit. In local mode
//! (`serve --local`, loopback only) a request without a token is the local user's.

use std::num::NonZeroU32;

use axum::extract::FromRequestParts;
use axum::http::request::Parts;
use governor::{DefaultKeyedRateLimiter, Quota, RateLimiter};

use super::error::ApiError;
use super::AppState;
use crate::store::users::User;

/// The authenticated user of a request.
pub struct Caller(pub User);

/// Per-user request rates.
pub struct RateLimits {
    limiter: DefaultKeyedRateLimiter<String>,
}

impl RateLimits {
    /// `per_second` sustained, bursts of `burst`.
    pub fn new(per_second: u32, burst: u32) -> RateLimits {
        let quota = Quota::per_second(NonZeroU32::new(per_second.max(1)).expect("positive"))
            .allow_burst(NonZeroU32::new(burst.max(1)).expect("positive"));
        RateLimits {
            limiter: RateLimiter::keyed(quota),
        }
    }

    fn check(&self, user_id: &str) -> Result<(), ApiError> {
        self.limiter.check_key(&user_id.to_string()).map_err(|_| {
            ApiError::too_many(
                "rate_limited",
                "too many requests from this user; slow down and retry",
            )
        })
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
                state
                    .store
                    .authenticate(token)
                    .await?
                    .ok_or_else(|| ApiError::unauthorized("unknown or revoked token"))?
            }
        };
        state.rate_limits.check(&user.id)?;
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
