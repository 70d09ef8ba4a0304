use crate::util::{
    Outputs, afford, assert_bad_input, assert_rows_are_whole_attempt_counts, curve_rows,
};

#[test]
fn simulate_prints_outcome_and_renders() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("episode.svg");
    let run = afford(&[
        "simulate",
        "--object",
        "saltbox-medium",
        "--region",
        "middle",
        "--force",
        "large",
        "--render",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(
        run.stdout.contains("outcome        success"),
        "{}",
        run.stdout
    );
    let drawing = std::fs::read_to_string(&svg).unwrap();
    assert!(
        drawing.starts_with("<svg"),
        "{}",
        &drawing[..60.min(drawing.len())]
    );
}

#[test]
fn dataset_csv_has_the_design_columns_and_144_rows() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("dataset.csv");
    let run = afford(&["dataset", "--out", csv.to_str().unwrap()]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with(
        "object,shape,size,region,force,force_newtons,mass_kg,friction,outcome,lift_height_m,slip_m,peak_force_n"
    ));
    assert_eq!(lines.len(), 145);
}

#[test]
fn experiment_csv_is_the_same_on_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let mut outputs = Vec::new();
    for threads in ["1", "2"] {
        let csv = dir.path().join(format!("curve-{threads}.csv"));
        let run = afford(&[
            "experiment",
            "--approach",
            "ontology",
            "--trials",
            "6",
            "--seed",
            "7",
            "--threads",
            threads,
            "--out",
            csv.to_str().unwrap(),
        ]);
        assert_eq!(run.status, 0, "{}", run.stderr);
        outputs.push(std::fs::read(&csv).unwrap());
    }
    assert_eq!(outputs[0], outputs[1]);
    let text = String::from_utf8(outputs.remove(0)).unwrap();
    assert!(
        text.starts_with("position,mean_attempts,ci95_low,ci95_high,trials,cap_hits,approach\n")
    );
    assert_eq!(text.lines().count(), 10);
}

