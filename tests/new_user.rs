//! What a new user meets, run as they would: the built binary from an empty folder outside the
//! repository (issue 14): the object list, output paths, the ontology checked before any run,
//! no silent fallbacks, saved knowledge that reads back.

use crate::util::{afford_in, assert_bad_input, data, ok, outside, root};
use std::path::Path;

/// A copy of the shipped ontology folder in `dir`, with `edit` applied to objects.ttl.
fn edited_ontology(dir: &Path, edit: impl Fn(String) -> String) -> String {
    let folder = dir.join("myontology");
    std::fs::create_dir(&folder).unwrap();
    for name in ["grasping.ttl", "objects.ttl", "ycb.ttl", "hands.ttl"] {
        let text = std::fs::read_to_string(root().join("ontology").join(name)).unwrap();
        let text = if name == "objects.ttl" {
            edit(text)
        } else {
            text
        };
        std::fs::write(folder.join(name), text).unwrap();
    }
    folder.display().to_string()
}

/// The line of objects.ttl that states the small coke bottle's size, 1-based.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn objects_lists_the_catalogue_with_hand_fit_in_three_formats() {
    let dir = outside();
    let table = afford_in(dir.path(), &["objects"]);
    ok(&table);
    let header = table.stdout.lines().next().unwrap();
    for column in [
        "object",
        "catalogue",
        "shape",
        "size",
        "width_m",
        "height_m",
        "mass_kg",
        "opens_barrett-bh8-282",
        "opens_robotiq-2f-85",
        "opens_franka-hand",
        "reaches_franka-hand",
    ] {
        assert!(header.contains(column), "{header}");
    }
    // The 1.25 l bottle's 90 mm body is wider than the 2F-85's 85 mm stroke; its neck is not.
    let coke = table
        .stdout
        .lines()
        .find(|l| l.starts_with("coke-large "))
        .unwrap();
    let cells: Vec<&str> = coke
        .split("  ")
        .map(str::trim)
        .filter(|c| !c.is_empty())
        .collect();
    assert_eq!(
        cells,
        [
            "coke-large",
            "lab",
            "cylinder",
            "large",
            "0.090",
            "0.090",
            "0.310",
            "1.340",
            "0.50",
            "yes",
            "yes",
            "top above",
            "top above",
            "top above",
            "top above"
        ],
        "{coke}"
    );
    assert!(table.stdout.contains("22 object(s)"), "{}", table.stdout);

    let csv = afford_in(
        dir.path(),
        &["objects", "--objects", "ycb", "--format", "csv"],
    );
    ok(&csv);
    let lines: Vec<&str> = csv.stdout.lines().collect();
    assert_eq!(lines.len(), 1 + 13, "{}", csv.stdout);
    assert!(lines[0].starts_with(
        "object,catalogue,shape,size,width_m,depth_m,height_m,mass_kg,friction,opens_"
    ));

    let json = afford_in(dir.path(), &["objects", "--format", "json"]);
    ok(&json);
    assert!(json.stdout.ends_with("]\n"));
    let value: serde_json::Value = serde_json::from_str(&json.stdout).unwrap();
    let rows = value.as_array().unwrap();
    assert_eq!(rows.len(), 22);
    let coke = rows.iter().find(|r| r["object"] == "coke-large").unwrap();
    assert_eq!(coke["mass_kg"], 1.34);
    assert_eq!(
        coke["opens_robotiq-2f-85"],
        serde_json::json!(["top", "above"])
    );
}

