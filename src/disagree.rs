//! `afford disagree`: where what the knowledge base lets the ontology policy infer and the
//! evidence it holds disagree, each disagreement with the axioms a user changes in Protégé.
//!
//! Three kinds, read by two queries of `queries/disagree/`:
//! - **type**: the type affords a grasp that succeeded (the cascade's first rung would pick it
//!   for the type) and the same grasp also failed on the type; the axioms are
//!   `T SubClassOf affords some A` and `A SubClassOf leadsTo value success` of each success A.
//! - **shape and size** / **shape** / **size**: a grasp that succeeded on types of the same shape
//!   (actionShape) or the same size (actionSize), what the policy generalises from, failed on
//!   this type; the axioms are the failing type's definition (which puts it among the types
//!   generalised from) and the successes generalised from. Each is reported once, at the rung
//!   the ontology's cascade (`policy::ontology::cascade`, no grasp excluded, as the literal
//!   ontology reads it) reaches for the type: none when the type has a known success (the
//!   policy never falls back past one), else the first non-empty of actionSize ∩ actionShape,
//!   actionShape and actionSize, and only when the grasp is among that rung's candidates.
//!
//! Each is graded as `verify` grades a claim, by the 95 % Wilson interval of the grasp's
//! successes in its attempts on the type: ERROR when the grasp fails there more often than not
//! (the upper bound below one half), WARN when the interval straddles one half, INFO when the
//! failures are a minority the interval sets aside.

use std::collections::BTreeMap;

use oxigraph::model::{NamedNode, NamedOrBlankNode, Term};
use oxigraph::sparql::QuerySolution;

use crate::domain::Grasp;
use crate::error::Error;
use crate::ontology::load::Document;
use crate::ontology::vocab::{GRASPING, OWL, RDFS, local_name};
use crate::policy::evidence::grasp_of;
use crate::policy::ontology::{EvidenceQuery, Rung, cascade};
use crate::store::queries::QuerySource;
use crate::store::{KnowledgeStore, StoreError};
use crate::verify::{Level, verdict_of, wilson_interval};

mod render;

/// The query of claims a type's own evidence contradicts.
pub const TYPE_CLAIMS_QUERY: &str = "disagree/type_claims_contradicted.rq";

/// The query of generalisations (same shape, same size) a type's evidence contradicts.
pub const GENERALISATIONS_QUERY: &str = "disagree/generalisations_contradicted.rq";

/// What kind of inferred claim the evidence contradicts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Kind {
    /// A known successful grasp of the type that also failed on it.
    Type,
    /// A grasp that succeeded on types of the same shape and on types of the same size (the
    /// cascade's actionSize ∩ actionShape) and failed on this type.
    ShapeAndSize,
    /// A grasp that succeeded on types of the same shape and failed on this size.
    Shape,
    /// A grasp that succeeded on types of the same size and failed on this shape.
    Size,
}

impl Kind {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Type => "type",
            Kind::ShapeAndSize => "shape and size",
            Kind::Shape => "shape",
            Kind::Size => "size",
        }
    }

    /// What the claim is and what contradicts it.
    pub fn description(self) -> &'static str {
        match self {
            Kind::Type => "known successful grasp of the type, which also failed on it",
            Kind::ShapeAndSize => {
                "actionSize ∩ actionShape: succeeded on types of the same shape and of the same \
                 size, failed on this type"
            }
            Kind::Shape => {
                "actionShape: succeeded on a type of the same shape, failed on this size"
            }
            Kind::Size => "actionSize: succeeded on a type of the same size, failed on this shape",
        }
    }
}

/// Attempts of one grasp on one object type, and the successes among them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Counts {
    /// Attempts recorded.
    pub attempts: u64,
    /// Of them, successes.
    pub successes: u64,
}

impl Counts {
    /// The success rate's 95 % Wilson score interval.
    pub fn interval(self) -> (f64, f64) {
        wilson_interval(self.successes as usize, self.attempts as usize)
    }
}

