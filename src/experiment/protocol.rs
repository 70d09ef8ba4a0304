//! A trial's plan as blocks of objects: each block is visited in a random order, one after the
//! other, and the knowledge base is carried from block to block (the trial's store is not reset
//! between them). The paper's protocol is one block, the lab's objects; the transfer protocol
//! (`--train lab --test ycb`) is two, so that the test block's attempts show what the first
//! block's knowledge is worth on objects it never met.

use super::curve::mean_and_ci95;
use super::{
    ExperimentConfig, ExperimentResult, TrialRecord, TrialRunner, World, permutations, run_protocol,
};
use crate::error::Error;
use crate::policy::Perceived;
use std::ops::Range;

/// The blocks of a trial: ranges of catalogue indices, visited in the order given.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Protocol {
    /// Each block's objects (indices into the perceived objects).
    pub blocks: Vec<Range<usize>>,
}

impl Protocol {
    /// The paper's protocol: every object in one block.
    pub fn single(objects: usize) -> Self {
        Protocol {
            blocks: std::iter::once(0..objects).collect(),
        }
    }

    /// Consecutive blocks, one per range.
    pub fn new(blocks: Vec<Range<usize>>) -> Self {
        Protocol { blocks }
    }

    /// Positions in a trial (visits over all blocks).
    pub fn positions(&self) -> usize {
        self.blocks.iter().map(|b| b.len()).sum()
    }

    /// The positions (0-based, in a trial's order) of block `index`.
    pub fn block_positions(&self, index: usize) -> Range<usize> {
        let start: usize = self.blocks[..index].iter().map(|b| b.len()).sum();
        start..start + self.blocks[index].len()
    }

    /// Only block `index`, as a protocol of its own: the same objects visited from an empty
    /// knowledge base, in the orders a one-block run of them gets.
    pub fn alone(&self, index: usize) -> Protocol {
        Protocol::new(vec![self.blocks[index].clone()])
    }

    /// The trials' orders: each block a random permutation of its own objects, not repeated
    /// across trials while distinct ones remain. Block `k` draws from its own stream, seeded
    /// from (seed, u64::MAX - k), so block 0 gets the orders of a one-block run and a run of
    /// one block is the paper's protocol as before.
    pub fn orders(&self, trials: usize, seed: u64) -> Vec<Vec<usize>> {
        let mut orders: Vec<Vec<usize>> = vec![Vec::with_capacity(self.positions()); trials];
        for (k, block) in self.blocks.iter().enumerate() {
            let stream = crate::domain::derive_seed(seed, u64::MAX - k as u64);
            for (order, permutation) in
                orders
                    .iter_mut()
                    .zip(permutations(block.len(), trials, stream))
            {
                order.extend(permutation.into_iter().map(|i| block.start + i));
            }
        }
        orders
    }
}

/// The mean attempts per visit over some positions of each trial, and its 95% interval over
/// trials (each trial's mean over those positions is one value: the trial is the unit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockSummary {
    /// Mean over trials of the trial's mean attempts at the positions.
    pub mean: f64,
    /// Lower end of the 95% interval (normal approximation).
    pub ci95_low: f64,
    /// Upper end.
    pub ci95_high: f64,
    /// Trials.
    pub trials: usize,
}

/// The summary of `positions` (0-based) over `trials`.
pub fn block_summary(trials: &[TrialRecord], positions: Range<usize>) -> BlockSummary {
    let means: Vec<f64> = trials
        .iter()
        .filter_map(|t| {
            let attempts = t.attempts.get(positions.clone())?;
            (!attempts.is_empty())
                .then(|| attempts.iter().sum::<usize>() as f64 / attempts.len() as f64)
        })
        .collect();
    let (mean, ci95_low, ci95_high) = mean_and_ci95(&means);
    BlockSummary {
        mean,
        ci95_low,
        ci95_high,
        trials: means.len(),
    }
}

/// A transfer run and its comparison.
#[derive(Debug, Clone)]
pub struct TransferResult {
    /// Every block in turn, knowledge carried over: the learning curve over all positions.
    pub transfer: ExperimentResult,
    /// The last (test) block alone, from an empty knowledge base.
    pub alone: ExperimentResult,
    /// The positions (0-based) of the test block in a transfer trial.
    pub test_positions: Range<usize>,
    /// The test block's mean attempts in the transfer run.
    pub test_block: BlockSummary,
    /// The same objects' mean attempts visited alone.
    pub test_alone: BlockSummary,
}

