//! One shape for every command (issue 25): the same object lookup, `--data KB` wherever a
//! knowledge base is read, flags without effect refused and missing ones named; the ontology's
//! source said and replaceable file by file; `init`, `query --show`, the manual pages.

use crate::util::{Outputs, afford, afford_in, assert_bad_input, data, ok, outside, root};
use std::path::Path;

/// The last line of a run's standard error.
fn last_line(stderr: &str) -> &str {
    stderr.lines().last().unwrap_or_default()
}

#[test]
fn vote_and_explain_find_an_object_of_any_catalogue_or_of_the_one_given() {
    let vote = afford(&["vote", "--object", "chips-can"]);
    ok(&vote);
    assert!(
        vote.stdout.starts_with("object chips-can · terms"),
        "{}",
        vote.stdout
    );
    let explain = afford(&["explain", "--object", "chips-can", "--approach", "voting"]);
    ok(&explain);
    assert!(
        explain.stdout.starts_with("object chips-can (cylinder, "),
        "{}",
        explain.stdout
    );
    // A file of one's own: its objects are loaded beside the ontology and looked up there.
    let bottle = data("two_litre_bottle.ttl");
    let own = afford(&["explain", "--object", "coke-2l", "--objects", &bottle]);
    ok(&own);
    assert!(
        own.stdout
            .starts_with("object coke-2l: shape cylinder, size large"),
        "{}",
        own.stdout
    );
    let vote = afford(&[
        "vote",
        "--object",
        "coke-2l",
        "--objects",
        &bottle,
        "--format",
        "json",
    ]);
    ok(&vote);
    assert!(
        vote.stdout.contains("\"object\": \"coke-2l\""),
        "{}",
        vote.stdout
    );
    // With a catalogue named, the object must be one of it.
    let run = afford(&["vote", "--object", "chips-can", "--objects", "lab"]);
    assert_eq!(run.status, 2, "{}", run.stderr);
    assert!(
        run.stderr
            .starts_with("afford: unknown object 'chips-can': expected one of coke-large, "),
        "{}",
        run.stderr
    );
}

#[test]
fn verify_and_disagree_take_their_knowledge_base_as_data() {
    let kb = data("refuted_claim.ttl");
    let positional = afford(&["verify", &kb, "--fail-on", "none"]);
    let flag = afford(&["verify", "--data", &kb, "--fail-on", "none"]);
    ok(&flag);
    assert_eq!(positional.stdout, flag.stdout);
    let disagree = afford(&["disagree", &data("lucky_success.ttl"), "--fail-on", "none"]);
    ok(&disagree);
    let by_flag = afford(&[
        "disagree",
        "--data",
        &data("lucky_success.ttl"),
        "--fail-on",
        "none",
    ]);
    assert_eq!(disagree.stdout, by_flag.stdout);
    assert_bad_input(
        &afford(&["disagree"]),
        &[
            "afford: disagree: expected a knowledge base: --data KB (or KB as an argument), as experiment --save-kb or dataset --ttl writes it",
        ],
        &[],
    );
    assert_bad_input(
        &afford(&["verify"]),
        &["afford: verify: expected a knowledge base: --data KB (or KB as an argument)"],
        &[],
    );
}

#[test]
fn a_missing_flag_is_named() {
    assert_bad_input(
        &afford(&["experiment", "--train", "lab"]),
        &["afford: the following required arguments were not provided: --test <NAME|FILE>"],
        &[],
    );
    assert_bad_input(
        &afford(&["experiment", "--robots", "2"]),
        &["afford: the following required arguments were not provided: --endpoint <URL>"],
        &[],
    );
    assert_bad_input(
        &afford(&["experiment", "--run-id", "a"]),
        &["afford: the following required arguments were not provided: --endpoint <URL>"],
        &[],
    );
    assert_bad_input(
        &afford(&["figures", "--rerun", "3"]),
        &["afford: the following required arguments were not provided: --check <DIR>"],
        &[],
    );
    assert_bad_input(
        &afford(&["figures", "--only", "ontology"]),
        &["afford: the following required arguments were not provided: --check <DIR>"],
        &[],
    );
    assert_bad_input(
        &afford(&[
            "simulate",
            "--object",
            "coke-small",
            "--region",
            "top",
            "--force",
            "large",
            "--position-noise",
            "0.01",
        ]),
        &["afford: the following required arguments were not provided: --noise-seed <N>"],
        &[],
    );
}

