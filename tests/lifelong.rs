//! `experiment --protocol lifelong`: one knowledge base never emptied, its windows, its first
//! order against the paper's first trial, and a lifetime saved and resumed against the unbroken one.

use super::util::{Outputs, assert_bad_input, ok, output_within, root};
use std::process::Command;
use std::time::Duration;

/// Random without replacement's expected attempts per visit in the lab's simulated world
/// (`afford dataset` prints it: 17 / (s + 1) averaged over the nine objects).
const RANDOM_EXPECTED: f64 = 2.290;

/// Run afford from the project root with a fixed SOURCE_DATE_EPOCH, so saved knowledge bases
/// are byte for byte reproducible.
fn afford_at_epoch(args: &[&str]) -> super::util::Run {
    let output = output_within(
        Command::new(env!("CARGO_BIN_EXE_afford"))
            .args(args)
            .env("SOURCE_DATE_EPOCH", "1781000000")
            .current_dir(root()),
        Duration::from_secs(600),
    );
    super::util::Run {
        status: output.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
    }
}

/// A window row: (first visit, last visit, mean, low, high, visits, cap hits, approach).
type Row = (usize, usize, f64, f64, f64, usize, usize, String);

fn rows(csv: &str) -> Vec<Row> {
    csv.lines()
        .skip(1)
        .map(|line| {
            let c: Vec<&str> = line.split(',').collect();
            (
                c[0].parse().unwrap(),
                c[1].parse().unwrap(),
                c[2].parse().unwrap(),
                c[3].parse().unwrap(),
                c[4].parse().unwrap(),
                c[5].parse().unwrap(),
                c[6].parse().unwrap(),
                c[7].to_owned(),
            )
        })
        .collect()
}

fn lifelong(approach: &str, orders: &str, window: &str, extra: &[&str]) -> super::util::Run {
    let mut args = vec![
        "experiment",
        "--protocol",
        "lifelong",
        "--approach",
        approach,
        "--trials",
        orders,
        "--window",
        window,
        "--seed",
        "1",
    ];
    args.extend(extra);
    afford_at_epoch(&args)
}

#[test]
fn a_lifetime_learns_below_random_and_writes_its_windows_and_chart() {
    let outputs = Outputs::new();
    let (csv, svg) = (outputs.path("life.csv"), outputs.path("life.svg"));
    let run = lifelong("voting", "30", "27", &["-o", &csv, "--chart", &svg]);
    ok(&run);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(
        text.lines().next().unwrap(),
        "first_visit,last_visit,mean_attempts,ci95_low,ci95_high,visits,cap_hits,approach"
    );
    let rows = rows(&text);
    // 30 orders of the nine lab objects: 270 visits, ten windows of 27.
    assert_eq!(rows.len(), 10, "{text}");
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(
            (row.0, row.1, row.5),
            (27 * k + 1, 27 * (k + 1), 27),
            "{text}"
        );
        assert!(row.3 <= row.2 && row.2 <= row.4, "{text}");
        assert_eq!(row.7, "voting G+Sh+Sz+ShSz");
    }
    // After the first window every window's mean is below random's expectation.
    for row in &rows[1..] {
        assert!(row.2 < RANDOM_EXPECTED, "{text}");
    }
    // A regression pin (seed 1, nominal world): 30 attempts in the first 27 visits, then one
    // attempt per visit, since in a world of certain outcomes the votes keep what succeeded.
    assert_eq!(
        (rows[0].2, rows[0].3, rows[0].4),
        (1.1111, 1.0, 1.3333),
        "{text}"
    );
    assert!(rows[1..].iter().all(|r| r.2 == 1.0 && r.6 == 0), "{text}");
    // A class per distinct (type, grasp, outcome) and one per object type: 12 actions and 9
    // types for 273 attempts.
    assert!(
        run.stdout
            .contains("knowledge: 519 learned triples, 21 learned classes, after 273 attempts"),
        "{}",
        run.stdout
    );
    // The paper's reading, a class per attempt, decides the same.
    let per_attempt = outputs.path("per_attempt.csv");
    let paper = lifelong(
        "voting",
        "30",
        "27",
        &["-o", &per_attempt, "--class-per-attempt"],
    );
    ok(&paper);
    assert!(
        paper
            .stdout
            .contains("knowledge: 6522 learned triples, 282 learned classes, after 273 attempts"),
        "{}",
        paper.stdout
    );
    assert_eq!(std::fs::read_to_string(&per_attempt).unwrap(), text);
    let chart = std::fs::read_to_string(&svg).unwrap();
    assert!(
        chart.starts_with("<svg"),
        "{}",
        &chart[..80.min(chart.len())]
    );
}

