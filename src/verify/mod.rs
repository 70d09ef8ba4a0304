//! `afford verify`: each claim of a knowledge base (an object type affords a grasp that led to
//! success) re-tested in physics, on every catalogue object of the type, and reported in the
//! manner of ROBOT's `report`: a row per claim and object with a level, TSV or JSON.
//!
//! At noise level 0 the simulator is deterministic: one episode per object is the whole
//! distribution, and its rate is exact (0 or 1); a grasp whose force is within
//! [`MARGINAL_SHARE`] of the lift bound (Coulomb's m (g + a) / (2 µ)) is marked marginal, since
//! the slightest change of the object could flip it. At a noise level L ≥ 1 each object gets K
//! noisy episodes, seeded as the experiment's bank is ([`bank_episode_seed`]) but from a seed the
//! knowledge base's run did not learn with ([`choose_seed`]), so the re-test meets fresh draws.
//! Each row is an exact one-sided binomial test of the success rate against one half, at the
//! family-wise level [`FAMILY_ALPHA`] with Bonferroni's correction over the report's tested rows:
//! refuted when the rate is below one half at that level, confirmed when above, weak otherwise,
//! and undecided when not even K failures (or K successes) in K could reach that level.

use oxigraph::model::{NamedNode, Term};
use rayon::prelude::*;

use crate::catalogue::Catalogue;
use crate::domain::{Grasp, Outcome};
use crate::error::Error;
use crate::ontology::vocab::{force_individual, local_name, region_individual};
use crate::simulation::{self, EpisodeConfig};
use crate::store::KnowledgeStore;
use crate::store::queries::QuerySource;
use crate::world::{bank_episode_seed, noise_level};

mod provenance;
mod report;
mod statistics;

pub use provenance::{Provenance, choose_seed, provenance};
pub use statistics::{
    binomial_cdf, clopper_pearson, lift_bound, noisy_verdict, nominal_verdict, one_sided_p_values,
    verdict_of, wilson_interval,
};

/// The query that lists a knowledge base's claims.
pub const CLAIMS_QUERY: &str = "evidence/claims.rq";

/// The query that lists the seeds of the runs a knowledge base records (PROV-O).
pub const PROVENANCE_QUERY: &str = "evidence/provenance.rq";

/// The probability that a report at a noise level above 0 refutes or confirms any claim wrongly
/// (family-wise, Bonferroni over its tested rows).
pub const FAMILY_ALPHA: f64 = 0.05;

/// Noisy episodes per claim and object by default: 0 successes in 12 refute a claim in a report
/// of up to 204 tested rows (0.5¹² = 2.4 × 10⁻⁴ ≤ 0.05 / 204), 100 rows needing K ≥ 11.
pub const DEFAULT_EPISODES: usize = 12;

/// The seed of a re-test when none is given: not the experiment's default (1). When a knowledge
/// base records it, the next seed it does not record is taken.
pub const DEFAULT_SEED: u64 = 1_000_003;

/// At noise 0, a grasp whose force per pad is within this share of the lift bound is marginal.
/// The simulator's least lifting force is within [0.96, 1.025] of Coulomb's bound on every
/// catalogue object (tests/physics.rs), so outside ±10 % the outcome follows the force.
pub const MARGINAL_SHARE: f64 = 0.1;

/// Standard gravity (m/s²), as the simulator's world has it.
const GRAVITY: f64 = 9.81;

/// z of a two-sided 95 % interval.
const Z95: f64 = 1.959_963_984_540_054;

/// One claim: a learned object type affords a grasp that succeeded.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// The object type's class.
    pub object_type: NamedNode,
    /// Its shape and size values.
    pub shape: NamedNode,
    /// The size value.
    pub size: NamedNode,
    /// The grasp.
    pub grasp: Grasp,
    /// Attempts of the grasp on the type recorded in the knowledge base.
    pub attempts: u64,
    /// Of them, successes.
    pub successes: u64,
}

impl Claim {
    /// "CylinderSmall affords middle/small".
    pub fn name(&self) -> String {
        format!(
            "{} affords {}",
            local_name(self.object_type.as_str()),
            self.grasp
        )
    }
}

/// What physics says of a claim on one object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Verdict {
    /// The interval lies at or above one half.
    Confirmed,
    /// The test could have decided at this K, and did not: the rate may be either side of one
    /// half.
    Weak,
    /// No count of K episodes could decide at the report's level: K is too small.
    Undecided,
    /// Nominal: the grasp's force is within [`MARGINAL_SHARE`] of the lift bound.
    Marginal,
    /// No catalogue object is of the type: nothing to re-test.
    Untested,
    /// The interval lies below one half.
    Refuted,
}

