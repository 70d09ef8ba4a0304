//! The committed figures (assets/figures) are re-derived: each curve from its trials, its first
//! trials run again at the committed seed; and what report.md states of them holds.
//! `afford figures --check assets/figures --trials 1000 --rerun 1000` re-runs every trial (too
//! long for CI, which re-runs the first trial of every curve).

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

/// Every curve the plan makes: the lab's worlds, the hands' and the transfer's.
const CURVES: usize = 51;

#[test]
fn committed_curves_are_their_trials_and_the_first_trial_of_each_runs_again() {
    let run = afford(&[
        "figures",
        "--check",
        DIR,
        "--trials",
        "1000",
        "--rerun",
        "1",
        "--readme",
        "README.md",
    ]);
    assert_eq!(run.status, 0, "{}\n{}", run.stdout, run.stderr);
    let lines: Vec<&str> = run.stdout.lines().collect();
    assert_eq!(
        lines.last().copied(),
        Some(format!("{CURVES} curves re-derived, 0 differ").as_str()),
        "{}",
        run.stdout
    );
    // The charts (SVG and PNG of each of the plan's figures), report.md and the README's table,
    // drawn again from the committed trials.
    assert!(
        lines.contains(&"same     report.md: drawn again from the trials")
            && lines.contains(&"same     README.md: drawn again from the trials")
            && lines.contains(&"same     noise.png: drawn again from the trials")
            && lines.contains(
                &"24 files (charts, report.md, README) drawn again from the trials, 0 differ"
            ),
        "{}",
        run.stdout
    );
    // Each one run again in its own world, the noisy, other-hand and transfer ones included.
    let rerun: Vec<&&str> = lines
        .iter()
        .filter(|l| l.starts_with("same ") && l.ends_with("; 1 run again"))
        .collect();
    assert_eq!(rerun.len(), CURVES, "{}", run.stdout);
    for world in [
        "-noise1",
        "-noise2",
        "-noise3",
        "-hand-franka-hand",
        "-hand-robotiq-2f-85",
        "-catalogues-lab-ycb",
    ] {
        assert!(
            rerun.iter().any(|l| l.contains(world)),
            "{world}: {}",
            run.stdout
        );
    }
}

/// A folder holding the committed CSV and trials of `stems`.
fn copy_of(stems: &[&str]) -> tempfile::TempDir {
    let work = tempfile::tempdir().unwrap();
    std::fs::create_dir(work.path().join("trials")).unwrap();
    for stem in stems {
        for name in [format!("{stem}.csv"), format!("trials/{stem}.txt")] {
            std::fs::copy(root().join(DIR).join(&name), work.path().join(&name)).unwrap();
        }
    }
    work
}

/// Check the curves `stems` in `dir`, re-running the first trial of each.
fn check_only(dir: &std::path::Path, stems: &[&str]) -> crate::util::Run {
    let dir = dir.display().to_string();
    let mut args = vec![
        "figures", "--check", &dir, "--trials", "1000", "--rerun", "1",
    ];
    for stem in stems {
        args.extend(["--only", stem]);
    }
    afford(&args)
}

/// Rewrite the trials file of `stem` in `dir` with `change` applied to its first trial.
fn change_first_trial(dir: &std::path::Path, stem: &str, change: impl Fn(&mut Vec<usize>)) {
    let path = dir.join(format!("trials/{stem}.txt"));
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let mut first: Vec<usize> = lines[1]
        .split(' ')
        .map(|w| w.trim_end_matches('+').parse().unwrap())
        .collect();
    change(&mut first);
    lines[1] = first
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(" ");
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
}

#[test]
fn a_changed_missing_or_unreadable_curve_is_caught() {
    let stem = "ontology-g_sh_sz_shsz-random-false-false-1000";
    let work = copy_of(&[stem]);
    let same = check_only(work.path(), &[stem]);
    assert_eq!(same.status, 0, "{}{}", same.stdout, same.stderr);
    assert!(
        same.stdout.contains(&format!("same     {stem}")),
        "{}",
        same.stdout
    );
    // Every other curve of the plan is missing from this folder: a failure, not "absent".
    let all = afford(&[
        "figures",
        "--check",
        &work.path().display().to_string(),
        "--trials",
        "1000",
        "--rerun",
        "1",
        "--only",
        stem,
        "--only",
        "voting-g-random-false-false-1000",
    ]);
    assert_eq!(all.status, 1, "{}{}", all.stdout, all.stderr);
    assert!(
        all.stdout
            .contains("MISSING  voting-g-random-false-false-1000: ")
            && all.stdout.ends_with("1 curves re-derived, 1 differ\n"),
        "{}",
        all.stdout
    );
    // The first trial's second visit one attempt longer: the curve is no longer its trials'.
    change_first_trial(work.path(), stem, |first| first[1] += 1);
    let changed = check_only(work.path(), &[stem]);
    assert_eq!(changed.status, 1, "{}{}", changed.stdout, changed.stderr);
    assert!(
        changed.stdout.contains(&format!(
            "DIFFERS  {stem}: the committed curve is not the one its trials give"
        )),
        "{}",
        changed.stdout
    );
    // A CSV that cannot be read (not UTF-8) fails.
    std::fs::write(work.path().join(format!("{stem}.csv")), [0xff, 0xfe, 0x00]).unwrap();
    let unreadable = check_only(work.path(), &[stem]);
    assert_eq!(unreadable.status, 1, "{}", unreadable.stdout);
    assert!(
        unreadable.stdout.contains(&format!("MISSING  {stem}: ")),
        "{}",
        unreadable.stdout
    );
}

