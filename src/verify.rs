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
use crate::simulation::{self, EpisodeConfig, ObjectModel};
use crate::store::KnowledgeStore;
use crate::store::queries::QuerySource;
use crate::world::{bank_episode_seed, noise_level};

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

/// What the knowledge base says of the runs that learned it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Provenance {
    /// No run recorded (a knowledge base saved without evidence): whether the re-test's seed
    /// drew the training episodes cannot be told.
    Unrecorded,
    /// The seeds of the recorded runs, ascending.
    Seeds(Vec<u64>),
}

impl Provenance {
    /// Whether a run of the knowledge base learned with `seed`.
    pub fn records(&self, seed: u64) -> bool {
        matches!(self, Provenance::Seeds(seeds) if seeds.contains(&seed))
    }

    /// "seeds 6" or "no provenance".
    pub fn describe(&self) -> String {
        match self {
            Provenance::Unrecorded => {
                "no provenance recorded: whether the seed drew its training episodes is unknown"
                    .to_owned()
            }
            Provenance::Seeds(seeds) => format!(
                "learned with seed {}",
                seeds
                    .iter()
                    .map(u64::to_string)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }
    }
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

/// The 95 % Wilson score interval of `successes` in `n` trials ((0, 1) for none).
pub fn wilson_interval(successes: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let n = n as f64;
    let p = successes as f64 / n;
    let z2 = Z95 * Z95;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = Z95 / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// The verdict of an interval of the success rate.
pub fn verdict_of(interval: (f64, f64)) -> Verdict {
    if interval.1 < 0.5 {
        Verdict::Refuted
    } else if interval.0 < 0.5 {
        Verdict::Weak
    } else {
        Verdict::Confirmed
    }
}

/// P(X ≤ s) for X ~ Binomial(n, p), summed in logarithms so large n does not underflow.
pub fn binomial_cdf(s: usize, n: usize, p: f64) -> f64 {
    if s >= n || p <= 0.0 {
        return 1.0;
    }
    if p >= 1.0 {
        return 0.0;
    }
    let (ln_p, ln_q) = (p.ln(), (1.0 - p).ln());
    let mut ln_pmf = n as f64 * ln_q;
    let mut total = ln_pmf.exp();
    for k in 0..s {
        ln_pmf += ((n - k) as f64 / (k + 1) as f64).ln() + ln_p - ln_q;
        total += ln_pmf.exp();
    }
    total.min(1.0)
}

/// One-sided exact p-values of `successes` in `n` against a rate of one half: (that the rate is
/// below, that it is above).
pub fn one_sided_p_values(successes: usize, n: usize) -> (f64, f64) {
    let below = binomial_cdf(successes, n, 0.5);
    let above = if successes == 0 {
        1.0
    } else {
        1.0 - binomial_cdf(successes - 1, n, 0.5)
    };
    (below, above)
}

/// Clopper-Pearson bounds of the rate, each one-sided at `level`: the rates at which
/// `successes` in `n` is as extreme as `level` (by bisection; 0 and 1 at the edges).
pub fn clopper_pearson(successes: usize, n: usize, level: f64) -> (f64, f64) {
    let solve = |too_high: &dyn Fn(f64) -> bool| {
        let (mut low, mut high) = (0.0f64, 1.0f64);
        for _ in 0..60 {
            let middle = (low + high) / 2.0;
            if too_high(middle) {
                high = middle;
            } else {
                low = middle;
            }
        }
        (low + high) / 2.0
    };
    let lower = if successes == 0 {
        0.0
    } else {
        // The smallest rate at which P(X ≥ s) exceeds the level.
        solve(&|p| 1.0 - binomial_cdf(successes - 1, n, p) > level)
    };
    let upper = if successes >= n {
        1.0
    } else {
        // The largest rate at which P(X ≤ s) exceeds the level.
        solve(&|p| binomial_cdf(successes, n, p) < level)
    };
    (lower, upper)
}

/// The verdict of `successes` in `n` noisy episodes, each one-sided test at `level`.
pub fn noisy_verdict(successes: usize, n: usize, level: f64) -> Verdict {
    let (below, above) = one_sided_p_values(successes, n);
    // The most extreme count, 0 or n in n, has p-value 0.5ⁿ: above the level, nothing decides.
    if 0.5f64.powi(n.min(i32::MAX as usize) as i32) > level {
        Verdict::Undecided
    } else if below <= level {
        Verdict::Refuted
    } else if above <= level {
        Verdict::Confirmed
    } else {
        Verdict::Weak
    }
}

/// Coulomb's least force per pad that lifts `object` with the lift's acceleration: two pads each
/// pressing F carry at most 2 µ F, against m (g + a).
pub fn lift_bound(object: &ObjectModel, config: &EpisodeConfig) -> f64 {
    object.mass_kg * (GRAVITY + config.lift_acceleration_m_s2) / (2.0 * object.friction)
}

/// The verdict of one nominal episode: its outcome, unless the force is within
/// [`MARGINAL_SHARE`] of the lift bound.
pub fn nominal_verdict(success: bool, force_share: f64) -> Verdict {
    if (force_share - 1.0).abs() <= MARGINAL_SHARE {
        Verdict::Marginal
    } else if success {
        Verdict::Confirmed
    } else {
        Verdict::Refuted
    }
}

/// What the knowledge base in `store` records of its runs' seeds
/// (`queries/evidence/provenance.rq`).
pub fn provenance(store: &KnowledgeStore, queries: &QuerySource) -> Result<Provenance, Error> {
    let query = queries.query(PROVENANCE_QUERY)?;
    let solutions = store.select(&query, &[])?;
    let mut seeds = Vec::new();
    for row in &solutions.rows {
        let seed = match row.get("seed") {
            Some(Term::Literal(literal)) => literal.value().parse::<u64>().ok(),
            _ => None,
        }
        .ok_or_else(|| -> Error {
            crate::store::StoreError::UnexpectedResult {
                source_name: query.source_name.clone(),
                message: "expected a whole number for ?seed in every row".to_owned(),
            }
            .into()
        })?;
        seeds.push(seed);
    }
    if seeds.is_empty() {
        return Ok(Provenance::Unrecorded);
    }
    seeds.sort_unstable();
    seeds.dedup();
    Ok(Provenance::Seeds(seeds))
}

/// The seed of a re-test at noise level `noise`: `given` unless the knowledge base learned with
/// it (a re-test on the training draws leans towards confirming them: refused), or by default
/// [`DEFAULT_SEED`] or the next seed the knowledge base does not record. At noise 0 no episode
/// draws from the seed, so any is accepted.
pub fn choose_seed(given: Option<u64>, provenance: &Provenance, noise: u8) -> Result<u64, Error> {
    match given {
        Some(seed) if noise > 0 && provenance.records(seed) => Err(crate::setting::BadValue {
            setting: crate::setting::Setting::Seed,
            value: seed.to_string(),
            expected: format!(
                "a seed the knowledge base did not learn with ({}): its episodes are the ones \
                 the claims were learned from",
                provenance.describe()
            ),
        }
        .into()),
        Some(seed) => Ok(seed),
        None => Ok((DEFAULT_SEED..)
            .find(|seed| !provenance.records(*seed))
            .unwrap_or(DEFAULT_SEED)),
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

impl Report {
    /// The worst level of any row (`None` for an empty report).
    pub fn worst(&self) -> Option<Level> {
        self.rows.iter().map(|r| r.verdict.level()).max()
    }

    /// Rows at each level: (ERROR, WARN, INFO).
    pub fn counts(&self) -> (usize, usize, usize) {
        let count = |level| {
            self.rows
                .iter()
                .filter(|r| r.verdict.level() == level)
                .count()
        };
        (count(Level::Error), count(Level::Warn), count(Level::Info))
    }

    /// The report as TSV, a header and a row per claim and object, worst first.
    pub fn to_tsv(&self) -> String {
        let mut out = String::from(
            "level\tclaim\tobject_type\tgrasp\tobject\tepisodes\tsuccesses\tinterval_low\tinterval_high\tverdict\tkb_attempts\tkb_successes\tp_value\tforce_share\n",
        );
        for row in self.sorted_rows() {
            let claim = &self.claims[row.claim];
            out += &format!(
                "{}\t{}\t{}\t{}\t{}\t{}\t{}\t{:.3}\t{:.3}\t{}\t{}\t{}\t{}\t{}\n",
                row.verdict.level().name(),
                claim.name(),
                claim.object_type.as_str(),
                claim.grasp,
                row.object.as_deref().unwrap_or(""),
                row.episodes,
                row.successes,
                row.interval.0,
                row.interval.1,
                row.verdict.name(),
                claim.attempts,
                claim.successes,
                row.p_value.map(|p| format!("{p:.3e}")).unwrap_or_default(),
                row.force_share
                    .map(|share| format!("{share:.3}"))
                    .unwrap_or_default()
            );
        }
        out
    }

    /// The report as JSON: the options, the counts per level and the rows, worst first.
    pub fn to_json(&self) -> String {
        let (errors, warnings, infos) = self.counts();
        let rows: Vec<serde_json::Value> = self
            .sorted_rows()
            .into_iter()
            .map(|row| {
                let claim = &self.claims[row.claim];
                serde_json::json!({
                    "level": row.verdict.level().name(),
                    "claim": claim.name(),
                    "object_type": claim.object_type.as_str(),
                    "region": claim.grasp.region.name(),
                    "force": claim.grasp.force.name(),
                    "object": row.object,
                    "episodes": row.episodes,
                    "successes": row.successes,
                    "interval": [round3(row.interval.0), round3(row.interval.1)],
                    "verdict": row.verdict.name(),
                    "kb_attempts": claim.attempts,
                    "kb_successes": claim.successes,
                    "p_value": row.p_value,
                    "force_share": row.force_share.map(round3),
                })
            })
            .collect();
        let value = serde_json::json!({
            "noise": self.options.noise,
            "episodes": if self.options.noise == 0 { 1 } else { self.options.episodes },
            "seed": self.options.seed,
            "provenance": match &self.provenance {
                Provenance::Unrecorded => serde_json::Value::Null,
                Provenance::Seeds(seeds) => serde_json::json!({ "seeds": seeds }),
            },
            "test": self.test_statement(),
            "claims": self.claims.len(),
            "counts": { "ERROR": errors, "WARN": warnings, "INFO": infos },
            "rows": rows,
        });
        let mut text = serde_json::to_string_pretty(&value).unwrap_or_default();
        text.push('\n');
        text
    }

    /// How the verdicts were decided, in a sentence the report states.
    pub fn test_statement(&self) -> String {
        if self.options.noise == 0 {
            format!(
                "nominal world: one deterministic episode per object decides; a force within \
                 {:.0} % of the lift bound m (g + a) / (2 µ) is marginal",
                MARGINAL_SHARE * 100.0
            )
        } else {
            format!(
                "exact one-sided binomial tests against a rate of 1/2, family-wise {FAMILY_ALPHA} \
                 with Bonferroni's correction over {} rows: each at {:.2e}; intervals \
                 Clopper-Pearson at that level",
                self.tests,
                self.threshold()
            )
        }
    }

    fn sorted_rows(&self) -> Vec<&Row> {
        let mut rows: Vec<&Row> = self.rows.iter().collect();
        // Stable: worst level first, then the query's order.
        rows.sort_by_key(|r| std::cmp::Reverse(r.verdict.level()));
        rows
    }
}

fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_intervals_by_hand() {
        // 8 of 8: centre (1 + 1.92/8) / 1.48, half-width 1.96/1.48 × √(3.84/256) = 0.162.
        let (low, high) = wilson_interval(8, 8);
        assert!((low - 0.6756).abs() < 1e-3 && high == 1.0, "{low} {high}");
        let (low, high) = wilson_interval(0, 8);
        assert!(low == 0.0 && (high - 0.3244).abs() < 1e-3, "{low} {high}");
        let (low, high) = wilson_interval(4, 8);
        assert!((low - 0.2152).abs() < 1e-3 && (high - 0.7848).abs() < 1e-3);
        assert_eq!(wilson_interval(0, 0), (0.0, 1.0));
    }

    #[test]
    fn verdicts_split_at_one_half() {
        assert_eq!(verdict_of(wilson_interval(0, 8)), Verdict::Refuted);
        assert_eq!(verdict_of(wilson_interval(1, 8)), Verdict::Refuted);
        assert_eq!(verdict_of(wilson_interval(4, 8)), Verdict::Weak);
        assert_eq!(verdict_of(wilson_interval(8, 8)), Verdict::Confirmed);
        assert_eq!(verdict_of((1.0, 1.0)), Verdict::Confirmed);
        assert_eq!(verdict_of((0.0, 0.0)), Verdict::Refuted);
        assert_eq!(Verdict::Refuted.level(), Level::Error);
        assert!(Level::Error > Level::Warn && Level::Warn > Level::Info);
    }

    #[test]
    fn exact_tails_by_hand() {
        assert!((binomial_cdf(0, 8, 0.5) - 1.0 / 256.0).abs() < 1e-15);
        assert!((binomial_cdf(1, 4, 0.5) - 5.0 / 16.0).abs() < 1e-15);
        assert_eq!(binomial_cdf(4, 4, 0.3), 1.0);
        let (below, above) = one_sided_p_values(2, 4);
        assert!((below - 11.0 / 16.0).abs() < 1e-12 && (above - 11.0 / 16.0).abs() < 1e-12);
        // Clopper-Pearson: 0 of n has upper bound 1 - level^(1/n).
        let (low, high) = clopper_pearson(0, 11, 0.0005);
        assert_eq!(low, 0.0);
        assert!(
            (high - (1.0 - 0.0005f64.powf(1.0 / 11.0))).abs() < 1e-9,
            "{high}"
        );
        let (low, high) = clopper_pearson(11, 11, 0.0005);
        assert!(high == 1.0 && (low - 0.0005f64.powf(1.0 / 11.0)).abs() < 1e-9);
    }

    #[test]
    fn a_grasp_that_never_succeeds_is_refuted_among_100_rows_from_11_episodes() {
        // Bonferroni over 100 rows: each at 0.05 / 100 = 5e-4; 0.5^11 = 4.9e-4 decides,
        // 0.5^10 = 9.8e-4 cannot.
        let level = FAMILY_ALPHA / 100.0;
        assert_eq!(noisy_verdict(0, 11, level), Verdict::Refuted);
        assert_eq!(noisy_verdict(11, 11, level), Verdict::Confirmed);
        assert_eq!(noisy_verdict(0, 10, level), Verdict::Undecided);
        assert_eq!(noisy_verdict(5, 10, level), Verdict::Undecided);
        assert_eq!(noisy_verdict(5, 11, level), Verdict::Weak);
        // The interval agrees with the test: its upper bound is below one half exactly when
        // the count refutes.
        assert!(clopper_pearson(0, 11, level).1 < 0.5);
        assert!(clopper_pearson(1, 11, level).1 >= 0.5);
        assert_eq!(noisy_verdict(1, 11, level), Verdict::Weak);
        // The default K decides a report of 204 rows, not of 205.
        let k = DEFAULT_EPISODES;
        assert_eq!(noisy_verdict(0, k, FAMILY_ALPHA / 204.0), Verdict::Refuted);
        assert_eq!(
            noisy_verdict(0, k, FAMILY_ALPHA / 205.0),
            Verdict::Undecided
        );
        // Three episodes never decide, even alone.
        assert_eq!(noisy_verdict(0, 3, FAMILY_ALPHA), Verdict::Undecided);
        assert_eq!(Verdict::Undecided.level(), Level::Warn);
    }

    #[test]
    fn a_nominal_force_near_the_lift_bound_is_marginal() {
        assert_eq!(nominal_verdict(true, 1.5), Verdict::Confirmed);
        assert_eq!(nominal_verdict(false, 0.5), Verdict::Refuted);
        assert_eq!(nominal_verdict(true, 1.09), Verdict::Marginal);
        assert_eq!(nominal_verdict(false, 0.91), Verdict::Marginal);
        assert_eq!(Verdict::Marginal.level(), Level::Warn);
    }

    #[test]
    fn the_seed_is_never_one_the_knowledge_base_learned_with() {
        let learned = Provenance::Seeds(vec![6, DEFAULT_SEED]);
        assert!(choose_seed(Some(6), &learned, 1).is_err());
        // At noise 0 nothing draws from the seed.
        assert_eq!(choose_seed(Some(6), &learned, 0).unwrap(), 6);
        assert_eq!(choose_seed(Some(7), &learned, 2).unwrap(), 7);
        assert_eq!(choose_seed(None, &learned, 1).unwrap(), DEFAULT_SEED + 1);
        assert_eq!(
            choose_seed(None, &Provenance::Unrecorded, 1).unwrap(),
            DEFAULT_SEED
        );
        assert_ne!(DEFAULT_SEED, 1, "the experiment's default seed");
    }
}
