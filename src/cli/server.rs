//! `--endpoint`: the commands that read or learn into a SPARQL 1.1 server, and `afford push`.

use super::args::{EndpointArgs, Inputs, ReadArgs};
use super::error::CliError;
use super::{options, print};
use afford::experiment::remote::RemoteRun;
use afford::experiment::runner::RunnerFactory;
use afford::served;
use afford::session::Session;
use afford::store::remote::Endpoint;
use afford::store::{Answer, Graph, KnowledgeStore, Query};
use oxigraph::model::NamedNode;
use std::path::PathBuf;

/// The SPARQL files a command without a session runs: as `Session::open` chooses them.
fn query_source(inputs: &Inputs) -> Result<afford::store::queries::QuerySource, afford::Error> {
    super::sources::queries(inputs)
}

/// The server named by the flags, if any.
pub(super) fn endpoint(args: &EndpointArgs) -> Result<Option<Endpoint>, CliError> {
    let Some(query) = &args.endpoint else {
        return Ok(None);
    };
    Ok(Some(
        Endpoint::new(
            query,
            args.update_endpoint.as_deref(),
            args.store_endpoint.as_deref(),
        )
        .map_err(afford::Error::from)?,
    ))
}

/// A run's identifier when none is given: the start time (seconds since 1970) and the process,
/// so two processes never share one.
pub(super) fn default_run_id() -> String {
    let seconds = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    format!("{seconds}-{}", std::process::id())
}

/// Open an experiment's run on the server (checked to answer, the ontology put), before any
/// work. With several approaches, each learns under its own run identifier (`<run>-<approach>`).
pub(super) fn open_run(
    server: &EndpointArgs,
    run_id: Option<&str>,
    session: &Session,
) -> Result<Option<RemoteRun>, CliError> {
    let Some(endpoint) = endpoint(server)? else {
        return Ok(None);
    };
    let run = run_id.map_or_else(default_run_id, str::to_owned);
    let factory = RunnerFactory {
        documents: &session.documents,
        queries: &session.queries,
        oracle: &[],
        approach: afford::approach::Approach::Random,
        options: Default::default(),
    };
    Ok(Some(RemoteRun::open(endpoint, &run, &factory)?))
}

/// Each approach's run (none without a server), checked to be new on the server.
pub(super) fn runs(
    remote: Option<&RemoteRun>,
    approaches: &[&str],
    session: &Session,
) -> Result<Vec<Option<RemoteRun>>, afford::Error> {
    let Some(remote) = remote else {
        return Ok(Vec::new());
    };
    let several = approaches.len() > 1;
    approaches
        .iter()
        .map(|name| run_for(remote, name, several, session).map(Some))
        .collect()
}

/// The run of one approach (of several: `<run>-<approach>`), checked to be new on the server.
fn run_for(
    remote: &RemoteRun,
    approach: &str,
    several: bool,
    session: &Session,
) -> Result<RemoteRun, afford::Error> {
    let run = if several {
        format!("{}-{approach}", remote.graphs.run)
    } else {
        remote.graphs.run.clone()
    };
    remote.for_run(&run, &session.queries)
}

/// `afford query --endpoint`: the query over the ontology and afford's graphs on the server
/// (one run's with `--run`).
pub(super) fn query(
    endpoint: &Endpoint,
    query: &Query,
    run: Option<&str>,
    inputs: &Inputs,
) -> Result<Answer, CliError> {
    Ok(served::query(endpoint, &query_source(inputs)?, query, run)?)
}

/// `afford export --endpoint`: the server's graphs of the given kinds (one run's with `--run`)
/// in a local store, each in its kind's graph, to be written as a local export is.
pub(super) fn store_of(
    endpoint: &Endpoint,
    kinds: &[Graph],
    run: Option<&str>,
    inputs: &Inputs,
) -> Result<KnowledgeStore, CliError> {
    let store = KnowledgeStore::new();
    for (kind, triples) in served::read(endpoint, &query_source(inputs)?, run, kinds)? {
        store
            .insert_triples(&triples, kind)
            .map_err(afford::Error::from)?;
    }
    Ok(store)
}

