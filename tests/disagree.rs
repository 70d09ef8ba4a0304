//! `afford disagree`: inferred claims the evidence contradicts, with the axioms to change, on
//! knowledge bases saved by afford (tests/data/lucky_success.ttl, tests/data/no_disagreement.ttl).

use crate::util::{afford, assert_bad_input, data};

const LEARNED: &str = "https://w3id.org/afford/learned#";

#[test]
fn a_claim_physics_refutes_is_reported_by_verify_and_by_disagree_with_its_axioms() {
    // Physics refutes the lucky success: the small bottle is not lifted at top/large.
    let run = afford(&["verify", &data("lucky_success.ttl")]);
    assert_eq!(run.status, 1, "{}", run.stderr);
    let refuted: Vec<&str> = run.stdout.lines().nth(1).unwrap().split('\t').collect();
    assert_eq!(
        &refuted[..7],
        &[
            "ERROR",
            "CylinderSmall affords top/large",
            &format!("{LEARNED}CylinderSmall"),
            "top/large",
            "coke-small",
            "1",
            "0"
        ]
    );
    assert_eq!(
        (refuted[9], refuted[10], refuted[11]),
        ("refuted", "1", "1")
    );
    assert!(
        run.stderr.contains("ERROR 1, WARN 0, INFO 6"),
        "{}",
        run.stderr
    );

    // disagree: the generalisation of that success to the other bottles fails 8 times in 8 on
    // each; the axioms named are the types' definitions and the lucky attempt's, each with the
    // line of the file that holds it. Each claim once, at the rung the cascade reaches: the
    // large and medium bottles have no known success, and top/large succeeded on a cylinder and
    // on a box of their size, so actionSize ∩ actionShape; the types whose own grasp held once
    // and failed once stop at their known success.
    let kb = data("lucky_success.ttl");
    let run = afford(&["disagree", "--data", &kb, "--format", "tsv"]);
    assert_eq!(run.status, 1, "{}", run.stderr);
    assert!(
        run.stderr.contains("5 disagreements in ")
            && run.stderr.contains("ERROR 2, WARN 3, INFO 0"),
        "{}",
        run.stderr
    );
    let rows: Vec<Vec<&str>> = run
        .stdout
        .lines()
        .skip(1)
        .map(|l| l.split('\t').collect())
        .collect();
    let kinds: Vec<(&str, &str, &str)> = rows.iter().map(|r| (r[0], r[1], r[2])).collect();
    assert_eq!(
        kinds,
        [
            ("ERROR", "shape and size", "CylinderLarge affords top/large"),
            (
                "ERROR",
                "shape and size",
                "CylinderMedium affords top/large"
            ),
            ("WARN", "type", "BoxLarge affords top/large"),
            ("WARN", "type", "ComplexLarge affords top/medium"),
            ("WARN", "type", "ComplexSmall affords top/medium"),
        ]
    );
    let large = &rows[0];
    assert_eq!(
        &large[3..11],
        &[
            &format!("{LEARNED}CylinderLarge"),
            "top/large",
            "8",
            "0",
            "0.000",
            "0.324",
            "CylinderSmall 1/1, BoxLarge 1/2",
            "CylinderLarge EquivalentTo ObjectType and (hasShape value cylinder) and (hasSize value large)",
        ]
    );
    // Each axiom's line is the line of the file that states it.
    let text = std::fs::read_to_string(&kb).unwrap();
    let line = |location: &str| -> String {
        let number: usize = location
            .strip_prefix(&format!("{kb}:"))
            .unwrap_or_else(|| panic!("{location}"))
            .parse()
            .unwrap();
        text.lines().nth(number - 1).unwrap().to_owned()
    };
    assert!(
        line(large[11]).contains("owl:equivalentClass"),
        "{}",
        large[11]
    );
    let also: Vec<(&str, &str)> = large[12]
        .split("; ")
        .map(|a| a.trim_end_matches(']').split_once(" [").unwrap())
        .collect();
    assert_eq!(
        also[0].0,
        "CylinderSmall SubClassOf affords some Attempt00001"
    );
    assert!(
        line(also[0].1).contains("owl:someValuesFrom kb:Attempt00001"),
        "{also:?}"
    );
    assert_eq!(also[1].0, "Attempt00001 SubClassOf leadsTo value success");
    assert!(
        line(also[1].1).contains("owl:hasValue g:success"),
        "{also:?}"
    );
    assert_ne!(
        also[1].1, also[3].1,
        "two attempts' restrictions are two lines"
    );
    let own = &rows[2];
    assert_eq!(
        (own[5], own[6], own[7], own[8]),
        ("2", "1", "0.095", "0.905")
    );
    assert_eq!(own[10], "BoxLarge SubClassOf affords some Attempt00026");

    // The reader's block names the same axiom and file.
    let run = afford(&["disagree", "--data", &kb, "--fail-on", "none"]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(run.stdout.starts_with(
        "ERROR shape and size CylinderLarge affords top/large (actionSize ∩ actionShape: succeeded on types of the same shape and of the same size, failed on this type)\n  evidence: 0 of 8 attempts succeeded, 95 % Wilson interval [0.000, 0.324]\n  generalised from: CylinderSmall 1/1, BoxLarge 1/2\n"
    ), "{}", run.stdout);
    assert!(
        run.stdout.contains(&format!(
            "CylinderSmall SubClassOf affords some Attempt00001    in {}\n",
            also[0].1
        )),
        "{}",
        run.stdout
    );
    // --fail-on warn fails too; only ERROR rows fail by default.
    let run = afford(&["disagree", "--data", &kb, "--fail-on", "warn"]);
    assert_eq!(run.status, 1, "{}", run.stderr);
}

#[test]
fn disagreements_are_written_as_json_and_tsv() {
    let dir = tempfile::tempdir().unwrap();
    let (tsv, json) = (dir.path().join("d.tsv"), dir.path().join("d.json"));
    let kb = data("lucky_success.ttl");
    let run = afford(&[
        "disagree",
        "--data",
        &kb,
        "-o",
        tsv.to_str().unwrap(),
        "-o",
        json.to_str().unwrap(),
        "--fail-on",
        "none",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(run.stdout.is_empty(), "{}", run.stdout);
    assert_eq!(std::fs::read_to_string(&tsv).unwrap().lines().count(), 6);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(json["disagreements"], 5);
    assert_eq!(json["counts"]["ERROR"], 2);
    let first = &json["rows"][0];
    assert_eq!(first["kind"], "shape and size");
    assert_eq!(first["object_type"], format!("{LEARNED}CylinderLarge"));
    assert_eq!(
        (&first["region"], &first["force"]),
        (&"top".into(), &"large".into())
    );
    assert_eq!(first["interval"][1], 0.324);
    assert_eq!(
        first["generalised_from"][0]["object_type"],
        format!("{LEARNED}CylinderSmall")
    );
    assert_eq!(
        first["axioms"][1]["subject"],
        format!("{LEARNED}CylinderSmall")
    );
    assert_eq!(
        first["axioms"][2]["axiom"],
        "Attempt00001 SubClassOf leadsTo value success"
    );
    let location = first["axioms"][2]["in"].as_str().unwrap();
    assert!(location.starts_with(&format!("{kb}:")), "{location}");
}

#[test]
fn a_knowledge_base_without_disagreement_gives_an_empty_report_and_exit_0() {
    let kb = data("no_disagreement.ttl");
    // Every claim holds in physics too; the large bottle's bottom/medium (16 N, 1.084 times its
    // lift bound) is marginal.
    let run = afford(&["verify", &kb]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(
        run.stderr.contains("ERROR 0, WARN 1, INFO 8"),
        "{}",
        run.stderr
    );
    for format in ["table", "tsv", "json"] {
        let run = afford(&[
            "disagree",
            "--data",
            &kb,
            "--format",
            format,
            "--fail-on",
            "warn",
        ]);
        assert_eq!(run.status, 0, "{}", run.stderr);
        assert!(run.stderr.contains("0 disagreements in"), "{}", run.stderr);
        match format {
            "table" => assert_eq!(run.stdout, ""),
            "tsv" => assert_eq!(run.stdout.lines().count(), 1, "{}", run.stdout),
            _ => {
                let json: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
                assert_eq!(json["disagreements"], 0);
                assert_eq!(json["rows"], serde_json::json!([]));
            }
        }
    }
}

#[test]
fn bad_disagree_input_exits_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d.csv");
    let out = out.to_str().unwrap();
    let run = afford(&["disagree", "--data", &data("lucky_success.ttl"), "-o", out]);
    assert_bad_input(
        &run,
        &[&format!(
            "afford: {out}: unknown report format: expected .tsv or .json"
        )],
        &[out],
    );
    let run = afford(&["disagree", "--data", &data("no_such_kb.ttl")]);
    assert_eq!(run.status, 2, "{}", run.stderr);
    assert!(run.stdout.is_empty());
}