#[test]
fn a_bad_output_path_is_refused_before_any_work_naming_the_users_path() {
    let dir = outside();
    let file = dir.path().join("a-file");
    std::fs::write(&file, "x").unwrap();
    let under_file = file.join("x.csv").display().to_string();
    let cases: Vec<(Vec<&str>, String)> =
        vec![
        (
            vec!["experiment", "--trials", "1000", "--out", "/nonexistent/x.csv"],
            "afford: /nonexistent/x.csv: cannot write: the folder /nonexistent does not exist"
                .to_owned(),
        ),
        (
            vec!["experiment", "--trials", "1000", "--save-kb", &under_file],
            format!(
                "afford: {under_file}: cannot write: {} is not a folder",
                file.display()
            ),
        ),
        (
            vec!["dataset", "--ttl", "/nonexistent/kb.ttl"],
            "afford: /nonexistent/kb.ttl: cannot write: the folder /nonexistent does not exist"
                .to_owned(),
        ),
        (
            vec![
                "simulate", "--object", "coke-small", "--region", "top", "--force", "large",
                "--render", "/nonexistent/e.svg",
            ],
            "afford: /nonexistent/e.svg: cannot write: the folder /nonexistent does not exist"
                .to_owned(),
        ),
        (
            vec!["export", "-o", "/nonexistent/store.ttl"],
            "afford: /nonexistent/store.ttl: cannot write: the folder /nonexistent does not exist"
                .to_owned(),
        ),
    ];
    for (args, line) in cases {
        let started = std::time::Instant::now();
        let result = afford_in(dir.path(), &args);
        assert_bad_input(&result, &[&line], &[]);
        // Refused before the run: nothing printed, and far sooner than 1000 trials take.
        assert!(result.stdout.is_empty(), "{args:?}: {}", result.stdout);
        assert!(started.elapsed().as_secs() < 20, "{args:?}");
    }
    let figures = afford_in(
        dir.path(),
        &["figures", "--trials", "1000", "--out-dir", &under_file],
    );
    assert_bad_input(
        &figures,
        &[&format!(
            "afford: {under_file}: cannot write: {} is not a folder",
            file.display()
        )],
        &[],
    );
    // Nothing but the file the test made.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn dash_is_standard_output_and_files_get_the_usual_mode() {
    let dir = outside();
    let csv = afford_in(
        dir.path(),
        &[
            "experiment",
            "--approach",
            "random",
            "--trials",
            "3",
            "-o",
            "-",
        ],
    );
    ok(&csv);
    // The curve alone on standard output; the report went to standard error.
    assert!(
        csv.stdout.starts_with("position,mean_attempts,"),
        "{}",
        csv.stdout
    );
    assert_eq!(csv.stdout.lines().count(), 1 + 9, "{}", csv.stdout);
    assert!(csv.stderr.contains("approach random"), "{}", csv.stderr);

    let turtle = afford_in(dir.path(), &["export", "--out", "-"]);
    ok(&turtle);
    assert!(
        turtle.stdout.starts_with("@prefix"),
        "{}",
        &turtle.stdout[..60]
    );
    let svg = afford_in(
        dir.path(),
        &[
            "simulate",
            "--object",
            "coke-small",
            "--region",
            "top",
            "--force",
            "large",
            "--render",
            "-",
        ],
    );
    ok(&svg);
    assert!(
        svg.stdout.trim_start().starts_with("<svg"),
        "{}",
        &svg.stdout[..60]
    );
    assert!(svg.stderr.contains("outcome"), "{}", svg.stderr);

    ok(&afford_in(dir.path(), &["dataset", "--out", "set.csv"]));
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let plain = dir.path().join("plain");
        std::fs::File::create(&plain).unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&dir.path().join("set.csv")), mode(&plain));
    }
}

#[test]
fn every_command_refuses_an_ontology_check_reports() {
    let dir = outside();
    let folder = edited_ontology(dir.path(), |text| {
        text.replacen(
            "g:hasShape g:cylinder ; g:hasSize g:small ;",
            "g:hasShape g:cylinder ; g:hasSize g:smal ;",
            1,
        )
    });
    let objects = format!("{folder}/objects.ttl");
    let line = line_of(&std::fs::read_to_string(&objects).unwrap(), "g:smal");
    let expected = format!(
        "afford: {objects}:{line}: g:smal is used but not declared: expected an rdf:type such as owl:Class, owl:ObjectProperty or owl:NamedIndividual (did you mean g:small?)"
    );
    let out = dir.path().join("curve.csv").display().to_string();
    for args in [
        vec![
            "experiment",
            "--trials",
            "2",
            "--ontology",
            &folder,
            "--out",
            &out,
        ],
        vec!["dataset", "--ontology", &folder],
        vec!["vote", "--object", "coke-small", "--ontology", &folder],
        vec!["query", "-e", "ASK {}", "--ontology", &folder],
    ] {
        assert_bad_input(&afford_in(dir.path(), &args), &[&expected], &[&out]);
    }
    let check = afford_in(dir.path(), &["check", &folder]);
    assert_bad_input(
        &check,
        &[&expected, "afford: check found 1 problem(s)"],
        &[],
    );
}