#[test]
fn a_noisy_or_other_hand_trial_changed_with_its_curve_fails_the_rerun() {
    // Trial 0 changed in the trials file and the CSV alike, so the curve check passes and only
    // running the trial again in its world (the noisy bank simulated, the other hand) sees it.
    let stems = [
        "ontology-g_sh_sz_shsz-random-false-false-1000-noise1",
        "voting-g_sh_sz_shsz-random-false-false-1000-hand-franka-hand",
    ];
    let work = copy_of(&stems);
    for stem in stems {
        change_first_trial(work.path(), stem, |first| first[0] += 1);
        let path = work.path().join(format!("trials/{stem}.txt"));
        let records = trials::parse(
            &path.display().to_string(),
            &std::fs::read_to_string(&path).unwrap(),
        )
        .unwrap();
        std::fs::write(
            work.path().join(format!("{stem}.csv")),
            Curve::from_trials(&records, 64).to_csv(),
        )
        .unwrap();
    }
    let run = check_only(work.path(), &stems);
    assert_eq!(run.status, 1, "{}{}", run.stdout, run.stderr);
    for stem in stems {
        assert!(
            run.stdout
                .contains(&format!("DIFFERS  {stem}: trial 0 re-run: attempts [")),
            "{}",
            run.stdout
        );
    }
}

/// A copy of the whole committed folder.
fn copy_all() -> tempfile::TempDir {
    let work = tempfile::tempdir().unwrap();
    for sub in ["", "trials"] {
        std::fs::create_dir_all(work.path().join(sub)).unwrap();
        for entry in std::fs::read_dir(root().join(DIR).join(sub)).unwrap() {
            let entry = entry.unwrap();
            if entry.file_type().unwrap().is_file() {
                std::fs::copy(entry.path(), work.path().join(sub).join(entry.file_name())).unwrap();
            }
        }
    }
    work
}

#[test]
fn a_figure_changed_in_report_md_a_chart_or_the_readme_table_is_caught() {
    let work = copy_all();
    // One figure of report.md (the ontology's nominal mean in the noise table), one point of a
    // chart's data, one figure of the README's table: each curve still its trials'.
    let report = work.path().join("report.md");
    let text = std::fs::read_to_string(&report).unwrap();
    let row = "| ontology, noise 0 | 1.571 [1.540, 1.601] | 0 |";
    assert!(text.contains(row), "{text}");
    std::fs::write(
        &report,
        text.replace(row, "| ontology, noise 0 | 1.570 [1.540, 1.601] | 0 |"),
    )
    .unwrap();
    let chart = work.path().join("fig7.svg");
    let svg = std::fs::read(&chart).unwrap();
    let mut changed = svg.clone();
    let at = changed.len() / 2;
    changed[at] = if changed[at] == b'1' { b'2' } else { b'1' };
    std::fs::write(&chart, changed).unwrap();
    let readme = work.path().join("README.md");
    let text = std::fs::read_to_string(root().join("README.md")).unwrap();
    let row = "| thompson (bandit) | 2.040 [2.013, 2.069] | 2.245 | 2.945 | 4.328 |";
    assert!(text.contains(row));
    std::fs::write(&readme, text.replace(row, &row.replace("2.945", "2.954"))).unwrap();
    let dir = work.path().display().to_string();
    let readme = readme.display().to_string();
    let run = afford(&[
        "figures", "--check", &dir, "--trials", "1000", "--rerun", "1", "--readme", &readme,
    ]);
    assert_eq!(run.status, 1, "{}{}", run.stdout, run.stderr);
    let lines: Vec<&str> = run.stdout.lines().collect();
    let report_line = text_line(
        &std::fs::read_to_string(&report).unwrap(),
        "| ontology, noise 0 |",
    );
    assert!(
        lines.contains(
            &format!(
                "DIFFERS  report.md: line {report_line}: committed `| ontology, noise 0 | 1.570 \
                 [1.540, 1.601] | 0 | |`, the trials give `| ontology, noise 0 | 1.571 [1.540, \
                 1.601] | 0 | |`"
            )
            .as_str()
        ),
        "{}",
        run.stdout
    );
    assert!(
        lines.contains(&"DIFFERS  fig7.svg: not the chart its curves' trials give"),
        "{}",
        run.stdout
    );
    let readme_line = text_line(
        &std::fs::read_to_string(work.path().join("README.md")).unwrap(),
        "| thompson (bandit) |",
    );
    assert!(
        lines.contains(
            &format!(
                "DIFFERS  {readme}: line {readme_line}: `| thompson (bandit) | 2.040 [2.013, 2.069] \
                 | 2.245 | 2.954 | 4.328 |`, the trials give `| thompson (bandit) | 2.040 [2.013, \
                 2.069] | 2.245 | 2.945 | 4.328 |`"
            )
            .as_str()
        ),
        "{}",
        run.stdout
    );
    assert!(
        lines.contains(
            &"21 files (charts, report.md, README) drawn again from the trials, 3 differ"
        ),
        "{}",
        run.stdout
    );
    assert_eq!(
        lines.last().copied(),
        Some("51 curves re-derived, 0 differ")
    );
}

/// The 1-based number of the first line of `text` that starts with `start`.
fn text_line(text: &str, start: &str) -> usize {
    text.lines().position(|l| l.starts_with(start)).unwrap() + 1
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
