//! The candidate tree of one model kind: the paper's LearnModel bookkeeping, pure.
//!
//! A [`Tree`] holds the scores of every candidate (node) and their Beta distributions; it picks
//! the node to refine by Thompson sampling ([`thompson`]), inserts children with the paper's
//! Beta update, says when to stop and which node is best. It knows nothing of programs, prompts
//! or storage: the runner in `learn::run` feeds it scores and persists what it decides. No IO, no
//! async; randomness is the caller's (a test in `tests/architecture.rs` keeps this folder free of
//! IO crates).

mod purpose;
mod target;
pub mod thompson;
pub use purpose::Purpose;
pub use target::Target;

use serde::{Deserialize, Serialize};

/// The paper's defaults (appendix, hyperparameters): C = 25, M = 25.
pub const DEFAULT_SMOOTHING: f64 = 25.0;
pub const DEFAULT_BUDGET: usize = 25;
/// The most refinements per kind a run may ask for, and the largest smoothing constant.
pub const MAX_BUDGET: usize = 1000;
pub const MAX_SMOOTHING: f64 = 1e6;
/// The most candidates of one tree in flight at once.
pub const MAX_PARALLEL: usize = 64;

/// What the tree needs to know of a scored (or failed) candidate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Score {
    /// Coverage of all samples (both halves); `None` when the candidate failed to build or run.
    pub coverage: Option<f64>,
    pub train_coverage: Option<f64>,
    pub test_coverage: Option<f64>,
    /// Log-likelihood of the covered held-out (test) samples, when every condition was exact.
    pub test_log_likelihood: Option<f64>,
}

impl Score {
    /// A candidate that never produced a working program.
    pub fn failed() -> Score {
        Score {
            coverage: None,
            train_coverage: None,
            test_coverage: None,
            test_log_likelihood: None,
        }
    }

    /// The coverage the Beta distributions and the ranking use (a failure counts as 0).
    pub fn value(&self) -> f64 {
        self.coverage.unwrap_or(0.0)
    }

    /// Coverage 1.0 on both halves (a half with no samples does not hold the run back).
    pub fn is_complete(&self) -> bool {
        self.coverage == Some(1.0)
            && self.train_coverage.is_none_or(|c| c == 1.0)
            && self.test_coverage.is_none_or(|c| c == 1.0)
    }
}

/// One node: its parent (by sequence), its score and its Beta(alpha, beta).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Node {
    /// Position in insertion order, 0 for the first root; the storage key with run and kind.
    pub sequence: usize,
    pub parent: Option<usize>,
    pub score: Score,
    pub alpha: f64,
    pub beta: f64,
}

impl Node {
    /// Whether Thompson sampling may pick this node: it has a program with a coverage.
    pub fn refinable(&self) -> bool {
        self.score.coverage.is_some()
    }
}

/// The Beta parameters of a fresh node of coverage `cov`: Beta(1 + C·cov, 1 + C·(1 − cov)).
pub fn fresh_beta(cov: f64, smoothing: f64) -> (f64, f64) {
    (1.0 + smoothing * cov, 1.0 + smoothing * (1.0 - cov))
}

/// What to do next in a kind's loop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Next {
    /// Ask for a fresh proposal (a new root): there is no refinable node yet.
    Propose,
    /// Refine the node with this sequence.
    Refine(usize),
    /// Stop: complete coverage, or the budget is spent.
    Stop,
}

/// The tree of one kind.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Tree {
    pub nodes: Vec<Node>,
    /// C, the smoothing constant.
    pub smoothing: f64,
    /// M, the most refinements (proposals after the first node).
    pub budget: usize,
    /// Nodes carried over from an earlier run's tree (re-scored on the new data): they are not
    /// refinements of this run, and the first of them stands for the first proposal.
    #[serde(default)]
    pub carried: usize,
}

impl Tree {
    pub fn new(smoothing: f64, budget: usize) -> Tree {
        Tree {
            nodes: Vec::new(),
            smoothing,
            budget,
            carried: 0,
        }
    }

    /// The next node's sequence.
    pub fn next_sequence(&self) -> usize {
        self.nodes.len()
    }

