//! The command line, as clap types only (each variant's doc comment is its help text).

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

mod commands;
mod groups;

pub use commands::*;
pub use groups::*;

/// The version `--version` prints: the package's, and the commit it was built from (build.rs).
pub const VERSION: &str = concat!(
    env!("CARGO_PKG_VERSION"),
    " (commit ",
    env!("AFFORD_COMMIT"),
    ")"
);

/// afford: learn and reason about which grasps an object affords.
#[derive(Debug, Parser)]
#[command(name = "afford", version = VERSION, about, long_about = None)]
pub struct Cli {
    /// Also print the developer's figures: time per attempt by stage, a noisy bank's time.
    #[arg(short = 'v', long, global = true)]
    pub verbose: bool,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Where the ontology and the SPARQL come from.
#[derive(Debug, Clone, Args)]
pub struct Inputs {
    /// Ontology file or folder (repeatable). Default: ontology/ if it exists, else the embedded copy.
    #[arg(long = "ontology", value_name = "PATH")]
    pub ontology: Vec<PathBuf>,
    /// A folder laid out like queries/ whose files replace the embedded SPARQL.
    #[arg(long = "queries", value_name = "DIR")]
    pub queries: Option<PathBuf>,
}

/// The subcommands.
// One parsed command per process: the size of its largest variant costs nothing worth a box.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Parse and lint ontology files (default: ontology/).
    Check {
        /// Files or folders to check.
        paths: Vec<PathBuf>,
    },
    /// Run SPARQL over the ontology and any knowledge files.
    Query(QueryArgs),
    /// One grasp episode in the simulator: its outcome and measurements.
    Simulate {
        /// The object's identifier (see `afford query queries/objects_with_shapes_and_sizes.rq`).
        #[arg(long)]
        object: String,
        /// bottom, middle, top or above.
        #[arg(long)]
        region: String,
        /// none, small, medium or large.
        #[arg(long)]
        force: String,
        /// Draw a side-view storyboard of the episode to this SVG file (`-`: standard output).
        #[arg(long, value_name = "FILE.svg")]
        render: Option<PathBuf>,
        /// How to print the episode.
        #[arg(long, value_enum, default_value_t = ReportFormat::Table)]
        format: ReportFormat,
        #[command(flatten)]
        world: WorldArgs,
        #[command(flatten)]
        objects: ObjectLookup,
        #[command(flatten)]
        inputs: Inputs,
    },
    /// Re-test each claim of a knowledge base in physics: a report row per claim and object.
    Verify(VerifyArgs),
    /// Where inferred claims and the evidence disagree, each with the axiom to change in Protégé.
    Disagree(DisagreeArgs),
    /// Every catalogue object × 16 grasps, simulated in parallel.
    Dataset(DatasetArgs),
    /// The paper's protocol: one learning curve of one approach.
    Experiment(ExperimentArgs),
    /// Load a saved knowledge base into a SPARQL server (Graph Store Protocol): the ontology and
    /// what it entails in their graphs, the knowledge and what the rules infer from it added to
    /// the learned and inferred graphs (nothing on the server is deleted but the ontology's).
    Push {
        /// Knowledge-base files (Turtle, RDF/XML, ...) to push.
        files: Vec<PathBuf>,
        /// The learned graph to add to (default: afford's learned graph); its inferred graph is
        /// the name with /learned made /inferred.
        #[arg(long, value_name = "IRI", conflicts_with = "run_id")]
        graph: Option<String>,
        /// Push into this run's graphs (…/graph/run/ID/learned and …/inferred), which reading
        /// commands then read with --run ID; letters, digits, '-' and '_'.
        #[arg(long, value_name = "ID")]
        run_id: Option<String>,
        #[command(flatten)]
        server: EndpointArgs,
        #[command(flatten)]
        inputs: Inputs,
    },
    /// The voting table for an object: each grasp's counts, terms and V, the chosen one marked.
    Vote {
        /// The object's identifier.
        #[arg(long)]
        object: String,
        /// Knowledge-base files (repeatable).
        #[arg(long = "data", value_name = "FILE")]
        data: Vec<PathBuf>,
        #[command(flatten)]
        voting: VotingArgs,
        /// Seed of the tie-breaking draw.
        #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = whole)]
        seed: u64,
        /// Take the object from an outcome table's objects (`shape-size`) instead of the catalogue.
        #[arg(long, value_name = "FILE.csv", conflicts_with = "objects")]
        outcomes: Option<PathBuf>,
        #[command(flatten)]
        objects: ObjectLookup,
        /// How to print the voting table.
        #[arg(long, value_enum, default_value_t = ReportFormat::Table)]
        format: ReportFormat,
        #[command(flatten)]
        server: ReadArgs,
        #[command(flatten)]
        inputs: Inputs,
    },
    /// Why a policy picks its grasp for an object: the ontology's chain of sets, or the votes.
    Explain {
        /// The object's identifier.
        #[arg(long)]
        object: String,
        /// Knowledge-base files (repeatable).
        #[arg(long = "data", value_name = "FILE")]
        data: Vec<PathBuf>,
        /// The approach whose reasoning is shown.
        #[arg(long, value_enum, default_value_t = ExplainApproach::Ontology)]
        approach: ExplainApproach,
        #[command(flatten)]
        voting: VotingArgs,
        /// Seed of the policy's draw among equally good grasps (the grasp shown as chosen).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// text for people, json for programs.
        #[arg(long, value_enum, default_value_t = ExplainFormat::Text)]
        format: ExplainFormat,
        /// Take the object from an outcome table's objects (`shape-size`) instead of the catalogue.
        #[arg(long, value_name = "FILE.csv", conflicts_with = "objects")]
        outcomes: Option<PathBuf>,
        #[command(flatten)]
        objects: ObjectLookup,
        #[command(flatten)]
        server: ReadArgs,
        #[command(flatten)]
        inputs: Inputs,
    },
    /// The paper's Fig. 4 (a-c) and Fig. 7 regenerated as SVG, PNG and CSV, with report.md.
    Figures {
        /// Where to write them.
        #[arg(long, value_name = "DIR", default_value = "out/figures")]
        out_dir: PathBuf,
        #[command(flatten)]
        protocol: ProtocolArgs,
        /// Noisy episodes simulated per object and grasp for the noisy worlds' figures.
        #[arg(long, value_name = "K", default_value_t = afford::world::DEFAULT_EPISODES, allow_negative_numbers = true, value_parser = at_least_one)]
        episodes: usize,
        /// Also run the paper's approaches and the hybrid on this outcome table.
        #[arg(long, value_name = "FILE.csv")]
        outcomes: Option<PathBuf>,
        /// Instead of writing figures, check those committed in DIR: each curve of the plan has
        /// a CSV, is the one its trials file gives, and its first trials (--rerun) run again in
        /// its world (every hand, noise level and transfer) give the same attempts.
        #[arg(long, value_name = "DIR")]
        check: Option<PathBuf>,
        /// With --check: the trials of each curve run again (at least 1; the full count
        /// re-derives all).
        #[arg(long, value_name = "N", default_value_t = 20, value_parser = at_least_one, requires = "check")]
        rerun: usize,
        /// With --check: only the curve of this file stem (repeatable; default every curve, and
        /// then the charts and report.md are drawn again from the trials and compared too).
        #[arg(long, value_name = "STEM", requires = "check")]
        only: Vec<String>,
        /// With --check: also this README's table of every approach against noise.
        #[arg(long, value_name = "FILE", requires = "check")]
        readme: Option<PathBuf>,
        #[command(flatten)]
        objects: ObjectsArgs,
        #[command(flatten)]
        hand: HandArgs,
        #[command(flatten)]
        inputs: Inputs,
    },
    /// The catalogue's objects: shape, size, dimensions, mass, and at which grasp regions each
    /// hand opens wide enough for it.
    Objects {
        /// The objects listed: a catalogue name (lab, ycb), an ontology file loaded beside the
        /// ontology, or all (the default).
        #[arg(long, value_name = "NAME|FILE|all", default_value = "all")]
        objects: String,
        /// How to print them.
        #[arg(long, value_enum, default_value_t = ReportFormat::Table)]
        format: ReportFormat,
        #[command(flatten)]
        inputs: Inputs,
    },
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell).
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// Print a manual page (roff) from the same definitions as --help: afford(1), or a
    /// subcommand's (afford man experiment: afford-experiment(1)); --out-dir writes them all.
    Man {
        /// The subcommand whose page is printed (default: the top page, afford(1)).
        subcommand: Option<String>,
        /// Write every page into this folder (afford.1, afford-experiment.1, ...) instead.
        #[arg(long, value_name = "DIR", conflicts_with = "subcommand")]
        out_dir: Option<PathBuf>,
    },
    /// Write the shipped ontology/ and queries/ into DIR for a user to edit, then run with
    /// --ontology DIR/ontology --queries DIR/queries (existing files are never overwritten).
    Init {
        /// The folder to write into (created if absent).
        #[arg(value_name = "DIR")]
        dir: PathBuf,
    },
    /// Write what the store holds (ontology and knowledge) as Turtle, N-Triples, RDF/XML or OWL
    /// functional syntax, by extension.
    Export {
        /// The file to write, its format by extension: .ttl Turtle, .nt N-Triples, .owl or .rdf
        /// RDF/XML, .ofn OWL functional syntax (`-`: Turtle on standard output).
        #[arg(short = 'o', long, value_name = "FILE")]
        out: PathBuf,
        /// Knowledge-base files to include (repeatable).
        #[arg(long = "data", value_name = "FILE")]
        data: Vec<PathBuf>,
        /// Leave out what the rules inferred (to give a DL reasoner only what was asserted).
        #[arg(long)]
        without_inferred: bool,
        /// Write only what the rules inferred (over the data given).
        #[arg(long, conflicts_with = "without_inferred")]
        only_inferred: bool,
        #[command(flatten)]
        server: ReadArgs,
        #[command(flatten)]
        inputs: Inputs,
    },
}

