//! The command line, as clap types only (each variant's doc comment is its help text).

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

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
    Query {
        /// A query file (.rq).
        file: Option<PathBuf>,
        /// The query text itself.
        #[arg(
            short = 'e',
            long = "expression",
            value_name = "TEXT",
            conflicts_with = "file"
        )]
        expression: Option<String>,
        /// Knowledge-base files loaded beside the ontology (repeatable).
        #[arg(long = "data", value_name = "FILE")]
        data: Vec<PathBuf>,
        /// How to print the answer.
        #[arg(long, value_enum, default_value_t = Format::Table)]
        format: Format,
        /// List the example queries shipped in queries/ with a line each.
        #[arg(long, conflicts_with_all = ["file", "expression"])]
        list: bool,
        /// Print a shipped query's text (a name `--list` prints, with or without queries/).
        #[arg(long, value_name = "NAME", conflicts_with_all = ["file", "expression", "list", "data", "format"])]
        show: Option<String>,
        #[command(flatten)]
        server: ReadArgs,
        #[command(flatten)]
        inputs: Inputs,
    },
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
    Verify(super::trust::VerifyArgs),
    /// Where inferred claims and the evidence disagree, each with the axiom to change in Protégé.
    Disagree(super::trust::DisagreeArgs),
    /// Every catalogue object × 16 grasps, simulated in parallel.
    Dataset {
        /// Write the training set as CSV (`-`: standard output).
        #[arg(short = 'o', long, value_name = "FILE.csv")]
        out: Option<PathBuf>,
        /// Write the training set as triples of the ontology (`-`: standard output).
        #[arg(long, value_name = "FILE.ttl")]
        ttl: Option<PathBuf>,
        /// How to print how hard the world is, per object.
        #[arg(long, value_enum, default_value_t = ReportFormat::Table)]
        format: ReportFormat,
        /// Describe an outcome table (Table I, shape,size,region,force,outcome, or a dataset
        /// CSV) instead of simulating the catalogue.
        #[arg(long, value_name = "FILE.csv", conflicts_with_all = ["out", "ttl"])]
        outcomes: Option<PathBuf>,
        #[command(flatten)]
        world: WorldArgs,
        #[command(flatten)]
        objects: ObjectsArgs,
        #[command(flatten)]
        inputs: Inputs,
    },
    /// The paper's protocol: one learning curve of one approach.
    Experiment {
        /// The approach, or several separated by commas (ontology,voting): one curve each.
        #[arg(
            long = "approach",
            value_enum,
            value_delimiter = ',',
            default_value = "ontology"
        )]
        approaches: Vec<ApproachArg>,
        #[command(flatten)]
        protocol: ProtocolArgs,
        #[command(flatten)]
        lifelong: LifelongArgs,
        #[command(flatten)]
        visit: VisitArgs,
        /// Worker threads (results do not depend on it).
        #[arg(long, allow_negative_numbers = true, value_parser = whole_usize)]
        threads: Option<usize>,
        /// Ontology approach: read the paper literally and repeat grasps that failed.
        #[arg(long)]
        literal: bool,
        #[command(flatten)]
        voting: VotingArgs,
        #[command(flatten)]
        hybrid: HybridArgs,
        #[command(flatten)]
        noise: NoiseArgs,
        /// An outcome table (Table I, shape,size,region,force,outcome, or a dataset CSV) to use
        /// as the world instead of the simulator.
        #[arg(long, value_name = "FILE.csv")]
        outcomes: Option<PathBuf>,
        #[command(flatten)]
        hand: HandArgs,
        /// Write the curves as CSV, or as JSON with each approach's results for a .json file
        /// (`-`: CSV on standard output).
        #[arg(short = 'o', long, value_name = "FILE.csv")]
        out: Option<PathBuf>,
        /// Draw the curves (lifelong: the windows) as a chart, SVG or PNG by extension.
        #[arg(long, value_name = "FILE.svg|FILE.png")]
        chart: Option<PathBuf>,
        /// Save the learned knowledge of the first trial (lifelong: of the lifetime) as Turtle
        /// importing the ontologies it was learned with (.nt N-Triples, .owl RDF/XML); with
        /// several approaches one file each (kb.ttl → kb-voting.ttl).
        #[arg(long, value_name = "FILE.ttl")]
        save_kb: Option<PathBuf>,
        /// Save what the rules inferred during that trial, the graph the policies read (Turtle;
        /// .nt N-Triples, .owl RDF/XML); with several approaches one file each.
        #[arg(long, value_name = "FILE.ttl")]
        save_inferred: Option<PathBuf>,
        /// Write each approach's results as JSON: the mean over positions 2 to the last, the
        /// capped visits and, for a transfer, the test block after and alone and which is better
        /// (`-`: standard output).
        #[arg(long, value_name = "FILE.json")]
        summary: Option<PathBuf>,
        /// How to print the curves.
        #[arg(long, value_enum, default_value_t = ReportFormat::Table)]
        format: ReportFormat,
        #[command(flatten)]
        server: EndpointArgs,
        /// With --endpoint: the run's identifier in its graphs' and learned IRIs (default: the
        /// start time and process id), letters, digits, '-' and '_'.
        #[arg(long, value_name = "ID", requires = "endpoint")]
        run_id: Option<String>,
        /// With --endpoint: this many robots learn at once into one shared graph per trial, each
        /// its own trial stream (robot 1's is the lone robot's); the curve is over all of them.
        #[arg(long, value_name = "N", requires = "endpoint", value_parser = at_least_one)]
        robots: Option<usize>,
        #[command(flatten)]
        inputs: Inputs,
    },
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
        #[arg(long, value_name = "K", default_value_t = afford::experiment::world::DEFAULT_EPISODES, allow_negative_numbers = true, value_parser = at_least_one)]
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
        /// With --check: only the curve of this file stem (repeatable; default every curve).
        #[arg(long, value_name = "STEM", requires = "check")]
        only: Vec<String>,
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

