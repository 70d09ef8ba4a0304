//! Evidence as triples: a saved knowledge base carries its counts and run (PROV-O), and the
//! example query turns them into Wilson intervals.

use crate::util::{afford, root};
use std::process::Command;

fn save_kb(path: &std::path::Path) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_afford"));
    command
        .args([
            "experiment",
            "--approach",
            "ontology",
            "--trials",
            "2",
            "--seed",
            "3",
        ])
        .arg("--save-kb")
        .arg(path)
        .env("SOURCE_DATE_EPOCH", "1781172000")
        .current_dir(root());
    let output = crate::util::output_within(&mut command, crate::util::CHILD_TIMEOUT);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
}

#[test]
fn a_saved_knowledge_base_carries_its_evidence_and_run() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.ttl"), dir.path().join("b.ttl"));
    save_kb(&a);
    save_kb(&b);
    let text = std::fs::read_to_string(&a).unwrap();
    // With the start time given, the same run saves the same bytes.
    assert_eq!(text, std::fs::read_to_string(&b).unwrap());
    for needle in [
        "<http://www.w3.org/ns/prov#wasGeneratedBy> kb:run",
        "<http://www.w3.org/ns/prov#startedAtTime> \"2026-06-11T10:00:00Z\"^^xsd:dateTime",
        "<https://w3id.org/afford/evidence#attempts> a owl:AnnotationProperty",
        "<https://w3id.org/afford/evidence#hand> \"barrett-bh8-282\"",
        "<https://w3id.org/afford/evidence#world> \"simulated\"",
    ] {
        assert!(text.contains(needle), "{needle} not in\n{text}");
    }
    // The knowledge base is still one the engine loads and lints clean.
    let run = afford(&["check", "ontology", a.to_str().unwrap()]);
    assert_eq!(run.status, 0, "{}{}", run.stdout, run.stderr);
    // Claims with counts and intervals, computed in SPARQL.
    let run = afford(&[
        "query",
        "queries/examples/claims_with_evidence.rq",
        "--data",
        a.to_str().unwrap(),
        "--format",
        "csv",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let mut lines = run.stdout.lines();
    assert_eq!(
        lines.next(),
        Some("type,region,force,attempts,successes,rate,low,high,seed,started")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(!rows.is_empty());
    for row in &rows {
        let (n, k): (f64, f64) = (row[3].parse().unwrap(), row[4].parse().unwrap());
        let (low, high): (f64, f64) = (row[6].parse().unwrap(), row[7].parse().unwrap());
        assert!(k >= 1.0 && low <= k / n && k / n <= high, "{row:?}");
        assert_eq!(row[8], "3");
        if (n, k) == (1.0, 1.0) {
            // Wilson's 95 % interval of one success in one attempt.
            assert_eq!((low, high), (0.207, 1.0), "{row:?}");
        }
    }
}

#[test]
fn a_shape_level_generalisation_one_size_refutes_is_listed() {
    let dir = tempfile::tempdir().unwrap();
    let kb = dir.path().join("dataset.ttl");
    let run = afford(&["dataset", "--ttl", kb.to_str().unwrap()]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let run = afford(&[
        "query",
        "queries/disagree/generalisations_contradicted.rq",
        "--data",
        kb.to_str().unwrap(),
        "--format",
        "csv",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    // The large salt box slips at the small force from above; the medium one is lifted so (by
    // the attempt the row names, whose axioms `afford disagree` prints).
    let (kb, g) = (
        "https://w3id.org/afford/learned#",
        "https://w3id.org/afford/grasping#",
    );
    let row = format!(
        "{kb}BoxLarge,{g}box,{g}large,{g}above,{g}smallForce,1,0,same shape,{kb}BoxMedium,1,1,{kb}BoxMedium-above-smallForce-success"
    );
    assert!(run.stdout.lines().any(|l| l == row), "{}", run.stdout);
    assert_eq!(run.stdout.lines().count(), 71);
}
