//! The knowledge-base writer: learned object types and grasp attempts as OWL classes.
//!
//! Paper, Section III.A: the first time a (shape, size) is perceived, "a new sub-class to
//! objectType" with hasShape and hasSize; after each attempt, "a new sub-class for action" that the
//! object affords, that uses its region and force and leads to its outcome. Each is written as
//! OWL 2 DL axioms with deterministic IRIs and labels, as triples in the learned graph, and the
//! rules run in the same transaction: an attempt is all there or absent.
//!
//! The learned ontology grows with what is distinct: one action class per (object type, grasp,
//! outcome) met (`kb:CylinderSmall-top-mediumForce-success`), written the first time, and each
//! attempt counted as evidence (`g:attemptCount`, kept by the rules in the counts graph, see
//! [`counts`]). The paper's reading, a class per attempt (`kb:Attempt00007`), is
//! [`KnowledgeWriter::class_per_attempt`].

pub mod counts;

use crate::domain::{Grasp, Outcome};
use crate::ontology::vocab::{
    self, GRASPING, LEARNED, LEARNED_ONTOLOGY, OWL, RDF, RDFS, force_individual, local_name,
    outcome_individual, region_individual,
};
use crate::rules::{RuleSet, Saturation};
use crate::store::{Graph, KnowledgeStore, StoreError};
use oxigraph::model::{BlankNode, Literal, NamedNode, NamedOrBlankNode, Term, Triple};
use std::collections::{BTreeMap, BTreeSet};

fn iri(namespace: &str, local: &str) -> NamedNode {
    NamedNode::new_unchecked(format!("{namespace}{local}"))
}

fn capitalised(word: &str) -> String {
    let mut chars = word.chars();
    match chars.next() {
        Some(first) => first.to_uppercase().collect::<String>() + chars.as_str(),
        None => String::new(),
    }
}

/// Builds triples with deterministic blank nodes.
struct Triples {
    triples: Vec<Triple>,
}

impl Triples {
    fn add(&mut self, s: impl Into<NamedOrBlankNode>, p: NamedNode, o: impl Into<Term>) {
        self.triples.push(Triple::new(s, p, o));
    }

    /// `subject rdfs:subClassOf [ owl:onProperty property ; kind value ]`.
    fn restriction(
        &mut self,
        node: &str,
        property: NamedNode,
        kind: &str,
        value: impl Into<Term>,
    ) -> BlankNode {
        let restriction = BlankNode::new_unchecked(node);
        self.add(
            restriction.clone(),
            iri(RDF, "type"),
            iri(OWL, "Restriction"),
        );
        self.add(restriction.clone(), iri(OWL, "onProperty"), property);
        self.add(restriction.clone(), iri(OWL, kind), value);
        restriction
    }

    fn list(&mut self, prefix: &str, members: Vec<Term>) -> Term {
        let mut rest: Term = iri(RDF, "nil").into();
        for (index, member) in members.into_iter().enumerate().rev() {
            let cell = BlankNode::new_unchecked(format!("{prefix}-list{index}"));
            self.add(cell.clone(), iri(RDF, "first"), member);
            self.add(cell.clone(), iri(RDF, "rest"), rest);
            rest = cell.into();
        }
        rest
    }
}

/// What recording an attempt wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Recorded {
    /// The action class the attempt counts for.
    pub action: NamedNode,
    /// Whether the action class was written by this attempt (else its count was replaced).
    pub new_action: bool,
    /// The object type it was recorded against.
    pub object_type: NamedNode,
    /// What the rules inferred.
    pub saturation: Saturation,
}

/// Writes learned knowledge into a store.
#[derive(Clone)]
pub struct KnowledgeWriter {
    rules: RuleSet,
    attempts: usize,
    types: BTreeMap<(String, String), NamedNode>,
    /// The action classes written so far.
    actions: BTreeSet<NamedNode>,
    /// A class per attempt (the paper's reading) rather than per (type, grasp, outcome).
    per_attempt: bool,
    /// Counts replaced since the store was last compacted ([`KnowledgeWriter::compaction_due`]).
    replaced: usize,
}

/// Counts replaced between compactions of the store: oxigraph's in-memory store keeps every
/// removed quad in its lists, so a lookup of the counts walks each replaced one until the store
/// is rebuilt from its live quads.
pub const COMPACT_EVERY: usize = 4096;

