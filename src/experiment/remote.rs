//! Experiments that learn into a SPARQL 1.1 server (`--endpoint`), alone or as a fleet.
//!
//! Alone, each trial learns into named graphs of its own on the server; the policy reads the
//! robot's local store, which holds exactly what that trial's graphs hold, so the curve is the
//! in-memory one. In a fleet, N robots (each a trial stream of its own) learn into one shared
//! pair of graphs per trial, and every policy query is sent to the server over those graphs, the
//! ontology and what it entails: each robot reads everyone's knowledge. In both, the rules run
//! locally over the robot's own knowledge (they join an attempt with its object type and the
//! ontology only, never two robots' attempts) and their conclusions travel with the attempt.

use super::runner::RunnerFactory;
use super::{
    AttemptTimings, ExperimentConfig, ExperimentResult, TrialRecord, TrialRunner, World,
    curve::Curve, orders,
};
use crate::error::Error;
use crate::policy::Perceived;
use crate::store::queries::QuerySource;
use crate::store::remote::publish::{Remote, RunGraphs, check_run_id};
use crate::store::remote::{Endpoint, index};
use crate::store::{Answer, Graph, KnowledgeStore, StoreError};
use oxigraph::model::Term;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Barrier};

/// Mixed into the seed for the fleet's robots after the first, whose stream is the lone robot's.
const FLEET_STREAM: u64 = 0xF1EE_7000_0000_0001;

/// The seed of robot `robot`'s trial stream: robot 0 runs the lone robot's.
pub fn robot_seed(seed: u64, robot: usize) -> u64 {
    if robot == 0 {
        seed
    } else {
        crate::domain::derive_seed(seed ^ FLEET_STREAM, robot as u64)
    }
}

/// A run on a server: checked to answer, the ontology and what it entails put in their graphs.
#[derive(Clone)]
pub struct RemoteRun {
    /// The server.
    pub endpoint: Arc<Endpoint>,
    /// The run's graphs.
    pub graphs: RunGraphs,
}

impl RemoteRun {
    /// Check the server answers (before any work), then put the ontology in its graph and what
    /// it entails in the entailed graph (Graph Store Protocol PUT: the same files give the same
    /// graphs, and nothing learned is touched).
    pub fn open(endpoint: Endpoint, run: &str, factory: &RunnerFactory) -> Result<Self, Error> {
        check_run_id(run)?;
        endpoint.check(&factory.queries.query("remote/alive.rq")?)?;
        let template = KnowledgeStore::new();
        template.load_documents(factory.documents, Graph::Ontology)?;
        crate::rules::entail(&template, factory.queries, &[Graph::Ontology])?;
        for graph in [Graph::Ontology, Graph::Entailed] {
            endpoint.put_graph(&graph.node(), &template.triples(&[graph])?)?;
        }
        Ok(RemoteRun {
            endpoint: Arc::new(endpoint),
            graphs: RunGraphs {
                run: run.to_owned(),
            },
        })
    }

    /// The same server and ontology under another run identifier, checked first to be new there
    /// (queries/remote/run_exists.rq): a run's graphs hold that run's attempts only.
    pub fn for_run(&self, run: &str, queries: &QuerySource) -> Result<RemoteRun, Error> {
        check_run_id(run)?;
        let graphs = RunGraphs {
            run: run.to_owned(),
        };
        let exists = queries.query("remote/run_exists.rq")?;
        let bound: Term = index::run_iri(run).into();
        if let Answer::Boolean(true) = self.endpoint.query(&exists, &[("run", bound)], &[])? {
            return Err(StoreError::RunExists {
                run: run.to_owned(),
            }
            .into());
        }
        // The run in the index (so the probe below has an entry to miss), then the probe: the
        // fleet's queries read the trial's graphs through the dataset they name.
        self.endpoint
            .post_graph(&index::index_graph(), &[index::run_entry(run)])?;
        self.endpoint.check_dataset(
            &queries.query("remote/dataset_probe.rq")?,
            &graphs.dataset(0),
        )?;
        Ok(RemoteRun {
            endpoint: Arc::clone(&self.endpoint),
            graphs,
        })
    }

    /// A runner whose every trial's store is linked to the server; in a fleet (`robot` given)
    /// its queries read the server.
    pub fn runner(
        &self,
        factory: &RunnerFactory,
        robot: Option<usize>,
    ) -> Result<TrialRunner<'static>, Error> {
        let mut runner = factory.runner()?;
        let link = {
            let (endpoint, graphs) = (self.endpoint.clone(), self.graphs.clone());
            move || Remote::new(endpoint.clone(), graphs.clone(), robot, robot.is_some())
        };
        runner.store = runner.store.clone().with_remote(link());
        if let Some(fresh) = runner.fresh_store.take() {
            runner.fresh_store = Some(Box::new(move || Ok(fresh()?.with_remote(link()))));
        }
        Ok(runner)
    }
}

/// What a fleet learned: every robot's trials, and the curve over all of them.
pub struct FleetResult {
    /// The policy's name.
    pub policy: String,
    /// `trials[robot][trial]`.
    pub trials: Vec<Vec<TrialRecord>>,
    /// The learning curve of shared learning: the mean over every robot's trials.
    pub curve: Curve,
    /// Where the attempts' time went, over every robot.
    pub timings: AttemptTimings,
}

