//! Every summary an experiment prints is also in its JSON and in `--summary`, with the sign of a
//! transfer said as better or worse; the curve CSV keeps its columns; `objects` says per hand and
//! region whether the hand reaches the grasp.

use crate::util::afford;

#[test]
fn a_transfers_summary_is_in_the_text_the_json_and_the_summary_file() {
    let dir = tempfile::tempdir().unwrap();
    let summary = dir.path().join("summary.json");
    let csv = dir.path().join("curve.csv");
    let common = [
        "experiment",
        "--approach",
        "voting",
        "--train",
        "lab",
        "--test",
        "ycb",
        "--trials",
        "3",
        "--seed",
        "1",
    ];
    let json = afford(
        &[
            &common[..],
            &[
                "--format",
                "json",
                "--summary",
                summary.to_str().unwrap(),
                "--out",
                csv.to_str().unwrap(),
            ],
        ]
        .concat(),
    );
    assert_eq!(json.status, 0, "{}", json.stderr);
    let printed: serde_json::Value = serde_json::from_str(&json.stdout).unwrap();
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    let transfer = &printed[0]["transfer"];
    // The summary file holds the same figures, without the points.
    assert_eq!(file[0]["transfer"], *transfer);
    assert_eq!(
        file[0]["mean_over_positions_2_to_last"],
        printed[0]["mean_over_positions_2_to_last"]
    );
    assert_eq!(file[0]["positions"], serde_json::json!([2, 22]));
    assert!(file[0].get("points").is_none());
    assert_eq!(transfer["train"], "lab");
    assert_eq!(transfer["test"], "ycb");
    assert_eq!(transfer["test_positions"], serde_json::json!([10, 22]));
    let after = transfer["test_block_after_transfer"]["mean_attempts"]
        .as_f64()
        .unwrap();
    let alone = transfer["test_block_alone"]["mean_attempts"]
        .as_f64()
        .unwrap();
    let difference = transfer["difference_after_less_alone"].as_f64().unwrap();
    assert!((difference - (after - alone)).abs() < 1e-12);
    let verdict = if difference > 0.0 { "worse" } else { "better" };
    assert_eq!(transfer["transfer_is"], verdict);
    // The CSV keeps the curve's columns alone.
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(
        text.lines().next().unwrap(),
        "position,mean_attempts,ci95_low,ci95_high,trials,cap_hits,approach"
    );
    assert_eq!(text.lines().count(), 1 + 22);
    // The text says which way the difference goes, with the same figures.
    let table = afford(&common);
    assert_eq!(table.status, 0, "{}", table.stderr);
    let more = if difference > 0.0 { "more" } else { "fewer" };
    let line = format!(
        "transfer from lab: {:.3} {more} attempts per visit than alone ({verdict})",
        difference.abs()
    );
    assert!(table.stdout.contains(&line), "{line}\n{}", table.stdout);
    assert!(
        table.stdout.contains("mean over positions 2-22: "),
        "{}",
        table.stdout
    );
}

#[test]
fn objects_says_per_hand_and_region_whether_the_hand_reaches_the_grasp() {
    let run = afford(&["objects", "--objects", "lab", "--format", "json"]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let rows: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    let coke = rows
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["object"] == "coke-medium")
        .unwrap();
    // The Franka hand opens wide enough everywhere, and its dataset gives a position error at
    // every bottom and middle grasp.
    assert_eq!(
        coke["opens_franka-hand"],
        serde_json::json!(["bottom", "middle", "top", "above"])
    );
    assert_eq!(
        coke["reaches_franka-hand"],
        serde_json::json!(["top", "above"])
    );
    assert_eq!(
        coke["reaches_barrett-bh8-282"],
        serde_json::json!(["bottom", "middle", "top", "above"])
    );
}
