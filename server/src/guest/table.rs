//! The tabular baseline evaluated natively: the four kinds' training counts
//! ([`CountTable`]) behind the planning core's [`Model`](crate::logic::plan::Model), through
//! the same [`ProgramCalls`] adapter the sandboxed programs use, so the planners keep and read
//! its answers as they do a program's.
//!
//! The counts are data the server made, not untrusted code, so they need no sandbox, and no
//! limit on source size applies to them (the tabular programs of the larger MiniGrid and object
//! search domains are hundreds of kilobytes of source). A [`TableModel`] seeded with `s` draws
//! exactly what the tabular program (`llm::tabular`) draws in a guest seeded with `s`: the
//! host's ChaCha8 words in order, one weighted draw per stochastic row, none for a row of one
//! outcome. Its enumeration answers as the guest's does within [`OBSERVATION_PATHS`]: a row of
//! more outcomes than that is not enumerable there.

use std::sync::Arc;

use guest_sdk::ModelKind;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sha2::{Digest, Sha256};

use crate::guest::model::{Enumerated, ProgramCalls, OBSERVATION_PATHS};
use crate::guest::sandbox::{HostWords, RunFailure};
use crate::logic::coverage::table::{CountTable, TableSize};
use crate::logic::coverage::Sample;
use crate::logic::plan::SharedAnswers;

/// The four kinds' counts, with the answers every model of them shares.
pub struct TableModels {
    tables: [CountTable; 4],
    answers: Arc<SharedAnswers>,
    digest: String,
}

impl TableModels {
    /// The counts of each kind's training samples (`train(kind)`).
    pub fn count(train: impl Fn(ModelKind) -> Vec<Sample>) -> TableModels {
        let tables = ModelKind::ALL.map(|kind| CountTable::count(&train(kind)));
        let mut hasher = Sha256::new();
        for (kind, table) in ModelKind::ALL.iter().zip(&tables) {
            hasher.update(kind.name().as_bytes());
            for (condition, outcomes) in table.rows() {
                hasher.update((condition.len() as u64).to_le_bytes());
                hasher.update(condition);
                for (outcome, count) in outcomes {
                    hasher.update((outcome.len() as u64).to_le_bytes());
                    hasher.update(outcome);
                    hasher.update(count.to_le_bytes());
                }
            }
        }
        TableModels {
            tables,
            answers: Arc::new(SharedAnswers::default()),
            digest: format!("table:sha256:{}", &hex::encode(hasher.finalize())[..16]),
        }
    }

    /// Names the tables by their counts: the same demonstrations give the same name.
    pub fn digest(&self) -> &str {
        &self.digest
    }

    /// The table of `kind`.
    pub fn table(&self, kind: ModelKind) -> &CountTable {
        &self.tables[kind.index()]
    }

    /// Each kind's table size.
    pub fn sizes(&self) -> Vec<(ModelKind, TableSize)> {
        ModelKind::ALL
            .iter()
            .map(|&kind| (kind, self.table(kind).size()))
            .collect()
    }

    /// A model over the tables drawing from `seed`.
    pub fn model(self: &Arc<Self>, seed: u64) -> TableModel {
        TableModel {
            tables: self.clone(),
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }
}

/// The tables as a model with its own seeded draws.
pub struct TableModel {
    tables: Arc<TableModels>,
    rng: ChaCha8Rng,
}

impl TableModel {
    /// Restarts the draws from `seed`, as a reseeded guest instance does.
    pub fn reseed(&mut self, seed: u64) {
        self.rng = ChaCha8Rng::seed_from_u64(seed);
    }
}

/// What the tabular program does on an empty table (it panics there).
fn empty(kind: ModelKind) -> RunFailure {
    RunFailure::Panicked(format!("the {kind} table is empty"))
}

impl ProgramCalls for TableModel {
    fn call(&mut self, kind: ModelKind, input: &[u8]) -> Result<Vec<u8>, RunFailure> {
        self.tables
            .table(kind)
            .draw(input, &mut HostWords(&mut self.rng))
            .map(<[u8]>::to_vec)
            .ok_or_else(|| empty(kind))
    }

    fn enumerate(&mut self, kind: ModelKind, condition: &[u8]) -> Enumerated {
        let table = self.tables.table(kind);
        match table.counts(condition) {
            None => Err(empty(kind)),
            Some(counts) if counts.len() > OBSERVATION_PATHS => Ok(None),
            Some(_) => Ok(table.distribution(condition)),
        }
    }

    fn shared_answers(&self) -> &SharedAnswers {
        &self.tables.answers
    }
}
