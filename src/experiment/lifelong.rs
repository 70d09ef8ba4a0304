//! The lifelong protocol: one knowledge base that is never emptied. A lifetime visits the objects
//! as the paper's trials do, one trial's order after the other (order k is the paper's trial k:
//! the same permutation, the policy's stream seeded from (seed, k), the world's draws from
//! [`super::attempt_stream`] with trial k), but the knowledge of every order before it stays. So
//! the first order of a lifetime is exactly the paper's first trial, and what follows shows what
//! growing knowledge does.
//!
//! A lifetime stands at a [`Position`] (orders, visits and attempts done), written into a saved
//! knowledge base beside its evidence and read back on resume
//! (`queries/evidence/lifetime.rq`): since every order's streams are derived from (seed, order),
//! a lifetime resumed at order N continues exactly as the one run that did not stop.

use super::curve::{Curve, Point, mean_and_ci95};
use super::{AttemptTimings, Protocol, TrialRunner, World};
use crate::error::Error;
use crate::knowledge::KnowledgeWriter;
use crate::ontology::vocab::{LEARNED_ONTOLOGY, OWL, RDF, RDFS};
use crate::policy::Perceived;
use crate::rules::RuleSet;
use crate::store::queries::QuerySource;
use crate::store::{Graph, KnowledgeStore, StoreError};
use oxigraph::model::{Literal, NamedNode, NamedOrBlankNode, Term, Triple};
use std::collections::HashSet;

/// The lifetime's individual in a saved knowledge base.
pub const LIFETIME_IRI: &str = "https://w3id.org/afford/learned#lifetime";

/// The query that reads a saved lifetime's position.
pub const POSITION_QUERY: &str = "evidence/lifetime.rq";

const EVIDENCE: &str = "https://w3id.org/afford/evidence#";
const PROV: &str = "http://www.w3.org/ns/prov#";

/// Where a lifetime stands: what it has done so far.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Position {
    /// The master seed its streams derive from.
    pub seed: u64,
    /// Orders visited (the next order is number `orders`, from 0).
    pub orders: usize,
    /// Visits made.
    pub visits: usize,
    /// Attempts recorded.
    pub attempts: usize,
}

/// One visit of a lifetime.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct VisitRecord {
    /// The object (index into the perceived objects).
    pub object: usize,
    /// Attempts until success or the cap.
    pub attempts: usize,
    /// The visit ended at the cap.
    pub capped: bool,
}

/// What one lifetime (or the part of it this run made) recorded.
#[derive(Debug, Clone)]
pub struct Lifetime {
    /// The policy's name.
    pub policy: String,
    /// Where the lifetime stood when this run began.
    pub start: Position,
    /// Orders this run visited.
    pub orders: usize,
    /// The visits this run made, in order.
    pub visits: Vec<VisitRecord>,
    /// Where the attempts' time went.
    pub timings: AttemptTimings,
}

impl Lifetime {
    /// Where the lifetime stands at the end of this run.
    pub fn end(&self) -> Position {
        Position {
            seed: self.start.seed,
            orders: self.start.orders + self.orders,
            visits: self.start.visits + self.visits.len(),
            attempts: self.start.attempts + self.visits.iter().map(|v| v.attempts).sum::<usize>(),
        }
    }
}

/// Run `orders` more orders of a lifetime standing at `start`, with `runner`'s store holding
/// the lifetime's knowledge (nothing is reset). `progress` is called after each order.
pub fn run_lifetime(
    runner: &mut TrialRunner,
    protocol: &Protocol,
    perceived: &[Perceived],
    world: &dyn World,
    (start, orders, cap): (Position, usize, usize),
    progress: &(dyn Fn() + Sync),
) -> Result<Lifetime, Error> {
    let all = protocol.orders(start.orders + orders, start.seed);
    // A store linked to a server learns the whole lifetime into one pair of graphs there.
    runner.store.set_trial(0)?;
    let mut visits = Vec::with_capacity(orders * protocol.positions());
    for (k, order) in all.iter().enumerate().skip(start.orders) {
        let record = runner.visit_order(perceived, world, order, cap, (start.seed, k as u64))?;
        visits.extend(
            record
                .order
                .iter()
                .zip(&record.attempts)
                .zip(&record.capped)
                .map(|((&object, &attempts), &capped)| VisitRecord {
                    object,
                    attempts,
                    capped,
                }),
        );
        progress();
    }
    Ok(Lifetime {
        policy: runner.policy.name(),
        start,
        orders,
        visits,
        timings: std::mem::take(&mut runner.timings),
    })
}

/// The mean attempts per visit over a window of consecutive visits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// The window's first visit number (from 1, counted over the whole lifetime).
    pub first_visit: usize,
    /// Its last visit number.
    pub last_visit: usize,
    /// Mean attempts per visit.
    pub mean: f64,
    /// Lower end of the 95 % bootstrap percentile interval over the window's visits.
    pub ci95_low: f64,
    /// Upper end.
    pub ci95_high: f64,
    /// Visits in the window (over every robot of a fleet).
    pub visits: usize,
    /// Visits that ended at the cap.
    pub cap_hits: usize,
}

