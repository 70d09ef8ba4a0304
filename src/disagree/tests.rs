use super::*;
use crate::domain::{Force, Outcome, Region};
use crate::ontology::vocab::grasping;
use crate::policy::ontology::{EvidenceQuery, cascade};
use crate::policy::test_kb::{BOTTOM_LARGE, Kb};
use crate::verify::Level;

const MIDDLE_SMALL: Grasp = Grasp {
    region: Region::Middle,
    force: Force::Small,
};

/// A small cylinder that both slipped and held at middle/small; a medium cylinder lifted at
/// bottom/large where the large one is not; a small box that slipped at middle/small, which the
/// small cylinder holds.
fn kb() -> Kb {
    use Outcome::*;
    Kb::with(&[
        ("cylinder", "small", MIDDLE_SMALL, GraspError),
        ("cylinder", "small", MIDDLE_SMALL, Success),
        ("cylinder", "small", MIDDLE_SMALL, GraspError),
        ("cylinder", "medium", BOTTOM_LARGE, Success),
        ("cylinder", "large", BOTTOM_LARGE, PositionError),
        ("box", "small", MIDDLE_SMALL, LiftError),
    ])
}

fn learned(local: &str) -> String {
    format!("https://w3id.org/afford/learned#{local}")
}

/// The knowledge base's learned graph as the file `kb.nt` (N-Triples: a triple a line).
fn file_of(kb: &Kb) -> Document {
    let bytes = kb
        .store
        .serialize(
            &[crate::store::Graph::Learned],
            oxigraph::io::RdfFormat::NTriples,
        )
        .unwrap();
    crate::ontology::load::parse_document("kb.nt", None, &bytes).unwrap()
}

fn report(kb: &Kb) -> Report {
    disagreements(&kb.store, &kb.queries, &[&file_of(kb)]).unwrap()
}

#[test]
fn an_axiom_no_file_holds_is_an_error() {
    let kb = kb();
    let error = disagreements(&kb.store, &kb.queries, &[]).unwrap_err();
    assert!(
        error.to_string().contains(
            "the axiom CylinderSmall SubClassOf affords some CylinderSmall-middle-smallForce-success is in no file loaded"
        ),
        "{error}"
    );
}

#[test]
fn each_axiom_is_named_by_the_line_that_holds_it() {
    let kb = kb();
    let file = file_of(&kb);
    let text = String::from_utf8_lossy(&file.text).into_owned();
    for d in report(&kb).disagreements {
        for axiom in &d.axioms {
            let line: usize = axiom
                .location
                .strip_prefix("kb.nt:")
                .unwrap()
                .parse()
                .unwrap();
            let held = text.lines().nth(line - 1).unwrap();
            // The line of the axiom's own triple: its subject, or the restriction it points to.
            assert!(
                held.contains(axiom.subject.as_str())
                    || held.contains("someValuesFrom")
                    || held.contains("hasValue")
                    || held.contains("equivalentClass"),
                "{}: {held}",
                axiom.text
            );
        }
    }
}

#[test]
fn each_kind_is_found_with_its_counts_sources_and_axioms() {
    let report = report(&kb());
    let found: Vec<(&str, String, Grasp, u64, u64)> = report
        .disagreements
        .iter()
        .map(|d| {
            (
                d.kind.name(),
                local_name(d.object_type.as_str()).to_owned(),
                d.grasp,
                d.counts.attempts,
                d.counts.successes,
            )
        })
        .collect();
    assert_eq!(
        found,
        [
            ("type", "CylinderSmall".to_owned(), MIDDLE_SMALL, 3, 1),
            ("shape", "CylinderLarge".to_owned(), BOTTOM_LARGE, 1, 0),
            ("size", "BoxSmall".to_owned(), MIDDLE_SMALL, 1, 0),
        ]
    );
    // The type's own claim: the success's two axioms, in the learned graph (no file loaded).
    let own = &report.disagreements[0];
    assert_eq!(own.claim(), "CylinderSmall affords middle/small");
    assert!(own.sources.is_empty());
    let texts: Vec<&str> = own.axioms.iter().map(|a| a.text.as_str()).collect();
    assert_eq!(
        texts,
        [
            "CylinderSmall SubClassOf affords some CylinderSmall-middle-smallForce-success",
            "CylinderSmall-middle-smallForce-success SubClassOf leadsTo value success"
        ]
    );
    assert!(own.axioms.iter().all(|a| a.location.starts_with("kb.nt:")));
    // The shape-level generalisation one size refutes: the large cylinder's definition first,
    // then the medium cylinder's success it is generalised from.
    let shape = &report.disagreements[1];
    assert_eq!(shape.object_type.as_str(), learned("CylinderLarge"));
    assert_eq!(shape.sources.len(), 1);
    assert_eq!(
        shape.sources[0].object_type.as_str(),
        learned("CylinderMedium")
    );
    assert_eq!(
        shape.sources[0].counts,
        Counts {
            attempts: 1,
            successes: 1
        }
    );
    let texts: Vec<&str> = shape.axioms.iter().map(|a| a.text.as_str()).collect();
    assert_eq!(
        texts,
        [
            "CylinderLarge EquivalentTo ObjectType and (hasShape value cylinder) and (hasSize value large)",
            "CylinderMedium SubClassOf affords some CylinderMedium-bottom-largeForce-success",
            "CylinderMedium-bottom-largeForce-success SubClassOf leadsTo value success"
        ]
    );
    // The size-level one: middle/small held the small cylinder, not the small box.
    let size = &report.disagreements[2];
    assert_eq!(
        (size.kind, size.object_type.as_str()),
        (Kind::Size, learned("BoxSmall").as_str())
    );
    assert_eq!(
        size.sources[0].object_type.as_str(),
        learned("CylinderSmall")
    );
    assert_eq!(
        size.sources[0].counts,
        Counts {
            attempts: 3,
            successes: 1
        }
    );
}

