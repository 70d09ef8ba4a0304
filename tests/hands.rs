//! `--hand`: the worlds of the hands in ontology/hands.ttl, and hands given as bad input.

use crate::util::{afford, assert_bad_input, data};

#[test]
fn simulate_with_the_robotiq_has_no_true_no_force() {
    let run = afford(&[
        "simulate",
        "--hand",
        "robotiq-2f-85",
        "--object",
        "saltbox-medium",
        "--region",
        "middle",
        "--force",
        "none",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(
        run.stdout.contains("hand           robotiq-2f-85"),
        "{}",
        run.stdout
    );
    // The 2F-85's least grip force, 20 N, is its "no force", and it lifts a 0.53 kg box.
    assert!(
        run.stdout.contains("force          20.00 N per finger"),
        "{}",
        run.stdout
    );
    assert!(
        run.stdout.contains("outcome        success"),
        "{}",
        run.stdout
    );
}

#[test]
fn dataset_with_the_franka_hand_names_its_hand() {
    let run = afford(&["dataset", "--hand", "franka-hand"]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let mut lines = run.stdout.lines();
    assert_eq!(
        lines.next(),
        Some("world: simulated · hand franka-hand (Franka Hand)")
    );
    assert!(lines.next().unwrap_or("").starts_with("object"));
    // The header, a row per object, the key; then how hard the world is.
    assert_eq!(
        run.stdout.lines().take_while(|l| !l.is_empty()).count(),
        12,
        "{}",
        run.stdout
    );
    // The 90 mm bottle is wider than the hand's 80 mm stroke at its body.
    let large = run
        .stdout
        .lines()
        .find(|l| l.starts_with("coke-large"))
        .unwrap();
    assert!(large.contains(" P "), "{large}");
}

#[test]
fn the_default_hand_is_the_barrett_pinch() {
    let run = afford(&["dataset"]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(
        run.stdout.starts_with(
            "world: simulated · hand barrett-bh8-282 (Barrett BH8-282 (two-finger pinch))\n"
        ),
        "{}",
        run.stdout
    );
}

#[test]
fn experiment_header_names_the_hand() {
    let run = afford(&[
        "experiment",
        "--approach",
        "oracle",
        "--trials",
        "2",
        "--hand",
        "robotiq-2f-85",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(
        run.stdout
            .contains(
                "approach oracle · 2 trials · seed 1 · cap 64 · world: simulated, nominal · hand robotiq-2f-85"
            ),
        "{}",
        run.stdout
    );
}

#[test]
fn an_unknown_hand_suggests_the_nearest() {
    let run = afford(&["dataset", "--hand", "robotiq-2f85"]);
    assert_bad_input(
        &run,
        &[
            "afford: unknown hand 'robotiq-2f85': expected one of barrett-bh8-282, franka-hand, robotiq-2f-85 (did you mean 'robotiq-2f-85'?)",
        ],
        &[],
    );
    let dir = tempfile::tempdir().unwrap();
    let run = afford(&[
        "figures",
        "--hand",
        "franka",
        "--out-dir",
        dir.path().to_str().unwrap(),
    ]);
    assert_bad_input(
        &run,
        &[
            "afford: unknown hand 'franka': expected one of barrett-bh8-282, franka-hand, robotiq-2f-85 (did you mean 'franka-hand'?)",
        ],
        &[dir.path().join("report.md").to_str().unwrap()],
    );
}

#[test]
fn a_hand_with_a_negative_force_is_refused_naming_it_and_the_expectation() {
    let file = data("negative_force_hand.ttl");
    let expected = "afford: hand <https://w3id.org/afford/test/hands#weak-hand>: g:maxForce -20 is out of range: expected newtons per finger in (0, 10000]";
    let run = afford(&[
        "simulate",
        "--ontology",
        "ontology",
        "--ontology",
        &file,
        "--hand",
        "weak-hand",
        "--object",
        "coke-small",
        "--region",
        "middle",
        "--force",
        "large",
    ]);
    assert_bad_input(&run, &[expected], &[]);
    let run = afford(&["check", "ontology", &file]);
    assert_bad_input(&run, &[expected, "afford: check found 1 problem(s)"], &[]);
    // An ontology check reports is refused by every command, even for another of its hands.
    let run = afford(&[
        "dataset",
        "--ontology",
        "ontology",
        "--ontology",
        &file,
        "--hand",
        "franka-hand",
    ]);
    assert_bad_input(&run, &[expected], &[]);
}