/// An axiom of the knowledge base as Protégé shows it (Manchester syntax), and where it is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Axiom {
    /// The axiom in Manchester syntax, by local names.
    pub text: String,
    /// The class it is about (the axiom's left-hand side).
    pub subject: NamedNode,
    /// The file that holds it (as given) and the line: `FILE:LINE`.
    pub location: String,
}

/// A type the generalised grasp succeeded on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Source {
    /// The type.
    pub object_type: NamedNode,
    /// The grasp's attempts and successes on it.
    pub counts: Counts,
}

/// One inferred claim the evidence contradicts.
#[derive(Debug, Clone, PartialEq)]
pub struct Disagreement {
    /// Its kind.
    pub kind: Kind,
    /// The object type the claim is made for.
    pub object_type: NamedNode,
    /// The grasp claimed.
    pub grasp: Grasp,
    /// The grasp's attempts and successes on the type.
    pub counts: Counts,
    /// For a generalisation, the types it succeeded on (none for a type's own claim).
    pub sources: Vec<Source>,
    /// The axioms to change: the one to look at first, then the others involved.
    pub axioms: Vec<Axiom>,
}

impl Disagreement {
    /// "BoxSmall affords above/small".
    pub fn claim(&self) -> String {
        format!(
            "{} affords {}",
            local_name(self.object_type.as_str()),
            self.grasp
        )
    }

    /// The success rate's 95 % Wilson interval on the type.
    pub fn interval(&self) -> (f64, f64) {
        self.counts.interval()
    }

    /// Its level: how firmly the type's evidence contradicts the claim.
    pub fn level(&self) -> Level {
        verdict_of(self.interval()).level()
    }
}

/// Every disagreement of a knowledge base, worst first.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Report {
    /// The disagreements: worst level first, then by kind, type and grasp order.
    pub disagreements: Vec<Disagreement>,
}

impl Report {
    /// The worst level of any row (`None` for an empty report).
    pub fn worst(&self) -> Option<Level> {
        self.disagreements.iter().map(Disagreement::level).max()
    }

    /// Rows at each level: (ERROR, WARN, INFO).
    pub fn counts(&self) -> (usize, usize, usize) {
        let count = |level| {
            self.disagreements
                .iter()
                .filter(|d| d.level() == level)
                .count()
        };
        (count(Level::Error), count(Level::Warn), count(Level::Info))
    }
}

/// The disagreements of the knowledge in `store` (learned graph and the rules' inferences); each
/// axiom is looked up in `documents` (the files loaded) to say which one holds it.
pub fn disagreements(
    store: &KnowledgeStore,
    queries: &QuerySource,
    documents: &[&Document],
) -> Result<Report, Error> {
    let locator = Locator { documents };
    let mut found = type_claims(store, queries, &locator)?;
    found.extend(generalisations(store, queries, &locator)?);
    found.sort_by(|a, b| {
        (
            std::cmp::Reverse(a.level()),
            a.kind,
            a.object_type.as_str(),
            a.grasp,
        )
            .cmp(&(
                std::cmp::Reverse(b.level()),
                b.kind,
                b.object_type.as_str(),
                b.grasp,
            ))
    });
    Ok(Report {
        disagreements: found,
    })
}

/// A row of one of the queries while it is decoded, for errors that name the query.
struct Row<'a> {
    solution: &'a QuerySolution,
    source_name: &'a str,
}

impl Row<'_> {
    fn bad(&self, what: &str) -> Error {
        StoreError::UnexpectedResult {
            source_name: self.source_name.to_owned(),
            message: format!("expected {what} in every row"),
        }
        .into()
    }

    fn node(&self, name: &str) -> Result<NamedNode, Error> {
        match self.solution.get(name) {
            Some(Term::NamedNode(node)) => Ok(node.clone()),
            _ => Err(self.bad(&format!("an IRI for ?{name}"))),
        }
    }

    fn count(&self, name: &str) -> Result<u64, Error> {
        match self.solution.get(name) {
            Some(Term::Literal(literal)) => literal.value().parse::<u64>().ok(),
            _ => None,
        }
        .ok_or_else(|| self.bad(&format!("a count for ?{name}")))
    }

    fn counts(&self, attempts: &str, successes: &str) -> Result<Counts, Error> {
        Ok(Counts {
            attempts: self.count(attempts)?,
            successes: self.count(successes)?,
        })
    }

    fn grasp(&self) -> Result<Grasp, Error> {
        grasp_of(self.solution).ok_or_else(|| self.bad("one of the 16 grasps in ?region, ?force"))
    }

    fn text(&self, name: &str) -> Result<String, Error> {
        match self.solution.get(name) {
            Some(Term::Literal(literal)) => Ok(literal.value().to_owned()),
            _ => Err(self.bad(&format!("a string for ?{name}"))),
        }
    }
}