    /// Refinements made so far (every node after the first).
    pub fn iterations(&self) -> usize {
        let first = usize::from(self.carried == 0);
        self.nodes.len().saturating_sub(self.carried + first)
    }

    /// Inserts a scored node under `parent` and returns it; the parent's Beta takes the child's
    /// coverage, as the paper's update says: Beta(α + C·cov′, β + C·(1 − cov′)).
    /// The child starts from its own fresh Beta.
    pub fn insert(&mut self, parent: Option<usize>, score: Score) -> &Node {
        let cov = score.value();
        if let Some(p) = parent {
            if let Some(parent) = self.nodes.get_mut(p) {
                parent.alpha += self.smoothing * cov;
                parent.beta += self.smoothing * (1.0 - cov);
            }
        }
        let (alpha, beta) = fresh_beta(cov, self.smoothing);
        let sequence = self.nodes.len();
        self.nodes.push(Node {
            sequence,
            parent,
            score,
            alpha,
            beta,
        });
        &self.nodes[sequence]
    }

    /// Rebuilds a tree from stored nodes (in sequence order), trusting their stored Betas.
    pub fn from_nodes(nodes: Vec<Node>, smoothing: f64, budget: usize) -> Tree {
        Tree {
            nodes,
            smoothing,
            budget,
            carried: 0,
        }
    }

    /// Whether the loop is over: a complete node exists, or the budget is spent.
    pub fn finished(&self) -> bool {
        self.nodes.iter().any(|n| n.score.is_complete())
            || (!self.nodes.is_empty() && self.iterations() >= self.budget)
    }

    /// The next step, with Thompson sampling over the refinable nodes drawing from `rng`.
    pub fn next<R: rand::Rng + ?Sized>(&self, rng: &mut R) -> Next {
        self.next_with_pending(rng, &[])
    }

    /// The next step while other nodes are in flight (`pending`: each one's parent, `None` for a
    /// fresh proposal), so that K proposals out at once do not all refine one node.
    ///
    /// The rule draws parents without replacement within the batch: Thompson sampling picks
    /// among the refinable nodes with no child in flight; only when every refinable node has one
    /// does it pick among all of them, each pending child counted as a failure against its
    /// parent (β + C, the pessimistic "constant liar"), so the least-loaded promising node is
    /// refined next. Pending nodes spend the budget as inserted ones do. With nothing pending
    /// this is [`Tree::next`] exactly, the same draws from `rng` included.
    pub fn next_with_pending<R: rand::Rng + ?Sized>(
        &self,
        rng: &mut R,
        pending: &[Option<usize>],
    ) -> Next {
        if self.finished() || self.budget_spent(pending.len()) {
            return Next::Stop;
        }
        let refinable: Vec<&Node> = self.nodes.iter().filter(|n| n.refinable()).collect();
        if refinable.is_empty() {
            return Next::Propose;
        }
        let out = |n: &Node| pending.iter().filter(|p| **p == Some(n.sequence)).count();
        let free: Vec<&Node> = refinable.iter().copied().filter(|n| out(n) == 0).collect();
        let (arms, params): (Vec<&Node>, Vec<(f64, f64)>) = if free.is_empty() {
            let lied = |n: &Node| (n.alpha, n.beta + self.smoothing * out(n) as f64);
            (
                refinable.clone(),
                refinable.iter().map(|n| lied(n)).collect(),
            )
        } else {
            let params = free.iter().map(|n| (n.alpha, n.beta)).collect();
            (free, params)
        };
        let chosen = thompson::select(&params, rng);
        Next::Refine(arms[chosen].sequence)
    }

    /// Whether `pending` nodes in flight, counted as refinements, spend what is left.
    fn budget_spent(&self, pending: usize) -> bool {
        // The first node (when nothing was carried) is not a refinement.
        let first = usize::from(self.carried == 0);
        pending > 0
            && (self.nodes.len() + pending).saturating_sub(self.carried + first) >= self.budget
    }

    /// The tree as it was with its first `len` nodes: the Betas replayed from their scores, as
    /// the nodes were inserted (what a resumed run chooses its in-flight nodes from).
    pub fn prefix(&self, len: usize) -> Tree {
        let mut tree = Tree::new(self.smoothing, self.budget);
        tree.carried = self.carried.min(len);
        for node in self.nodes.iter().take(len) {
            tree.insert(node.parent, node.score.clone());
        }
        tree
    }

