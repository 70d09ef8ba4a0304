//! The conventions of the neighbouring tools and the smaller things a new user tripped over
//! (issue 14, items 10 and 11, and the numbers of item 8), run from a folder outside the
//! repository.

use crate::util::{afford_in, assert_bad_input, ok, outside};

#[test]
fn completions_man_page_and_version_with_the_commit() {
    let dir = outside();
    let bash = afford_in(dir.path(), &["completions", "bash"]);
    ok(&bash);
    assert!(bash.stdout.contains("_afford()"), "{}", &bash.stdout[..200]);
    assert!(
        bash.stdout.contains("experiment"),
        "completions name the commands"
    );
    let zsh = afford_in(dir.path(), &["completions", "zsh"]);
    ok(&zsh);
    assert!(
        zsh.stdout.starts_with("#compdef afford"),
        "{}",
        &zsh.stdout[..80]
    );
    let man = afford_in(dir.path(), &["man"]);
    ok(&man);
    assert!(
        man.stdout.starts_with(".ie") || man.stdout.contains(".TH afford"),
        "{}",
        &man.stdout[..200]
    );
    assert!(man.stdout.contains("experiment"));
    let version = afford_in(dir.path(), &["--version"]);
    ok(&version);
    let line = version.stdout.trim();
    let commit = line
        .strip_prefix(&format!("afford {} (commit ", env!("CARGO_PKG_VERSION")))
        .and_then(|rest| rest.strip_suffix(')'))
        .unwrap_or_else(|| panic!("{line}"));
    assert!(
        commit == "unknown" || (commit.len() >= 7 && commit.chars().all(|c| c.is_ascii_hexdigit())),
        "{line}"
    );
}

#[test]
fn format_csv_and_json_on_vote_simulate_dataset_and_experiment() {
    let dir = outside();
    let simulate = [
        "simulate",
        "--object",
        "coke-small",
        "--region",
        "middle",
        "--force",
        "large",
    ];
    let csv = afford_in(dir.path(), &[&simulate[..], &["--format", "csv"]].concat());
    ok(&csv);
    assert!(
        csv.stdout
            .starts_with("object,hand,region,force,force_newtons,outcome,cause,"),
        "{}",
        csv.stdout
    );
    assert_eq!(csv.stdout.lines().count(), 2);
    let json = afford_in(dir.path(), &[&simulate[..], &["--format", "json"]].concat());
    ok(&json);
    let episode: serde_json::Value = serde_json::from_str(&json.stdout).unwrap();
    assert_eq!(episode["outcome"], "success");
    assert_eq!(episode["region"], "middle");

    let vote = afford_in(
        dir.path(),
        &["vote", "--object", "coke-small", "--format", "json"],
    );
    ok(&vote);
    let votes: serde_json::Value = serde_json::from_str(&vote.stdout).unwrap();
    assert_eq!(votes["grasps"].as_array().unwrap().len(), 16);
    let chosen: Vec<&serde_json::Value> = votes["grasps"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|g| g["chosen"] == true)
        .collect();
    assert_eq!(chosen.len(), 1);
    let csv = afford_in(
        dir.path(),
        &["vote", "--object", "coke-small", "--format", "csv"],
    );
    ok(&csv);
    assert!(
        csv.stdout
            .starts_with("region,force,g_successes,g_attempts,g_p,"),
        "{}",
        csv.stdout
    );
    assert_eq!(csv.stdout.lines().count(), 17);

    let dataset = afford_in(dir.path(), &["dataset", "--format", "json"]);
    ok(&dataset);
    let objects: serde_json::Value = serde_json::from_str(&dataset.stdout).unwrap();
    assert_eq!(objects.as_array().unwrap().len(), 9);
    assert!(objects[0]["random_attempts"].is_number());
    let dataset = afford_in(dir.path(), &["dataset", "--format", "csv"]);
    ok(&dataset);
    assert!(
        dataset
            .stdout
            .starts_with("object,successes,failures,random_attempts\n")
    );

    let args = ["experiment", "--approach", "random,oracle", "--trials", "3"];
    let csv = afford_in(dir.path(), &[&args[..], &["--format", "csv"]].concat());
    ok(&csv);
    assert!(
        csv.stdout
            .starts_with("position,mean_attempts,ci95_low,ci95_high,trials,cap_hits,approach\n")
    );
    assert_eq!(csv.stdout.lines().count(), 1 + 2 * 9, "{}", csv.stdout);
    let json = afford_in(dir.path(), &[&args[..], &["--format", "json"]].concat());
    ok(&json);
    let curves: serde_json::Value = serde_json::from_str(&json.stdout).unwrap();
    assert_eq!(curves[1]["approach"], "oracle");
    assert_eq!(curves[1]["mean_over_positions_2_to_last"], 1.0);
    assert_eq!(curves[0]["points"].as_array().unwrap().len(), 9);
}

