//! The fully observable MDP under a POMDP, solved on the states reachable from a belief: the
//! value estimate the default planner ([`super::lookahead`]) puts at its leaves, so that a reward
//! beyond its search depth still guides it.
//!
//! From the belief's states, a breadth-first walk over every action's next states (exact, or
//! `rollouts` samples, through [`Queries`]) collects up to `max_states` states; value iteration
//! then gives V_h(s), the best expected discounted return over h steps when the state is known at
//! every step. States past the cap count as worth 0. V_h is an optimistic estimate of what a
//! belief over those states is worth (information is free in it), the usual upper bound of
//! belief-space search (the QMDP value).
//!
//! Pure logic over [`Model`]: no randomness of its own.

use super::intern::FxHashMap;
use super::queries::Queries;
use super::Model;

/// Where an edge leads: a state's row, or past the cap.
const PAST_THE_CAP: u32 = u32::MAX;

/// Relative change under which value iteration counts as converged (later horizons equal it).
const CONVERGED: f64 = 1e-9;

/// The values V_h of the states reached, for the horizons a caller asked to keep.
pub struct MdpValues {
    /// State id → row.
    rows: FxHashMap<u32, u32>,
    /// `kept[k]` holds V_h for h = `first_kept` + k (every row).
    kept: Vec<Vec<f64>>,
    first_kept: usize,
}

impl MdpValues {
    /// Walks the MDP from `roots` (at most `max_states` states) and iterates values up to
    /// `horizon` steps, keeping V_h for h in `keep_from..=horizon`.
    pub fn solve<M: Model>(
        q: &mut Queries<'_, M>,
        roots: &[u32],
        max_states: usize,
        discount: f64,
        horizon: usize,
        keep_from: usize,
    ) -> Result<MdpValues, M::Error> {
        let max_states = max_states.max(1);
        let actions = q.actions.len();
        let mut rows: FxHashMap<u32, u32> = FxHashMap::default();
        let mut order: Vec<u32> = Vec::new();
        for &s in roots {
            if order.len() < max_states && !rows.contains_key(&s) {
                rows.insert(s, order.len() as u32);
                order.push(s);
            }
        }
        // Per (row, action): the expected reward and the range of `edges` it owns.
        let mut rewards: Vec<f64> = Vec::new();
        let mut spans: Vec<(u32, u32)> = Vec::new();
        // (row reached while the episode goes on, probability).
        let mut edges: Vec<(u32, f64)> = Vec::new();
        let mut next_row = 0;
        while next_row < order.len() {
            let s = order[next_row];
            next_row += 1;
            for a in 0..actions as u32 {
                let mut reward = 0.0;
                let start = edges.len() as u32;
                for (s2, p) in q.next_states(s, a)? {
                    let split = q.reward_of(s, a, s2)?;
                    reward += p * (split.reward[0] + split.reward[1]);
                    let w = p * split.mass[0];
                    if w <= 0.0 {
                        continue;
                    }
                    let row = match rows.get(&s2) {
                        Some(&row) => row,
                        None if order.len() < max_states => {
                            let row = order.len() as u32;
                            rows.insert(s2, row);
                            order.push(s2);
                            row
                        }
                        None => PAST_THE_CAP,
                    };
                    edges.push((row, w));
                }
                rewards.push(reward);
                spans.push((start, edges.len() as u32));
            }
        }

        let n = order.len();
        let mut values = vec![0.0; n];
        let mut kept = Vec::new();
        let first_kept = keep_from.min(horizon);
        if first_kept == 0 {
            kept.push(values.clone());
        }
        let mut converged = false;
        for h in 1..=horizon {
            if !converged {
                let mut next = vec![f64::NEG_INFINITY; n];
                let mut change: f64 = 0.0;
                let mut scale: f64 = 1.0;
                for (row, best) in next.iter_mut().enumerate() {
                    for a in 0..actions {
                        let i = row * actions + a;
                        let (start, end) = spans[i];
                        let future: f64 = edges[start as usize..end as usize]
                            .iter()
                            .filter(|e| e.0 != PAST_THE_CAP)
                            .map(|&(r, w)| w * values[r as usize])
                            .sum();
                        *best = best.max(rewards[i] + discount * future);
                    }
                    change = change.max((*best - values[row]).abs());
                    scale = scale.max(best.abs());
                }
                values = next;
                converged = change <= CONVERGED * scale;
            }
            if h >= first_kept {
                kept.push(values.clone());
            }
            if converged && h >= first_kept {
                // Every later horizon has these values.
                break;
            }
        }
        Ok(MdpValues {
            rows,
            kept,
            first_kept,
        })
    }

    /// V_h(s): 0 for a state past the cap or a horizon of 0; horizons outside the kept range
    /// take the nearest kept one.
    pub fn value(&self, state: u32, h: usize) -> f64 {
        if h == 0 {
            return 0.0;
        }
        let Some(&row) = self.rows.get(&state) else {
            return 0.0;
        };
        let k = h.saturating_sub(self.first_kept).min(self.kept.len() - 1);
        self.kept[k][row as usize]
    }

    /// States valued.
    pub fn states(&self) -> usize {
        self.rows.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::plan::toy::{actions, Tiger, LEFT, RIGHT};

    #[test]
    fn tiger_knowing_the_tiger_opens_the_other_door_at_once() {
        let mut model = Tiger::new(0, true);
        let actions = actions();
        let mut q = Queries::new(&mut model, &actions, 1);
        let roots = [q.state_id(&[LEFT]), q.state_id(&[RIGHT])];
        let values = MdpValues::solve(&mut q, &roots, 100, 0.98, 20, 18).unwrap();
        assert_eq!(values.states(), 2);
        // Opening ends the episode with 1: worth 1 from any horizon of at least one step.
        for h in [1, 5, 18, 19, 20, 50] {
            assert!((values.value(roots[0], h) - 1.0).abs() < 1e-12, "h {h}");
        }
        assert_eq!(values.value(roots[1], 0), 0.0);
    }

    #[test]
    fn states_past_the_cap_are_worth_nothing() {
        let mut model = Tiger::new(0, true);
        let actions = actions();
        let mut q = Queries::new(&mut model, &actions, 1);
        let roots = [q.state_id(&[LEFT]), q.state_id(&[RIGHT])];
        let values = MdpValues::solve(&mut q, &roots, 1, 0.98, 10, 0).unwrap();
        assert_eq!(values.states(), 1);
        assert!(values.value(roots[0], 3) > 0.0);
        assert_eq!(values.value(roots[1], 3), 0.0);
    }
}