    /// The best node: highest coverage; among equal coverages the higher held-out
    /// log-likelihood where both are exact (a tighter model explains the data better); then
    /// the earlier node.
    pub fn best(&self) -> Option<&Node> {
        let mut best: Option<&Node> = None;
        for node in &self.nodes {
            let better = match best {
                None => true,
                Some(b) => {
                    let (c, bc) = (node.score.value(), b.score.value());
                    if c != bc {
                        c > bc
                    } else {
                        match (node.score.test_log_likelihood, b.score.test_log_likelihood) {
                            (Some(l), Some(bl)) => l > bl,
                            _ => false,
                        }
                    }
                }
            };
            if better {
                best = Some(node);
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn score(cov: f64) -> Score {
        Score {
            coverage: Some(cov),
            train_coverage: Some(cov),
            test_coverage: Some(cov),
            test_log_likelihood: None,
        }
    }

    #[test]
    fn the_paper_beta_update_goes_to_the_parent() {
        let mut tree = Tree::new(25.0, 25);
        tree.insert(None, score(0.5));
        assert_eq!((tree.nodes[0].alpha, tree.nodes[0].beta), (13.5, 13.5));
        let child = tree.insert(Some(0), score(0.8)).clone();
        assert_eq!(child.parent, Some(0));
        assert!((child.alpha - 21.0).abs() < 1e-12 && (child.beta - 6.0).abs() < 1e-12);
        assert!((tree.nodes[0].alpha - 33.5).abs() < 1e-12);
        assert!((tree.nodes[0].beta - 18.5).abs() < 1e-12);
    }

    #[test]
    fn propose_until_something_runs_then_refine_then_stop() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut tree = Tree::new(25.0, 3);
        assert_eq!(tree.next(&mut rng), Next::Propose);
        tree.insert(None, Score::failed());
        assert_eq!(tree.next(&mut rng), Next::Propose);
        tree.insert(None, score(0.4));
        assert_eq!(tree.next(&mut rng), Next::Refine(1));
        tree.insert(Some(1), score(0.6));
        // Budget 3: three nodes after the first; one more allowed.
        assert!(matches!(tree.next(&mut rng), Next::Refine(_)));
        tree.insert(Some(2), score(0.7));
        assert_eq!(tree.next(&mut rng), Next::Stop);
        assert_eq!(tree.best().unwrap().sequence, 3);
    }

    #[test]
    fn complete_coverage_stops_at_once() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut tree = Tree::new(25.0, 25);
        tree.insert(None, score(1.0));
        assert_eq!(tree.next(&mut rng), Next::Stop);
        // Full train coverage alone is not enough.
        let mut tree = Tree::new(25.0, 25);
        tree.insert(
            None,
            Score {
                coverage: Some(0.9),
                train_coverage: Some(1.0),
                test_coverage: Some(0.8),
                test_log_likelihood: None,
            },
        );
        assert!(matches!(tree.next(&mut rng), Next::Refine(0)));
    }

    #[test]
    fn carried_nodes_do_not_spend_the_budget() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut tree = Tree::new(25.0, 1);
        tree.insert(None, score(0.5));
        tree.insert(Some(0), score(0.6));
        tree.carried = 2;
        assert_eq!(tree.iterations(), 0);
        assert!(matches!(tree.next(&mut rng), Next::Refine(_)));
        tree.insert(Some(1), score(0.7));
        assert_eq!(tree.next(&mut rng), Next::Stop);
    }

    #[test]
    fn ties_are_broken_by_held_out_log_likelihood() {
        let mut tree = Tree::new(25.0, 25);
        let with_ll = |ll| Score {
            test_log_likelihood: Some(ll),
            ..score(0.9)
        };
        tree.insert(None, with_ll(-10.0));
        tree.insert(Some(0), with_ll(-4.0));
        tree.insert(Some(0), score(0.9));
        tree.insert(Some(0), score(0.5));
        assert_eq!(tree.best().unwrap().sequence, 1);
    }