fn rows(
    store: &KnowledgeStore,
    queries: &QuerySource,
    path: &str,
    mut each: impl FnMut(Row) -> Result<(), Error>,
) -> Result<(), Error> {
    let query = queries.query(path)?;
    let solutions = store.select(&query, &[])?;
    for solution in &solutions.rows {
        each(Row {
            solution,
            source_name: &query.source_name,
        })?;
    }
    Ok(())
}

/// Kind "type": rows of `queries/disagree/type_claims_contradicted.rq`, one per success.
fn type_claims(
    store: &KnowledgeStore,
    queries: &QuerySource,
    locator: &Locator,
) -> Result<Vec<Disagreement>, Error> {
    let mut found: BTreeMap<(String, Grasp), Disagreement> = BTreeMap::new();
    rows(store, queries, TYPE_CLAIMS_QUERY, |row| {
        let (object_type, grasp) = (row.node("type")?, row.grasp()?);
        let held = row.node("held")?;
        let counts = row.counts("attempts", "successes")?;
        let entry = found
            .entry((object_type.as_str().to_owned(), grasp))
            .or_insert_with(|| Disagreement {
                kind: Kind::Type,
                object_type: object_type.clone(),
                grasp,
                counts,
                sources: Vec::new(),
                axioms: Vec::new(),
            });
        entry
            .axioms
            .extend(locator.success_axioms(&object_type, &held)?);
        Ok(())
    })?;
    Ok(found.into_values().collect())
}

/// Kinds "shape" and "size": rows of `queries/disagree/generalisations_contradicted.rq`, one
/// per failing type, grasp and success generalised from.
fn generalisations(
    store: &KnowledgeStore,
    queries: &QuerySource,
    locator: &Locator,
) -> Result<Vec<Disagreement>, Error> {
    let evidence_query = EvidenceQuery::new(queries)?;
    // The rung the cascade reaches for each failing type, and its candidates (None: a known
    // success of the type, so the policy never generalises to it).
    let mut reached: BTreeMap<String, Option<(Rung, Vec<Grasp>)>> = BTreeMap::new();
    let mut found: BTreeMap<(Kind, String, Grasp), Disagreement> = BTreeMap::new();
    rows(store, queries, GENERALISATIONS_QUERY, |row| {
        let via = match row.text("via")?.as_str() {
            "same shape" => Kind::Shape,
            "same size" => Kind::Size,
            _ => return Err(row.bad("\"same shape\" or \"same size\" for ?via")),
        };
        let (object_type, grasp) = (row.node("type")?, row.grasp()?);
        let (shape, size) = (row.node("shape")?, row.node("size")?);
        let rung = match reached.get(object_type.as_str()) {
            Some(rung) => rung.clone(),
            None => {
                let evidence = evidence_query.read(store, &shape, &size)?;
                let rung =
                    cascade(&evidence, |_| true, true).filter(|(rung, _)| *rung != Rung::Known);
                reached.insert(object_type.as_str().to_owned(), rung.clone());
                rung
            }
        };
        let kind = match rung {
            Some((rung, candidates)) if candidates.contains(&grasp) => match (rung, via) {
                (Rung::SizeAndShape, _) => Kind::ShapeAndSize,
                (Rung::Shape, Kind::Shape) => Kind::Shape,
                (Rung::Size, Kind::Size) => Kind::Size,
                // A source of the other set: the cascade does not read it at this rung.
                _ => return Ok(()),
            },
            _ => return Ok(()),
        };
        let source = Source {
            object_type: row.node("succeededOn")?,
            counts: row.counts("sourceAttempts", "sourceSuccesses")?,
        };
        let held = row.node("held")?;
        let counts = row.counts("attempts", "successes")?;
        let key = (kind, object_type.as_str().to_owned(), grasp);
        if !found.contains_key(&key) {
            let definition = locator.definition(&object_type, &shape, &size)?;
            found.insert(
                key.clone(),
                Disagreement {
                    kind,
                    object_type: object_type.clone(),
                    grasp,
                    counts,
                    sources: Vec::new(),
                    axioms: vec![definition],
                },
            );
        }
        let entry = found.get_mut(&key).expect("inserted above");
        if !entry.sources.contains(&source) {
            entry.sources.push(source.clone());
        }
        entry
            .axioms
            .extend(locator.success_axioms(&source.object_type, &held)?);
        Ok(())
    })?;
    Ok(found.into_values().collect())
}