/// Run `robots` robots at once, trial by trial: in trial t every robot visits the objects in its
/// own stream's order t, all learning into trial t's shared graphs, each trial starting empty.
/// Robot r's stream is seeded from [`robot_seed`]. How the robots' attempts interleave depends on
/// timing, so a fleet's curve (unlike a lone robot's) can differ between runs.
pub fn run_fleet<F>(
    config: &ExperimentConfig,
    perceived: &[Perceived],
    world: &dyn World,
    robots: usize,
    make_runner: F,
    progress: &(dyn Fn() + Sync),
) -> Result<FleetResult, Error>
where
    F: Fn(usize) -> Result<TrialRunner<'static>, Error> + Sync,
{
    // Each robot a thread of its own for the whole run (its runner is built there); a barrier
    // starts every trial together, and a failure stops every robot at the next trial.
    let barrier = Barrier::new(robots);
    let stop = AtomicBool::new(false);
    type Robot = (String, Vec<TrialRecord>, AttemptTimings, Option<Error>);
    let results: Vec<Robot> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..robots)
            .map(|robot| {
                let (barrier, stop, make_runner) = (&barrier, &stop, &make_runner);
                scope.spawn(move || -> Robot {
                    let seed = robot_seed(config.seed, robot);
                    let orders = orders(perceived.len(), config.trials, seed);
                    let mut records = Vec::with_capacity(config.trials);
                    let mut failure = None;
                    let mut runner = match make_runner(robot) {
                        Ok(runner) => Some(runner),
                        Err(error) => {
                            stop.store(true, Ordering::SeqCst);
                            failure = Some(error);
                            None
                        }
                    };
                    for (trial, order) in orders.iter().enumerate() {
                        barrier.wait();
                        if stop.load(Ordering::SeqCst) {
                            break;
                        }
                        let Some(runner) = runner.as_mut() else {
                            continue;
                        };
                        match runner.run(perceived, world, order, config.cap, (seed, trial as u64))
                        {
                            Ok(record) => records.push(record),
                            Err(error) => {
                                stop.store(true, Ordering::SeqCst);
                                failure = Some(error);
                            }
                        }
                        if robot == 0 {
                            progress();
                        }
                    }
                    let (name, timings) = runner
                        .map(|mut r| (r.policy.name(), std::mem::take(&mut r.timings)))
                        .unwrap_or_default();
                    (name, records, timings, failure)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a robot's thread does not panic"))
            .collect()
    });
    let mut timings = AttemptTimings::default();
    let mut trials = Vec::with_capacity(robots);
    let mut policy = String::new();
    for (name, records, time, failure) in results {
        if let Some(error) = failure {
            return Err(error);
        }
        policy = name;
        timings += time;
        trials.push(records);
    }
    let all: Vec<TrialRecord> = trials.iter().flatten().cloned().collect();
    Ok(FleetResult {
        policy,
        curve: Curve::from_trials(&all, config.cap),
        trials,
        timings,
    })
}

/// Run `robots` robots' lifetimes at once, all learning into one shared pair of graphs on the
/// server for the whole run and reading each other's knowledge there. Robot r's lifetime is the
/// lifelong protocol's with its own stream ([`robot_seed`]); the robots do not wait for each
/// other, so how their attempts interleave depends on timing.
pub fn run_fleet_lifetimes<F>(
    protocol: &super::Protocol,
    perceived: &[Perceived],
    world: &dyn World,
    robots: usize,
    (seed, orders, cap): (u64, usize, usize),
    make_runner: F,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<super::lifelong::Lifetime>, Error>
where
    F: Fn(usize) -> Result<TrialRunner<'static>, Error> + Sync,
{
    use super::lifelong::{Position, run_lifetime};
    let results: Vec<Result<super::lifelong::Lifetime, Error>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..robots)
            .map(|robot| {
                let make_runner = &make_runner;
                scope.spawn(move || {
                    let mut runner = make_runner(robot)?;
                    let start = Position {
                        seed: robot_seed(seed, robot),
                        ..Position::default()
                    };
                    // Only the first robot reports progress: one tick per order of the lifetime.
                    let silent = || {};
                    let tick: &(dyn Fn() + Sync) = if robot == 0 { progress } else { &silent };
                    run_lifetime(
                        &mut runner,
                        protocol,
                        perceived,
                        world,
                        (start, orders, cap),
                        tick,
                    )
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a robot's thread does not panic"))
            .collect()
    });
    results.into_iter().collect()
}

/// The result of a fleet as an experiment's: every robot's trials, robot by robot.
impl From<FleetResult> for ExperimentResult {
    fn from(fleet: FleetResult) -> Self {
        ExperimentResult {
            policy: fleet.policy,
            trials: fleet.trials.into_iter().flatten().collect(),
            curve: fleet.curve,
            timings: fleet.timings,
            first_trial: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_robot_runs_the_lone_robots_stream() {
        assert_eq!(robot_seed(7, 0), 7);
        assert_ne!(robot_seed(7, 1), robot_seed(7, 2));
        assert_ne!(robot_seed(7, 1), 7);
    }
}
