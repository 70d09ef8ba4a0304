//! `explain` shows the grasp the policy itself picks, names empty sets, and offers only the
//! approaches it explains.

use crate::util::{afford, save_trial};

#[test]
fn explain_names_the_grasp_the_policy_picks_among_its_candidates() {
    let dir = tempfile::tempdir().unwrap();
    let kb = dir.path().join("kb.ttl");
    let kb = kb.to_str().unwrap();
    save_trial("ontology", kb);
    for approach in ["ontology", "hybrid"] {
        for object in ["coke-small", "saltbox-large", "homer-medium"] {
            for seed in ["1", "2"] {
                let run = afford(&[
                    "explain",
                    "--object",
                    object,
                    "--data",
                    kb,
                    "--approach",
                    approach,
                    "--seed",
                    seed,
                    "--format",
                    "json",
                ]);
                assert_eq!(run.status, 0, "{}", run.stderr);
                assert!(run.stdout.ends_with("}\n"), "JSON ends with a newline");
                let value: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
                let chosen = value["chosen"].as_str().expect("a chosen grasp");
                let candidates = value["candidates"].as_array().unwrap();
                assert!(
                    candidates.is_empty() || candidates.iter().any(|c| c == chosen),
                    "{approach} {object}: {chosen} among {candidates:?}"
                );
            }
        }
    }
    let run = afford(&["explain", "--object", "coke-small", "--approach", "hybrid"]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(
        run.stdout
            .contains("failed on its object type (excluded): none"),
        "{}",
        run.stdout
    );
    assert!(run.stdout.contains("chosen (seed 1): "), "{}", run.stdout);
}

#[test]
fn vote_says_chosen_once_and_prints_plain_numbers() {
    let run = afford(&["vote", "--object", "coke-small"]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert_eq!(run.stdout.matches("chosen").count(), 1, "{}", run.stdout);
    assert!(run.stdout.contains("0.062500"), "{}", run.stdout);
    assert!(!run.stdout.contains("e-2"), "{}", run.stdout);
}

#[test]
fn explain_offers_only_the_approaches_it_explains() {
    let help = afford(&["explain", "--help"]);
    assert!(help.stdout.contains("ontology") && help.stdout.contains("hybrid"));
    assert!(!help.stdout.contains("thompson"), "{}", help.stdout);
    let run = afford(&[
        "explain",
        "--object",
        "coke-small",
        "--approach",
        "thompson",
    ]);
    assert_eq!(run.status, 2, "{}", run.stderr);
    assert!(
        run.stderr
            .contains("possible values: ontology, voting, hybrid"),
        "{}",
        run.stderr
    );
}

#[test]
fn shipped_queries_run_from_any_folder_and_from_standard_input() {
    let dir = tempfile::tempdir().unwrap();
    let listed = afford(&["query", "--list"]);
    let first = listed
        .stdout
        .lines()
        .find(|l| l.starts_with("queries/examples/"))
        .and_then(|l| l.split_whitespace().next())
        .unwrap()
        .to_owned();
    let run = crate::util::afford_in(dir.path(), &["query", &first]);
    assert_eq!(run.status, 0, "{first}: {}", run.stderr);
    let output = crate::util::output_with_input(
        std::process::Command::new(env!("CARGO_BIN_EXE_afford"))
            .args(["query", "-", "--format", "csv"])
            .current_dir(dir.path()),
        Some(b"SELECT (COUNT(*) AS ?n) WHERE { ?s a ?o }"),
        crate::util::CHILD_TIMEOUT,
    );
    assert!(output.status.success());
    assert!(String::from_utf8_lossy(&output.stdout).starts_with("n\r\n"));
}