impl KnowledgeWriter {
    /// A writer for a store whose learned graph is empty.
    pub fn new(rules: RuleSet) -> Self {
        KnowledgeWriter {
            rules,
            attempts: 0,
            types: BTreeMap::new(),
            actions: BTreeSet::new(),
            per_attempt: false,
            replaced: 0,
        }
    }

    /// Write a class per attempt (`kb:Attempt00007`, the paper's reading, each counted once)
    /// rather than one per (object type, grasp, outcome).
    pub fn class_per_attempt(mut self, per_attempt: bool) -> Self {
        self.per_attempt = per_attempt;
        self
    }

    /// Whether enough counts were replaced since the last call that returned true for the store
    /// to be compacted ([`KnowledgeStore::compacted`]); true resets the tally.
    pub fn compaction_due(&mut self) -> bool {
        if self.replaced >= COMPACT_EVERY {
            self.replaced = 0;
            return true;
        }
        false
    }

    /// A writer that continues a learned graph already in the store (a loaded knowledge base):
    /// the known object types and action classes are read back from it, and the attempts are
    /// the sum of the counts (an action without a valid count is an error, see [`counts::read`]).
    pub fn resume(rules: RuleSet, store: &KnowledgeStore) -> Result<Self, StoreError> {
        let mut writer = KnowledgeWriter::new(rules);
        let type_shape = iri(GRASPING, "typeShape");
        let type_size = iri(GRASPING, "typeSize");
        let mut shapes = BTreeMap::new();
        let mut sizes = BTreeMap::new();
        let learned = store.triples(&[Graph::Learned, Graph::Counts])?;
        let actions = counts::read(&learned, "the knowledge base")?;
        writer.attempts = actions.values().sum::<u64>() as usize;
        writer.actions = actions.into_keys().collect();
        for triple in store.triples(&[Graph::Inferred])? {
            let NamedOrBlankNode::NamedNode(subject) = &triple.subject else {
                continue;
            };
            if !subject.as_str().starts_with(LEARNED) {
                continue;
            }
            if triple.predicate == type_shape {
                shapes.insert(subject.clone(), triple.object.to_string());
            } else if triple.predicate == type_size {
                sizes.insert(subject.clone(), triple.object.to_string());
            }
        }
        for (node, shape) in shapes {
            if let Some(size) = sizes.get(&node) {
                let key = (strip(&shape), strip(size));
                writer.types.insert(key, node);
            }
        }
        Ok(writer)
    }

    /// Attempts recorded so far.
    pub fn attempts(&self) -> usize {
        self.attempts
    }

    /// The rules this writer runs.
    pub fn rules(&self) -> &RuleSet {
        &self.rules
    }

    /// The learned object type for a (shape, size), if it exists.
    pub fn object_type(&self, shape: &NamedNode, size: &NamedNode) -> Option<&NamedNode> {
        self.types
            .get(&(shape.as_str().to_owned(), size.as_str().to_owned()))
    }

    /// Forget everything learned: empty the learned and inferred graphs of the store.
    pub fn reset(&mut self, store: &KnowledgeStore) -> Result<(), StoreError> {
        store.clear(Graph::Learned)?;
        store.clear(Graph::Inferred)?;
        store.clear(Graph::Counts)?;
        self.forget();
        Ok(())
    }

    /// Forget what this writer knows of a store that is being replaced by one with an empty
    /// learned graph (clearing the old one would be work thrown away).
    pub fn forget(&mut self) {
        self.attempts = 0;
        self.types.clear();
        self.actions.clear();
        self.replaced = 0;
    }

    /// Perceive an object of this shape and size: the first time, add its object type.
    pub fn perceive(
        &mut self,
        store: &KnowledgeStore,
        shape: &NamedNode,
        size: &NamedNode,
    ) -> Result<NamedNode, StoreError> {
        if let Some(existing) = self.object_type(shape, size) {
            return Ok(existing.clone());
        }
        let (node, triples) = object_type_triples(shape, size);
        self.rules
            .insert_and_saturate(store, &triples, Graph::Learned)?;
        self.types.insert(
            (shape.as_str().to_owned(), size.as_str().to_owned()),
            node.clone(),
        );
        Ok(node)
    }

