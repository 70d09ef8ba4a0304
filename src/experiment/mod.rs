//! The paper's protocol (Section I.B): each trial starts with an empty learned knowledge base; the
//! catalogue's objects come in a random order (orders not repeated across trials while distinct
//! ones remain); each object is attempted until success (or the cap), every attempt is written to
//! the knowledge base at once; the learning curve is the mean attempts at each position.

pub mod curve;
pub mod difficulty;
pub mod lifelong;
pub mod protocol;
pub mod remote;
pub mod runner;
pub mod setup;
pub mod trials;

use crate::catalogue::Catalogue;
use crate::domain::{Grasp, derive_seed};
use crate::error::Error;
use crate::knowledge::KnowledgeWriter;
use crate::policy::{Perceived, Policy, Situation};
use crate::store::KnowledgeStore;
use crate::world::World;
use curve::Curve;
pub use protocol::{BlockSummary, Protocol, block_summary};
use rand::SeedableRng;
use rand::prelude::*;
use rand::rngs::StdRng;
use rayon::prelude::*;
pub use setup::{Outcomes, Visits};
use std::collections::HashSet;
use std::ops::AddAssign;
use std::time::{Duration, Instant};

/// How to run an experiment.
#[derive(Debug, Clone)]
pub struct ExperimentConfig {
    /// Number of trials.
    pub trials: usize,
    /// Master seed.
    pub seed: u64,
    /// Attempts after which a visit ends without success (a capped visit counts as the cap).
    pub cap: usize,
    /// Keep the store of trial 0 as it ended (`ExperimentResult::first_trial`): what a saved
    /// knowledge base holds, kept rather than learned again.
    pub keep_first_trial: bool,
}

/// What one trial recorded.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TrialRecord {
    /// The order objects came in (catalogue indices).
    pub order: Vec<usize>,
    /// Attempts at each position.
    pub attempts: Vec<usize>,
    /// Positions whose visit hit the cap.
    pub capped: Vec<bool>,
}

/// Where the attempts' time went, summed over attempts (thread time: on several threads the sum
/// exceeds the wall time). Measured beside the run; it never feeds back into choices or outcomes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct AttemptTimings {
    /// In `policy.choose` (the policy's queries and decision).
    pub choose: Duration,
    /// In the writer, rules excluded: building the attempt's triples and the transaction.
    pub write: Duration,
    /// In the rules' saturation.
    pub rules: Duration,
    /// In the world's outcome lookup.
    pub outcome: Duration,
    /// Attempts timed.
    pub attempts: usize,
    /// Outside the attempts: each trial's fresh store, reset and perceiving its objects.
    pub setup: Duration,
}

impl AttemptTimings {
    /// Microseconds per attempt: (choose, write, rules, outcome).
    pub fn micros_per_attempt(&self) -> [f64; 4] {
        let per = |d: Duration| d.as_secs_f64() * 1e6 / self.attempts.max(1) as f64;
        [
            per(self.choose),
            per(self.write),
            per(self.rules),
            per(self.outcome),
        ]
    }
}

impl AddAssign for AttemptTimings {
    fn add_assign(&mut self, other: AttemptTimings) {
        self.choose += other.choose;
        self.write += other.write;
        self.rules += other.rules;
        self.outcome += other.outcome;
        self.attempts += other.attempts;
        self.setup += other.setup;
    }
}

/// Everything an experiment produced.
#[derive(Debug, Clone)]
pub struct ExperimentResult {
    /// The policy's name.
    pub policy: String,
    /// Each trial.
    pub trials: Vec<TrialRecord>,
    /// The learning curve.
    pub curve: Curve,
    /// Where the attempts' time went (varies run to run; not part of the results).
    pub timings: AttemptTimings,
    /// The store as trial 0 ended, when the configuration asked to keep it.
    pub first_trial: Option<KnowledgeStore>,
}

/// Mixed into the master seed for the worlds' streams, so they are apart from the policies'.
const WORLD_STREAM: u64 = 0x5EED_0FA0_B5E4_7ED0;

/// The world's random stream for one attempt: it depends only on (seed, trial, object, grasp, how
/// many times the trial tried that grasp on that object before), never on how many numbers the
/// policy drew, so every approach meets the same world and comparisons under noise are paired.
pub fn attempt_stream(seed: u64, trial: u64, object: usize, grasp: Grasp, repeat: usize) -> StdRng {
    let trial = derive_seed(seed ^ WORLD_STREAM, trial);
    let cell = derive_seed(trial, (object * Grasp::ALL.len() + grasp.index()) as u64);
    StdRng::seed_from_u64(derive_seed(cell, repeat as u64))
}

