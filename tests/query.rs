use crate::util::{Outputs, afford, assert_bad_input, data};

#[test]
fn objects_with_shapes_and_sizes() {
    let run = afford(&[
        "query",
        "queries/objects_with_shapes_and_sizes.rq",
        "--format",
        "csv",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let lines: Vec<&str> = run.stdout.lines().collect();
    assert_eq!(lines[0], "object,type,shape,size,mass,catalogue");
    // The lab's nine, then the YCB catalogue's thirteen.
    assert_eq!(lines.len(), 23, "{}", run.stdout);
    assert!(lines.contains(
        &"https://w3id.org/afford/objects#coke-small,Coke bottle,cylinder,small,0.54,lab"
    ));
    assert!(
        lines.contains(
            &"https://w3id.org/afford/objects#homer-large,Homer toy,complex,large,0.9,lab"
        )
    );
    assert!(lines.contains(
        &"https://w3id.org/afford/ycb#master-chef-can,Master chef can,cylinder,medium,0.414,ycb"
    ));
}

#[test]
fn grasp_actions_are_the_sixteen_in_design_order() {
    let run = afford(&["query", "queries/grasp_actions.rq", "--format", "tsv"]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let lines: Vec<&str> = run.stdout.lines().collect();
    assert_eq!(lines.len(), 17, "{}", run.stdout);
    assert_eq!(lines[0], "?region\t?force\t?forceLevel");
    assert!(
        lines[1].starts_with("\"bottom\"@en\t\"none\"@en\t1"),
        "{}",
        lines[1]
    );
    assert!(
        lines[16].starts_with("\"above\"@en\t\"large\"@en\t5"),
        "{}",
        lines[16]
    );
}

#[test]
fn ask_and_json() {
    let run = afford(&[
        "query",
        "-e",
        "ASK { <https://w3id.org/afford/objects#coke-small> ?p ?o }",
        "--format",
        "json",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(run.stdout.contains("\"boolean\":true"), "{}", run.stdout);
}

#[test]
fn construct_prints_turtle() {
    let run = afford(&[
        "query",
        "-e",
        "PREFIX g: <https://w3id.org/afford/grasping#> CONSTRUCT { ?o g:hasShape ?s } WHERE { ?o g:hasShape ?s }",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(
        run.stdout.contains("obj:coke-small g:hasShape g:cylinder"),
        "{}",
        run.stdout
    );
}

#[test]
fn sparql_syntax_error_has_position() {
    let file = data("syntax_error.rq");
    let run = afford(&["query", &file]);
    // What stands there and what could, in words: not the parser's list of tokens.
    let line = format!(
        "afford: {file}:4:1: SPARQL syntax error: found '}}': expected a term: a variable, an IRI, a prefixed name, a literal or a blank node"
    );
    assert_bad_input(&run, &[&line], &[]);
    assert!(run.stdout.is_empty(), "{}", run.stdout);
}

#[test]
fn query_file_that_does_not_exist() {
    let run = afford(&["query", "queries/no_such_query.rq"]);
    assert_bad_input(
        &run,
        &[
            "afford: queries/no_such_query.rq: cannot read: no such file, and no shipped query of that name: expected a file, '-' for standard input, or a name from `afford query --list`",
        ],
        &[],
    );
    assert!(run.stdout.is_empty(), "{}", run.stdout);
}

#[test]
fn update_is_refused() {
    let file = data("update.rq");
    let run = afford(&["query", &file]);
    assert_bad_input(
        &run,
        &[&format!(
            "afford: {file}: this is a SPARQL update; afford query is read-only (expected SELECT, ASK, CONSTRUCT or DESCRIBE)"
        )],
        &[],
    );
    assert!(run.stdout.is_empty(), "{}", run.stdout);
}

#[test]
fn export_rdf_xml_loads_back_with_the_same_triples() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("store.owl");
    let run = afford(&["export", "--out", out.to_str().unwrap()]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.starts_with("<?xml"), "{}", &text[..80.min(text.len())]);
    // The exported file is a whole ontology: check reads it as RDF/XML.
    let run = afford(&["check", out.to_str().unwrap()]);
    assert_eq!(run.status, 0, "{}{}", run.stdout, run.stderr);
    assert!(run.stdout.contains("RDF/XML"), "{}", run.stdout);
    // The export keeps the catalogues apart: each object still names its catalogue's ontology.
    assert!(
        run.stdout.contains("22 objects") && run.stdout.contains("catalogues: lab 9, ycb 13"),
        "{}",
        run.stdout
    );
}

/// The example questions over one saved trial (ontology approach, seed 3, cap 16). Regression
/// pin: the figures this build's simulator and policy gave: 17 attempts, 8 failures (the large
/// salt box slips from an above grasp at small force, and 7 grasps of the bottles fail: 5 from
/// above, where the fingertips close on the shoulder, one at no force and one at small force on
/// the 1.25 l bottle); re-pin after an intended change. Beside it, what follows from the protocol
/// whatever the pin: each of the 9 visits ends at its first success (none is capped), so the
/// attempts are 9 plus the failures, and 9 of them succeed.
#[test]
fn example_queries_over_a_saved_knowledge_base() {
    let dir = tempfile::tempdir().unwrap();
    let kb = dir.path().join("kb.ttl");
    let kb = kb.to_str().unwrap();
    crate::util::save_trial("ontology", kb);
    let csv = |query: &str| {
        let run = afford(&["query", query, "--data", kb, "--format", "csv"]);
        assert_eq!(run.status, 0, "{}", run.stderr);
        run.stdout.replace("\r\n", "\n")
    };
    assert_eq!(
        csv("queries/examples/failures_by_kind.rq"),
        "failure,attempts\ngrasp error,7\nlift error,1\n"
    );
    let types = csv("queries/examples/learned_object_types.rq");
    assert_eq!(types.lines().count(), 10, "{types}");
    assert!(
        types.contains("https://w3id.org/afford/learned#BoxLarge,box,large,2,"),
        "{types}"
    );
    assert_eq!(
        csv("queries/examples/success_rate_by_region.rq"),
        "region,attempts,successes,rate\nbottom,1,0,0\nmiddle,4,3,0.75\nabove,12,6,0.5\n"
    );
    let by_force = csv("queries/examples/success_rate_by_force.rq");
    assert_eq!(
        by_force,
        "force,attempts,successes,rate\nnone,2,0,0\nsmall,8,5,0.625\nmedium,1,0,0\nlarge,6,4,0.666666666666666666\n"
    );
    // Independent of the pin: attempts = visits + failures, successes = visits.
    let failures: usize = csv("queries/examples/failures_by_kind.rq")
        .lines()
        .skip(1)
        .map(|line| line.rsplit(',').next().unwrap().parse::<usize>().unwrap())
        .sum();
    let (mut attempts, mut succeeded) = (0, 0);
    for line in csv("queries/examples/success_rate_by_region.rq")
        .lines()
        .skip(1)
    {
        let cells: Vec<&str> = line.split(',').collect();
        attempts += cells[1].parse::<usize>().unwrap();
        succeeded += cells[2].parse::<usize>().unwrap();
    }
    assert_eq!((attempts, succeeded), (9 + failures, 9));
    let successes = csv("queries/examples/successful_grasps_by_object_type.rq");
    assert_eq!(successes.lines().count(), 10, "{successes}");
    assert!(
        successes.contains("learned#ComplexSmall,above,small\n"),
        "{successes}"
    );
    let shared = csv("queries/examples/object_types_sharing_a_successful_grasp.rq");
    assert!(
        shared.contains(
            "learned#ComplexLarge,https://w3id.org/afford/learned#ComplexSmall,above,small\n"
        ),
        "{shared}"
    );
}

#[test]
fn list_shows_every_example_with_its_question() {
    let run = afford(&["query", "--list"]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(
        run.stdout.contains("queries/examples/failures_by_kind.rq")
            && run
                .stdout
                .contains("How many recorded attempts failed, by kind of failure?"),
        "{}",
        run.stdout
    );
}

#[test]
fn unwritable_output_path() {
    let run = afford(&["export", "--out", "no/such/folder/store.ttl"]);
    assert_bad_input(
        &run,
        &[
            "afford: no/such/folder/store.ttl: cannot write: the folder no/such/folder does not exist",
        ],
        &["no/such/folder/store.ttl"],
    );
    assert!(!crate::util::root().join("no").exists());
}

#[test]
fn unknown_output_format_writes_nothing() {
    let outputs = Outputs::new();
    let out = outputs.path("store.txt");
    let run = afford(&["export", "--out", &out]);
    assert_bad_input(
        &run,
        &[&format!(
            "afford: {out}: unknown output format: expected .ttl (Turtle), .nt (N-Triples), .owl or .rdf (RDF/XML), .ofn (OWL functional syntax), or - (Turtle on standard output)"
        )],
        &[&out],
    );
    outputs.assert_empty();
}

/// The inferred graph an experiment's policies read (`--save-inferred`) is the one the rules give
/// its saved knowledge again (`export --only-inferred`), as N-Triples; and it is not empty.
#[test]
fn the_runs_inferred_graph_is_the_rules_over_its_saved_knowledge() {
    let outputs = Outputs::new();
    let (kb, inferred, reloaded) = (
        outputs.path("kb.ttl"),
        outputs.path("inferred.nt"),
        outputs.path("reloaded.nt"),
    );
    let run = afford(&[
        "experiment",
        "--approach",
        "ontology",
        "--trials",
        "1",
        "--seed",
        "7",
        "--cap",
        "16",
        "--outcomes",
        &data("every_failure.csv"),
        "--save-kb",
        &kb,
        "--save-inferred",
        &inferred,
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let run = afford(&[
        "export",
        "--out",
        &reloaded,
        "--data",
        &kb,
        "--only-inferred",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let lines = |path: &str| {
        let mut lines: Vec<String> = std::fs::read_to_string(path)
            .unwrap()
            .lines()
            .map(str::to_owned)
            .collect();
        lines.sort();
        lines
    };
    let during = lines(&inferred);
    assert_eq!(during, lines(&reloaded));
    // Every failure kind of the table was recorded and indexed.
    for kind in [
        "positionError",
        "graspError",
        "liftError",
        "simulationError",
    ] {
        let outcome = format!(
            "<https://w3id.org/afford/grasping#actionOutcome> <https://w3id.org/afford/grasping#{kind}> ."
        );
        assert!(during.iter().any(|l| l.ends_with(&outcome)), "no {kind}");
    }
}
