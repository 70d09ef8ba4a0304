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
    // The medium bottle held at middle/small: 12 N per pad is 1.009 times its lift bound, so
    // the nominal success is marginal.
    let marginal: Vec<&str> = lines.next().unwrap().split('\t').collect();
    assert_eq!(
        (marginal[0], marginal[1], marginal[9], marginal[13]),
        (
            "WARN",
            "CylinderMedium affords middle/small",
            "marginal",
            "1.009"
        )
    );
    // Every other claim of the trial holds in the nominal world.
    assert!(lines.all(|l| l.starts_with("INFO\t")), "{}", run.stdout);
    assert!(
        run.stderr.contains("ERROR 1, WARN 1, INFO 8"),
        "{}",
        run.stderr
    );
    // Gating is the user's choice.
    let run = afford(&["verify", &data("refuted_claim.ttl"), "--fail-on", "none"]);
    assert_eq!(run.status, 0, "{}", run.stderr);
}

#[test]
fn noisy_reports_are_written_as_tsv_and_json_and_too_few_episodes_are_undecided() {
    let dir = tempfile::tempdir().unwrap();
    let (tsv, json) = (dir.path().join("r.tsv"), dir.path().join("r.json"));
    let args = |fail_on: &str| -> Vec<String> {
        vec![
            "verify".to_owned(),
            data("refuted_claim.ttl"),
            "--noise".to_owned(),
            "1".to_owned(),
            "--episodes".to_owned(),
            "4".to_owned(),
            "--fail-on".to_owned(),
            fail_on.to_owned(),
            "-o".to_owned(),
            tsv.display().to_string(),
            "-o".to_owned(),
            json.display().to_string(),
        ]
    };
    let run = afford(&args("error").iter().map(String::as_str).collect::<Vec<_>>());
    // 4 episodes decide nothing among 10 rows (0.5⁴ > 0.05 / 10): no ERROR, every row WARN.
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(run.stdout.is_empty(), "{}", run.stdout);
    assert!(
        run.stderr.contains("ERROR 0, WARN 10, INFO 0"),
        "{}",
        run.stderr
    );
    assert!(
        run.stderr.contains("no provenance recorded")
            && run
                .stderr
                .contains("Bonferroni's correction over 10 rows: each at 5.00e-3"),
        "{}",
        run.stderr
    );
    let tsv = std::fs::read_to_string(&tsv).unwrap();
    assert_eq!(tsv.lines().count(), 11, "{tsv}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(json["episodes"], 4);
    assert_eq!(json["claims"], 10);
    assert_eq!(json["seed"], 1_000_003, "not the experiment's default seed");
    assert_eq!(json["provenance"], serde_json::Value::Null);
    let rows = json["rows"].as_array().unwrap();
    assert!(rows.iter().all(|r| r["verdict"] == "undecided"), "{json}");
    let refuted = rows
        .iter()
        .find(|r| r["claim"] == "CylinderSmall affords bottom/large")
        .unwrap();
    assert_eq!(refuted["successes"], 0);
    // --fail-on warn fails on an undecided claim.
    let run = afford(&args("warn").iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(run.status, 1, "{}", run.stderr);
}

#[test]
fn the_default_episodes_refute_on_fresh_draws_and_the_training_seed_is_refused() {
    // lucky_success.ttl records its run: seed 6, noise 2. Re-testing with that seed would draw
    // the very episodes it learned from.
    let kb = data("lucky_success.ttl");
    let run = afford(&["verify", &kb, "--noise", "2", "--seed", "6"]);
    assert_eq!(run.status, 2, "{}", run.stderr);
    assert_eq!(
        run.stderr.trim_end(),
        "afford: --seed 6: expected a seed the knowledge base did not learn with (learned with \
         seed 6): its episodes are the ones the claims were learned from"
    );
    // By default a fresh seed. Regression pin: on it the lucky top/large holds the small bottle
    // in 2 of 12 noisy episodes, too many to refute at 0.05 / 7.
    let run = afford(&["verify", &kb, "--noise", "1", "--format", "json"]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let json: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(json["seed"], 1_000_003);
    assert_eq!(json["episodes"], 12);
    assert_eq!(json["provenance"]["seeds"], serde_json::json!([6]));
    let lucky = json["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["claim"] == "CylinderSmall affords top/large")
        .unwrap();
    assert_eq!(
        (lucky["successes"].as_u64(), lucky["verdict"].as_str()),
        (Some(2), Some("weak"))
    );
    assert!(run.stderr.contains("learned with seed 6"), "{}", run.stderr);
    // A grasp that never succeeds (the small bottle gripped at the bottom: the palm meets the
    // table) is refuted by the default K among the report's 10 rows: 0.5¹² ≤ 0.05 / 10.
    let run = afford(&[
        "verify",
        &data("refuted_claim.ttl"),
        "--noise",
        "1",
        "--format",
        "json",
    ]);
    assert_eq!(run.status, 1, "{}", run.stderr);
    let json: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    let refuted = &json["rows"][0];
    assert_eq!(refuted["claim"], "CylinderSmall affords bottom/large");
    assert_eq!(
        (refuted["successes"].as_u64(), refuted["verdict"].as_str()),
        (Some(0), Some("refuted"))
    );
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