/// Windows of `width` consecutive visit numbers over one or more lifetimes run side by side (a
/// fleet's robots), the first visit numbered `start + 1`; a window pools every lifetime's visits
/// at its numbers. The interval is the bootstrap percentile one of the learning curve
/// ([`mean_and_ci95`]) over the pooled visits, which treats them as independent draws: a
/// description of the window's spread, not a test between lifetimes.
pub fn windows(lifetimes: &[&[VisitRecord]], start: usize, width: usize) -> Vec<Window> {
    let width = width.max(1);
    let longest = lifetimes.iter().map(|l| l.len()).max().unwrap_or(0);
    (0..longest.div_ceil(width))
        .map(|w| {
            let range = w * width..((w + 1) * width).min(longest);
            let pooled: Vec<&VisitRecord> = lifetimes
                .iter()
                .flat_map(|l| l.get(range.start..range.end.min(l.len())).unwrap_or(&[]))
                .collect();
            let values: Vec<f64> = pooled.iter().map(|v| v.attempts as f64).collect();
            let (mean, ci95_low, ci95_high) = mean_and_ci95(&values);
            Window {
                first_visit: start + range.start + 1,
                last_visit: start + range.end,
                mean,
                ci95_low,
                ci95_high,
                visits: values.len(),
                cap_hits: pooled.iter().filter(|v| v.capped).count(),
            }
        })
        .collect()
}

/// The header of the lifelong CSV.
pub const WINDOWS_HEADER: &str =
    "first_visit,last_visit,mean_attempts,ci95_low,ci95_high,visits,cap_hits,approach";

/// Each approach's windows as CSV ([`WINDOWS_HEADER`]).
pub fn windows_csv(series: &[(String, Vec<Window>)]) -> String {
    let mut out = format!("{WINDOWS_HEADER}\n");
    for (label, windows) in series {
        for w in windows {
            out += &format!(
                "{},{},{:.4},{:.4},{:.4},{},{},{label}\n",
                w.first_visit, w.last_visit, w.mean, w.ci95_low, w.ci95_high, w.visits, w.cap_hits
            );
        }
    }
    out
}

/// The windows as a curve a chart draws (point k is window k, from 1).
pub fn windows_curve(windows: &[Window], cap: usize) -> Curve {
    Curve {
        points: windows
            .iter()
            .enumerate()
            .map(|(k, w)| Point {
                position: k + 1,
                mean: w.mean,
                ci95_low: w.ci95_low,
                ci95_high: w.ci95_high,
                trials: w.visits,
                cap_hits: w.cap_hits,
            })
            .collect(),
        cap,
    }
}

/// The triples that say where a lifetime stands, saved with its knowledge: an individual with
/// annotation properties (so the knowledge base stays OWL 2 DL and the reasoner draws nothing
/// from them), read back by `queries/evidence/lifetime.rq`.
pub fn position_triples(position: &Position) -> Vec<Triple> {
    let node = NamedNode::new_unchecked(LIFETIME_IRI);
    let iri = |ns: &str, local: &str| NamedNode::new_unchecked(format!("{ns}{local}"));
    let number = |n: usize| Literal::from(n as i64);
    let mut triples = vec![
        Triple::new(node.clone(), iri(RDF, "type"), iri(OWL, "NamedIndividual")),
        Triple::new(node.clone(), iri(RDF, "type"), iri(PROV, "Activity")),
        Triple::new(
            node.clone(),
            iri(RDFS, "label"),
            Literal::new_language_tagged_literal_unchecked(
                "the lifelong run that recorded this knowledge, and where it stands",
                "en",
            ),
        ),
        Triple::new(
            node.clone(),
            iri(EVIDENCE, "seed"),
            Literal::from(position.seed as i64),
        ),
        Triple::new(
            node.clone(),
            iri(EVIDENCE, "ordersVisited"),
            number(position.orders),
        ),
        Triple::new(
            node.clone(),
            iri(EVIDENCE, "visits"),
            number(position.visits),
        ),
        Triple::new(node, iri(EVIDENCE, "attempts"), number(position.attempts)),
        Triple::new(iri(PROV, "Activity"), iri(RDF, "type"), iri(OWL, "Class")),
    ];
    for property in ["seed", "ordersVisited", "visits", "attempts"] {
        triples.push(Triple::new(
            iri(EVIDENCE, property),
            iri(RDF, "type"),
            iri(OWL, "AnnotationProperty"),
        ));
    }
    triples
}

