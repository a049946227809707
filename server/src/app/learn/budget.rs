//! Token budgets: the most prompt and completion tokens a run (or an experiment, shared by its
//! runs and direct-LLM cells) may spend. A request reserves its estimate before it is sent and
//! settles what it spent once answered, so requests in flight at once cannot pass the limit
//! together: one that fits what is spent but not what is reserved waits for the requests out to
//! settle; one whose estimate would pass what is spent is not sent, and the work stops in the
//! state `budget_exhausted`, resumable with a larger budget.
//!
//! The estimate of a request is its prompt's characters at the endpoint's own rate (the prompt
//! tokens it reported per character so far; 4 characters a token, a common rule of thumb for
//! English and code, before the first answer) plus the mean completion so far (before the
//! first answer, as many tokens as the prompt). An answer is
//! counted by the tokens the endpoint reports, or, when it reports none, by the same 4
//! characters a token on its prompt and reply ([`exchange_tokens`]), so a resumed budget counts
//! the stored exchanges exactly as the live one did.

use std::sync::Arc;

use parking_lot::Mutex;

use crate::store::learning::ExchangeRow;

/// Characters per token of the estimate.
const CHARS_PER_TOKEN: usize = 4;

/// What an exchange spent: the tokens the endpoint reported, else the estimate from the
/// characters of its prompt and reply.
pub fn exchange_tokens(
    prompt_tokens: Option<i64>,
    completion_tokens: Option<i64>,
    prompt_chars: usize,
    reply_chars: usize,
) -> (i64, i64) {
    match (prompt_tokens, completion_tokens) {
        (None, None) => (estimate(prompt_chars), estimate(reply_chars)),
        (p, c) => (p.unwrap_or(0), c.unwrap_or(0)),
    }
}

/// The bounds of a run's or an experiment's `parallel` (1 to `MAX_PARALLEL` candidates in
/// flight per kind) and `max_tokens` (positive): the field at fault and why, for each use case
/// to answer in its own error.
pub fn check_bounds(
    parallel: Option<usize>,
    max_tokens: Option<i64>,
) -> Result<(), (&'static str, String)> {
    use crate::logic::tree::MAX_PARALLEL;
    if let Some(k) = parallel.filter(|k| !(1..=MAX_PARALLEL).contains(k)) {
        return Err((
            "parallel",
            format!("`parallel` must be from 1 to {MAX_PARALLEL} candidates in flight, not {k}"),
        ));
    }
    if let Some(max) = max_tokens.filter(|m| *m <= 0) {
        return Err((
            "max_tokens",
            format!("`max_tokens` must be a positive number of tokens, not {max}"),
        ));
    }
    Ok(())
}

/// What the answered exchanges among `rows` spent, as a budget counts them: each one's
/// `(prompt, completion)` tokens and its prompt's characters.
pub fn answered(rows: &[ExchangeRow]) -> impl Iterator<Item = ((i64, i64), usize)> + '_ {
    rows.iter().filter_map(|e| {
        let reply = e.response.as_ref()?;
        let tokens = exchange_tokens(
            e.prompt_tokens,
            e.completion_tokens,
            e.prompt.len(),
            reply.len(),
        );
        Some((tokens, e.prompt.len()))
    })
}

fn estimate(chars: usize) -> i64 {
    chars.div_ceil(CHARS_PER_TOKEN) as i64
}

/// A limit on tokens and what has been spent and reserved against it.
#[derive(Debug)]
pub struct TokenBudget {
    limit: i64,
    state: Mutex<Spent>,
    /// Told when a reservation is settled or given back.
    changed: tokio::sync::Notify,
}

#[derive(Debug, Default)]
struct Spent {
    tokens: i64,
    reserved: i64,
    completions: i64,
    answers: i64,
    /// Prompt tokens counted and their prompts' characters: the endpoint's rate.
    prompt_tokens: i64,
    prompt_chars: i64,
}

impl Spent {
    fn count(&mut self, (prompt, completion): (i64, i64), prompt_chars: usize) {
        self.tokens += prompt + completion;
        self.completions += completion;
        self.answers += 1;
        self.prompt_tokens += prompt;
        self.prompt_chars += prompt_chars as i64;
    }

    fn estimate(&self, prompt_chars: usize) -> i64 {
        let prompt = match (self.prompt_tokens, self.prompt_chars) {
            (t, c) if t > 0 && c > 0 => (prompt_chars as f64 * t as f64 / c as f64).ceil() as i64,
            _ => estimate(prompt_chars),
        };
        // Before the first answer, a reply as long as its prompt: a program is rarely longer
        // than the samples and instructions it answers, and requests sent together before any
        // answer must not pass the limit by their replies.
        let completion = match self.answers {
            0 => prompt,
            n => self.completions / n,
        };
        prompt + completion
    }
}

