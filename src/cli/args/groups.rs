//! The groups of flags several commands share (flattened into each command's struct).

use super::{at_least_one, whole, whole_usize};
use clap::{Args, ValueEnum};
use std::path::PathBuf;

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
    #[arg(long, value_name = "K", default_value_t = afford::world::DEFAULT_EPISODES, allow_negative_numbers = true, value_parser = at_least_one)]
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
