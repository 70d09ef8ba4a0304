//! The written rule that gives a novel object its shape and size, so that a catalogue such as
//! ontology/ycb.ttl is classified the way the lab's objects are, from figures rather than by eye:
//!
//! - shape, from the cross-section the object stands with (`g:crossSection`): "round" gives
//!   g:cylinder, "rectangular" g:box, "irregular" g:complex (an object of parts);
//! - size: among the reference objects (the lab's) of the same shape, the one whose bounding-box
//!   volume is nearest on a log scale gives the size. A log scale, because sizes are ratios: the
//!   lab's small, medium and large bottles are 0.87, 1.73 and 2.51 l, each about 1.5-2 times the
//!   one before. Ties go to the first reference in catalogue order.

use crate::catalogue::{Catalogue, CatalogueError, CatalogueObject, ShapeKind};
use crate::error::Error;
use crate::ontology::vocab::local_name;
use crate::store::queries::QuerySource;
use crate::store::{KnowledgeStore, StoreError};
use oxigraph::model::{NamedNode, Term};
use std::collections::BTreeMap;

/// The shape a cross-section gives: "round", "rectangular" or "irregular".
pub fn shape_of_cross_section(cross_section: &str) -> Option<ShapeKind> {
    match cross_section.trim() {
        "round" => Some(ShapeKind::Cylinder),
        "rectangular" => Some(ShapeKind::Box),
        "irregular" => Some(ShapeKind::Complex),
        _ => None,
    }
}

/// Each object's stated cross-section, by IRI (queries/catalogue/cross_sections.rq).
pub fn cross_sections(
    store: &KnowledgeStore,
    queries: &QuerySource,
) -> Result<BTreeMap<String, String>, StoreError> {
    let query = queries.query("catalogue/cross_sections.rq")?;
    let mut found = BTreeMap::new();
    for row in store.select(&query, &[])?.rows {
        if let (Some(Term::NamedNode(object)), Some(Term::Literal(text))) =
            (row.get("object"), row.get("crossSection"))
        {
            found.insert(object.as_str().to_owned(), text.value().to_owned());
        }
    }
    Ok(found)
}

/// The volume of an object's bounding box (m³): width × depth × height, over its parts for a
/// complex shape (the box the simulator cuts the grasp regions from).
pub fn bounding_volume(object: &CatalogueObject) -> Result<f64, Error> {
    let [width, depth, height] = object.model()?.bounding_box();
    Ok(width * depth * height)
}

/// What the rule gives an object, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Ruling {
    /// The shape its cross-section gives.
    pub shape: ShapeKind,
    /// The size of the nearest reference object of that shape.
    pub size: NamedNode,
    /// That reference object's identifier.
    pub nearest: String,
    /// The object's bounding-box volume (m³).
    pub volume: f64,
}

/// The rule applied to `object` with cross-section `cross_section`, against the reference
/// objects `references` (the lab's catalogue).
pub fn rule(
    object: &CatalogueObject,
    cross_section: &str,
    references: &Catalogue,
) -> Result<Ruling, Error> {
    let iri = object.iri.as_str();
    let refused = |message: String| CatalogueError {
        iri: iri.to_owned(),
        message,
    };
    let shape = shape_of_cross_section(cross_section).ok_or_else(|| {
        refused(format!(
            "g:crossSection \"{cross_section}\": expected \"round\", \"rectangular\" or \"irregular\""
        ))
    })?;
    let volume = bounding_volume(object)?;
    let mut nearest: Option<(f64, &CatalogueObject)> = None;
    for reference in &references.objects {
        if reference.shape_kind().ok() != Some(shape) || reference.size.is_none() {
            continue;
        }
        let distance = (volume.ln() - bounding_volume(reference)?.ln()).abs();
        if nearest.is_none_or(|(best, _)| distance < best) {
            nearest = Some((distance, reference));
        }
    }
    let (_, reference) = nearest.ok_or_else(|| {
        refused(format!(
            "no reference object of shape {shape:?} to take a size from"
        ))
    })?;
    Ok(Ruling {
        shape,
        size: reference.size.clone().expect("references have a size"),
        nearest: reference.id.clone(),
        volume,
    })
}

/// Where an object's stated shape or size differs from the rule's, one message each.
pub fn disagreements(
    objects: &Catalogue,
    cross_sections: &BTreeMap<String, String>,
    references: &Catalogue,
) -> Result<Vec<String>, Error> {
    let mut found = Vec::new();
    for object in &objects.objects {
        let Some(cross_section) = cross_sections.get(object.iri.as_str()) else {
            found.push(format!("{}: no g:crossSection stated", object.id));
            continue;
        };
        let ruling = rule(object, cross_section, references)?;
        let stated_shape = object.shape_kind()?;
        if stated_shape != ruling.shape {
            found.push(format!(
                "{}: shape {stated_shape:?}, but a {cross_section} cross-section gives {:?}",
                object.id, ruling.shape
            ));
        }
        let stated_size = object.size.as_ref().map(|s| local_name(s.as_str()));
        let ruled_size = local_name(ruling.size.as_str());
        if stated_size != Some(ruled_size) {
            found.push(format!(
                "{}: size {}, but its {:.2} l bounding box is nearest {} ({ruled_size})",
                object.id,
                stated_size.unwrap_or("none"),
                ruling.volume * 1000.0,
                ruling.nearest
            ));
        }
    }
    Ok(found)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::{Session, SessionOptions};

    /// Every YCB object's stated shape and size follow the rule from its dimensions and the lab
    /// catalogue: edit a figure of ontology/ycb.ttl (or of the lab) and this says which object
    /// now needs another size.
    #[test]
    fn every_ycb_object_follows_the_rule() {
        let session = Session::open(&SessionOptions::default()).unwrap();
        let ycb = session.memberships.select(&session.objects, "ycb").unwrap();
        let lab = session.memberships.select(&session.objects, "lab").unwrap();
        let sections = cross_sections(&session.store, &session.queries).unwrap();
        assert!(ycb.objects.len() >= 10);
        assert_eq!(
            disagreements(&ycb, &sections, &lab).unwrap(),
            Vec::<String>::new()
        );
    }

    #[test]
    fn a_wrong_size_is_reported_with_the_nearest_lab_object() {
        let session = Session::open(&SessionOptions::default()).unwrap();
        let lab = session.memberships.select(&session.objects, "lab").unwrap();
        let mut can = session.objects.find("master-chef-can").unwrap().clone();
        can.size = Some(crate::ontology::vocab::grasping("large"));
        let sections = BTreeMap::from([(can.iri.as_str().to_owned(), "round".to_owned())]);
        let found = disagreements(&Catalogue { objects: vec![can] }, &sections, &lab).unwrap();
        assert_eq!(
            found,
            vec![
                "master-chef-can: size large, but its 1.45 l bounding box is nearest coke-medium (medium)"
                    .to_owned()
            ]
        );
    }

    #[test]
    fn cross_sections_give_shapes() {
        assert_eq!(shape_of_cross_section("round"), Some(ShapeKind::Cylinder));
        assert_eq!(shape_of_cross_section("rectangular"), Some(ShapeKind::Box));
        assert_eq!(
            shape_of_cross_section("irregular"),
            Some(ShapeKind::Complex)
        );
        assert_eq!(shape_of_cross_section("oval"), None);
    }
}