#[test]
fn levels_follow_the_wilson_interval_of_the_type_evidence() {
    let report = report(&kb());
    // 1 of 3, 0 of 1: intervals straddle one half.
    assert!(
        report
            .disagreements
            .iter()
            .all(|d| d.level() == Level::Warn)
    );
    assert_eq!(report.counts(), (0, 3, 0));
    assert_eq!(report.worst(), Some(Level::Warn));
    // Seven more slips of the small cylinder: 1 of 10 is an ERROR, and worst first.
    let mut kb = kb();
    for _ in 0..7 {
        kb.record("cylinder", "small", MIDDLE_SMALL, Outcome::GraspError);
    }
    let report = self::report(&kb);
    let first = &report.disagreements[0];
    assert_eq!((first.kind, first.counts.attempts), (Kind::Type, 10));
    assert_eq!(first.level(), Level::Error);
    let (low, high) = first.interval();
    assert!(
        (low - 0.0179).abs() < 1e-3 && (high - 0.4042).abs() < 1e-3,
        "{low} {high}"
    );
    // The size-level row now rests on 1 success in 10 on the small cylinder.
    assert_eq!(report.counts(), (1, 2, 0));
}

#[test]
fn the_rows_are_what_the_ontology_policy_reads() {
    // Every "type" row is a grasp the cascade's first rung picks for the type and that failed on
    // it; every "shape" and "size" row one of actionShape or actionSize that failed on it.
    let kb = kb();
    let reader = EvidenceQuery::new(&kb.queries).unwrap();
    let report = report(&kb);
    assert!(!report.disagreements.is_empty());
    for d in &report.disagreements {
        let name = local_name(d.object_type.as_str()).to_lowercase();
        let (shape, size) = ["cylinder", "box"]
            .into_iter()
            .find_map(|s| name.strip_prefix(s).map(|z| (s, z.to_owned())))
            .unwrap();
        let evidence = reader
            .read(&kb.store, &grasping(shape), &grasping(&size))
            .unwrap();
        assert!(evidence.failed.contains(&d.grasp), "{d:?}");
        match d.kind {
            Kind::Type => {
                let (_, known) = cascade(&evidence, |_| true, false).unwrap();
                assert!(known.contains(&d.grasp), "{d:?}");
            }
            Kind::ShapeAndSize => {
                assert!(evidence.size_and_shape().contains(&d.grasp), "{d:?}")
            }
            Kind::Shape => assert!(evidence.shape.contains(&d.grasp), "{d:?}"),
            Kind::Size => assert!(evidence.size.contains(&d.grasp), "{d:?}"),
        }
    }
}

#[test]
fn consistent_evidence_is_no_disagreement() {
    use Outcome::*;
    let kb = Kb::with(&[
        ("cylinder", "small", MIDDLE_SMALL, Success),
        ("cylinder", "medium", MIDDLE_SMALL, Success),
        ("cylinder", "large", BOTTOM_LARGE, GraspError),
        ("box", "large", BOTTOM_LARGE, GraspError),
    ]);
    let report = report(&kb);
    assert_eq!(report, Report::default());
    assert_eq!(report.worst(), None);
    assert_eq!(report.to_table(), "");
    assert_eq!(report.to_tsv().lines().count(), 1);
    let json: serde_json::Value = serde_json::from_str(&report.to_json()).unwrap();
    assert_eq!(json["disagreements"], 0);
    assert_eq!(json["rows"].as_array().unwrap().len(), 0);
}