#[test]
fn check_reports_a_functional_property_given_twice_and_a_value_that_is_no_number() {
    let dir = outside();
    let folder = edited_ontology(dir.path(), |text| {
        text.replacen("g:mass 0.54 ;", "g:mass 0.54 , 0.6 ;", 1)
            .replacen("g:height 0.205 ;", "g:height \"tall\" ;", 1)
    });
    let objects = format!("{folder}/objects.ttl");
    let text = std::fs::read_to_string(&objects).unwrap();
    let (mass, height) = (line_of(&text, "0.54 , 0.6"), line_of(&text, "\"tall\""));
    let run = afford_in(dir.path(), &["check", &folder]);
    assert_bad_input(
        &run,
        &[
            &format!(
                "afford: {objects}:{mass}: obj:coke-small g:mass is given 2 values (0.54, 0.6): g:mass is functional: expected one value"
            ),
            &format!(
                "afford: {objects}:{height}: obj:coke-small g:height \"tall\" is not a number: expected a number (xsd:decimal)"
            ),
            "afford: object <https://w3id.org/afford/objects#coke-small>: no g:height: expected a length in metres",
            "afford: check found 3 problem(s)",
        ],
        &[],
    );
}

#[test]
fn a_misspelt_queries_folder_or_subfolder_is_an_error_saying_what_it_found() {
    let dir = outside();
    assert_bad_input(
        &afford_in(
            dir.path(),
            &["experiment", "--trials", "1", "--queries", "qeuries"],
        ),
        &[
            "afford: qeuries: no such folder: expected a folder of SPARQL laid out like queries/ (rules/, policy/, voting/, ...)",
        ],
        &[],
    );
    let rule = dir.path().join("mine/rule");
    std::fs::create_dir_all(&rule).unwrap();
    std::fs::copy(
        root().join("queries/rules/70_diagnosis.ru"),
        rule.join("70_diagnosis.ru"),
    )
    .unwrap();
    let expected = "afford: mine/rule: a folder afford does not read: expected catalogue/, disagree/, entailment/, evidence/, examples/, policy/, remote/, rules/, thompson/, voting/ (did you mean rules/?)";
    assert_bad_input(
        &afford_in(
            dir.path(),
            &["experiment", "--trials", "1", "--queries", "mine"],
        ),
        &[expected],
        &[],
    );
    assert_bad_input(
        &afford_in(dir.path(), &["query", "--list", "--queries", "mine"]),
        &[expected],
        &[],
    );
    // A file of a fixed name misspelt is never run: refused too.
    std::fs::rename(&rule, dir.path().join("mine/rules")).unwrap();
    std::fs::create_dir(dir.path().join("mine/voting")).unwrap();
    std::fs::write(dir.path().join("mine/voting/vote.rq"), "SELECT * {}").unwrap();
    assert_bad_input(
        &afford_in(
            dir.path(),
            &["experiment", "--trials", "1", "--queries", "mine"],
        ),
        &[
            "afford: mine/voting/vote.rq: a file afford never runs: expected one of voting/votes.rq (did you mean voting/votes.rq?)",
        ],
        &[],
    );
}