    #[test]
    fn with_nothing_pending_the_batched_choice_is_the_sequential_one() {
        let mut tree = Tree::new(25.0, 50);
        tree.insert(None, score(0.3));
        tree.insert(Some(0), score(0.6));
        tree.insert(Some(0), Score::failed());
        tree.insert(Some(1), score(0.5));
        for seed in 0..20 {
            let mut a = ChaCha8Rng::seed_from_u64(seed);
            let mut b = ChaCha8Rng::seed_from_u64(seed);
            assert_eq!(tree.next(&mut a), tree.next_with_pending(&mut b, &[]));
            assert_eq!(
                a.random::<u64>(),
                b.random::<u64>(),
                "the same draws were taken"
            );
        }
    }

    #[test]
    fn parents_in_flight_are_drawn_without_replacement_then_by_a_pessimistic_lie() {
        let mut tree = Tree::new(25.0, 50);
        // Nothing refinable yet: every slot proposes a fresh root.
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        assert_eq!(
            tree.next_with_pending(&mut rng, &[None, None, None]),
            Next::Propose
        );
        tree.insert(None, score(0.9));
        tree.insert(None, score(0.2));
        tree.insert(None, score(0.5));
        for seed in 0..50 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            // Node 0 out: one of the others, never 0.
            let Next::Refine(p) = tree.next_with_pending(&mut rng, &[Some(0)]) else {
                panic!("refines")
            };
            assert_ne!(p, 0);
            let Next::Refine(p) = tree.next_with_pending(&mut rng, &[Some(0), Some(2)]) else {
                panic!("refines")
            };
            assert_eq!(p, 1, "the one node with no child in flight");
        }
        // Every node has a child out: node 0 (0.9, Beta(23.5, 3.5)) with four failures lied
        // against it (β + 100: mean 0.19) loses to node 2 (0.5) with one (Beta(13.5, 38.5):
        // mean 0.26), mostly; node 0 with two lies (mean 0.31) still wins.
        let picks = |pending: &[Option<usize>]| {
            let mut picks = [0usize; 3];
            for seed in 0..200 {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                if let Next::Refine(p) = tree.next_with_pending(&mut rng, pending) {
                    picks[p] += 1;
                }
            }
            picks
        };
        let four = picks(&[Some(0), Some(0), Some(0), Some(0), Some(1), Some(2)]);
        assert!(four[2] > four[0] && four[2] > 120, "{four:?}");
        let two = picks(&[Some(0), Some(0), Some(1), Some(2)]);
        assert!(two[0] > two[2], "{two:?}");
    }

    #[test]
    fn pending_nodes_spend_the_budget() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut tree = Tree::new(25.0, 3);
        // The first node and three refinements: four in flight at most.
        assert_eq!(
            tree.next_with_pending(&mut rng, &[None, None, None]),
            Next::Propose
        );
        assert_eq!(
            tree.next_with_pending(&mut rng, &[None, None, None, None]),
            Next::Stop
        );
        tree.insert(None, score(0.5));
        assert!(matches!(
            tree.next_with_pending(&mut rng, &[Some(0), Some(0)]),
            Next::Refine(0)
        ));
        assert_eq!(
            tree.next_with_pending(&mut rng, &[Some(0), Some(0), Some(0)]),
            Next::Stop
        );
    }

    #[test]
    fn a_prefix_replays_the_betas_of_its_nodes() {
        let mut tree = Tree::new(25.0, 10);
        tree.insert(None, score(0.5));
        let after_one = tree.clone();
        tree.insert(Some(0), score(0.8));
        tree.insert(Some(1), score(0.7));
        assert_eq!(tree.prefix(1), after_one);
        assert_eq!(tree.prefix(3), tree);
    }

    #[test]
    fn thompson_sampling_prefers_high_coverage_nodes() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut tree = Tree::new(25.0, 1000);
        tree.insert(None, score(0.1));
        tree.insert(Some(0), score(0.9));
        let mut picks = [0usize; 2];
        for _ in 0..500 {
            if let Next::Refine(s) = tree.next(&mut rng) {
                picks[s] += 1;
            }
        }
        assert!(picks[1] > 450, "{picks:?}");
    }
}
