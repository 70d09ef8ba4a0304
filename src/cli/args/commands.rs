//! Each command's own flags, one clap struct per command, read where they are used.

use super::*;
use afford::approach::Approach;
use afford::verify;
use clap::{Args, ValueEnum};
use std::path::PathBuf;

/// `afford experiment`'s flags: every flag once, read where it is used.
#[derive(Debug, Args)]
pub struct ExperimentArgs {
    /// The approach, or several separated by commas (ontology,voting): one curve each.
    #[arg(
        long = "approach",
        value_delimiter = ',',
        default_value = "ontology",
        value_parser = approach_parser()
    )]
    pub approaches: Vec<Approach>,
    #[command(flatten)]
    pub protocol: ProtocolArgs,
    #[command(flatten)]
    pub lifelong: LifelongArgs,
    #[command(flatten)]
    pub visit: VisitArgs,
    /// Worker threads (results do not depend on it).
    #[arg(long, allow_negative_numbers = true, value_parser = whole_usize)]
    pub threads: Option<usize>,
    /// Ontology approach: read the paper literally and repeat grasps that failed.
    #[arg(long)]
    pub literal: bool,
    #[command(flatten)]
    pub voting: VotingArgs,
    #[command(flatten)]
    pub hybrid: HybridArgs,
    #[command(flatten)]
    pub noise: NoiseArgs,
    /// An outcome table (Table I, shape,size,region,force,outcome, or a dataset CSV) to use
    /// as the world instead of the simulator.
    #[arg(long, value_name = "FILE.csv")]
    pub outcomes: Option<PathBuf>,
    #[command(flatten)]
    pub hand: HandArgs,
    /// Write the curves as CSV, or as JSON with each approach's results for a .json file
    /// (`-`: CSV on standard output).
    #[arg(short = 'o', long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Draw the curves (lifelong: the windows) as a chart, SVG or PNG by extension.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub chart: Option<PathBuf>,
    /// Save the learned knowledge of the first trial (lifelong: of the lifetime) as Turtle
    /// importing the ontologies it was learned with (.nt N-Triples, .owl RDF/XML); with
    /// several approaches one file each (kb.ttl → kb-voting.ttl).
    #[arg(long, value_name = "FILE.ttl")]
    pub save_kb: Option<PathBuf>,
    /// Save what the rules inferred during that trial, the graph the policies read (Turtle;
    /// .nt N-Triples, .owl RDF/XML); with several approaches one file each.
    #[arg(long, value_name = "FILE.ttl")]
    pub save_inferred: Option<PathBuf>,
    /// Write each approach's results as JSON: the mean over positions 2 to the last, the
    /// capped visits and, for a transfer, the test block after and alone and which is better
    /// (`-`: standard output).
    #[arg(long, value_name = "FILE.json")]
    pub summary: Option<PathBuf>,
    /// How to print the curves.
    #[arg(long, value_enum, default_value_t = ReportFormat::Table)]
    pub format: ReportFormat,
    #[command(flatten)]
    pub server: EndpointArgs,
    /// With --endpoint: the run's identifier in its graphs' and learned IRIs (default: the
    /// start time and process id), letters, digits, '-' and '_'.
    #[arg(long, value_name = "ID", requires = "endpoint")]
    pub run_id: Option<String>,
    /// With --endpoint: this many robots learn at once into one shared graph per trial, each
    /// its own trial stream (robot 1's is the lone robot's); the curve is over all of them.
    #[arg(long, value_name = "N", requires = "endpoint", value_parser = at_least_one)]
    pub robots: Option<usize>,
    #[command(flatten)]
    pub inputs: Inputs,
    /// Print the developer's figures (time per attempt by stage): the global `--verbose`.
    #[arg(skip)]
    pub verbose: bool,
}

/// `afford dataset`'s flags.
#[derive(Debug, Args)]
pub struct DatasetArgs {
    /// Write the training set as CSV (`-`: standard output).
    #[arg(short = 'o', long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Write the training set as triples of the ontology (`-`: standard output).
    #[arg(long, value_name = "FILE.ttl")]
    pub ttl: Option<PathBuf>,
    /// How to print how hard the world is, per object.
    #[arg(long, value_enum, default_value_t = ReportFormat::Table)]
    pub format: ReportFormat,
    /// Describe an outcome table (Table I, shape,size,region,force,outcome, or a dataset
    /// CSV) instead of simulating the catalogue.
    #[arg(long, value_name = "FILE.csv", conflicts_with_all = ["out", "ttl"])]
    pub outcomes: Option<PathBuf>,
    #[command(flatten)]
    pub world: WorldArgs,
    #[command(flatten)]
    pub objects: ObjectsArgs,
    #[command(flatten)]
    pub inputs: Inputs,
}

