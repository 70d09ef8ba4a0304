//! What a knowledge base's PROV-O records of the runs that learned it, and the seed of a re-test
//! chosen so that it meets draws the claims were not learned from.

use super::{DEFAULT_SEED, PROVENANCE_QUERY};
use crate::error::Error;
use crate::store::KnowledgeStore;
use crate::store::queries::QuerySource;
use oxigraph::model::Term;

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
