//! `afford verify`: each claim of a knowledge base (an object type affords a grasp that led to
//! success) re-tested in physics, on every catalogue object of the type, and reported in the
//! manner of ROBOT's `report`: a row per claim and object with a level, TSV or JSON.
//!
//! At noise level 0 the simulator is deterministic: one episode per object is the whole
//! distribution, and its interval is exact (the rate is 0 or 1). At a noise level L ≥ 1 each
//! object gets K noisy episodes (seeded as the experiment's bank, [`bank_episode_seed`]) and the
//! success rate's 95 % Wilson score interval decides the verdict: refuted when even its upper
//! bound is below one half (the grasp fails more often than not), weak when the interval
//! straddles one half, confirmed when its lower bound is at least one half.

use oxigraph::model::{NamedNode, Term};
use rayon::prelude::*;

use crate::catalogue::Catalogue;
use crate::domain::{Grasp, Outcome};
use crate::error::Error;
use crate::experiment::world::{bank_episode_seed, noise_level};
use crate::ontology::vocab::{force_individual, local_name, region_individual};
use crate::simulation::{self, EpisodeConfig};
use crate::store::KnowledgeStore;
use crate::store::queries::QuerySource;

/// The query that lists a knowledge base's claims.
pub const CLAIMS_QUERY: &str = "evidence/claims.rq";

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
    /// The interval straddles one half.
    Weak,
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
            Verdict::Untested => "untested",
            Verdict::Refuted => "refuted",
        }
    }

    /// The ROBOT-style level of a row with this verdict.
    pub fn level(self) -> Level {
        match self {
            Verdict::Confirmed => Level::Info,
            Verdict::Weak | Verdict::Untested => Level::Warn,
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
    /// Seed of the noisy episodes.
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
    /// The success rate's interval (exact at noise 0, 95 % Wilson otherwise).
    pub interval: (f64, f64),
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
pub fn verify(
    claims: Vec<Claim>,
    catalogue: &Catalogue,
    base: &EpisodeConfig,
    options: VerifyOptions,
) -> Result<Report, Error> {
    let noise = noise_level(options.noise)?;
    if options.episodes == 0 {
        return Err(Error::BadValue {
            setting: crate::error::Setting::Episodes,
            value: options.episodes.to_string(),
            expected: "at least 1 episode per claim and object".to_owned(),
        });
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
                .map(|episode| (pair, episode.outcome))
                .map_err(|e| {
                    Error::from(crate::catalogue::CatalogueError {
                        iri: catalogue.objects[object].iri.as_str().to_owned(),
                        message: e.to_string(),
                    })
                })
        })
        .collect::<Result<Vec<(usize, Outcome)>, Error>>()?;
    let mut successes = vec![0usize; pairs.len()];
    for (pair, outcome) in outcomes {
        successes[pair] += usize::from(outcome.is_success());
    }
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
                verdict: Verdict::Untested,
            },
            Some(object) => {
                let won = successes[pair];
                let interval = if options.noise == 0 {
                    let rate = won as f64;
                    (rate, rate)
                } else {
                    wilson_interval(won, episodes)
                };
                Row {
                    claim,
                    object: Some(catalogue.objects[object].id.clone()),
                    episodes,
                    successes: won,
                    interval,
                    verdict: verdict_of(interval),
                }
            }
        })
        .collect();
    Ok(Report {
        claims,
        rows,
        options,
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
            "level\tclaim\tobject_type\tgrasp\tobject\tepisodes\tsuccesses\tinterval_low\tinterval_high\tverdict\tkb_attempts\tkb_successes\n",
        );
        for row in self.sorted_rows() {
            let claim = &self.claims[row.claim];
            out += &format!(
                "{}\t{}\t{}\t{}\t{}\t{}\t{}\t{:.3}\t{:.3}\t{}\t{}\t{}\n",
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
                claim.successes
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
                })
            })
            .collect();
        let value = serde_json::json!({
            "noise": self.options.noise,
            "episodes": if self.options.noise == 0 { 1 } else { self.options.episodes },
            "seed": self.options.seed,
            "claims": self.claims.len(),
            "counts": { "ERROR": errors, "WARN": warnings, "INFO": infos },
            "rows": rows,
        });
        let mut text = serde_json::to_string_pretty(&value).unwrap_or_default();
        text.push('\n');
        text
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
}