impl Verdict {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Confirmed => "confirmed",
            Verdict::Weak => "weak",
            Verdict::Undecided => "undecided",
            Verdict::Marginal => "marginal",
            Verdict::Untested => "untested",
            Verdict::Refuted => "refuted",
        }
    }

    /// The ROBOT-style level of a row with this verdict.
    pub fn level(self) -> Level {
        match self {
            Verdict::Confirmed => Level::Info,
            Verdict::Weak | Verdict::Undecided | Verdict::Marginal | Verdict::Untested => {
                Level::Warn
            }
            Verdict::Refuted => Level::Error,
        }
    }
}

/// A row's level, as ROBOT's report grades its violations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Level {
    /// Nothing to act on.
    Info,
    /// Worth a look.
    Warn,
    /// The claim is wrong for this object.
    Error,
}

impl Level {
    /// Upper-case name, as ROBOT prints it.
    pub fn name(self) -> &'static str {
        match self {
            Level::Info => "INFO",
            Level::Warn => "WARN",
            Level::Error => "ERROR",
        }
    }
}

/// How claims are re-tested.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerifyOptions {
    /// Noise level 0-3 (0: the nominal, deterministic world).
    pub noise: u8,
    /// Episodes per claim and object at a noise level above 0.
    pub episodes: usize,
    /// Seed of the noisy episodes (see [`choose_seed`]).
    pub seed: u64,
}

/// One row of the report: a claim re-tested on one object (or on none).
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Index into [`Report::claims`].
    pub claim: usize,
    /// The object's identifier; `None` when no catalogue object is of the type.
    pub object: Option<String>,
    /// Episodes run.
    pub episodes: usize,
    /// Of them, successes.
    pub successes: usize,
    /// The success rate's interval: exact at noise 0; otherwise Clopper-Pearson's, each bound
    /// one-sided at the report's corrected level (so a bound beyond one half is a decision).
    pub interval: (f64, f64),
    /// The smaller one-sided exact p-value against a rate of one half (noise above 0).
    pub p_value: Option<f64>,
    /// The grasp's force per pad over the object's lift bound (noise 0).
    pub force_share: Option<f64>,
    /// What physics says.
    pub verdict: Verdict,
}

/// The report of one verification.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// The claims, in the query's order.
    pub claims: Vec<Claim>,
    /// A row per claim and object of its type.
    pub rows: Vec<Row>,
    /// How they were re-tested.
    pub options: VerifyOptions,
    /// What the knowledge base records of its runs.
    pub provenance: Provenance,
    /// Rows tested at a noise level above 0 (the Bonferroni family), and the level each is
    /// tested at: [`FAMILY_ALPHA`] over their number.
    pub tests: usize,
}

impl Report {
    /// The level each row's one-sided test is decided at ([`FAMILY_ALPHA`] / tested rows).
    pub fn threshold(&self) -> f64 {
        FAMILY_ALPHA / self.tests.max(1) as f64
    }
}

/// The claims of the knowledge base in `store` (learned graph and the rules' inferences).
pub fn claims(store: &KnowledgeStore, queries: &QuerySource) -> Result<Vec<Claim>, Error> {
    let query = queries.query(CLAIMS_QUERY)?;
    let solutions = store.select(&query, &[])?;
    let grasps: Vec<(NamedNode, NamedNode, Grasp)> = Grasp::ALL
        .into_iter()
        .map(|g| (region_individual(g.region), force_individual(g.force), g))
        .collect();
    let bad = |what: &str| -> Error {
        crate::store::StoreError::UnexpectedResult {
            source_name: query.source_name.clone(),
            message: format!("expected {what} in every row"),
        }
        .into()
    };
    let mut out = Vec::new();
    for row in &solutions.rows {
        let node = |name: &str| match row.get(name) {
            Some(Term::NamedNode(node)) => Ok(node.clone()),
            _ => Err(bad(&format!("an IRI for ?{name}"))),
        };
        let count = |name: &str| match row.get(name) {
            Some(Term::Literal(literal)) => literal
                .value()
                .parse::<u64>()
                .map_err(|_| bad(&format!("a count for ?{name}"))),
            _ => Err(bad(&format!("a count for ?{name}"))),
        };
        let (region, force) = (node("region")?, node("force")?);
        let Some(grasp) = grasps
            .iter()
            .find(|(r, f, _)| *r == region && *f == force)
            .map(|(_, _, g)| *g)
        else {
            return Err(crate::store::StoreError::UnexpectedResult {
                source_name: query.source_name.clone(),
                message: format!(
                    "<{}> with <{}> is none of the 16 grasps",
                    region.as_str(),
                    force.as_str()
                ),
            }
            .into());
        };
        out.push(Claim {
            object_type: node("type")?,
            shape: node("typeShape")?,
            size: node("typeSize")?,
            grasp,
            attempts: count("attempts")?,
            successes: count("successes")?,
        });
    }
    Ok(out)
}