impl TokenBudget {
    /// A budget of `limit` tokens of which the answers in `spent` (`(prompt, completion)`
    /// tokens and the prompt's characters) are gone.
    pub fn new(
        limit: i64,
        spent: impl IntoIterator<Item = ((i64, i64), usize)>,
    ) -> Arc<TokenBudget> {
        let mut state = Spent::default();
        for (tokens, chars) in spent {
            state.count(tokens, chars);
        }
        Arc::new(TokenBudget {
            limit,
            state: Mutex::new(state),
            changed: tokio::sync::Notify::new(),
        })
    }

    pub fn limit(&self) -> i64 {
        self.limit
    }

    /// Tokens spent so far.
    pub fn spent(&self) -> i64 {
        self.state.lock().tokens
    }

    /// Reserves the estimate of a request whose prompt has `prompt_chars` characters, once the
    /// requests out leave room for it; `None` when spending it would pass the limit even with
    /// nothing out.
    pub async fn reserve(self: &Arc<Self>, prompt_chars: usize) -> Option<Reservation> {
        loop {
            let changed = self.changed.notified();
            tokio::pin!(changed);
            changed.as_mut().enable();
            {
                let mut state = self.state.lock();
                let tokens = state.estimate(prompt_chars);
                if state.tokens + tokens > self.limit {
                    return None;
                }
                if state.tokens + state.reserved + tokens <= self.limit {
                    state.reserved += tokens;
                    return Some(Reservation {
                        budget: self.clone(),
                        tokens,
                        prompt_chars,
                    });
                }
            }
            changed.await;
        }
    }
}

/// A request's estimate held against a budget until it is settled (or dropped unanswered).
#[derive(Debug)]
pub struct Reservation {
    budget: Arc<TokenBudget>,
    tokens: i64,
    prompt_chars: usize,
}

impl Reservation {
    /// The answer spent `(prompt, completion)` tokens.
    pub fn settle(self, spent: (i64, i64)) {
        self.budget.state.lock().count(spent, self.prompt_chars);
    }
}

impl Drop for Reservation {
    fn drop(&mut self) {
        self.budget.state.lock().reserved -= self.tokens;
        self.budget.changed.notify_waiters();
    }
}

/// Reserves a request's estimate against every budget in `budgets` (always in their order, so
/// that requests waiting on two budgets never wait on each other), or none of them.
pub async fn reserve_all(
    budgets: &[Arc<TokenBudget>],
    prompt_chars: usize,
) -> Option<Vec<Reservation>> {
    let mut held = Vec::with_capacity(budgets.len());
    for budget in budgets {
        held.push(budget.reserve(prompt_chars).await?);
    }
    Some(held)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[tokio::test]
    async fn requests_in_flight_together_cannot_pass_the_limit() {
        let budget = TokenBudget::new(100, []);
        // Before any answer: 20 for the prompt and as much again for the reply.
        let a = budget.reserve(80).await.expect("40 of 100");
        let b = budget.reserve(80).await.expect("80 of 100");
        // A third fits what is spent, not what is out: it waits.
        let third = tokio::spawn({
            let budget = budget.clone();
            async move { budget.reserve(80).await.map(|r| r.tokens) }
        });
        tokio::task::yield_now().await;
        assert!(!third.is_finished(), "it waits for the requests out");
        // The endpoint counted 20 prompt tokens for 80 characters (1 a 4) and replied with 10:
        // the next estimate is 20 + the mean completion, 10, and 30 + 40 + 30 fits.
        a.settle((20, 10));
        assert_eq!(third.await.unwrap(), Some(30));
        assert_eq!(budget.spent(), 30);
        drop(b);
        // One that would pass the limit even alone is refused at once.
        assert!(
            budget.reserve(244).await.is_none(),
            "30 + 61 + 10 passes 100"
        );
        assert!(budget.reserve(240).await.is_some(), "30 + 60 + 10 is 100");
    }

    #[tokio::test]
    async fn an_answer_without_usage_is_counted_by_its_characters() {
        assert_eq!(exchange_tokens(None, None, 401, 8), (101, 2));
        assert_eq!(exchange_tokens(Some(7), None, 401, 8), (7, 0));
        let budget = TokenBudget::new(10, [((3, 4), 12), ((1, 2), 4)]);
        assert_eq!(budget.spent(), 10);
        assert!(
            budget.reserve(0).await.is_none(),
            "the mean completion alone passes it"
        );
    }

    #[tokio::test]
    async fn prompts_are_estimated_at_the_endpoints_own_rate() {
        // 100 prompt tokens for 4000 characters: 1 a 40, not 1 a 4.
        let budget = TokenBudget::new(1000, [((100, 50), 4000)]);
        let r = budget.reserve(4000).await.expect("150 of the 850 left");
        assert_eq!(r.tokens, 150);
    }
}
