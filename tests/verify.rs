//! `afford verify`: a knowledge base's claims re-tested in physics, ROBOT-style levels and exits.

use crate::util::{afford, data};

#[test]
fn a_claim_physics_refutes_is_an_error_and_fails_the_run() {
    let run = afford(&["verify", &data("refuted_claim.ttl")]);
    assert_eq!(run.status, 1, "{}", run.stderr);
    let mut lines = run.stdout.lines();
    assert!(
        lines
            .next()
            .unwrap()
            .starts_with("level\tclaim\tobject_type\tgrasp\tobject")
    );
    // Worst first: the edited attempt's claim, on the one small bottle.
    let first: Vec<&str> = lines.next().unwrap().split('\t').collect();
    assert_eq!(
        &first[..7],
        &[
            "ERROR",
            "CylinderSmall affords bottom/large",
            "https://w3id.org/afford/learned#CylinderSmall",
            "bottom/large",
            "coke-small",
            "1",
            "0"
        ]
    );
    assert_eq!(first[9], "refuted");
    // Every other claim of the trial holds in the nominal world.
    assert!(lines.all(|l| l.starts_with("INFO\t")), "{}", run.stdout);
    assert!(
        run.stderr.contains("ERROR 1, WARN 0, INFO 9"),
        "{}",
        run.stderr
    );
    // Gating is the user's choice.
    let run = afford(&["verify", &data("refuted_claim.ttl"), "--fail-on", "none"]);
    assert_eq!(run.status, 0, "{}", run.stderr);
}

#[test]
fn noisy_reports_are_written_as_tsv_and_json_with_wilson_intervals() {
    let dir = tempfile::tempdir().unwrap();
    let (tsv, json) = (dir.path().join("r.tsv"), dir.path().join("r.json"));
    let run = afford(&[
        "verify",
        &data("refuted_claim.ttl"),
        "--noise",
        "1",
        "--episodes",
        "4",
        "--fail-on",
        "none",
        "-o",
        tsv.to_str().unwrap(),
        "-o",
        json.to_str().unwrap(),
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(run.stdout.is_empty(), "{}", run.stdout);
    let tsv = std::fs::read_to_string(&tsv).unwrap();
    assert_eq!(tsv.lines().count(), 11, "{tsv}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(json["episodes"], 4);
    assert_eq!(json["claims"], 10);
    let rows = json["rows"].as_array().unwrap();
    let refuted = rows
        .iter()
        .find(|r| r["claim"] == "CylinderSmall affords bottom/large")
        .unwrap();
    // 0 of 4: the Wilson interval's upper bound is 0.490.
    assert_eq!(refuted["successes"], 0);
    assert_eq!(refuted["interval"][1], 0.49);
    assert_eq!(refuted["verdict"], "refuted");
}

#[test]
fn bad_verify_input_exits_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.csv");
    let run = afford(&[
        "verify",
        &data("refuted_claim.ttl"),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status, 2, "{}", run.stderr);
    assert!(!out.exists());
    let run = afford(&["verify", &data("refuted_claim.ttl"), "--noise", "4"]);
    assert_eq!(run.status, 2, "{}", run.stderr);
    let run = afford(&["verify", &data("no_such_kb.ttl")]);
    assert_eq!(run.status, 2, "{}", run.stderr);
}