#[test]
fn one_short_out_flag_and_functional_syntax_that_exports_byte_identically() {
    let dir = outside();
    let kb = dir.path().join("kb.ttl").display().to_string();
    ok(&afford_in(
        dir.path(),
        &[
            "experiment",
            "--trials",
            "1",
            "--cap",
            "8",
            "--save-kb",
            &kb,
            "-o",
            "c.csv",
        ],
    ));
    assert!(dir.path().join("c.csv").is_file());
    ok(&afford_in(dir.path(), &["dataset", "-o", "d.csv"]));
    assert!(dir.path().join("d.csv").is_file());
    for name in ["a.ofn", "b.ofn"] {
        ok(&afford_in(
            dir.path(),
            &["export", "-o", name, "--data", "kb.ttl"],
        ));
    }
    let a = std::fs::read_to_string(dir.path().join("a.ofn")).unwrap();
    assert_eq!(
        a,
        std::fs::read_to_string(dir.path().join("b.ofn")).unwrap()
    );
    assert!(
        a.contains("Prefix(g:=<https://w3id.org/afford/grasping#>)"),
        "{}",
        &a[..400]
    );
    assert!(
        a.contains("Ontology(<https://w3id.org/afford/export>"),
        "{}",
        &a[..800]
    );
    assert!(
        a.contains("SubClassOf(kb:BoxMedium-bottom-mediumForce-positionError "),
        "the learned actions are exported"
    );
    assert!(
        a.contains("AnnotationAssertion(g:attemptCount kb:BoxMedium-bottom-mediumForce-positionError \"1\"^^xsd:integer)"),
        "with their counts"
    );
    // What was written reads back as a whole ontology.
    let check = afford_in(dir.path(), &["check", "a.ofn"]);
    ok(&check);
    assert!(
        check.stdout.contains("a.ofn: OWL functional, "),
        "{}",
        check.stdout
    );
    assert!(check.stdout.contains("22 objects"), "{}", check.stdout);
}

#[test]
fn every_error_has_one_prefix_and_says_what_was_expected() {
    let dir = outside();
    assert_bad_input(
        &afford_in(dir.path(), &["experiment", "--trials", "-5"]),
        &[
            "afford: invalid value '-5' for '--trials <TRIALS>': expected a whole number of at least 1",
        ],
        &[],
    );
    assert_bad_input(
        &afford_in(
            dir.path(),
            &[
                "experiment",
                "--approach",
                "voting",
                "--trials",
                "1",
                "--ties",
                "frist",
            ],
        ),
        &[
            "afford: --ties: unknown ties 'frist': expected one of random, first (did you mean 'first'?)",
        ],
        &[],
    );
    let unknown = afford_in(dir.path(), &["experimnt"]);
    assert_eq!(unknown.status, 2);
    assert_eq!(unknown.stderr.lines().count(), 1, "{}", unknown.stderr);
    assert!(
        unknown
            .stderr
            .starts_with("afford: unrecognized subcommand 'experimnt' (")
            && unknown.stderr.contains("'experiment'"),
        "{}",
        unknown.stderr
    );
}

#[test]
fn the_smaller_things() {
    let dir = outside();
    // An object as query output shows it.
    let episode = afford_in(
        dir.path(),
        &[
            "simulate",
            "--object",
            "obj:coke-small",
            "--region",
            "top",
            "--force",
            "none",
        ],
    );
    ok(&episode);
    // No negative zero: the bottle stays on the table, a hair below where it stood.
    assert!(
        episode.stdout.contains("lift height    0.0000 m"),
        "{}",
        episode.stdout
    );
    assert!(!episode.stdout.contains("-0.0"), "{}", episode.stdout);
    let vote = afford_in(
        dir.path(),
        &[
            "vote",
            "--object",
            "<https://w3id.org/afford/objects#coke-small>",
        ],
    );
    ok(&vote);
    // A PNG render is refused, not SVG written into a .png.
    assert_bad_input(
        &afford_in(
            dir.path(),
            &[
                "simulate",
                "--object",
                "coke-small",
                "--region",
                "top",
                "--force",
                "none",
                "--render",
                "x.png",
            ],
        ),
        &[
            "afford: x.png: the storyboard is drawn as SVG: expected a .svg file, or - for standard output",
        ],
        &[&dir.path().join("x.png").display().to_string()],
    );
    // JSON ends in a newline; a CONSTRUCT gives JSON-LD; CSV of a graph is refused.
    let ask = afford_in(dir.path(), &["query", "-e", "ASK {}", "--format", "json"]);
    ok(&ask);
    assert!(ask.stdout.ends_with("}\n"), "{:?}", ask.stdout);
    let construct = "CONSTRUCT { ?s a ?c } WHERE { ?s a ?c } LIMIT 3";
    let jsonld = afford_in(dir.path(), &["query", "-e", construct, "--format", "json"]);
    ok(&jsonld);
    let graph: serde_json::Value = serde_json::from_str(&jsonld.stdout).unwrap();
    assert!(
        graph.as_array().is_some_and(|nodes| !nodes.is_empty()),
        "{}",
        jsonld.stdout
    );
    assert!(jsonld.stdout.contains("\"@id\""), "{}", jsonld.stdout);
    assert_bad_input(
        &afford_in(dir.path(), &["query", "-e", construct, "--format", "csv"]),
        &[
            "afford: -e: --format csv: a CONSTRUCT or DESCRIBE answer is a graph, not a table: expected table (Turtle) or json (JSON-LD)",
        ],
        &[],
    );
    // A decimal in a table as a person reads it; every digit in CSV.
    let division = "SELECT (11/18 AS ?x) (-0.0 AS ?z) WHERE {}";
    let table = afford_in(dir.path(), &["query", "-e", division]);
    ok(&table);
    assert!(table.stdout.contains("0.6111  0"), "{}", table.stdout);
    let csv = afford_in(dir.path(), &["query", "-e", division, "--format", "csv"]);
    ok(&csv);
    assert!(
        csv.stdout.contains("0.611111111111111111"),
        "{}",
        csv.stdout
    );
    // Every description in the list is a whole sentence.
    let list = afford_in(dir.path(), &["query", "--list"]);
    ok(&list);
    for line in list.stdout.lines() {
        assert!(line.trim_end().ends_with(['.', '?']), "cut: {line}");
    }
}