#[test]
fn a_new_objects_file_alone_adds_to_the_default_ontology() {
    let dir = outside();
    std::fs::copy(data("two_litre_bottle.ttl"), dir.path().join("bottle.ttl")).unwrap();
    let list = afford_in(
        dir.path(),
        &["objects", "--ontology", "bottle.ttl", "--objects", "lab"],
    );
    ok(&list);
    assert!(list.stdout.contains("10 object(s)"), "{}", list.stdout);
    assert!(list.stdout.contains("coke-2l "), "{}", list.stdout);
    let episode = afford_in(
        dir.path(),
        &[
            "simulate",
            "--ontology",
            "bottle.ttl",
            "--object",
            "coke-2l",
            "--region",
            "middle",
            "--force",
            "large",
        ],
    );
    ok(&episode);
    assert!(
        episode.stdout.contains("object         coke-2l"),
        "{}",
        episode.stdout
    );
}

#[test]
fn several_files_declaring_an_import_are_an_error_naming_them() {
    let dir = outside();
    let grasping = root().join("ontology/grasping.ttl");
    std::fs::copy(&grasping, dir.path().join("grasping.ttl")).unwrap();
    std::fs::copy(&grasping, dir.path().join("grasping-old.ttl")).unwrap();
    std::fs::copy(data("two_litre_bottle.ttl"), dir.path().join("bottle.ttl")).unwrap();
    assert_bad_input(
        &afford_in(dir.path(), &["check", "bottle.ttl"]),
        &[
            "afford: bottle.ttl: owl:imports <https://w3id.org/afford/grasping> is declared by several files beside it: ./grasping-old.ttl, ./grasping.ttl: expected one (give the one meant as an ontology file, or map it in a catalog-v001.xml)",
        ],
        &[],
    );
}

#[test]
fn save_kb_with_several_approaches_saves_one_each_that_reads_back_with_its_objects() {
    let dir = outside();
    std::fs::copy(data("two_litre_bottle.ttl"), dir.path().join("bottle.ttl")).unwrap();
    let saved = afford_in(
        dir.path(),
        &[
            "experiment",
            "--approach",
            "ontology,voting",
            "--ontology",
            "bottle.ttl",
            "--trials",
            "1",
            "--cap",
            "4",
            "--save-kb",
            "kb.ttl",
            "--save-inferred",
            "inf.nt",
        ],
    );
    ok(&saved);
    for name in [
        "kb-ontology.ttl",
        "kb-voting.ttl",
        "inf-ontology.nt",
        "inf-voting.nt",
    ] {
        assert!(dir.path().join(name).is_file(), "{name}: {}", saved.stderr);
    }
    assert!(!dir.path().join("kb.ttl").exists());
    let kb = std::fs::read_to_string(dir.path().join("kb-voting.ttl")).unwrap();
    assert!(
        kb.contains("<https://w3id.org/afford/test/heavy>"),
        "{}",
        &kb[..800]
    );
    // The two approaches learned differently.
    assert_ne!(
        kb,
        std::fs::read_to_string(dir.path().join("kb-ontology.ttl")).unwrap()
    );

    // Read again elsewhere without --ontology: the new object comes with its file beside the KB,
    // or its absence is named.
    let later = dir.path().join("later");
    std::fs::create_dir(&later).unwrap();
    std::fs::copy(dir.path().join("kb-voting.ttl"), later.join("kb.ttl")).unwrap();
    let query = "SELECT ?o WHERE { ?o <https://w3id.org/afford/grasping#mass> 2.13 }";
    assert_bad_input(
        &afford_in(&later, &["query", "-e", query, "--data", "kb.ttl"]),
        &[
            "afford: kb.ttl: owl:imports <https://w3id.org/afford/test/heavy> cannot be resolved locally: expected a file declaring that ontology beside it, in the files given, or in a catalog-v001.xml",
        ],
        &[],
    );
    std::fs::copy(dir.path().join("bottle.ttl"), later.join("bottle.ttl")).unwrap();
    let found = afford_in(
        &later,
        &["query", "-e", query, "--data", "kb.ttl", "--format", "csv"],
    );
    ok(&found);
    assert!(found.stdout.contains("#coke-2l"), "{}", found.stdout);
}