/// The trials' object orders: random permutations, none repeated while distinct ones remain.
pub fn orders(objects: usize, trials: usize, seed: u64) -> Vec<Vec<usize>> {
    permutations(objects, trials, derive_seed(seed, u64::MAX))
}

/// `trials` random permutations of `0..objects` from the RNG seeded with `stream`, none repeated
/// while distinct ones remain.
pub(crate) fn permutations(objects: usize, trials: usize, stream: u64) -> Vec<Vec<usize>> {
    let mut rng = StdRng::seed_from_u64(stream);
    let distinct = (1..=objects).try_fold(1usize, |acc, k| acc.checked_mul(k));
    let mut seen: HashSet<Vec<usize>> = HashSet::new();
    let mut orders = Vec::with_capacity(trials);
    for _ in 0..trials {
        let mut order: Vec<usize> = (0..objects).collect();
        loop {
            order.shuffle(&mut rng);
            let exhausted = distinct.is_some_and(|d| seen.len() >= d);
            if exhausted {
                seen.clear();
            }
            if seen.insert(order.clone()) {
                break;
            }
        }
        orders.push(order);
    }
    orders
}

/// Runs one trial's visits with a given policy, world and store.
pub struct TrialRunner<'a> {
    /// The store, with the ontology loaded (its learned graph is reset per trial).
    pub store: KnowledgeStore,
    /// The writer of learned knowledge.
    pub writer: KnowledgeWriter,
    /// The policy.
    pub policy: Box<dyn Policy + 'a>,
    /// Builds a fresh store with the ontology, used at the start of each trial when set.
    pub fresh_store: Option<Box<dyn Fn() -> Result<KnowledgeStore, Error> + 'a>>,
    /// Where this runner's attempts spent their time, accumulated over its runs.
    pub timings: AttemptTimings,
}

impl TrialRunner<'_> {
    /// Run trial `trial` of a run seeded with `seed`: reset the learned knowledge, then visit
    /// the objects in `order`. The policy draws from the trial's stream (seeded from (seed,
    /// trial)); the world from its own ([`attempt_stream`]).
    pub fn run(
        &mut self,
        perceived: &[Perceived],
        world: &dyn World,
        order: &[usize],
        cap: usize,
        (seed, trial): (u64, u64),
    ) -> Result<TrialRecord, Error> {
        let started = Instant::now();
        if let Some(fresh) = &self.fresh_store {
            // A new store per trial: oxigraph's in-memory store keeps removed quads' versions,
            // which would slow every later lookup of a long run.
            self.store = fresh()?;
            self.writer.forget();
        } else {
            self.writer.reset(&self.store)?;
        }
        // A store linked to a server learns into this trial's graphs there.
        self.store.set_trial(trial)?;
        self.timings.setup += started.elapsed();
        self.visit_order(perceived, world, order, cap, (seed, trial))
    }

    /// The store as the last trial left it, for the caller to keep: the runner goes on with a
    /// fresh one (its next trial would reset it anyway).
    pub fn take_store(&mut self) -> Result<KnowledgeStore, Error> {
        let next = match &self.fresh_store {
            Some(fresh) => fresh()?,
            None => KnowledgeStore::new(),
        };
        Ok(std::mem::replace(&mut self.store, next))
    }

    /// Visit the objects of `order` with whatever knowledge the store holds, resetting nothing
    /// (the lifelong protocol's orders follow each other this way). The policy draws from the
    /// stream seeded from (seed, trial); the world from its own ([`attempt_stream`]).
    pub fn visit_order(
        &mut self,
        perceived: &[Perceived],
        world: &dyn World,
        order: &[usize],
        cap: usize,
        (seed, trial): (u64, u64),
    ) -> Result<TrialRecord, Error> {
        let rng = &mut StdRng::seed_from_u64(derive_seed(seed, trial));
        let started = Instant::now();
        // Time inside attempts; the rest of the order is setup.
        let mut in_attempts = Duration::ZERO;
        let mut record = TrialRecord {
            order: order.to_vec(),
            attempts: Vec::with_capacity(order.len()),
            capped: Vec::with_capacity(order.len()),
        };
        for &index in order {
            let object = &perceived[index];
            let mut tried: Vec<Grasp> = Vec::new();
            let mut succeeded = false;
            while tried.len() < cap {
                let situation = Situation {
                    store: &self.store,
                    object,
                    tried: &tried,
                };
                let started = Instant::now();
                let choice = self.policy.choose(&situation, rng)?;
                let chosen = Instant::now();
                let repeat = tried.iter().filter(|g| **g == choice.grasp).count();
                let mut draws = attempt_stream(seed, trial, index, choice.grasp, repeat);
                let outcome = world.outcome(index, choice.grasp, &mut draws);
                let looked_up = Instant::now();
                let rules_before = self.writer.rules().saturating();
                self.writer.record(
                    &self.store,
                    &object.shape,
                    &object.size,
                    choice.grasp,
                    outcome,
                )?;
                // Linked to a server: the attempt and its rules' conclusions, as one update.
                self.store.publish()?;
                if self.writer.compaction_due() {
                    // Replaced counts stay in the store's lists until it is rebuilt.
                    self.store = self.store.compacted()?;
                }
                let recorded = looked_up.elapsed();
                in_attempts += recorded + (looked_up - started);
                let rules = self.writer.rules().saturating() - rules_before;
                self.timings += AttemptTimings {
                    choose: chosen - started,
                    write: recorded.saturating_sub(rules),
                    rules,
                    outcome: looked_up - chosen,
                    attempts: 1,
                    ..AttemptTimings::default()
                };
                tried.push(choice.grasp);
                if outcome.is_success() {
                    succeeded = true;
                    break;
                }
            }
            record.attempts.push(tried.len());
            record.capped.push(!succeeded);
        }
        self.timings.setup += started.elapsed().saturating_sub(in_attempts);
        Ok(record)
    }
}

