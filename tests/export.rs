//! Exports a user can keep under version control: the same store gives the same bytes, and a file
//! that merges several ontologies declares one.

use crate::util::{afford, save_trial};

#[test]
fn the_same_store_exports_byte_identically_with_one_ontology_header() {
    let dir = tempfile::tempdir().unwrap();
    let kb = dir.path().join("kb.ttl");
    save_trial("ontology", kb.to_str().unwrap());
    let mut exports = Vec::new();
    for name in ["a.ttl", "b.ttl", "c.owl", "d.owl"] {
        let out = dir.path().join(name);
        let run = afford(&[
            "export",
            "--data",
            kb.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(run.status, 0, "{}", run.stderr);
        exports.push(std::fs::read_to_string(out).unwrap());
    }
    assert_eq!(exports[0], exports[1], "two Turtle exports of one store");
    assert_eq!(exports[2], exports[3], "two RDF/XML exports of one store");
    assert!(
        exports[0].contains("_:"),
        "the export has blank nodes to label"
    );
    assert_eq!(
        exports[0].matches("a owl:Ontology").count(),
        1,
        "one header"
    );
    assert!(exports[0].contains("<https://w3id.org/afford/export> a owl:Ontology"));
    // The knowledge base saved twice from the same seed is the same file too.
    let again = dir.path().join("kb2.ttl");
    save_trial("ontology", again.to_str().unwrap());
    // Apart from the run's start time in its evidence (fixed by SOURCE_DATE_EPOCH when set).
    let without_time = |path: &std::path::Path| -> Vec<String> {
        std::fs::read_to_string(path)
            .unwrap()
            .lines()
            .filter(|l| !l.contains("startedAtTime"))
            .map(str::to_owned)
            .collect()
    };
    assert_eq!(without_time(&kb), without_time(&again));
}
