//! The paper's tabular baseline as data: the training counts of one model kind, condition ->
//! outcomes with their counts, in canonical wire bytes. It covers what it saw and nothing else:
//! a condition it never saw gets the most frequent training outcome (the smallest bytes on a
//! tie), as the released code's tables do.
//!
//! One counting serves both readings of the baseline: the tabular proposer writes it out as a
//! program (`llm::tabular`), and the experiments evaluate it natively (`guest::table`), with the
//! same draws: an outcome in proportion to its count, by `guest_sdk::sampling::weighted` over
//! the counts in byte order, as the program's `rng.categorical` draws them.

use std::collections::BTreeMap;

use guest_sdk::sampling::{self, Words};

use super::Sample;
use crate::logic::plan::intern::FxHashMap;

/// One kind's training counts.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CountTable {
    /// Condition -> its row, hashed: the filter and the planners look conditions up thousands
    /// of times a step (an ordered map's comparisons of long keys cost more than one hash).
    rows: FxHashMap<Vec<u8>, Row>,
    /// The most frequent training outcome, as a one-outcome row; None for an empty table.
    fallback: Option<Row>,
    samples: usize,
}

/// One condition's outcomes in byte order with their counts, and the counts' sum (added in
/// that order, as the program's draw adds them).
#[derive(Clone, Debug, Default, PartialEq)]
struct Row {
    outcomes: Vec<(Vec<u8>, f64)>,
    total: f64,
}

impl Row {
    fn new(outcomes: Vec<(Vec<u8>, f64)>) -> Row {
        let total = outcomes.iter().fold(0.0, |sum, (_, c)| sum + c);
        Row { outcomes, total }
    }
}

/// A condition's outcomes with their counts, in the outcomes' byte order.
pub type Counts = [(Vec<u8>, f64)];

/// How large a table is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TableSize {
    /// Distinct conditions.
    pub conditions: usize,
    /// Distinct (condition, outcome) pairs.
    pub entries: usize,
    /// The samples counted.
    pub samples: usize,
    /// Bytes of the conditions and outcomes kept.
    pub bytes: usize,
}

impl CountTable {
    /// The counts of `samples` (the caller passes the training half).
    pub fn count(samples: &[Sample]) -> CountTable {
        let mut counted: BTreeMap<&[u8], BTreeMap<&[u8], u64>> = BTreeMap::new();
        let mut totals: BTreeMap<&[u8], u64> = BTreeMap::new();
        for s in samples {
            *counted
                .entry(&s.condition)
                .or_default()
                .entry(&s.outcome)
                .or_default() += 1;
            *totals.entry(&s.outcome).or_default() += 1;
        }
        let fallback = totals
            .iter()
            .max_by(|a, b| a.1.cmp(b.1).then_with(|| b.0.cmp(a.0)))
            .map(|(o, _)| Row::new(vec![(o.to_vec(), 1.0)]));
        let rows = counted
            .into_iter()
            .map(|(condition, outcomes)| {
                let outcomes = outcomes
                    .into_iter()
                    .map(|(o, c)| (o.to_vec(), c as f64))
                    .collect();
                (condition.to_vec(), Row::new(outcomes))
            })
            .collect();
        CountTable {
            rows,
            fallback,
            samples: samples.len(),
        }
    }

    /// The rows in condition byte order: (condition, [(outcome, count)]).
    pub fn rows(&self) -> Vec<(&[u8], &Counts)> {
        let mut rows: Vec<(&[u8], &Counts)> = self
            .rows
            .iter()
            .map(|(c, row)| (c.as_slice(), row.outcomes.as_slice()))
            .collect();
        rows.sort_unstable_by(|a, b| a.0.cmp(b.0));
        rows
    }

    /// The outcome of a condition never seen; None for an empty table.
    pub fn fallback(&self) -> Option<&[u8]> {
        self.fallback
            .as_ref()
            .map(|row| row.outcomes[0].0.as_slice())
    }

    fn row(&self, condition: &[u8]) -> Option<&Row> {
        self.rows.get(condition).or(self.fallback.as_ref())
    }