/// Finds the file and line that hold an axiom among the documents loaded.
struct Locator<'a> {
    documents: &'a [&'a Document],
}

impl Locator<'_> {
    /// `T SubClassOf affords some A` and `A SubClassOf leadsTo value success`, as a loaded file
    /// states them.
    fn success_axioms(
        &self,
        object_type: &NamedNode,
        held: &NamedNode,
    ) -> Result<[Axiom; 2], Error> {
        let g = |local: &str| NamedNode::new_unchecked(format!("{GRASPING}{local}"));
        let some = NamedNode::new_unchecked(format!("{OWL}someValuesFrom"));
        let value = NamedNode::new_unchecked(format!("{OWL}hasValue"));
        Ok([
            self.restriction(object_type, &g("affords"), &some, &held.clone().into())?,
            self.restriction(held, &g("leadsTo"), &value, &g("success").into())?,
        ])
    }

    /// `T EquivalentTo ObjectType and (hasShape value s) and (hasSize value z)`, as the
    /// knowledge writer defines a learned type: the file and line of T's `owl:equivalentClass`.
    fn definition(
        &self,
        object_type: &NamedNode,
        shape: &NamedNode,
        size: &NamedNode,
    ) -> Result<Axiom, Error> {
        let equivalent = NamedNode::new_unchecked(format!("{OWL}equivalentClass"));
        let subject: NamedOrBlankNode = object_type.clone().into();
        let text = format!(
            "{} EquivalentTo ObjectType and (hasShape value {}) and (hasSize value {})",
            local_name(object_type.as_str()),
            local_name(shape.as_str()),
            local_name(size.as_str())
        );
        let document = self
            .documents
            .iter()
            .find(|d| {
                d.triples
                    .iter()
                    .any(|t| t.subject == subject && t.predicate == equivalent)
            })
            .ok_or_else(|| not_found(&text))?;
        Ok(Axiom {
            location: location(document, object_type, &equivalent, None),
            text,
            subject: object_type.clone(),
        })
    }

    /// `subject SubClassOf property <kind> filler`, read from the first document holding
    /// `subject rdfs:subClassOf [ owl:onProperty property ; kind filler ]`; its text is written
    /// from the triples found there.
    fn restriction(
        &self,
        subject: &NamedNode,
        property: &NamedNode,
        kind: &NamedNode,
        filler: &Term,
    ) -> Result<Axiom, Error> {
        let sub_class_of = NamedNode::new_unchecked(format!("{RDFS}subClassOf"));
        let on_property = NamedNode::new_unchecked(format!("{OWL}onProperty"));
        let subject_node: NamedOrBlankNode = subject.clone().into();
        let property_term: Term = property.clone().into();
        let word = if kind.as_str().ends_with("someValuesFrom") {
            "some"
        } else {
            "value"
        };
        let filler_name = match filler {
            Term::NamedNode(node) => local_name(node.as_str()).to_owned(),
            other => other.to_string(),
        };
        let expected = format!(
            "{} SubClassOf {} {word} {filler_name}",
            local_name(subject.as_str()),
            local_name(property.as_str())
        );
        for document in self.documents {
            let triples = &document.triples;
            let found = triples.iter().find_map(|t| {
                let restriction = (t.subject == subject_node && t.predicate == sub_class_of)
                    .then_some(&t.object)?;
                let on = triples.iter().find(|r| {
                    Term::from(r.subject.clone()) == *restriction
                        && r.predicate == on_property
                        && r.object == property_term
                })?;
                let fill = triples.iter().find(|r| {
                    Term::from(r.subject.clone()) == *restriction
                        && r.predicate == *kind
                        && r.object == *filler
                })?;
                Some((on, fill))
            });
            if let Some((on, fill)) = found {
                let name = |term: &Term| match term {
                    Term::NamedNode(node) => local_name(node.as_str()).to_owned(),
                    other => other.to_string(),
                };
                return Ok(Axiom {
                    text: format!(
                        "{} SubClassOf {} {word} {}",
                        local_name(subject.as_str()),
                        name(&on.object),
                        name(&fill.object)
                    ),
                    subject: subject.clone(),
                    location: location(document, subject, &fill.predicate, Some(&fill.object)),
                });
            }
        }
        Err(not_found(&expected))
    }
}

