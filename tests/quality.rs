//! Grasp quality from contacts: `afford dataset`'s columns and report, `afford simulate`'s line.

use crate::util::afford;

#[test]
fn dataset_has_epsilon_and_volume_columns_and_reports_the_auc() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("dataset.csv");
    let run = afford(&["dataset", "--out", csv.to_str().unwrap()]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut rows = csv::Reader::from_reader(text.as_bytes());
    let header = rows.headers().unwrap().clone();
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (epsilon, volume, outcome, region) = (
        column("epsilon"),
        column("volume"),
        column("outcome"),
        column("region"),
    );
    let records: Vec<csv::StringRecord> = rows.records().map(|r| r.unwrap()).collect();
    assert_eq!(records.len(), 144);
    for record in &records {
        let (e, v): (f64, f64) = (
            record[epsilon].parse().unwrap(),
            record[volume].parse().unwrap(),
        );
        assert!(e >= 0.0 && v >= 0.0, "{record:?}");
        // An episode that never reached the squeeze has no contacts: no wrench space.
        if &record[outcome] == "position_error" {
            assert_eq!((e, v), (0.0, 0.0), "{record:?}");
        }
    }
    // A side grasp of a salt box's middle presses two flat faces: force closure.
    let salt = records
        .iter()
        .find(|r| &r[0] == "saltbox-small" && &r[region] == "middle")
        .unwrap();
    assert!(salt[epsilon].parse::<f64>().unwrap() > 0.1, "{salt:?}");
    let auc = run
        .stdout
        .lines()
        .find(|l| l.starts_with("epsilon predicts the lift: ROC AUC "))
        .unwrap_or_else(|| panic!("{}", run.stdout));
    assert!(auc.contains("over 144 episodes"), "{auc}");
    let value: f64 = auc["epsilon predicts the lift: ROC AUC ".len()..]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((0.5..=1.0).contains(&value), "{auc}");
    assert!(
        run.stdout.contains("too little force for the weight"),
        "{}",
        run.stdout
    );
}

#[test]
fn simulate_prints_the_grasp_quality() {
    let run = afford(&[
        "simulate",
        "--object",
        "saltbox-small",
        "--region",
        "middle",
        "--force",
        "large",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let line = run
        .stdout
        .lines()
        .find(|l| l.starts_with("quality"))
        .unwrap_or_else(|| panic!("{}", run.stdout));
    assert!(
        line.contains("epsilon 0.1") && line.contains("contacts at the squeeze"),
        "{line}"
    );
    // No squeeze, no contacts: a bottom grasp of the small box is out of reach.
    let run = afford(&[
        "simulate",
        "--object",
        "saltbox-small",
        "--region",
        "bottom",
        "--force",
        "large",
    ]);
    assert!(
        run.stdout
            .contains("epsilon 0.0000 · volume 0.000000 (0 contacts"),
        "{}",
        run.stdout
    );
}
