//! The reference curves: every approach's decisions in the paper's protocol, pinned byte for byte.

use crate::util::{Outputs, afford, data, ok};

#[test]
fn every_approach_gives_its_reference_curve_byte_for_byte() {
    let out = Outputs::new();
    let csv = out.path("curves.csv");
    let run = afford(&[
        "experiment",
        "--approach",
        "ontology,voting,hybrid,thompson,random,oracle",
        "--trials",
        "200",
        "--seed",
        "1",
        "--out",
        &csv,
    ]);
    ok(&run);
    let expected = std::fs::read_to_string(data("reference/curves.csv")).unwrap();
    let found = std::fs::read_to_string(&csv).unwrap();
    // Compare line by line first, so a failure names the approach and position that moved.
    for (line, (want, got)) in expected.lines().zip(found.lines()).enumerate() {
        assert_eq!(got, want, "line {} of the curve moved", line + 1);
    }
    assert_eq!(
        found, expected,
        "the curves differ in length or line endings"
    );
}
