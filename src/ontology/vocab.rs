//! The IRIs the engine relies on: the grasping ontology's namespace, the catalogue's, the learned
//! knowledge base's, and the store's named graphs.

use crate::domain::{Force, Outcome, Region};
use oxigraph::model::NamedNode;

/// Namespace of the grasping ontology (ontology/grasping.ttl).
pub const GRASPING: &str = "https://w3id.org/afford/grasping#";
/// IRI of the grasping ontology itself.
pub const GRASPING_ONTOLOGY: &str = "https://w3id.org/afford/grasping";
/// Namespace of the lab's object catalogue (ontology/objects.ttl).
pub const OBJECTS: &str = "https://w3id.org/afford/objects#";
/// Namespace of the shipped hands (ontology/hands.ttl).
pub const HANDS: &str = "https://w3id.org/afford/hands#";
/// Namespace of learned object types and actions.
pub const LEARNED: &str = "https://w3id.org/afford/learned#";
/// IRI of a saved knowledge base.
pub const LEARNED_ONTOLOGY: &str = "https://w3id.org/afford/learned";

/// Named graph holding the ontology and catalogue as loaded.
pub const ONTOLOGY_GRAPH: &str = "https://w3id.org/afford/graph/ontology";
/// Named graph holding what the knowledge-base writer inserted.
pub const LEARNED_GRAPH: &str = "https://w3id.org/afford/graph/learned";
/// Named graph holding what the rules materialised.
pub const INFERRED_GRAPH: &str = "https://w3id.org/afford/graph/inferred";
/// Named graph holding what the ontology entails, computed once at load (queries/entailment/):
/// the closures the per-attempt rules look up instead of walking.
pub const ENTAILED_GRAPH: &str = "https://w3id.org/afford/graph/entailed";
/// Named graph holding the attempt counts (`g:attemptCount`), kept by queries/rules/80: evidence,
/// replaced at each attempt, and not an OWL entailment (the DL check leaves it out).
pub const COUNTS_GRAPH: &str = "https://w3id.org/afford/graph/counts";

/// OWL namespace.
pub const OWL: &str = "http://www.w3.org/2002/07/owl#";
/// RDF namespace.
pub const RDF: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#";
/// RDFS namespace.
pub const RDFS: &str = "http://www.w3.org/2000/01/rdf-schema#";
/// XSD namespace.
pub const XSD: &str = "http://www.w3.org/2001/XMLSchema#";

/// The prefixes afford writes and shows.
pub const PREFIXES: [(&str, &str); 7] = [
    ("g", GRASPING),
    ("obj", OBJECTS),
    ("kb", LEARNED),
    ("owl", OWL),
    ("rdf", RDF),
    ("rdfs", RDFS),
    ("xsd", XSD),
];

/// An IRI with afford's prefixes applied.
pub fn compact_iri(iri: &str) -> String {
    for (prefix, namespace) in PREFIXES {
        if let Some(local) = iri.strip_prefix(namespace)
            && !local.is_empty()
            && !local.contains(['/', '#'])
        {
            return format!("{prefix}:{local}");
        }
    }
    format!("<{iri}>")
}

/// A term of the grasping ontology by local name.
pub fn grasping(local: &str) -> NamedNode {
    NamedNode::new_unchecked(format!("{GRASPING}{local}"))
}

/// A term of the learned namespace by local name.
pub fn learned(local: &str) -> NamedNode {
    NamedNode::new_unchecked(format!("{LEARNED}{local}"))
}

/// A named graph by IRI.
pub fn graph(iri: &str) -> NamedNode {
    NamedNode::new_unchecked(iri)
}

/// The individual standing for a region.
pub fn region_individual(region: Region) -> NamedNode {
    grasping(region.individual_name())
}

/// The individual standing for a force.
pub fn force_individual(force: Force) -> NamedNode {
    grasping(force.individual_name())
}

/// The individual standing for an outcome.
pub fn outcome_individual(outcome: Outcome) -> NamedNode {
    grasping(outcome.individual_name())
}

/// The local name of an IRI: what follows its last '#' or '/'.
pub fn local_name(iri: &str) -> &str {
    iri.rsplit(['#', '/']).next().unwrap_or(iri)
}

/// Classes the engine cannot run without, by local name in the grasping namespace.
pub const REQUIRED_CLASSES: [&str; 33] = [
    "Shape",
    "Cylinder",
    "Box",
    "Complex",
    "Size",
    "SmallSize",
    "MediumSize",
    "LargeSize",
    "ObjectType",
    "Coke",
    "SaltBox",
    "Homer",
    "GraspRegion",
    "LowRegion",
    "MiddleRegion",
    "HighRegion",
    "FromTop",
    "GraspForce",
    "NoForce",
    "LowForce",
    "MiddleForce",
    "HighForce",
    "Action",
    "Grasp",
    "SuccessfulAction",
    "Outcome",
    "Success",
    "PositionError",
    "GraspError",
    "LiftError",
    "SimulationError",
    "Part",
    "FailedAction",
];

/// Object properties the engine cannot run without.
pub const REQUIRED_OBJECT_PROPERTIES: [&str; 12] = [
    "hasShape",
    "isShapeOf",
    "hasSize",
    "isSizeOf",
    "affords",
    "isAffordedBy",
    "uses",
    "usedBy",
    "leadsTo",
    "isOutcomeOf",
    "hasPart",
    "partShape",
];

/// Data properties the engine cannot run without.
pub const REQUIRED_DATA_PROPERTIES: [&str; 10] = [
    "width",
    "depth",
    "height",
    "mass",
    "friction",
    "centreX",
    "centreY",
    "centreZ",
    "forceLevel",
    "order",
];

/// Individuals the engine cannot run without: shape, size, region, force and outcome values.
pub fn required_individuals() -> Vec<&'static str> {
    let mut names = vec!["cylinder", "box", "complex", "small", "medium", "large"];
    names.extend(Region::ALL.map(Region::individual_name));
    names.extend(Force::ALL.map(Force::individual_name));
    names.extend(Outcome::ALL.map(Outcome::individual_name));
    names
}
