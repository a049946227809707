//! Token budgets: the most prompt and completion tokens a run (or an experiment, shared by its
//! runs and direct-LLM cells) may spend. A request reserves its estimate before it is sent and
//! settles what it spent once answered, so requests in flight at once cannot pass the limit
//! together; one whose estimate would pass it is not sent, and the work stops in the state
//! `budget_exhausted`, resumable with a larger budget.
//!
//! The estimate of a request is its prompt's characters ÷ 4 (a common rule of thumb for
//! English and code) plus the mean completion of the answers counted so far. An answer is
//! counted by the tokens the endpoint reports, or, when it reports none, by the same
//! characters ÷ 4 rule on its prompt and reply ([`exchange_tokens`]), so a resumed budget
//! counts the stored exchanges exactly as the live one did.

use std::sync::Arc;

use parking_lot::Mutex;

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
        (None, None) => (
            estimate(prompt_chars),
            estimate(reply_chars),
        ),
        (p, c) => (p.unwrap_or(0), c.unwrap_or(0)),
    }
}

fn estimate(chars: usize) -> i64 {
    chars.div_ceil(CHARS_PER_TOKEN) as i64
}

/// A limit on tokens and what has been spent and reserved against it.
#[derive(Debug)]
pub struct TokenBudget {
    limit: i64,
    state: Mutex<Spent>,
}

#[derive(Debug, Default)]
struct Spent {
    tokens: i64,
    reserved: i64,
    completions: i64,
    answers: i64,
}

impl TokenBudget {
    /// A budget of `limit` tokens of which the `(prompt, completion)` pairs in `spent` are gone.
    pub fn new(limit: i64, spent: impl IntoIterator<Item = (i64, i64)>) -> Arc<TokenBudget> {
        let mut state = Spent::default();
        for (prompt, completion) in spent {
            state.tokens += prompt + completion;
            state.completions += completion;
            state.answers += 1;
        }
        Arc::new(TokenBudget {
            limit,
            state: Mutex::new(state),
        })
    }

    pub fn limit(&self) -> i64 {
        self.limit
    }

    /// Tokens spent so far.
    pub fn spent(&self) -> i64 {
        self.state.lock().tokens
    }

    /// Reserves the estimate of a request whose prompt has `prompt_chars` characters; `None`
    /// when spending it would pass the limit.
    pub fn reserve(self: &Arc<Self>, prompt_chars: usize) -> Option<Reservation> {
        let mut state = self.state.lock();
        let completion = match state.answers {
            0 => 0,
            n => state.completions / n,
        };
        let tokens = estimate(prompt_chars) + completion;
        if state.tokens + state.reserved + tokens > self.limit {
            return None;
        }
        state.reserved += tokens;
        Some(Reservation {
            budget: self.clone(),
            tokens,
        })
    }
}

/// A request's estimate held against a budget until it is settled (or dropped unanswered).
#[derive(Debug)]
pub struct Reservation {
    budget: Arc<TokenBudget>,
    tokens: i64,
}

impl Reservation {
    /// The answer spent `(prompt, completion)` tokens.
    pub fn settle(self, (prompt, completion): (i64, i64)) {
        let mut state = self.budget.state.lock();
        state.tokens += prompt + completion;
        state.completions += completion;
        state.answers += 1;
    }
}

impl Drop for Reservation {
    fn drop(&mut self) {
        self.budget.state.lock().reserved -= self.tokens;
    }
}

/// Reserves a request's estimate against every budget in `budgets`, or none of them.
pub fn reserve_all(budgets: &[Arc<TokenBudget>], prompt_chars: usize) -> Option<Vec<Reservation>> {
    budgets.iter().map(|b| b.reserve(prompt_chars)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn requests_in_flight_together_cannot_pass_the_limit() {
        let budget = TokenBudget::new(100, []);
        let a = budget.reserve(160).expect("40 of 100");
        let b = budget.reserve(160).expect("80 of 100");
        assert!(budget.reserve(160).is_none(), "120 would pass 100");
        a.settle((40, 10));
        drop(b);
        // 50 spent, nothing reserved; the next estimate is 40 + the mean completion, 10.
        assert_eq!(budget.spent(), 50);
        assert!(budget.reserve(160).is_some());
        assert!(budget.reserve(200).is_none(), "50 + 60 passes 100");
    }

    #[test]
    fn an_answer_without_usage_is_counted_by_its_characters() {
        assert_eq!(exchange_tokens(None, None, 401, 8), (101, 2));
        assert_eq!(exchange_tokens(Some(7), None, 401, 8), (7, 0));
        let budget = TokenBudget::new(10, [(3, 4), (1, 2)]);
        assert_eq!(budget.spent(), 10);
        assert!(budget.reserve(0).is_none(), "the mean completion alone passes it");
    }
}