/// The approaches `explain` can explain (the others reason about nothing a user could change).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ExplainApproach {
    /// Approach II: the ontology's chain of sets.
    Ontology,
    /// Approach I: every grasp's V of Eq. 1.
    Voting,
    /// The hybrid: diagnosis, branch and candidates.
    Hybrid,
}

/// Output formats of `explain`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ExplainFormat {
    /// Plain text.
    Text,
    /// JSON.
    Json,
}

/// Output formats of `query`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// An aligned table.
    Table,
    /// W3C SPARQL 1.1 CSV.
    Csv,
    /// W3C SPARQL 1.1 TSV.
    Tsv,
    /// W3C SPARQL 1.1 JSON.
    Json,
}

/// Output formats of `objects`, `simulate`, `vote`, `dataset` and `experiment`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ReportFormat {
    /// Text for people.
    Table,
    /// CSV with a header.
    Csv,
    /// JSON.
    Json,
}

/// A whole number of at least 1 (trials, attempts, episodes).
fn at_least_one(text: &str) -> Result<usize, String> {
    match text.trim().parse() {
        Ok(0) | Err(_) => Err("expected a whole number of at least 1".to_owned()),
        Ok(n) => Ok(n),
    }
}

/// A whole number, 0 or more.
fn whole_usize(text: &str) -> Result<usize, String> {
    text.trim()
        .parse()
        .map_err(|_| "expected a whole number, 0 or more".to_owned())
}

/// A whole number, 0 or more (seeds).
fn whole(text: &str) -> Result<u64, String> {
    text.trim()
        .parse()
        .map_err(|_| "expected a whole number, 0 or more".to_owned())
}