/// The transfer protocol: `protocol`'s blocks in turn, then its last block alone (in the orders
/// and with the trial seeds a one-block run of those objects gets), so that the test block's
/// mean attempts with and without the earlier blocks' knowledge can be compared.
pub fn run_transfer<'a, F>(
    config: &ExperimentConfig,
    protocol: &Protocol,
    perceived: &[Perceived],
    world: &dyn World,
    make_runner: F,
    progress: &(dyn Fn() + Sync),
) -> Result<TransferResult, Error>
where
    F: Fn() -> Result<TrialRunner<'a>, Error> + Sync,
{
    let last = protocol
        .blocks
        .len()
        .checked_sub(1)
        .ok_or(crate::failure::EngineError::EmptyProtocol)?;
    let transfer = run_protocol(config, protocol, perceived, world, &make_runner, progress)?;
    let alone = run_protocol(
        config,
        &protocol.alone(last),
        perceived,
        world,
        &make_runner,
        progress,
    )?;
    let test_positions = protocol.block_positions(last);
    let test_block = block_summary(&transfer.trials, test_positions.clone());
    let test_alone = block_summary(&alone.trials, 0..protocol.blocks[last].len());
    Ok(TransferResult {
        transfer,
        alone,
        test_positions,
        test_block,
        test_alone,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::orders;
    use std::collections::HashSet;

    #[test]
    fn one_block_gives_the_paper_protocols_orders() {
        assert_eq!(Protocol::single(9).orders(50, 7), orders(9, 50, 7));
    }

    #[test]
    fn each_block_is_a_permutation_of_its_own_objects() {
        let protocol = Protocol::new(vec![0..9, 9..22]);
        assert_eq!(protocol.positions(), 22);
        assert_eq!(protocol.block_positions(1), 9..22);
        for order in protocol.orders(40, 3) {
            let mut first = order[..9].to_vec();
            let mut second = order[9..].to_vec();
            first.sort_unstable();
            second.sort_unstable();
            assert_eq!(first, (0..9).collect::<Vec<_>>());
            assert_eq!(second, (9..22).collect::<Vec<_>>());
        }
    }

    #[test]
    fn orders_are_seeded_and_not_repeated_within_a_block() {
        let protocol = Protocol::new(vec![0..3, 3..7]);
        assert_eq!(protocol.orders(30, 11), protocol.orders(30, 11));
        assert_ne!(protocol.orders(30, 11), protocol.orders(30, 12));
        // 3! = 6 orders of the first block: the first six trials use each once.
        let orders = protocol.orders(30, 11);
        let first: HashSet<Vec<usize>> = orders[..6].iter().map(|o| o[..3].to_vec()).collect();
        assert_eq!(first.len(), 6);
        let second: HashSet<Vec<usize>> = orders[..24].iter().map(|o| o[3..].to_vec()).collect();
        assert_eq!(second.len(), 24);
    }

    #[test]
    fn a_block_alone_is_visited_in_a_one_block_runs_orders() {
        let protocol = Protocol::new(vec![0..9, 9..22]);
        let alone = protocol.alone(1);
        let shifted: Vec<Vec<usize>> = orders(13, 20, 5)
            .into_iter()
            .map(|o| o.into_iter().map(|i| i + 9).collect())
            .collect();
        assert_eq!(alone.orders(20, 5), shifted);
    }

    #[test]
    fn block_summary_averages_each_trials_positions() {
        let trial = |attempts: Vec<usize>| TrialRecord {
            order: (0..attempts.len()).collect(),
            capped: vec![false; attempts.len()],
            attempts,
        };
        let trials = [trial(vec![5, 1, 3]), trial(vec![5, 3, 3])];
        let summary = block_summary(&trials, 1..3);
        assert_eq!(summary.trials, 2);
        assert!((summary.mean - 2.5).abs() < 1e-12);
        // Trial means 2 and 3: a bootstrap resample of two is (2, 2), (2, 3), (3, 2) or (3, 3),
        // so the percentile interval runs from 2 to 3.
        assert_eq!((summary.ci95_low, summary.ci95_high), (2.0, 3.0));
    }
}