/// Which objects a command visits.
#[derive(Debug, Clone, Args)]
pub struct ObjectsArgs {
    /// The catalogue visited: a name (lab, the default; ycb) or an ontology file, loaded beside
    /// the ontology, whose objects are visited.
    #[arg(long, value_name = "NAME|FILE")]
    pub objects: Option<String>,
}

/// Where a command looking at one object finds it: any loaded object by default, or those of
/// one catalogue (a file's objects are loaded beside the ontology).
#[derive(Debug, Clone, Args)]
pub struct ObjectLookup {
    /// Find --object among this catalogue's objects: a name (lab, ycb) or an ontology file,
    /// loaded beside the ontology (default: every loaded object, whatever its catalogue).
    #[arg(long, value_name = "NAME|FILE")]
    pub objects: Option<String>,
}

/// How an experiment's knowledge lives: emptied at every trial (the paper's), or never.
#[derive(Debug, Clone, Args)]
pub struct LifelongArgs {
    /// paper: every trial starts from an empty knowledge base; lifelong: one knowledge base
    /// that is never emptied, visiting the objects in --trials orders one after the other (order
    /// k is the paper's trial k: its permutation and random streams).
    #[arg(long = "protocol", value_enum, default_value_t = ProtocolArg::Paper)]
    pub protocol: ProtocolArg,
    /// Lifelong: the windowed mean's width, in visits (default: ten orders' visits).
    #[arg(long, value_name = "VISITS", allow_negative_numbers = true, value_parser = at_least_one)]
    pub window: Option<usize>,
    /// Lifelong: continue the lifetime of a knowledge base saved with --save-kb (its seed, and
    /// the order it stopped at, are read from it).
    #[arg(long = "data", value_name = "KB")]
    pub data: Option<PathBuf>,
    /// Write an OWL class per attempt (kb:Attempt00007, the paper's reading) rather than one
    /// per (object type, grasp, outcome) met with its attempts counted; decisions are the same.
    #[arg(long)]
    pub class_per_attempt: bool,
}

/// The protocols of `experiment`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ProtocolArg {
    /// Every trial from an empty knowledge base (paper, Section I.B).
    Paper,
    /// One knowledge base for the whole run, never emptied.
    Lifelong,
}

/// Which objects an experiment visits: one catalogue, or a transfer from one to another.
#[derive(Debug, Clone, Args)]
pub struct VisitArgs {
    /// The catalogue visited: a name (lab, the default; ycb) or an ontology file, loaded beside
    /// the ontology, whose objects are visited.
    #[arg(long, value_name = "NAME|FILE", conflicts_with_all = ["train", "test"])]
    pub objects: Option<String>,
    /// Transfer: each trial first visits this catalogue's objects (name or file), then those
    /// of --test, with the knowledge carried over.
    #[arg(long, value_name = "NAME|FILE", requires = "test")]
    pub train: Option<String>,
    /// Transfer: the catalogue visited after --train; its block is also run alone from an
    /// empty knowledge base, for comparison.
    #[arg(long, value_name = "NAME|FILE", requires = "train")]
    pub test: Option<String>,
}

/// Options of the simulated world.
#[derive(Debug, Clone, Args)]
pub struct WorldArgs {
    /// Seed of the noise draws; without it the world is nominal and deterministic.
    #[arg(long, value_name = "N")]
    pub noise_seed: Option<u64>,
    /// Standard deviation of the object's position error, in metres (with --noise-seed).
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.005,
        requires = "noise_seed"
    )]
    pub position_noise: f64,
    /// Standard deviation of the object's yaw error, in degrees (with --noise-seed).
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 5.0,
        requires = "noise_seed"
    )]
    pub yaw_noise: f64,
    /// Relative standard deviation of the friction coefficient (with --noise-seed).
    #[arg(
        long,
        value_name = "FRACTION",
        default_value_t = 0.1,
        requires = "noise_seed"
    )]
    pub friction_noise: f64,
    #[command(flatten)]
    pub hand: HandArgs,
}