#[test]
fn a_flag_without_effect_is_refused_and_one_of_several_approaches_says_so() {
    let out = Outputs::new();
    let curve = out.path("curve.csv");
    assert_bad_input(
        &afford(&[
            "experiment",
            "--trials",
            "2",
            "--episodes",
            "4",
            "--out",
            &curve,
        ]),
        &[
            "afford: --episodes without --noise 1-3: the nominal world simulates each object and grasp once; a bank of episodes is drawn from only in a noisy world",
        ],
        &[&curve],
    );
    assert_bad_input(
        &afford(&[
            "experiment",
            "--trials",
            "2",
            "--terms",
            "G",
            "--out",
            &curve,
        ]),
        &[
            "afford: --terms with --approach ontology: --terms applies to voting alone, which is not run",
        ],
        &[&curve],
    );
    assert_bad_input(
        &afford(&[
            "experiment",
            "--trials",
            "2",
            "--approach",
            "ontology",
            "--ties",
            "first",
        ]),
        &[
            "afford: --ties with --approach ontology: --ties applies to voting alone, which is not run",
        ],
        &[],
    );
    assert_bad_input(
        &afford(&[
            "experiment",
            "--trials",
            "2",
            "--approach",
            "voting",
            "--literal",
        ]),
        &[
            "afford: --literal with --approach voting: --literal applies to ontology alone, which is not run",
        ],
        &[],
    );
    assert_bad_input(
        &afford(&["explain", "--object", "coke-small", "--terms", "G"]),
        &["afford: --terms with --approach ontology: --terms applies to the voting approach alone"],
        &[],
    );
    // Among several approaches the flag applies to its own, and a note says so.
    let both = afford(&[
        "experiment",
        "--trials",
        "2",
        "--approach",
        "ontology,voting",
        "--terms",
        "G",
        "--format",
        "csv",
    ]);
    ok(&both);
    assert!(
        both.stderr
            .starts_with("afford: note: --terms applies to voting only (not ontology)\n"),
        "{}",
        both.stderr
    );
    let voting_alone = afford(&[
        "experiment",
        "--trials",
        "2",
        "--approach",
        "voting",
        "--terms",
        "G",
        "--format",
        "csv",
    ]);
    let voting_rows: Vec<&str> = voting_alone
        .stdout
        .lines()
        .filter(|l| l.ends_with(",voting"))
        .collect();
    let both_rows: Vec<&str> = both
        .stdout
        .lines()
        .filter(|l| l.ends_with(",voting"))
        .collect();
    assert_eq!(voting_rows, both_rows);
}

#[test]
fn a_run_ends_saying_which_ontology_and_queries_it_used() {
    let dir = outside();
    let run = afford_in(dir.path(), &["objects", "--format", "csv"]);
    ok(&run);
    assert_eq!(
        last_line(&run.stderr),
        "afford: ontology embedded (grasping.ttl, objects.ttl, ycb.ttl, hands.ttl) · queries embedded"
    );
    // From the project root: its ontology/ and queries/ folders.
    let here = afford(&["objects", "--format", "csv"]);
    assert_eq!(
        last_line(&here.stderr),
        "afford: ontology ontology/grasping.ttl, ontology/hands.ttl, ontology/objects.ttl, ontology/ycb.ttl · queries queries/ (over the embedded)"
    );
    assert_eq!(run.stdout, here.stdout);
}

