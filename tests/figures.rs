//! The committed figures (assets/figures) are re-derived: each curve from its trials, its first
//! trials run again at the committed seed; and what report.md states of them holds.
//! `afford figures --check assets/figures --trials 1000 --rerun 1000 --all-worlds` re-runs every
//! trial (too long for CI).

use crate::util::{afford, root};
use afford::experiment::curve::Curve;
use afford::experiment::trials;
use afford::figures::Summary;

const DIR: &str = "assets/figures";

/// A committed curve's trials, by file stem.
fn committed(stem: &str) -> Vec<afford::experiment::TrialRecord> {
    let path = root().join(DIR).join("trials").join(format!("{stem}.txt"));
    let text = std::fs::read_to_string(&path).expect("a committed trials file");
    trials::parse(&path.display().to_string(), &text).unwrap()
}

fn summary(stem: &str) -> Summary {
    Summary::of(&committed(stem))
}

#[test]
fn committed_curves_are_their_trials_and_the_first_trials_run_again() {
    let run = afford(&[
        "figures", "--check", DIR, "--trials", "1000", "--rerun", "2",
    ]);
    assert_eq!(run.status, 0, "{}\n{}", run.stdout, run.stderr);
    let last = run.stdout.lines().last().unwrap_or_default();
    let re_derived: usize = last.split(' ').next().unwrap().parse().unwrap();
    // Every curve the plan makes in the lab's worlds, the hands' and the transfer's.
    assert!(re_derived >= 40, "{last}");
    assert!(last.ends_with(", 0 differ"), "{last}");
}

#[test]
fn a_changed_trial_is_caught() {
    let work = tempfile::tempdir().unwrap();
    let stem = "ontology-g_sh_sz_shsz-random-false-false-1000";
    std::fs::create_dir(work.path().join("trials")).unwrap();
    for name in [format!("{stem}.csv"), format!("trials/{stem}.txt")] {
        std::fs::copy(root().join(DIR).join(&name), work.path().join(&name)).unwrap();
    }
    let dir = work.path().display().to_string();
    let same = afford(&[
        "figures", "--check", &dir, "--trials", "1000", "--rerun", "2",
    ]);
    assert_eq!(same.status, 0, "{}{}", same.stdout, same.stderr);
    assert!(
        same.stdout.contains(&format!("same     {stem}")),
        "{}",
        same.stdout
    );
    // The first trial's second visit one attempt longer: the curve is no longer its trials'.
    let path = work.path().join(format!("trials/{stem}.txt"));
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let mut first: Vec<usize> = lines[1]
        .split(' ')
        .map(|w| w.trim_end_matches('+').parse().unwrap())
        .collect();
    first[1] += 1;
    lines[1] = first
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(" ");
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    let changed = afford(&[
        "figures", "--check", &dir, "--trials", "1000", "--rerun", "2",
    ]);
    assert_eq!(changed.status, 1, "{}{}", changed.stdout, changed.stderr);
    assert!(
        changed.stdout.contains(&format!(
            "DIFFERS  {stem}: the committed curve is not the one its trials give"
        )),
        "{}",
        changed.stdout
    );
}

#[test]
fn the_oracle_needs_one_attempt_everywhere() {
    let trials = committed("oracle-g_sh_sz_shsz-random-false-false-1000");
    assert_eq!(trials.len(), 1000);
    assert!(trials.iter().all(|t| t.attempts.iter().all(|a| *a == 1)));
}

#[test]
fn shsz_alone_is_random_exactly() {
    // The report says ShSz alone does exactly what random does: the same curve, byte for byte.
    let read = |stem: &str| std::fs::read_to_string(root().join(DIR).join(format!("{stem}.csv")));
    assert_eq!(
        read("voting-shsz-random-false-false-1000").unwrap(),
        read("random-g_sh_sz_shsz-random-false-false-1000").unwrap()
    );
}

#[test]
fn every_learning_approach_is_below_random_and_the_hybrid_below_the_ontology() {
    let random = summary("random-g_sh_sz_shsz-random-false-false-1000");
    for stem in [
        "ontology-g_sh_sz_shsz-random-false-false-1000",
        "voting-g_sh_sz_shsz-random-false-false-1000",
        "hybrid-g_sh_sz_shsz-random-false-false-1000-switch2-true",
        "thompson-g_sh_sz_shsz-random-false-false-1000",
    ] {
        let learned = summary(stem);
        assert!(
            learned.high < random.low,
            "{stem}: mean 2-9 {learned:?} not below random's {random:?}"
        );
    }
    let ontology = summary("ontology-g_sh_sz_shsz-random-false-false-1000");
    let hybrid = summary("hybrid-g_sh_sz_shsz-random-false-false-1000-switch2-true");
    assert!(
        hybrid.high < ontology.low,
        "hybrid {hybrid:?} not below the ontology {ontology:?} outside the intervals"
    );
    // Each summary is its curve's: the committed CSV is the trials' curve.
    let curve = Curve::from_trials(
        &committed("ontology-g_sh_sz_shsz-random-false-false-1000"),
        64,
    );
    assert!((curve.mean_over(2, 9) - ontology.mean).abs() < 1e-9);
}