/// The hand the world is simulated with.
#[derive(Debug, Clone, Args)]
pub struct HandArgs {
    /// The hand, a gripper of ontology/hands.ttl by identifier (barrett-bh8-282, robotiq-2f-85,
    /// franka-hand, ...). Default: barrett-bh8-282, the paper's hand.
    #[arg(long = "hand", value_name = "ID")]
    pub hand: Option<String>,
}

/// The uncertain world of `experiment`.
#[derive(Debug, Clone, Args)]
pub struct NoiseArgs {
    /// Noise level of the world: 0 nominal; 1, 2, 3 perturb each attempt's object by L × (5 mm,
    /// 5°, 10 % friction), seeded from --seed.
    #[arg(long, value_name = "LEVEL", default_value = "0")]
    pub noise: String,
    /// Noisy episodes simulated per object and grasp (with --noise 1-3); an attempt draws one.
    #[arg(long, value_name = "K", default_value_t = afford::experiment::world::DEFAULT_EPISODES, allow_negative_numbers = true, value_parser = at_least_one)]
    pub episodes: usize,
}

/// A SPARQL 1.1 server the learned and inferred graphs live in.
#[derive(Debug, Clone, Args)]
pub struct EndpointArgs {
    /// A SPARQL 1.1 server's query URL (`oxigraph serve`: http://127.0.0.1:7878/query): read
    /// (and, for experiment, learn into) its graphs instead of the files.
    #[arg(long, value_name = "URL")]
    pub endpoint: Option<String>,
    /// Its update URL (default: the query URL's /query made /update, else the query URL).
    #[arg(long, value_name = "URL", requires = "endpoint")]
    pub update_endpoint: Option<String>,
    /// Its Graph Store Protocol URL (default: /query made /store, else the query URL).
    #[arg(long, value_name = "URL", requires = "endpoint")]
    pub store_endpoint: Option<String>,
}

/// A server a reading command reads, and which of its runs.
#[derive(Debug, Clone, Args)]
pub struct ReadArgs {
    #[command(flatten)]
    pub server: EndpointArgs,
    /// With --endpoint: read this run's graphs only (its --run-id), not every run's.
    #[arg(long, value_name = "ID", requires = "endpoint")]
    pub run: Option<String>,
}

/// The protocol's figures: trials, seed and attempt cap.
#[derive(Debug, Clone, Args)]
pub struct ProtocolArgs {
    /// Number of trials (per curve; `figures` adds one curve at ten times as many, as Fig. 4c).
    #[arg(long, default_value_t = 1000, allow_negative_numbers = true, value_parser = at_least_one)]
    pub trials: usize,
    /// Master seed.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = whole)]
    pub seed: u64,
    /// Attempts after which a visit ends without success (a capped visit counts as the cap).
    #[arg(long, default_value_t = 64, allow_negative_numbers = true, value_parser = at_least_one)]
    pub cap: usize,
}

/// Options of the voting approach.
#[derive(Debug, Clone, Args)]
pub struct VotingArgs {
    /// Voting: the terms of Eq. 1 to multiply, joined by '+': G, Sh, Sz, ShSz (any non-empty set).
    #[arg(long, value_name = "TERMS", default_value = "G+Sh+Sz+ShSz")]
    pub terms: String,
    /// Voting: break ties at random among equal V, or take the first in grasp order.
    #[arg(long, value_name = "RULE", default_value = "random")]
    pub ties: String,
    /// Voting: never repeat a grasp already tried in the visit (the paper's voting may repeat one
    /// that failed).
    #[arg(long)]
    pub no_repeat: bool,
}

/// Options of the hybrid approach.
#[derive(Debug, Clone, Args)]
pub struct HybridArgs {
    /// Hybrid: recorded attempts on object types of the same shape or size from which V of
    /// Eq. 1 decides instead of the ontology's rules.
    #[arg(long, value_name = "N", default_value_t = afford::policy::hybrid::DEFAULT_SWITCH, allow_negative_numbers = true, value_parser = whole_usize)]
    pub switch: usize,
    /// Hybrid: ignore the failure diagnosis (rule 70_diagnosis).
    #[arg(long)]
    pub no_diagnosis: bool,
}

/// Approaches for `experiment`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ApproachArg {
    /// Approach II: the ontology (paper, Section III).
    Ontology,
    /// Approach I: the voting function (paper, Section II).
    Voting,
    /// Random without replacement.
    Random,
    /// Always a successful grasp (the floor).
    Oracle,
    /// Rules while evidence is thin, V of Eq. 1 once it is not, with failure diagnosis.
    Hybrid,
    /// Thompson sampling over Beta posteriors pooled across shape and size.
    Thompson,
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
