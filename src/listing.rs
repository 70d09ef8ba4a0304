//! What `afford objects` lists: each loaded object as the ontology states it, and for each hand
//! where it opens wide enough and where it reaches (from the hand's simulated dataset).

use crate::catalogue::Catalogue;
use crate::catalogues::Memberships;
use crate::error::Error;

/// One object as `afford objects` lists it: what the ontology states, and for each hand the
/// grasp regions at which it opens wide enough.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectListing {
    /// The identifier users type.
    pub id: String,
    /// Its catalogues (the lab's when no named one holds it).
    pub catalogues: Vec<String>,
    /// Shape and size values, by local name (`cylinder`, `small`).
    pub shape: Option<String>,
    /// See `shape`.
    pub size: Option<String>,
    /// Bounding box, metres: width (x), depth (y), height (z) (a complex object's: its parts').
    pub dimensions: [Option<f64>; 3],
    /// Mass, kg.
    pub mass: Option<f64>,
    /// Friction against the pads.
    pub friction: Option<f64>,
    /// Per hand (identifier): the regions whose width the hand opens to; every region when it
    /// fits the object anywhere it grasps, none when it fits nowhere.
    pub fits: Vec<(String, Vec<crate::domain::Region>)>,
    /// Per hand: the regions the hand reaches, those at which no grasp of the hand's dataset
    /// (every force, nominal world) ends in a position error.
    pub reaches: Vec<(String, Vec<crate::domain::Region>)>,
}

/// Every loaded object with its catalogues and hand fit, in the order of `objects`. The hands are
/// the ontology's (the built-in Barrett pinch when it states none).
pub fn listing(
    objects: &Catalogue,
    memberships: &Memberships,
    hands: &crate::hands::Hands,
) -> Result<Vec<ObjectListing>, Error> {
    use crate::domain::Region;
    use crate::simulation::{EpisodeConfig, width_to_open};
    let mut chosen = Vec::new();
    if hands.entries.is_empty() {
        chosen.push(hands.select(None)?);
    }
    for entry in &hands.entries {
        chosen.push(hands.select(Some(&entry.id))?);
    }
    let local = |iri: &oxigraph::model::NamedNode| {
        let text = iri.as_str();
        text[text.rfind(['#', '/']).map_or(0, |i| i + 1)..].to_owned()
    };
    // Each hand's dataset, simulated once: which (object, region) grasps end in a position error.
    let mut unreached = Vec::with_capacity(chosen.len());
    for hand in &chosen {
        let config = EpisodeConfig {
            gripper: hand.gripper.clone(),
            ..EpisodeConfig::default()
        };
        let dataset = crate::dataset::Dataset::simulate(objects, &config)?;
        let missed: std::collections::HashSet<(usize, Region)> = dataset
            .instances
            .iter()
            .filter(|i| i.episode.outcome == crate::domain::Outcome::PositionError)
            .map(|i| (i.object, i.grasp.region))
            .collect();
        unreached.push(missed);
    }
    let mut rows = Vec::with_capacity(objects.objects.len());
    for (index, object) in objects.objects.iter().enumerate() {
        let model = object.model()?;
        let fits = chosen
            .iter()
            .map(|hand| {
                let config = EpisodeConfig {
                    gripper: hand.gripper.clone(),
                    ..EpisodeConfig::default()
                };
                let regions = Region::ALL
                    .into_iter()
                    .filter(|&r| width_to_open(&model, r, &config) <= hand.gripper.max_opening_m)
                    .collect();
                (hand.id.clone(), regions)
            })
            .collect();
        let reaches = chosen
            .iter()
            .zip(&unreached)
            .map(|(hand, missed)| {
                let regions = Region::ALL
                    .into_iter()
                    .filter(|&r| !missed.contains(&(index, r)))
                    .collect();
                (hand.id.clone(), regions)
            })
            .collect();
        rows.push(ObjectListing {
            id: object.id.clone(),
            catalogues: memberships
                .of(object)
                .into_iter()
                .map(str::to_owned)
                .collect(),
            shape: object.shape.as_ref().map(local),
            size: object.size.as_ref().map(local),
            // A complex object states its parts, not a box: give the parts' bounding box.
            dimensions: {
                let extents = model.aabb().extents();
                [object.width, object.depth, object.height]
                    .map(Some)
                    .into_iter()
                    .zip(extents)
                    .map(|(stated, extent)| stated.flatten().or(Some(extent)))
                    .collect::<Vec<_>>()
                    .try_into()
                    .unwrap_or([None; 3])
            },
            mass: object.mass,
            friction: object.friction,
            fits,
            reaches,
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::{Session, SessionOptions};

    #[test]
    fn the_listing_gives_every_object_and_which_hands_open_for_it() {
        use crate::domain::Region;
        let session = Session::open(&SessionOptions::default()).unwrap();
        let rows = listing(&session.objects, &session.memberships, &session.hands).unwrap();
        assert_eq!(rows.len(), session.objects.objects.len());
        let coke = rows.iter().find(|r| r.id == "coke-large").unwrap();
        assert_eq!(coke.catalogues, vec!["lab"]);
        assert_eq!(coke.shape.as_deref(), Some("cylinder"));
        // The 90 mm body is wider than the Robotiq 2F-85's 85 mm stroke; its neck and cap are not.
        let robotiq = &coke
            .fits
            .iter()
            .find(|(h, _)| h == "robotiq-2f-85")
            .unwrap()
            .1;
        assert!(!robotiq.contains(&Region::Bottom), "{robotiq:?}");
        assert!(robotiq.contains(&Region::Above), "{robotiq:?}");
        let barrett = &coke
            .fits
            .iter()
            .find(|(h, _)| h == "barrett-bh8-282")
            .unwrap()
            .1;
        assert_eq!(barrett.len(), 4);
    }
}