/// An axiom the queries rest on that no loaded file holds: the report cannot name what to edit.
fn not_found(axiom: &str) -> Error {
    crate::store::StoreError::UnexpectedResult {
        source_name: "disagree".to_owned(),
        message: format!(
            "the axiom {axiom} is in no file loaded: expected the file it was read from"
        ),
    }
    .into()
}

/// "FILE:LINE" of an axiom of `subject` in `document`, found in its text: the statements
/// (a line that starts a subject, and its indented continuations; one line each in N-Triples)
/// whose subject is `subject`; in them the line naming `predicate`, or, for a restriction (a
/// blank node `_:label` they point to, as a saved knowledge base writes them), the line of the
/// restriction's own statement that names `predicate` and `filler`.
fn location(
    document: &Document,
    subject: &NamedNode,
    predicate: &NamedNode,
    filler: Option<&Term>,
) -> String {
    let text = String::from_utf8_lossy(&document.text);
    let lines: Vec<&str> = text.lines().collect();
    let names = |line: &str, node: &NamedNode| {
        crate::ontology::check::names(line, node.as_str(), local_name(node.as_str()))
    };
    // Statements: (first line index, one past the last).
    let mut statements: Vec<(usize, usize)> = Vec::new();
    for (index, line) in lines.iter().enumerate() {
        let starts = !line.is_empty() && !line.starts_with(char::is_whitespace);
        match statements.last_mut() {
            Some(last) if !starts => last.1 = index + 1,
            _ => statements.push((index, index + 1)),
        }
    }
    let first_token = |at: usize| lines[at].split_whitespace().next().unwrap_or("");
    let own: Vec<(usize, usize)> = statements
        .iter()
        .copied()
        .filter(|&(first, _)| names(first_token(first), subject))
        .collect();
    let found = match filler {
        None => own
            .iter()
            .find_map(|&(first, end)| (first..end).find(|&i| names(lines[i], predicate))),
        Some(filler) => {
            let filler_named = |line: &str| match filler {
                Term::NamedNode(node) => names(line, node),
                other => line.contains(&other.to_string()),
            };
            let labels: Vec<&str> = own
                .iter()
                .flat_map(|&(first, end)| lines[first..end].iter())
                .flat_map(|line| line.split_whitespace())
                .filter(|word| word.starts_with("_:"))
                .map(|word| word.trim_end_matches([';', ',', '.']))
                .collect();
            statements
                .iter()
                .filter(|&&(first, _)| labels.contains(&first_token(first)))
                .chain(own.iter())
                .find_map(|&(first, end)| {
                    (first..end).find(|&i| names(lines[i], predicate) && filler_named(lines[i]))
                })
        }
    };
    match found.or_else(|| own.first().map(|&(first, _)| first)) {
        Some(line) => format!("{}:{}", document.source_name, line + 1),
        None => document.source_name.clone(),
    }
}

#[cfg(test)]
mod tests;