    /// Record one attempt in one transaction: the object type's axioms too the first time its
    /// (shape, size) is met, so that a new type and its first attempt are there together or not at
    /// all, and the rules run once over both.
    pub fn record(
        &mut self,
        store: &KnowledgeStore,
        shape: &NamedNode,
        size: &NamedNode,
        grasp: Grasp,
        outcome: Outcome,
    ) -> Result<Recorded, StoreError> {
        let (object_type, mut triples) = match self.object_type(shape, size) {
            Some(known) => (known.clone(), Vec::new()),
            None => object_type_triples(shape, size),
        };
        let number = self.attempts + 1;
        let (action, axioms) = if self.per_attempt {
            attempt_triples(number, &object_type, grasp, outcome)
        } else {
            action_triples(&object_type, grasp, outcome)
        };
        let new_action = !self.actions.contains(&action);
        if new_action {
            triples.extend(axioms);
        }
        let saturation = self.rules.insert_marked_and_saturate(
            store,
            &triples,
            &[counts::mark(&action)],
            Graph::Learned,
        )?;
        // Only once the transaction committed does the writer count the type and the attempt.
        self.types
            .entry((shape.as_str().to_owned(), size.as_str().to_owned()))
            .or_insert_with(|| object_type.clone());
        self.attempts = number;
        if new_action {
            self.actions.insert(action.clone());
        } else {
            self.replaced += 1;
        }
        Ok(Recorded {
            action,
            new_action,
            object_type,
            saturation,
        })
    }
}

fn strip(term: &str) -> String {
    term.trim_start_matches('<')
        .trim_end_matches('>')
        .to_owned()
}

/// The IRI and axioms of the learned object type for a (shape, size):
/// T ≡ ObjectType ⊓ (hasShape value s) ⊓ (hasSize value z), and the inverses
/// s ∈ isShapeOf some T, z ∈ isSizeOf some T.
pub fn object_type_triples(shape: &NamedNode, size: &NamedNode) -> (NamedNode, Vec<Triple>) {
    let shape_name = local_name(shape.as_str());
    let size_name = local_name(size.as_str());
    let name = format!("{}{}", capitalised(shape_name), capitalised(size_name));
    let node = iri(LEARNED, &name);
    let mut t = Triples {
        triples: Vec::new(),
    };
    t.add(node.clone(), iri(RDF, "type"), iri(OWL, "Class"));
    t.add(
        node.clone(),
        iri(RDFS, "subClassOf"),
        iri(GRASPING, "ObjectType"),
    );
    t.add(
        node.clone(),
        iri(RDFS, "label"),
        Literal::new_language_tagged_literal_unchecked(
            format!("{shape_name} {size_name} object"),
            "en",
        ),
    );
    t.add(
        node.clone(),
        iri(RDFS, "comment"),
        Literal::new_language_tagged_literal_unchecked(
            format!("Learned object type: every object type member of shape {shape_name} and size {size_name}."),
            "en",
        ),
    );
    let has_shape = t.restriction(
        &format!("{name}-shape"),
        iri(GRASPING, "hasShape"),
        "hasValue",
        shape.clone(),
    );
    let has_size = t.restriction(
        &format!("{name}-size"),
        iri(GRASPING, "hasSize"),
        "hasValue",
        size.clone(),
    );
    let members = t.list(
        &name,
        vec![
            iri(GRASPING, "ObjectType").into(),
            has_shape.into(),
            has_size.into(),
        ],
    );
    let definition = BlankNode::new_unchecked(format!("{name}-definition"));
    t.add(definition.clone(), iri(RDF, "type"), iri(OWL, "Class"));
    t.add(definition.clone(), iri(OWL, "intersectionOf"), members);
    t.add(node.clone(), iri(OWL, "equivalentClass"), definition);
    let shape_of = t.restriction(
        &format!("{name}-shapeOf"),
        iri(GRASPING, "isShapeOf"),
        "someValuesFrom",
        node.clone(),
    );
    t.add(shape.clone(), iri(RDF, "type"), shape_of);
    let size_of = t.restriction(
        &format!("{name}-sizeOf"),
        iri(GRASPING, "isSizeOf"),
        "someValuesFrom",
        node.clone(),
    );
    t.add(size.clone(), iri(RDF, "type"), size_of);
    (node, t.triples)
}

/// The IRI and axioms of attempt `number`, a class of its own (the paper's reading):
/// A ⊑ Grasp ⊓ (uses value r) ⊓ (uses value f) ⊓ (leadsTo value o) ⊓ (isAffordedBy some T), and
/// T ⊑ affords some A.
pub fn attempt_triples(
    number: usize,
    object_type: &NamedNode,
    grasp: Grasp,
    outcome: Outcome,
) -> (NamedNode, Vec<Triple>) {
    let type_name = local_name(object_type.as_str()).to_owned();
    let label = format!(
        "attempt {number}: {} grasp with {} force on {type_name} -> {}",
        grasp.region, grasp.force, outcome
    );
    class_triples(
        &format!("Attempt{number:05}"),
        &label,
        object_type,
        grasp,
        outcome,
    )
}