#[test]
fn the_first_order_of_a_lifetime_is_the_papers_first_trial() {
    let outputs = Outputs::new();
    let (life, paper) = (outputs.path("life.csv"), outputs.path("paper.csv"));
    ok(&lifelong("ontology", "1", "9", &["-o", &life]));
    ok(&afford_at_epoch(&[
        "experiment",
        "--approach",
        "ontology",
        "--trials",
        "1",
        "--seed",
        "1",
        "-o",
        &paper,
        "--chart",
        &outputs.path("paper.png"),
    ]));
    // The paper's protocol draws its curves too.
    let png = std::fs::read(outputs.path("paper.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let window = rows(&std::fs::read_to_string(&life).unwrap());
    let trial = super::util::curve_rows(&std::fs::read_to_string(&paper).unwrap());
    let attempts: f64 = trial.iter().map(|r| r.mean).sum();
    assert_eq!(window.len(), 1);
    assert!(
        (window[0].2 - attempts / 9.0).abs() < 1e-4,
        "{window:?} {attempts}"
    );
}

#[test]
fn a_resumed_lifetime_is_the_unbroken_one() {
    let outputs = Outputs::new();
    let path = |name: &str| outputs.path(name);
    // Five orders at once, and two then three more from the saved knowledge base.
    ok(&lifelong(
        "ontology",
        "5",
        "9",
        &["-o", &path("whole.csv"), "--save-kb", &path("whole.ttl")],
    ));
    ok(&lifelong(
        "ontology",
        "2",
        "9",
        &["--save-kb", &path("first.ttl")],
    ));
    let resumed = lifelong(
        "ontology",
        "3",
        "9",
        &[
            "--data",
            &path("first.ttl"),
            "-o",
            &path("rest.csv"),
            "--save-kb",
            &path("rest.ttl"),
        ],
    );
    ok(&resumed);
    assert!(resumed.stdout.contains("orders 3-5"), "{}", resumed.stdout);
    let whole = rows(&std::fs::read_to_string(path("whole.csv")).unwrap());
    let rest = rows(&std::fs::read_to_string(path("rest.csv")).unwrap());
    // The same decisions after the restart: the last three orders' windows are the same.
    assert_eq!(rest, whole[2..].to_vec());
    // And the same knowledge, byte for byte.
    let (whole, rest) = (
        std::fs::read_to_string(path("whole.ttl")).unwrap(),
        std::fs::read_to_string(path("rest.ttl")).unwrap(),
    );
    assert!(whole.contains("ordersVisited"), "{whole}");
    assert!(
        whole == rest,
        "the resumed knowledge base differs from the unbroken one"
    );
}

#[test]
fn lifelong_options_are_refused_by_the_papers_protocol_and_a_kb_without_a_lifetime() {
    let outputs = Outputs::new();
    let csv = outputs.path("c.csv");
    let run = afford_at_epoch(&["experiment", "--window", "9", "-o", &csv]);
    assert_bad_input(
        &run,
        &[
            "afford: --window: expected --protocol lifelong (the paper's protocol empties the knowledge base at every trial)",
        ],
        &[&csv],
    );
    let kb = outputs.path("paper.ttl");
    ok(&afford_at_epoch(&[
        "experiment",
        "--trials",
        "1",
        "--save-kb",
        &kb,
    ]));
    let run = lifelong("ontology", "1", "9", &["--data", &kb, "-o", &csv]);
    assert_bad_input(
        &run,
        &[&format!(
            "afford: --data {kb}: no lifetime in it: expected a knowledge base saved by experiment --protocol lifelong --save-kb"
        )],
        &[&csv],
    );
}
