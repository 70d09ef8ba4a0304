//! Bad input end to end: the whole error line, exit status 2, and no output file left behind.

use crate::util::{Outputs, afford, assert_bad_input};

/// `afford simulate` with a bad name and a picture to render: the one-line error, no picture.
fn assert_simulate_refused(object: &str, region: &str, force: &str, line: &str) {
    let outputs = Outputs::new();
    let svg = outputs.path("episode.svg");
    let run = afford(&[
        "simulate", "--object", object, "--region", region, "--force", force, "--render", &svg,
    ]);
    assert_bad_input(&run, &[line], &[&svg]);
    assert!(run.stdout.is_empty(), "{}", run.stdout);
    outputs.assert_empty();
}

#[test]
fn simulate_unknown_region_suggests_nearest() {
    assert_simulate_refused(
        "coke-small",
        "midle",
        "large",
        "afford: unknown region 'midle': expected one of bottom, middle, top, above (did you mean 'middle'?)",
    );
}

#[test]
fn simulate_unknown_object_suggests_nearest() {
    assert_simulate_refused(
        "coke-smal",
        "top",
        "large",
        "afford: unknown object 'coke-smal': expected one of coke-large, coke-medium, coke-small, homer-large, homer-medium, homer-small, saltbox-large, saltbox-medium, saltbox-small, bleach-cleanser, chips-can, cracker-box, foam-brick, gelatin-box, master-chef-can, mug, mustard-bottle, potted-meat-can, pudding-box, sugar-box, tomato-soup-can, wood-block (did you mean 'coke-small'?)",
    );
}

#[test]
fn simulate_unknown_force_suggests_nearest() {
    assert_simulate_refused(
        "coke-small",
        "top",
        "larg",
        "afford: unknown force 'larg': expected one of none, small, medium, large (did you mean 'large'?)",
    );
}

/// A command with several outputs writes all or none: a knowledge base that cannot be saved
/// leaves no curve behind either, and a dataset whose Turtle cannot be written leaves no CSV.
#[test]
fn an_output_that_cannot_be_written_leaves_none_of_the_others() {
    let outputs = Outputs::new();
    let csv = outputs.path("curve.csv");
    let run = afford(&[
        "experiment",
        "--approach",
        "oracle",
        "--trials",
        "2",
        "--out",
        &csv,
        "--save-kb",
        "no/such/folder/kb.ttl",
    ]);
    assert_bad_input(
        &run,
        &["afford: no/such/folder/kb.ttl: cannot write: the folder no/such/folder does not exist"],
        &[&csv, "no/such/folder/kb.ttl"],
    );
    let csv = outputs.path("dataset.csv");
    let run = afford(&["dataset", "--out", &csv, "--ttl", "no/such/folder/kb.ttl"]);
    assert_bad_input(
        &run,
        &["afford: no/such/folder/kb.ttl: cannot write: the folder no/such/folder does not exist"],
        &[&csv],
    );
    outputs.assert_empty();
}

/// A rule file of one's own (`--queries DIR`) that writes into the learned graph is refused before
/// anything runs: bad input, one line naming the file, nothing written.
#[test]
fn a_rule_writing_into_a_protected_graph_is_refused() {
    let queries = tempfile::tempdir().unwrap();
    std::fs::create_dir(queries.path().join("rules")).unwrap();
    let rule = queries.path().join("rules/80_overwrite.ru");
    std::fs::write(
        &rule,
        "PREFIX afford: <https://w3id.org/afford/graph/>\n\
         INSERT { GRAPH afford:learned { ?s ?p ?o } } WHERE { GRAPH afford:delta { ?s ?p ?o } }\n",
    )
    .unwrap();
    let outputs = Outputs::new();
    let (csv, kb) = (outputs.path("curve.csv"), outputs.path("kb.ttl"));
    let run = afford(&[
        "experiment",
        "--queries",
        queries.path().to_str().unwrap(),
        "--trials",
        "1",
        "--out",
        &csv,
        "--save-kb",
        &kb,
    ]);
    assert_bad_input(
        &run,
        &[&format!(
            "afford: {}: a rule may not write into <https://w3id.org/afford/graph/learned>: expected INSERT {{ GRAPH afford:next {{ ... }} }}",
            rule.display()
        )],
        &[&csv, &kb],
    );
    assert!(run.stdout.is_empty(), "{}", run.stdout);
    outputs.assert_empty();
}