#[test]
fn oracle_needs_one_attempt_everywhere() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("oracle.csv");
    let run = afford(&[
        "experiment",
        "--approach",
        "oracle",
        "--trials",
        "20",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(run.stdout.contains("approach oracle"), "{}", run.stdout);
    assert!(run.stdout.contains("cap_hits 0"), "{}", run.stdout);
    let text = std::fs::read_to_string(&csv).unwrap();
    for line in text.lines().skip(1) {
        assert!(line.contains(",1.0000,1.0000,1.0000,20,0,oracle"), "{line}");
    }
}

/// A 2 l bottle added to the lab is lifted by no grasp (two 20 N pads at µ 0.5 hold less than
/// its weight): each of its visits ends at the cap, counts as the cap, and the run names it.
#[test]
fn an_object_no_grasp_lifts_ends_by_the_cap_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("oracle.csv");
    let heavy = crate::util::data("two_litre_bottle.ttl");
    let run = afford(&[
        "experiment",
        "--approach",
        "oracle",
        "--ontology",
        "ontology",
        "--ontology",
        &heavy,
        "--trials",
        "20",
        "--cap",
        "16",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(run.stdout.contains("cap_hits 20"), "{}", run.stdout);
    assert!(
        run.stdout
            .contains("visits ended at the cap without a success: coke-2l (20)"),
        "{}",
        run.stdout
    );
    // Ten positions; the mean at each is 1 + 15 × (share of trials with the bottle there).
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 11);
    for line in text.lines().skip(1) {
        let fields: Vec<&str> = line.split(',').collect();
        let mean: f64 = fields[1].parse().unwrap();
        let capped: f64 = fields[5].parse().unwrap();
        let expected = 1.0 + 15.0 * capped / 20.0;
        assert!((mean - expected).abs() < 1e-9, "{line}");
    }
}

/// Regression pin: seed 3, 20 trials, cap 16, on the shipped lab, the exact figures this build
/// produced. It catches any change to the simulator, the rules, the policy or the RNG streams; it
/// says nothing about whether the figures are right (tests/learning.rs does, statistically).
/// Re-pin after an intended change, saying why. Beside it, the independent part: every row is
/// the mean and normal interval of 20 whole attempt counts, and no visit hit the cap.
#[test]
fn ontology_curve_with_fixed_seed() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("curve.csv");
    let run = afford(&[
        "experiment",
        "--approach",
        "ontology",
        "--trials",
        "20",
        "--seed",
        "3",
        "--cap",
        "16",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(run.stdout.contains("cap_hits 0"), "{}", run.stdout);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(
        text,
        "position,mean_attempts,ci95_low,ci95_high,trials,cap_hits,approach\n\
         1,2.5000,1.6500,3.5500,20,0,ontology\n\
         2,1.9500,1.3500,2.6500,20,0,ontology\n\
         3,2.1500,1.4500,3.0000,20,0,ontology\n\
         4,1.8500,1.0500,2.9000,20,0,ontology\n\
         5,1.2000,1.0000,1.4500,20,0,ontology\n\
         6,1.1000,1.0000,1.3000,20,0,ontology\n\
         7,1.3500,1.0000,1.8000,20,0,ontology\n\
         8,1.2500,1.0000,1.6000,20,0,ontology\n\
         9,2.0000,1.2500,3.0500,20,0,ontology\n"
    );
    assert_rows_are_whole_attempt_counts(&curve_rows(&text));
}

#[test]
fn vote_table_on_a_saved_knowledge_base() {
    let dir = tempfile::tempdir().unwrap();
    let kb = dir.path().join("kb.ttl");
    crate::util::save_trial("voting", kb.to_str().unwrap());
    let run = afford(&[
        "vote",
        "--object",
        "saltbox-small",
        "--data",
        kb.to_str().unwrap(),
        "--ties",
        "first",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(run.stdout.contains("terms G+Sh+Sz+ShSz"), "{}", run.stdout);
    assert!(run.stdout.contains("chosen: "), "{}", run.stdout);
    // 16 grasps in the table.
    for region in ["bottom", "middle", "top", "above"] {
        assert!(run.stdout.matches(region).count() >= 4, "{}", run.stdout);
    }
}

#[test]
fn bad_terms_are_refused_with_the_valid_names() {
    let outputs = Outputs::new();
    let (csv, kb) = (outputs.path("curve.csv"), outputs.path("kb.ttl"));
    let run = afford(&[
        "experiment",
        "--approach",
        "voting",
        "--terms",
        "G+Shape",
        "--trials",
        "1",
        "--out",
        &csv,
        "--save-kb",
        &kb,
    ]);
    assert_bad_input(
        &run,
        &[
            "afford: --terms: unknown terms 'G+Shape': expected one of G, Sh, Sz, ShSz, G+Sh, G+Sz, G+ShSz, Sh+Sz, Sh+ShSz, Sz+ShSz, G+Sh+Sz, G+Sh+ShSz, G+Sz+ShSz, Sh+Sz+ShSz, G+Sh+Sz+ShSz",
        ],
        &[&csv, &kb],
    );
    outputs.assert_empty();
}

#[test]
fn two_approaches_print_two_curves() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("curves.csv");
    let run = afford(&[
        "experiment",
        "--approach",
        "ontology,voting",
        "--trials",
        "4",
        "--cap",
        "16",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(run.stdout.contains("approach ontology"), "{}", run.stdout);
    assert!(
        run.stdout.contains("approach voting G+Sh+Sz+ShSz"),
        "{}",
        run.stdout
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 19);
}

#[test]
fn dataset_csv_is_the_same_on_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let mut outputs = Vec::new();
    for threads in ["1", "2"] {
        let csv = dir.path().join(format!("dataset-{threads}.csv"));
        let output = crate::util::output_within(
            std::process::Command::new(env!("CARGO_BIN_EXE_afford"))
                .args(["dataset", "--out", csv.to_str().unwrap()])
                .current_dir(crate::util::root())
                .env("RAYON_NUM_THREADS", threads),
            crate::util::CHILD_TIMEOUT,
        );
        assert!(output.status.success());
        outputs.push(std::fs::read(&csv).unwrap());
    }
    assert_eq!(outputs[0], outputs[1]);
}

/// Over the saved trial of `save_trial` (seed 3). Regression pin: which grasps that trial learned
/// (above/large on the medium bottle, the large salt box's slip at above/small) is what this
/// build produced; re-pin after an intended change. What the hybrid rules out follows from those
/// by the diagnosis (a lift error suggests more force: the region at that force and below).
#[test]
fn explain_shows_the_ontology_chain_and_the_votes() {
    let dir = tempfile::tempdir().unwrap();
    let kb = dir.path().join("kb.ttl");
    let kb = kb.to_str().unwrap();
    crate::util::save_trial("ontology", kb);
    let run = afford(&["explain", "--object", "coke-medium", "--data", kb]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(
        run.stdout
            // The 1 l bottle's shoulder fails from above since it has one: a middle grasp lifts it.
            .contains("known successes of its object type: middle/small"),
        "{}",
        run.stdout
    );
    assert!(
        run.stdout
            .contains("decision: known successful action of this object type"),
        "{}",
        run.stdout
    );
    let run = afford(&[
        "explain",
        "--object",
        "homer-small",
        "--data",
        kb,
        "--approach",
        "voting",
        "--format",
        "json",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let value: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(value["approach"], "voting");
    assert_eq!(value["grasps"].as_array().unwrap().len(), 16);
    // One form for one table: the rows are `afford vote`'s, value for value.
    let vote = afford(&[
        "vote",
        "--object",
        "homer-small",
        "--data",
        kb,
        "--format",
        "json",
    ]);
    assert_eq!(vote.status, 0, "{}", vote.stderr);
    let vote: serde_json::Value = serde_json::from_str(&vote.stdout).unwrap();
    assert_eq!(value["grasps"], vote["grasps"]);
    assert_eq!(value["chosen"], vote["chosen"]);
    // The large salt box slipped from above at small force: the diagnosis (more force) rules out
    // above at no and small force; its known success decides.
    let run = afford(&[
        "explain",
        "--object",
        "saltbox-large",
        "--data",
        kb,
        "--approach",
        "hybrid",
        "--format",
        "json",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let value: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(value["approach"], "hybrid");
    assert_eq!(
        value["ruled_out"],
        serde_json::json!(["above/none", "above/small"])
    );
    assert_eq!(value["candidates"], serde_json::json!(["above/large"]));
    assert_eq!(
        value["decision"],
        "known successful action of its object type"
    );
}

/// Regression pin: Thompson sampling in the nominal world, seed 1, 6 trials, cap 16, the exact
/// figures this build produced (a change detector, not a claim that they are right; re-pin after
/// an intended change). Independent of the pin: no visit is capped, as every lab object has a
/// grasp that lifts it, and every row is the mean and interval of 6 whole attempt counts.
#[test]
fn thompson_curve_with_fixed_seed() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("thompson.csv");
    let run = afford(&[
        "experiment",
        "--approach",
        "thompson",
        "--trials",
        "6",
        "--seed",
        "1",
        "--cap",
        "16",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(run.stdout.contains("approach thompson"), "{}", run.stdout);
    assert!(run.stdout.contains("cap_hits 0"), "{}", run.stdout);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(
        text,
        "position,mean_attempts,ci95_low,ci95_high,trials,cap_hits,approach\n\
         1,2.0000,1.3333,2.6667,6,0,thompson\n\
         2,3.3333,1.6667,5.1667,6,0,thompson\n\
         3,2.5000,1.6667,3.3333,6,0,thompson\n\
         4,1.5000,1.0000,2.1667,6,0,thompson\n\
         5,2.0000,1.1667,3.0000,6,0,thompson\n\
         6,2.3333,1.1667,3.8333,6,0,thompson\n\
         7,1.5000,1.0000,2.1667,6,0,thompson\n\
         8,1.8333,1.1667,2.8333,6,0,thompson\n\
         9,1.6667,1.1667,2.3333,6,0,thompson\n"
    );
    assert_rows_are_whole_attempt_counts(&curve_rows(&text));
}

/// Regression pin: Thompson sampling in the noisy world of level 1, seed 2, 4 trials, cap 16, 2
/// episodes per grasp to keep the bank quick, the exact figures this build produced (a change
/// detector; re-pin after an intended change). One thread gives the same; the bank's independence
/// of threads is a unit test. With 4 trials the normal interval is wide: position 4's
/// [-0.2000, 4.7000] is that of the counts 1, 1, 1, 6 (mean 2.25, s 2.5; src/experiment/curve.rs
/// checks the arithmetic) and reaches below the least possible count, 1: the formula's, not a
/// claim about attempts. Every row is checked to be such counts' mean and interval.
#[test]
fn thompson_in_a_noisy_world_with_fixed_seed() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("noisy.csv");
    let run = afford(&[
        "experiment",
        "--approach",
        "thompson",
        "--noise",
        "1",
        "--episodes",
        "2",
        "--trials",
        "4",
        "--seed",
        "2",
        "--cap",
        "16",
        "--threads",
        "2",
        "--out",
        csv.to_str().unwrap(),
        // The bank's time is a developer's figure.
        "--verbose",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(
        run.stdout.contains("noise 1 (2 episodes per grasp)"),
        "{}",
        run.stdout
    );
    assert!(
        run.stderr.contains("288 episodes simulated"),
        "{}",
        run.stderr
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(
        text,
        "position,mean_attempts,ci95_low,ci95_high,trials,cap_hits,approach\n\
         1,3.2500,1.0000,7.0000,4,0,thompson\n\
         2,2.0000,1.0000,4.0000,4,0,thompson\n\
         3,1.7500,1.0000,3.2500,4,0,thompson\n\
         4,2.7500,1.0000,4.7500,4,0,thompson\n\
         5,1.2500,1.0000,1.7500,4,0,thompson\n\
         6,2.5000,1.2500,4.2500,4,0,thompson\n\
         7,1.2500,1.0000,1.7500,4,0,thompson\n\
         8,3.0000,2.0000,4.2500,4,0,thompson\n\
         9,2.5000,1.0000,4.0000,4,0,thompson\n"
    );
    assert_rows_are_whole_attempt_counts(&curve_rows(&text));
}

#[test]
fn noise_level_out_of_range_is_bad_input() {
    for level in ["7", "one"] {
        let outputs = Outputs::new();
        let csv = outputs.path("curve.csv");
        let run = afford(&[
            "experiment",
            "--approach",
            "thompson",
            "--noise",
            level,
            "--trials",
            "1",
            "--out",
            &csv,
        ]);
        assert_bad_input(
            &run,
            &[&format!(
                "afford: --noise {level}: expected a level from 0 (nominal) to 3"
            )],
            &[&csv],
        );
        outputs.assert_empty();
    }
}

/// `afford figures` end to end on a tiny budget: every chart as SVG and PNG, the CSVs, and a
/// report that compares the hybrid with the others in each world.
#[test]
fn figures_writes_every_chart_and_the_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("figures");
    let run = afford(&[
        "figures",
        "--trials",
        "2",
        "--episodes",
        "1",
        "--out-dir",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    for name in [
        "fig4a",
        "fig4b",
        "fig4c",
        "fig7",
        "variants",
        "approaches",
        "hybrid",
        "noise2",
        "noise",
        "hands",
        "transfer",
    ] {
        let svg = std::fs::read_to_string(out.join(format!("{name}.svg"))).unwrap();
        assert!(svg.starts_with("<svg"), "{name}");
        let png = std::fs::read(out.join(format!("{name}.png"))).unwrap();
        assert_eq!(&png[..4], b"\x89PNG", "{name}");
    }
    // A short summary on stdout, each figure's title and files; the report is in report.md.
    let lines: Vec<&str> = run.stdout.lines().collect();
    assert_eq!(lines.len(), 2 * 11 + 1, "{}", run.stdout);
    assert!(
        lines[22]
            .starts_with("11 figures; the report, with each curve's table and the comparisons: "),
        "{}",
        run.stdout
    );
    assert!(!run.stdout.contains('|'), "{}", run.stdout);
    // Staged beside the folder and renamed into place: nothing else is left beside it.
    let beside: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(beside.len(), 1);
    let noise = std::fs::read_to_string(out.join("noise.svg")).unwrap();
    assert!(noise.contains("noise level (0: nominal)"));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("## The hybrid against the others"),
        "{report}"
    );
    for line in [
        "- Nominal world: hybrid",
        "- Noise level 1:",
        "- Noise level 3:",
    ] {
        assert!(report.contains(line), "{line}\n{report}");
    }
    let csvs = std::fs::read_dir(&out)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "csv")
        })
        .count();
    // 8 voting term sets, the 10× curve, ties first and no repeat; 2 ontology, random, oracle,
    // thompson, 6 hybrid, and the five approaches at noise 1-3; ontology, voting, hybrid and
    // random with the two other hands; ontology, voting and hybrid on lab then ycb and on ycb
    // alone: each distinct curve once.
    assert_eq!(csvs, 11 + 2 + 1 + 1 + 1 + 6 + 15 + 4 * 2 + 3 * 2, "{csvs}");
}