/// Re-test every claim on every object of `catalogue` of its type's shape and size, with the
/// hand and solver of `base`, in parallel on rayon's current pool (results do not depend on it).
/// `provenance` is what the knowledge base records of its runs, for the report; the seed of
/// `options` is taken as given ([`choose_seed`] chooses it).
pub fn verify(
    claims: Vec<Claim>,
    catalogue: &Catalogue,
    base: &EpisodeConfig,
    options: VerifyOptions,
    provenance: Provenance,
) -> Result<Report, Error> {
    let noise = noise_level(options.noise)?;
    if options.episodes == 0 {
        return Err(crate::setting::BadValue {
            setting: crate::setting::Setting::Episodes,
            value: options.episodes.to_string(),
            expected: "at least 1 episode per claim and object".to_owned(),
        }
        .into());
    }
    let episodes = if options.noise == 0 {
        1
    } else {
        options.episodes
    };
    let models = catalogue
        .objects
        .iter()
        .map(|o| o.model())
        .collect::<Result<Vec<_>, _>>()?;
    // (claim, object) pairs, and one job per episode of each.
    let mut pairs: Vec<(usize, Option<usize>)> = Vec::new();
    for (index, claim) in claims.iter().enumerate() {
        let of_type: Vec<usize> = (0..catalogue.objects.len())
            .filter(|&o| {
                let object = &catalogue.objects[o];
                object.shape.as_ref() == Some(&claim.shape)
                    && object.size.as_ref() == Some(&claim.size)
            })
            .collect();
        if of_type.is_empty() {
            pairs.push((index, None));
        }
        pairs.extend(of_type.into_iter().map(|o| (index, Some(o))));
    }
    let jobs: Vec<(usize, usize, Grasp, usize)> = pairs
        .iter()
        .enumerate()
        .filter_map(|(pair, (claim, object))| object.map(|o| (pair, o, claims[*claim].grasp)))
        .flat_map(|(pair, object, grasp)| (0..episodes).map(move |k| (pair, object, grasp, k)))
        .collect();
    let outcomes = jobs
        .par_iter()
        .map(|&(pair, object, grasp, k)| {
            let config = EpisodeConfig {
                noise,
                noise_seed: (options.noise > 0)
                    .then(|| bank_episode_seed(options.seed, object, grasp, k)),
                record_frames: false,
                ..base.clone()
            };
            simulation::simulate(&models[object], grasp, &config)
                .map(|episode| (pair, episode.outcome, episode.force_newtons))
                .map_err(|e| {
                    Error::from(crate::catalogue::CatalogueError {
                        iri: catalogue.objects[object].iri.as_str().to_owned(),
                        message: e.to_string(),
                    })
                })
        })
        .collect::<Result<Vec<(usize, Outcome, f64)>, Error>>()?;
    let mut successes = vec![0usize; pairs.len()];
    let mut forces = vec![0.0f64; pairs.len()];
    for (pair, outcome, force) in outcomes {
        successes[pair] += usize::from(outcome.is_success());
        forces[pair] = force;
    }
    // The Bonferroni family: every row with episodes drawn from the noisy world.
    let tests = if options.noise == 0 {
        0
    } else {
        pairs.iter().filter(|(_, object)| object.is_some()).count()
    };
    let level = FAMILY_ALPHA / tests.max(1) as f64;
    let rows = pairs
        .iter()
        .enumerate()
        .map(|(pair, &(claim, object))| match object {
            None => Row {
                claim,
                object: None,
                episodes: 0,
                successes: 0,
                interval: (0.0, 1.0),
                p_value: None,
                force_share: None,
                verdict: Verdict::Untested,
            },
            Some(object) => {
                let won = successes[pair];
                let row = Row {
                    claim,
                    object: Some(catalogue.objects[object].id.clone()),
                    episodes,
                    successes: won,
                    interval: (0.0, 1.0),
                    p_value: None,
                    force_share: None,
                    verdict: Verdict::Untested,
                };
                if options.noise == 0 {
                    let share = forces[pair] / lift_bound(&models[object], base);
                    let rate = won as f64;
                    Row {
                        interval: (rate, rate),
                        force_share: Some(share),
                        verdict: nominal_verdict(won > 0, share),
                        ..row
                    }
                } else {
                    let (below, above) = one_sided_p_values(won, episodes);
                    Row {
                        interval: clopper_pearson(won, episodes, level),
                        p_value: Some(below.min(above)),
                        verdict: noisy_verdict(won, episodes, level),
                        ..row
                    }
                }
            }
        })
        .collect();
    Ok(Report {
        claims,
        rows,
        options,
        provenance,
        tests,
    })
}

#[cfg(test)]
mod tests;