#[test]
fn a_copied_objects_file_replaces_the_shipped_one() {
    let dir = outside();
    let shipped = std::fs::read_to_string(root().join("ontology/objects.ttl")).unwrap();
    // The copy without the medium salt box: its block runs from its name to the next object's.
    let start = shipped
        .find(":saltbox-medium a owl:NamedIndividual")
        .unwrap();
    let end = shipped
        .find(":saltbox-large a owl:NamedIndividual")
        .unwrap();
    let copy = format!("{}{}", &shipped[..start], &shipped[end..]);
    std::fs::write(dir.path().join("objects.ttl"), &copy).unwrap();
    let run = afford_in(
        dir.path(),
        &[
            "objects",
            "--ontology",
            "objects.ttl",
            "--objects",
            "lab",
            "--format",
            "csv",
        ],
    );
    ok(&run);
    assert!(!run.stdout.contains("saltbox-medium"), "{}", run.stdout);
    assert_eq!(run.stdout.lines().count(), 1 + 8, "{}", run.stdout);
    assert_eq!(
        last_line(&run.stderr),
        "afford: ontology embedded grasping.ttl, embedded ycb.ttl, embedded hands.ttl, objects.ttl (in place of ontology/objects.ttl) · queries embedded"
    );
    // An error in the copy is reported against the copy.
    let broken = shipped.replacen("g:mass 0.54", "g:mass \"heavy\"", 1);
    assert_ne!(broken, shipped);
    std::fs::write(dir.path().join("objects.ttl"), &broken).unwrap();
    let line = broken
        .lines()
        .position(|l| l.contains("\"heavy\""))
        .unwrap()
        + 1;
    let run = afford_in(dir.path(), &["objects", "--ontology", "objects.ttl"]);
    assert_eq!(run.status, 2, "{}", run.stderr);
    assert!(
        run.stderr
            .starts_with(&format!("afford: objects.ttl:{line}: ")),
        "{}",
        run.stderr
    );
    assert!(!run.stderr.contains("embedded:"), "{}", run.stderr);
}

#[test]
fn an_unrelated_ontology_folder_is_not_read_and_the_run_says_so() {
    let dir = outside();
    let folder = dir.path().join("ontology");
    std::fs::create_dir(&folder).unwrap();
    std::fs::write(
        folder.join("pizza.ttl"),
        "@prefix owl: <http://www.w3.org/2002/07/owl#> .\n<https://example.org/pizza> a owl:Ontology .\n",
    )
    .unwrap();
    let run = afford_in(
        dir.path(),
        &["objects", "--objects", "lab", "--format", "csv"],
    );
    ok(&run);
    assert_eq!(run.stdout.lines().count(), 1 + 9, "{}", run.stdout);
    assert!(
        last_line(&run.stderr).ends_with(
            "· queries embedded · ./ontology/ not read: none of its 1 ontology file(s) names https://w3id.org/afford/grasping (give it with --ontology to load it beside afford's)"
        ),
        "{}",
        run.stderr
    );
}