/// The objects as policies perceive them (shape and size), in catalogue order.
pub fn perceive_catalogue(catalogue: &Catalogue) -> Result<Vec<Perceived>, Error> {
    catalogue
        .objects
        .iter()
        .enumerate()
        .map(|(index, object)| perceive(object, index))
        .collect()
}

/// One object as the policies perceive it (its shape and size), the `index`-th of its catalogue.
pub fn perceive(
    object: &crate::catalogue::CatalogueObject,
    index: usize,
) -> Result<Perceived, Error> {
    object.shape_kind()?;
    let (Some(shape), Some(size)) = (object.shape.clone(), object.size.clone()) else {
        return Err(crate::catalogue::CatalogueError {
            iri: object.iri.as_str().to_owned(),
            message: "expected a shape and a size".to_owned(),
        }
        .into());
    };
    Ok(Perceived { index, shape, size })
}

/// Run the protocol in parallel. `make_runner` builds one runner per worker thread (each with its
/// own store); trial `i` uses an RNG seeded from (seed, i), so results do not depend on threads.
pub fn run_experiment<'a, F>(
    config: &ExperimentConfig,
    perceived: &[Perceived],
    world: &dyn World,
    make_runner: F,
    progress: &(dyn Fn() + Sync),
) -> Result<ExperimentResult, Error>
where
    F: Fn() -> Result<TrialRunner<'a>, Error> + Sync,
{
    let protocol = Protocol::single(perceived.len());
    run_protocol(config, &protocol, perceived, world, make_runner, progress)
}

/// Run trials of `protocol`'s blocks in parallel, as [`run_experiment`] does the paper's one
/// block: each trial visits every block in turn, its knowledge carried across them.
pub fn run_protocol<'a, F>(
    config: &ExperimentConfig,
    protocol: &Protocol,
    perceived: &[Perceived],
    world: &dyn World,
    make_runner: F,
    progress: &(dyn Fn() + Sync),
) -> Result<ExperimentResult, Error>
where
    F: Fn() -> Result<TrialRunner<'a>, Error> + Sync,
{
    if let Some(block) = protocol.blocks.iter().find(|b| b.end > perceived.len()) {
        return Err(crate::failure::EngineError::BlockBeyondObjects {
            start: block.start,
            end: block.end,
            perceived: perceived.len(),
        }
        .into());
    }
    let orders = protocol.orders(config.trials, config.seed);
    let name = make_runner()?.policy.name();
    type Done = (TrialRecord, AttemptTimings, Option<KnowledgeStore>);
    let trials: Vec<Done> = orders
        .par_iter()
        .enumerate()
        .map_init(
            || make_runner().map_err(|e| e.to_string()),
            |runner, (index, order)| {
                let runner = runner
                    .as_mut()
                    .map_err(|e| crate::failure::EngineError::Worker { message: e.clone() })?;
                let record = runner.run(
                    perceived,
                    world,
                    order,
                    config.cap,
                    (config.seed, index as u64),
                )?;
                progress();
                let kept = if config.keep_first_trial && index == 0 {
                    Some(runner.take_store()?)
                } else {
                    None
                };
                Ok((record, std::mem::take(&mut runner.timings), kept))
            },
        )
        .collect::<Result<_, Error>>()?;
    let mut timings = AttemptTimings::default();
    let mut first_trial = None;
    let trials: Vec<TrialRecord> = trials
        .into_iter()
        .map(|(record, time, kept)| {
            timings += time;
            first_trial = first_trial.take().or(kept);
            record
        })
        .collect();
    let curve = Curve::from_trials(&trials, config.cap);
    Ok(ExperimentResult {
        policy: name,
        trials,
        curve,
        timings,
        first_trial,
    })
}