/// `afford query`'s flags.
#[derive(Debug, Args)]
pub struct QueryArgs {
    /// A query file (.rq).
    pub file: Option<PathBuf>,
    /// The query text itself.
    #[arg(
        short = 'e',
        long = "expression",
        value_name = "TEXT",
        conflicts_with = "file"
    )]
    pub expression: Option<String>,
    /// Knowledge-base files loaded beside the ontology (repeatable).
    #[arg(long = "data", value_name = "FILE")]
    pub data: Vec<PathBuf>,
    /// How to print the answer.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// List the example queries shipped in queries/ with a line each.
    #[arg(long, conflicts_with_all = ["file", "expression"])]
    pub list: bool,
    /// Print a shipped query's text (a name `--list` prints, with or without queries/).
    #[arg(long, value_name = "NAME", conflicts_with_all = ["file", "expression", "list", "data", "format"])]
    pub show: Option<String>,
    #[command(flatten)]
    pub server: ReadArgs,
    #[command(flatten)]
    pub inputs: Inputs,
}

/// `--approach`: the library's approaches, each with its summary as its help.
fn approach_parser() -> impl clap::builder::TypedValueParser<Value = Approach> {
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    PossibleValuesParser::new(Approach::ALL.map(|a| PossibleValue::new(a.name()).help(a.summary())))
        .map(|name| {
            name.parse::<Approach>()
                .expect("clap accepts only the approaches' names")
        })
}

/// `afford verify`'s options.
#[derive(Debug, Clone, Args)]
pub struct VerifyArgs {
    /// The knowledge base whose claims are re-tested (as `experiment --save-kb` writes it);
    /// the same as --data KB.
    #[arg(value_name = "KB")]
    pub kb: Option<PathBuf>,
    /// The knowledge base whose claims are re-tested.
    #[arg(long = "data", value_name = "KB", conflicts_with = "kb")]
    pub data: Option<PathBuf>,
    /// Noisy episodes per claim and catalogue object (at --noise 0 the world is deterministic
    /// and one episode is run); the default lets 0 successes in K refute a claim in a report of
    /// up to 204 rows.
    #[arg(long, value_name = "K", default_value_t = verify::DEFAULT_EPISODES)]
    pub episodes: usize,
    /// Noise level 0-3 of the re-test (0: the nominal world).
    #[arg(long, value_name = "L", default_value = "0")]
    pub noise: String,
    /// Seed of the noisy episodes; refused when the knowledge base learned with it (default: a
    /// seed it does not record, from 1000003).
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Write the report to this file, TSV or JSON by its extension (repeatable).
    #[arg(long = "output", short = 'o', value_name = "FILE.tsv|FILE.json")]
    pub output: Vec<PathBuf>,
    /// The report's form on standard output (when no --output is given).
    #[arg(long, value_enum, default_value_t = VerifyFormat::Tsv)]
    pub format: VerifyFormat,
    /// Exit 1 when a row is at this level or worse: error (a refuted claim), warn (also weak,
    /// undecided, marginal or untested claims) or none.
    #[arg(long = "fail-on", value_enum, default_value_t = FailOn::Error)]
    pub fail_on: FailOn,
    #[command(flatten)]
    pub objects: ObjectsArgs,
    #[command(flatten)]
    pub hand: HandArgs,
    #[command(flatten)]
    pub inputs: Inputs,
}

/// A verify report's form.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum VerifyFormat {
    /// Tab-separated values, a header and a row per claim and object.
    Tsv,
    /// One JSON object.
    Json,
}

/// The level that fails the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FailOn {
    /// A row at ERROR: a claim refuted (verify: by physics; disagree: by the evidence).
    Error,
    /// A row at WARN or ERROR (verify: also weak or untested claims; disagree: any the
    /// interval does not set aside).
    Warn,
    /// Never.
    None,
}
/// `afford disagree`'s options.
#[derive(Debug, Clone, Args)]
pub struct DisagreeArgs {
    /// A knowledge base (as `experiment --save-kb` or `dataset --ttl` writes it; repeatable).
    #[arg(long = "data", value_name = "KB")]
    pub data: Vec<PathBuf>,
    /// Knowledge bases given as arguments: the same as --data.
    #[arg(value_name = "KB")]
    pub kb: Vec<PathBuf>,
    /// The report's form on standard output (when no --output is given): a block per
    /// disagreement, or a row each.
    #[arg(long, value_enum, default_value_t = DisagreeFormat::Table)]
    pub format: DisagreeFormat,
    /// Write the report to this file, TSV or JSON by its extension (repeatable).
    #[arg(long = "output", short = 'o', value_name = "FILE.tsv|FILE.json")]
    pub output: Vec<PathBuf>,
    /// Exit 1 when a disagreement is at this level or worse: error (the grasp fails on the type
    /// more often than not, by the 95 % Wilson interval), warn (any disagreement the interval
    /// does not set aside) or none.
    #[arg(long = "fail-on", value_enum, default_value_t = FailOn::Error)]
    pub fail_on: FailOn,
    #[command(flatten)]
    pub inputs: Inputs,
}

/// A disagreement report's form on standard output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DisagreeFormat {
    /// A block per disagreement: the claim, the evidence, the axioms and their files.
    Table,
    /// Tab-separated values, a header and a row per disagreement.
    Tsv,
    /// One JSON object.
    Json,
}