#[test]
fn init_writes_the_shipped_files_that_then_give_the_default_results() {
    let dir = outside();
    let project = dir.path().join("mine");
    let init = afford_in(dir.path(), &["init", "mine"]);
    ok(&init);
    for name in ["grasping.ttl", "objects.ttl", "ycb.ttl", "hands.ttl"] {
        assert_eq!(
            std::fs::read(project.join("ontology").join(name)).unwrap(),
            std::fs::read(root().join("ontology").join(name)).unwrap(),
            "{name}"
        );
    }
    assert_eq!(
        std::fs::read(project.join("queries/voting/votes.rq")).unwrap(),
        std::fs::read(root().join("queries/voting/votes.rq")).unwrap()
    );
    // A second init writes nothing over what is there.
    let again = afford_in(dir.path(), &["init", "mine"]);
    assert_eq!(again.status, 2, "{}", again.stderr);
    assert!(
        again
            .stderr
            .starts_with("afford: init: mine/ontology/grasping.ttl, "),
        "{}",
        again.stderr
    );
    let args = [
        "experiment",
        "--approach",
        "ontology,voting",
        "--trials",
        "5",
        "--format",
        "csv",
    ];
    let default = afford_in(dir.path(), &args);
    let mut own_args = args.to_vec();
    own_args.extend(["--ontology", "mine/ontology", "--queries", "mine/queries"]);
    let own = afford_in(dir.path(), &own_args);
    ok(&own);
    assert_eq!(default.stdout, own.stdout);
    assert!(
        last_line(&own.stderr).ends_with("· queries mine/queries/ (over the embedded)"),
        "{}",
        own.stderr
    );
}

#[test]
fn query_show_prints_a_shipped_query() {
    let dir = outside();
    let run = afford_in(dir.path(), &["query", "--show", "queries/voting/votes.rq"]);
    ok(&run);
    assert_eq!(
        run.stdout,
        std::fs::read_to_string(root().join("queries/voting/votes.rq")).unwrap()
    );
    let short = afford_in(dir.path(), &["query", "--show", "voting/votes.rq"]);
    assert_eq!(short.stdout, run.stdout);
    let unknown = afford_in(dir.path(), &["query", "--show", "voting/vote.rq"]);
    assert_eq!(unknown.status, 2, "{}", unknown.stderr);
    assert!(
        unknown.stderr.contains("(did you mean 'voting/votes.rq'?)"),
        "{}",
        unknown.stderr
    );
}

#[test]
fn man_writes_a_page_for_every_subcommand_the_top_page_names() {
    let dir = outside();
    let run = afford_in(dir.path(), &["man", "--out-dir", "man"]);
    ok(&run);
    let top = std::fs::read_to_string(dir.path().join("man/afford.1")).unwrap();
    for sub in ["experiment", "verify", "disagree", "init", "query", "man"] {
        assert!(
            top.contains(&format!("afford\\-{sub}(1)")),
            "{sub} not named in afford(1)"
        );
        let page = dir.path().join(format!("man/afford-{sub}.1"));
        let text = std::fs::read_to_string(&page).unwrap_or_else(|_| panic!("{}", page.display()));
        assert!(
            text.starts_with(".ie \\n(.g .ds Aq") || text.contains(".TH"),
            "{text}"
        );
    }
    let printed = afford_in(dir.path(), &["man", "experiment"]);
    ok(&printed);
    assert_eq!(
        printed.stdout,
        std::fs::read_to_string(dir.path().join("man/afford-experiment.1")).unwrap()
    );
    assert!(!Path::new(&dir.path().join("man/afford-help.1")).exists());
}

#[test]
fn a_hand_named_by_its_first_word_gets_a_suggestion() {
    let run = afford(&["dataset", "--hand", "franka"]);
    assert_eq!(run.status, 2, "{}", run.stderr);
    assert!(
        run.stderr
            .trim_end()
            .ends_with("(did you mean 'franka-hand'?)"),
        "{}",
        run.stderr
    );
    let run = afford(&["dataset", "--objects", "yvb"]);
    assert!(
        run.stderr.trim_end().ends_with("(did you mean 'ycb'?)"),
        "{}",
        run.stderr
    );
}

#[test]
fn the_timing_line_is_the_developers_behind_verbose() {
    let plain = afford(&["experiment", "--trials", "2"]);
    ok(&plain);
    assert!(!plain.stdout.contains("µs per attempt"), "{}", plain.stdout);
    let verbose = afford(&["experiment", "--trials", "2", "--verbose"]);
    ok(&verbose);
    assert!(
        verbose
            .stdout
            .contains("µs per attempt (thread time): choose "),
        "{}",
        verbose.stdout
    );
}