/// The position a saved knowledge base's lifetime stands at (in `store`'s learned graph), or
/// `None` when it holds no lifetime (a knowledge base saved by the paper's protocol).
pub fn saved_position(
    store: &KnowledgeStore,
    queries: &QuerySource,
) -> Result<Option<Position>, Error> {
    let query = queries.query(POSITION_QUERY)?;
    let solutions = store.select(&query, &[])?;
    let Some(row) = solutions.rows.first() else {
        return Ok(None);
    };
    let number = |name: &str| -> Result<u64, Error> {
        match row.get(name) {
            Some(Term::Literal(l)) => l.value().parse().ok(),
            _ => None,
        }
        .ok_or_else(|| {
            StoreError::UnexpectedResult {
                source_name: query.source_name.clone(),
                message: format!("expected a whole number ?{name}"),
            }
            .into()
        })
    };
    if solutions.rows.len() > 1 {
        return Err(StoreError::UnexpectedResult {
            source_name: query.source_name.clone(),
            message: format!("expected one lifetime, found {}", solutions.rows.len()),
        }
        .into());
    }
    Ok(Some(Position {
        seed: number("seed")?,
        orders: number("orders")? as usize,
        visits: number("visits")? as usize,
        attempts: number("attempts")? as usize,
    }))
}

/// What a saved knowledge base's learned graph holds that a lifetime learned, without what
/// saving it added: the file's ontology header, the evidence and run (PROV-O entities and
/// activities, derived again at every save), the lifetime's position and their declarations.
pub fn learned_part(triples: Vec<Triple>) -> Vec<Triple> {
    let rdf_type = NamedNode::new_unchecked(format!("{RDF}type"));
    let provenance: HashSet<NamedOrBlankNode> = triples
        .iter()
        .filter(|t| {
            t.predicate == rdf_type
                && matches!(&t.object, Term::NamedNode(n)
                    if n.as_str() == format!("{PROV}Entity") || n.as_str() == format!("{PROV}Activity"))
        })
        .map(|t| t.subject.clone())
        .collect();
    triples
        .into_iter()
        .filter(|t| match &t.subject {
            NamedOrBlankNode::NamedNode(n) => {
                let iri = n.as_str();
                iri != LEARNED_ONTOLOGY
                    && !iri.starts_with(PROV)
                    && !iri.starts_with(EVIDENCE)
                    && !provenance.contains(&t.subject)
            }
            NamedOrBlankNode::BlankNode(_) => !provenance.contains(&t.subject),
        })
        .collect()
}

/// Continue a lifetime in `store` (the ontology and what it entails, nothing learned): the
/// saved knowledge's learned part put in its learned graph, the rules run over it to their
/// fixpoint, and the writer resumed from it.
pub fn resume(
    store: &KnowledgeStore,
    rules: RuleSet,
    saved: Vec<Triple>,
) -> Result<KnowledgeWriter, Error> {
    let (counts, learned): (Vec<Triple>, Vec<Triple>) = learned_part(saved)
        .into_iter()
        .partition(crate::knowledge::counts::is_count);
    let mut rules = rules;
    store.insert_triples(&learned, Graph::Learned)?;
    store.insert_triples(&counts, Graph::Counts)?;
    rules.saturate_graphs(store, &[Graph::Learned])?;
    Ok(KnowledgeWriter::resume(rules, store)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn visit(attempts: usize) -> VisitRecord {
        VisitRecord {
            object: 0,
            attempts,
            capped: attempts >= 4,
        }
    }

    #[test]
    fn windows_number_visits_over_the_lifetime_and_pool_robots() {
        let one: Vec<VisitRecord> = [1, 3, 1, 1, 4].into_iter().map(visit).collect();
        let windows = windows(&[&one], 9, 2);
        let spans: Vec<(usize, usize, usize)> = windows
            .iter()
            .map(|w| (w.first_visit, w.last_visit, w.visits))
            .collect();
        // Resumed after 9 visits: numbers 10-14, the last window short.
        assert_eq!(spans, vec![(10, 11, 2), (12, 13, 2), (14, 14, 1)]);
        assert_eq!(windows[0].mean, 2.0);
        assert_eq!((windows[2].mean, windows[2].cap_hits), (4.0, 1));
        let other: Vec<VisitRecord> = [1, 1].into_iter().map(visit).collect();
        let pooled = super::windows(&[&one, &other], 0, 2);
        assert_eq!((pooled[0].visits, pooled[0].mean), (4, 1.5));
        assert_eq!(pooled[1].visits, 2);
    }

    #[test]
    fn what_saving_adds_is_left_out_of_the_learned_part() {
        let n = |iri: &str| NamedNode::new_unchecked(iri);
        let rdf_type = n(&format!("{RDF}type"));
        let attempt = Triple::new(
            n(&format!("{LEARNED_ONTOLOGY}#Attempt00001")),
            rdf_type.clone(),
            n(&format!("{OWL}Class")),
        );
        let mut saved = vec![
            attempt.clone(),
            Triple::new(
                n(LEARNED_ONTOLOGY),
                rdf_type.clone(),
                n(&format!("{OWL}Ontology")),
            ),
            Triple::new(
                n(&format!("{LEARNED_ONTOLOGY}#run")),
                rdf_type.clone(),
                n(&format!("{PROV}Activity")),
            ),
            Triple::new(
                n(&format!("{LEARNED_ONTOLOGY}#run")),
                n(&format!("{EVIDENCE}seed")),
                Literal::from(1),
            ),
        ];
        saved.extend(position_triples(&Position {
            seed: 1,
            orders: 2,
            visits: 18,
            attempts: 20,
        }));
        assert_eq!(learned_part(saved), vec![attempt]);
    }
}