    /// The counts that answer `condition`: its row, else the fallback's; None for an empty
    /// table.
    pub fn counts(&self, condition: &[u8]) -> Option<&Counts> {
        self.row(condition).map(|row| row.outcomes.as_slice())
    }

    /// An outcome for `condition` drawn in proportion to its counts from `words` (a one-outcome
    /// row draws nothing, as the program returns it without a draw); None for an empty table.
    pub fn draw(&self, condition: &[u8], words: &mut impl Words) -> Option<&[u8]> {
        let row = self.row(condition)?;
        let outcomes = &row.outcomes;
        if outcomes.len() == 1 {
            return Some(&outcomes[0].0);
        }
        let i = sampling::weighted(outcomes.len(), row.total, |i| outcomes[i].1, words);
        Some(&outcomes[i].0)
    }

    /// The exact outcome distribution of `condition`, outcomes in byte order, each count over
    /// the row's total (as enumerating the program's one draw gives it); None for an empty table.
    pub fn distribution(&self, condition: &[u8]) -> Option<Vec<(Vec<u8>, f64)>> {
        let row = self.row(condition)?;
        if row.outcomes.len() == 1 {
            return Some(vec![(row.outcomes[0].0.clone(), 1.0)]);
        }
        Some(
            row.outcomes
                .iter()
                .map(|(o, c)| (o.clone(), c / row.total))
                .collect(),
        )
    }

    /// How large the table is.
    pub fn size(&self) -> TableSize {
        let entries = self.rows.values().map(|row| row.outcomes.len()).sum();
        let bytes = self
            .rows
            .iter()
            .map(|(c, row)| c.len() + row.outcomes.iter().map(|(o, _)| o.len()).sum::<usize>())
            .sum();
        TableSize {
            conditions: self.rows.len(),
            entries,
            samples: self.samples,
            bytes,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::coverage::Split;

    fn s(c: u8, o: u8) -> Sample {
        Sample {
            episode: 0,
            step: 0,
            split: Split::Train,
            condition: vec![c],
            outcome: vec![o],
        }
    }

    /// Words that give the unit float `u` (its top 53 bits) from two 32-bit words.
    struct Unit(Vec<u32>);

    impl Words for Unit {
        fn next_u32(&mut self) -> u32 {
            self.0.remove(0)
        }
    }

    fn unit(u: f64) -> Unit {
        let word = ((u * (1u64 << 53) as f64) as u64) << 11;
        Unit(vec![word as u32, (word >> 32) as u32])
    }

    #[test]
    fn a_table_counts_answers_by_counts_and_falls_back_to_the_most_frequent_outcome() {
        let table = CountTable::count(&[s(1, 2), s(1, 2), s(1, 3), s(4, 2), s(5, 3)]);
        assert_eq!(
            table.distribution(&[1]).unwrap(),
            vec![(vec![2], 2.0 / 3.0), (vec![3], 1.0 / 3.0)]
        );
        // Outcome 2 was seen three times, 3 twice: an unseen condition gets 2.
        assert_eq!(table.fallback(), Some(&[2u8][..]));
        assert_eq!(table.distribution(&[9]).unwrap(), vec![(vec![2], 1.0)]);
        // A draw below 2/3 falls in outcome 2's count, above it in outcome 3's.
        assert_eq!(table.draw(&[1], &mut unit(0.5)), Some(&[2u8][..]));
        assert_eq!(table.draw(&[1], &mut unit(0.9)), Some(&[3u8][..]));
        // A one-outcome row draws no words.
        assert_eq!(table.draw(&[4], &mut Unit(Vec::new())), Some(&[2u8][..]));
        assert_eq!(
            table.size(),
            TableSize {
                conditions: 3,
                entries: 4,
                samples: 5,
                bytes: 3 + 4
            }
        );
        assert_eq!(CountTable::count(&[]).counts(&[1]), None);
    }

    #[test]
    fn a_tie_between_outcomes_falls_back_to_the_smallest_bytes() {
        let table = CountTable::count(&[s(1, 7), s(2, 3)]);
        assert_eq!(table.fallback(), Some(&[3u8][..]));
    }
}