/// `afford push FILES --endpoint URL`.
pub(super) fn push(
    files: &[PathBuf],
    graph: Option<&str>,
    run: Option<&str>,
    server: &EndpointArgs,
    inputs: &Inputs,
) -> Result<(), CliError> {
    let Some(endpoint) = endpoint(server)? else {
        return Err(CliError::NoEndpoint { command: "push" });
    };
    let graph = graph
        .map(|iri| {
            NamedNode::new(iri).map_err(|e| CliError::BadGraph {
                iri: iri.to_owned(),
                message: e.to_string(),
            })
        })
        .transpose()?;
    let session = super::open(&options(inputs, files))?;
    let target = served::PushTarget {
        graph,
        run: run.map(str::to_owned),
    };
    let pushed = served::push(&session, &endpoint, &target)?;
    let mut out = String::new();
    for (graph, triples) in &pushed.graphs {
        out += &format!("{triples:>7} triples  {graph}\n");
    }
    print(out.as_bytes());
    Ok(())
}

/// `experiment --robots N --endpoint URL`: the fleet's curve (named `<approach>-fleet<N>`), a
/// line per position with the lone robot's mean beside it, and the lone robot's curve (in memory,
/// the same seed: robot 1's stream).
pub(super) fn fleet(
    remote: &RemoteRun,
    factory: &RunnerFactory,
    robots: usize,
    config: &afford::experiment::ExperimentConfig,
    visits: &afford::experiment::Visits,
    progress: &(dyn Fn() + Sync),
) -> Result<
    (
        afford::experiment::ExperimentResult,
        String,
        (String, afford::experiment::curve::Curve),
    ),
    afford::Error,
> {
    let lone = afford::experiment::run_experiment(
        config,
        &visits.perceived,
        visits.world(),
        || factory.runner(),
        progress,
    )?;
    let fleet = afford::experiment::remote::run_fleet(
        config,
        &visits.perceived,
        visits.world(),
        robots,
        |robot| remote.runner(factory, Some(robot)),
        progress,
    )?;
    let mut result = afford::experiment::ExperimentResult::from(fleet);
    result.policy = format!("{}-fleet{robots}", lone.policy);
    // A saved knowledge base is the lone robot's first trial, as in memory.
    result.first_trial = lone.first_trial;
    let mut lines = format!(
        "{robots} robots learning into one graph per trial, beside the lone robot (in memory):\n\
         position  fleet_mean  lone_mean\n"
    );
    for (shared, alone) in result.curve.points.iter().zip(&lone.curve.points) {
        lines += &format!(
            "{:>8}  {:>10.3}  {:>9.3}\n",
            shared.position, shared.mean, alone.mean
        );
    }
    lines.push('\n');
    Ok((result, lines, (lone.policy, lone.curve)))
}

/// The knowledge a command reads: files, and (with `--endpoint`) the learned and inferred graphs
/// of afford's on a server (one run's with `--run`), in the session's learned and inferred graphs.
pub(crate) struct Knowledge<'a> {
    /// Knowledge-base files.
    pub data: &'a [PathBuf],
    /// The server, if any, and the run read there.
    pub server: &'a ReadArgs,
    /// Where the command's object is looked up (`--objects`).
    pub lookup: &'a super::args::ObjectLookup,
}

impl Knowledge<'_> {
    /// Open the session over the files, then add the server's knowledge.
    pub(crate) fn open(&self, inputs: &Inputs) -> Result<Session, afford::Error> {
        let session = super::open(&afford::session::SessionOptions {
            visit: super::visit::lookup_choices(self.lookup),
            ..options(inputs, self.data)
        })?;
        let endpoint = match endpoint(&self.server.server) {
            Ok(Some(endpoint)) => endpoint,
            Ok(None) => return Ok(session),
            Err(CliError::Library(error)) => return Err(error),
            Err(other) => unreachable!("endpoint() fails only with the library's error: {other}"),
        };
        let kinds = [Graph::Learned, Graph::Inferred];
        let run = self.server.run.as_deref();
        for (kind, triples) in served::read(&endpoint, &session.queries, run, &kinds)? {
            session.store.insert_triples(&triples, kind)?;
        }
        Ok(session)
    }
}