/// The IRI and axioms of the action class of a (type, grasp, outcome), e.g.
/// `kb:CylinderSmall-top-mediumForce-success`, with the same axioms as [`attempt_triples`]: every
/// attempt of that grasp on that type with that outcome counts for it.
pub fn action_triples(
    object_type: &NamedNode,
    grasp: Grasp,
    outcome: Outcome,
) -> (NamedNode, Vec<Triple>) {
    let type_name = local_name(object_type.as_str()).to_owned();
    let name = format!(
        "{type_name}-{}-{}-{}",
        grasp.region.individual_name(),
        grasp.force.individual_name(),
        outcome.individual_name()
    );
    let label = format!(
        "{} grasp with {} force on {type_name} -> {}",
        grasp.region, grasp.force, outcome
    );
    class_triples(&name, &label, object_type, grasp, outcome)
}

fn class_triples(
    name: &str,
    label: &str,
    object_type: &NamedNode,
    grasp: Grasp,
    outcome: Outcome,
) -> (NamedNode, Vec<Triple>) {
    let node = iri(LEARNED, name);
    let mut t = Triples {
        triples: Vec::new(),
    };
    t.add(node.clone(), iri(RDF, "type"), iri(OWL, "Class"));
    t.add(
        node.clone(),
        iri(RDFS, "subClassOf"),
        iri(GRASPING, "Grasp"),
    );
    t.add(
        node.clone(),
        iri(RDFS, "label"),
        Literal::new_language_tagged_literal_unchecked(label, "en"),
    );
    let pieces: [(&str, NamedNode, &str, Term); 4] = [
        (
            "region",
            iri(GRASPING, "uses"),
            "hasValue",
            region_individual(grasp.region).into(),
        ),
        (
            "force",
            iri(GRASPING, "uses"),
            "hasValue",
            force_individual(grasp.force).into(),
        ),
        (
            "outcome",
            iri(GRASPING, "leadsTo"),
            "hasValue",
            outcome_individual(outcome).into(),
        ),
        (
            "affordedBy",
            iri(GRASPING, "isAffordedBy"),
            "someValuesFrom",
            object_type.clone().into(),
        ),
    ];
    for (part, property, kind, value) in pieces {
        let restriction = t.restriction(&format!("{name}-{part}"), property, kind, value);
        t.add(node.clone(), iri(RDFS, "subClassOf"), restriction);
    }
    let affords = t.restriction(
        &format!("{name}-affords"),
        iri(GRASPING, "affords"),
        "someValuesFrom",
        node.clone(),
    );
    t.add(object_type.clone(), iri(RDFS, "subClassOf"), affords);
    (node, t.triples)
}

/// An empty knowledge base over the embedded ontology, with the embedded rules: for tests.
#[cfg(test)]
pub(crate) fn empty_for_tests() -> (KnowledgeStore, KnowledgeWriter) {
    let store = KnowledgeStore::new();
    store
        .load_documents(
            &crate::ontology::load::embedded_documents(),
            Graph::Ontology,
        )
        .unwrap();
    let queries = crate::store::queries::QuerySource::embedded();
    crate::rules::entail(&store, &queries, &[Graph::Ontology]).unwrap();
    (
        store,
        KnowledgeWriter::new(RuleSet::load(&queries).unwrap()),
    )
}

/// The header of a saved knowledge base: an ontology that imports the grasping ontology.
pub fn knowledge_base_header() -> Vec<Triple> {
    let node = NamedNode::new_unchecked(LEARNED_ONTOLOGY);
    vec![
        Triple::new(node.clone(), iri(RDF, "type"), iri(OWL, "Ontology")),
        Triple::new(
            node.clone(),
            iri(OWL, "imports"),
            NamedNode::new_unchecked(vocab::GRASPING_ONTOLOGY),
        ),
        Triple::new(
            node,
            iri(RDFS, "comment"),
            Literal::new_language_tagged_literal_unchecked(
                "Object types and grasp attempts learned by afford.",
                "en",
            ),
        ),
    ]
}

#[cfg(test)]
mod tests;