#[test]
fn renderings_name_the_claim_evidence_and_axioms() {
    let report = report(&kb());
    let tsv = report.to_tsv();
    let row: Vec<&str> = tsv.lines().nth(2).unwrap().split('\t').collect();
    assert_eq!(
        row[..11],
        [
            "WARN",
            "shape",
            "CylinderLarge affords bottom/large",
            &learned("CylinderLarge"),
            "bottom/large",
            "1",
            "0",
            "0.000",
            "0.793",
            "CylinderMedium 1/1",
            "CylinderLarge EquivalentTo ObjectType and (hasShape value cylinder) and (hasSize value large)",
        ]
    );
    assert!(row[11].starts_with("kb.nt:"), "{}", row[11]);
    assert!(
        row[12].starts_with("CylinderMedium SubClassOf affords some CylinderMedium-bottom-largeForce-success [kb.nt:")
            && row[12].contains("; CylinderMedium-bottom-largeForce-success SubClassOf leadsTo value success [kb.nt:"),
        "{}",
        row[12]
    );
    let table = report.to_table();
    assert!(
        table.starts_with(
            "WARN type CylinderSmall affords middle/small (known successful grasp of the type, which also failed on it)\n  evidence: 1 of 3 attempts succeeded, 95 % Wilson interval [0.061, 0.792]\n  axiom:    CylinderSmall SubClassOf affords some CylinderSmall-middle-smallForce-success    in kb.nt:"
        ),
        "{table}"
    );
    let json: serde_json::Value = serde_json::from_str(&report.to_json()).unwrap();
    assert_eq!(json["counts"]["WARN"], 3);
    assert_eq!(json["rows"][1]["generalised_from"][0]["successes"], 1);
    assert_eq!(json["rows"][1]["interval"][1], 0.793);
    assert_eq!(
        json["rows"][0]["axioms"][1]["subject"],
        learned("CylinderSmall-middle-smallForce-success")
    );
}

#[test]
fn a_type_with_a_known_success_is_never_generalised_to() {
    use Outcome::*;
    // The large cylinder lifts at middle/small, so the cascade stops at its known success: the
    // medium cylinder's bottom/large, which failed on it, is no claim the policy makes for it.
    let kb = Kb::with(&[
        ("cylinder", "medium", BOTTOM_LARGE, Success),
        ("cylinder", "large", MIDDLE_SMALL, Success),
        ("cylinder", "large", BOTTOM_LARGE, GraspError),
    ]);
    assert_eq!(report(&kb).disagreements, []);
}

#[test]
fn a_grasp_of_both_sets_is_one_disagreement_at_the_intersection() {
    use Outcome::*;
    // bottom/large succeeded on the medium cylinder (same shape) and the large box (same size):
    // the cascade's first guess for the large cylinder is actionSize ∩ actionShape, once.
    let kb = Kb::with(&[
        ("cylinder", "medium", BOTTOM_LARGE, Success),
        ("box", "large", BOTTOM_LARGE, Success),
        ("cylinder", "large", BOTTOM_LARGE, GraspError),
    ]);
    let report = report(&kb);
    assert_eq!(report.disagreements.len(), 1, "{report:?}");
    let found = &report.disagreements[0];
    assert_eq!(found.kind, Kind::ShapeAndSize);
    assert_eq!(found.object_type.as_str(), learned("CylinderLarge"));
    let sources: Vec<&str> = found
        .sources
        .iter()
        .map(|s| local_name(s.object_type.as_str()))
        .collect();
    assert_eq!(sources, ["CylinderMedium", "BoxLarge"]);
}

#[test]
fn a_grasp_the_reached_rung_does_not_offer_is_no_disagreement() {
    use Outcome::*;
    // For the large cylinder the cascade's first guess is actionSize ∩ actionShape (bottom/large,
    // lifted on the medium cylinder and the large box), so it never falls back to actionShape,
    // where middle/small (lifted on the medium cylinder, failed on the large one) would be.
    let kb = Kb::with(&[
        ("cylinder", "medium", BOTTOM_LARGE, Success),
        ("cylinder", "medium", MIDDLE_SMALL, Success),
        ("box", "large", BOTTOM_LARGE, Success),
        ("cylinder", "large", BOTTOM_LARGE, GraspError),
        ("cylinder", "large", MIDDLE_SMALL, GraspError),
    ]);
    let report = report(&kb);
    let found: Vec<(Kind, Grasp)> = report
        .disagreements
        .iter()
        .map(|d| (d.kind, d.grasp))
        .collect();
    assert_eq!(found, [(Kind::ShapeAndSize, BOTTOM_LARGE)], "{report:?}");
}

#[test]
fn a_type_definition_no_file_holds_is_an_error() {
    // The learned file without its types' definitions: the shape and size rows rest on one
    // (`CylinderLarge EquivalentTo ...`), which the report must not take from another file.
    let kb = kb();
    let file = file_of(&kb);
    let kept: String = String::from_utf8_lossy(&file.text)
        .lines()
        .filter(|line| !line.contains("owl#equivalentClass>"))
        .map(|line| format!("{line}\n"))
        .collect();
    let without = crate::ontology::load::parse_document("kb.nt", None, kept.as_bytes()).unwrap();
    let error = disagreements(&kb.store, &kb.queries, &[&without])
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("EquivalentTo ObjectType and (hasShape value")
            && error.contains("is in no file loaded"),
        "{error}"
    );
}
