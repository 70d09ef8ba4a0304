//! Outputs never destroy what they name: a symlink's target is written, a FIFO and a device are
//! written in place, two outputs naming one file and an extension naming a format the output is
//! not written in are refused before any work; and `figures` stages its folder, so a killed run
//! leaves nothing. These run as root too (CI does), on nodes made in a temporary folder, never on
//! the machine's own /dev files.

use crate::util::{CHILD_TIMEOUT, afford, data, output_within};
use std::os::unix::fs::FileTypeExt;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

/// One short experiment with extra arguments.
fn experiment(extra: &[&str]) -> crate::util::Run {
    let mut args = vec!["experiment", "--trials", "2", "--seed", "3"];
    args.extend_from_slice(extra);
    afford(&args)
}

fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn a_symlink_given_as_an_output_has_its_target_written() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("curve.csv");
    std::fs::write(&target, "old\n").unwrap();
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink("curve.csv", &link).unwrap();
    let run = experiment(&["--out", link.to_str().unwrap()]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink(),
        "the link was replaced"
    );
    let written = std::fs::read_to_string(&target).unwrap();
    assert!(written.starts_with("position,mean_attempts,"), "{written}");
    assert_eq!(names_in(dir.path()), ["curve.csv", "link.csv"]);
}

#[test]
fn a_fifo_is_written_in_place_to_its_reader() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("curve.csv");
    let made = output_within(Command::new("mkfifo").arg(&fifo), CHILD_TIMEOUT);
    assert!(made.status.success());
    // The reader, bounded by a timeout like every child of a test.
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            output_within(Command::new("cat").arg(&fifo), Duration::from_secs(300))
        })
    };
    let run = experiment(&["--out", fifo.to_str().unwrap()]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let read = reader.join().unwrap();
    let text = String::from_utf8(read.stdout).unwrap();
    assert!(text.starts_with("position,mean_attempts,"), "{text}");
    assert!(
        std::fs::metadata(&fifo).unwrap().file_type().is_fifo(),
        "the FIFO was replaced"
    );
}

/// A device node made in a temporary folder (`mknod DIR/full c 1 7`: the kernel's full device,
/// whose writes fail for want of space), where the machine lets us make one.
fn device(dir: &Path, name: &str, minor: &str) -> Option<std::path::PathBuf> {
    let node = dir.join(name);
    let made = output_within(
        Command::new("mknod").arg(&node).args(["c", "1", minor]),
        CHILD_TIMEOUT,
    );
    if !made.status.success() || !node.exists() {
        eprintln!(
            "SKIP: mknod is not permitted here ({})",
            String::from_utf8_lossy(&made.stderr).trim()
        );
        return None;
    }
    Some(node)
}

#[test]
fn a_device_is_written_in_place_after_every_file_and_never_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let Some(full) = device(dir.path(), "full", "7") else {
        return;
    };
    let Some(null) = device(dir.path(), "null", "3") else {
        return;
    };
    let is_device = |p: &Path| std::fs::metadata(p).unwrap().file_type().is_char_device();
    let run = experiment(&["--out", null.to_str().unwrap()]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(is_device(&null), "the null device was replaced");
    // The full device refuses the curve; the knowledge base, a file, is already in place.
    let kb = dir.path().join("kb.ttl");
    let run = experiment(&[
        "--out",
        full.to_str().unwrap(),
        "--save-kb",
        kb.to_str().unwrap(),
    ]);
    assert_eq!(run.status, 2, "{}", run.stderr);
    assert!(
        run.stderr.contains(&format!(
            "{}: cannot write: No space left on device",
            full.display()
        )),
        "{}",
        run.stderr
    );
    assert!(is_device(&full), "the full device was replaced");
    assert!(std::fs::read_to_string(&kb).unwrap().contains("@prefix"));
    assert_eq!(names_in(dir.path()), ["full", "kb.ttl", "null"]);
}

#[test]
fn two_outputs_naming_one_file_are_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).display().to_string();
    let real = |name: &str| {
        dir.path()
            .canonicalize()
            .unwrap()
            .join(name)
            .display()
            .to_string()
    };
    let started = Instant::now();
    let same = experiment(&[
        "--save-kb",
        &path("k.ttl"),
        "--save-inferred",
        &path("k.ttl"),
    ]);
    assert_eq!(
        same.stderr.trim(),
        format!(
            "afford: {} and {}: both name {}: expected a file of its own for each output",
            path("k.ttl"),
            path("k.ttl"),
            real("k.ttl")
        )
    );
    assert_eq!(same.status, 2);
    // Names derived for each approach of several (kb.ttl: kb-ontology.ttl, kb-voting.ttl).
    let derived = experiment(&[
        "--approach",
        "ontology,voting",
        "--save-kb",
        &path("kb.ttl"),
        "--save-inferred",
        &path("kb.ttl"),
    ]);
    assert_eq!(derived.status, 2, "{}", derived.stderr);
    assert_eq!(
        derived.stderr.trim(),
        format!(
            "afford: {} and {}: both name {}: expected a file of its own for each output",
            path("kb-ontology.ttl"),
            path("kb-ontology.ttl"),
            real("kb-ontology.ttl")
        )
    );
    std::os::unix::fs::symlink("a.ttl", dir.path().join("link.ttl")).unwrap();
    let linked = experiment(&[
        "--save-kb",
        &path("a.ttl"),
        "--save-inferred",
        &path("link.ttl"),
    ]);
    assert_eq!(linked.status, 2, "{}", linked.stderr);
    assert!(
        linked
            .stderr
            .contains(&format!("both name {}", real("a.ttl"))),
        "{}",
        linked.stderr
    );
    // Refused before any work: nothing written, and no experiment run.
    assert_eq!(names_in(dir.path()), ["link.ttl"]);
    assert!(started.elapsed() < CHILD_TIMEOUT);
}

#[test]
fn every_output_honours_its_extension_or_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).display().to_string();
    let refused = experiment(&["--save-kb", &path("k.json")]);
    assert_eq!(refused.status, 2, "{}", refused.stderr);
    assert_eq!(
        refused.stderr.trim(),
        format!(
            "afford: {}: the knowledge base cannot be written as JSON: expected .ttl (Turtle) or \
             .nt (N-Triples) or .owl, .rdf, .xml (RDF/XML)",
            path("k.json")
        )
    );
    // A learned graph alone is not OWL that functional syntax can hold (it lacks the imported
    // ontology's declarations): refused before any work, `afford export` writes it.
    let ofn = experiment(&["--save-inferred", &path("i.ofn")]);
    assert_eq!(ofn.status, 2, "{}", ofn.stderr);
    assert!(
        ofn.stderr
            .contains("the inferred graph cannot be written as OWL functional syntax"),
        "{}",
        ofn.stderr
    );
    let dataset = afford(&["dataset", "--out", &path("d.json")]);
    assert_eq!(dataset.status, 2, "{}", dataset.stderr);
    assert!(
        dataset
            .stderr
            .contains("the training set cannot be written as JSON: expected .csv (CSV)"),
        "{}",
        dataset.stderr
    );
    assert!(names_in(dir.path()).is_empty());
    let run = experiment(&[
        "--out",
        &path("c.json"),
        "--save-kb",
        &path("k.nt"),
        "--save-inferred",
        &path("i.owl"),
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let curves: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path("c.json")).unwrap()).unwrap();
    assert_eq!(curves[0]["approach"], "ontology");
    assert_eq!(curves[0]["points"].as_array().unwrap().len(), 9);
    let kb = std::fs::read_to_string(path("k.nt")).unwrap();
    assert!(kb.lines().all(|l| l.ends_with(" .")), "{kb}");
    let inferred = std::fs::read_to_string(path("i.owl")).unwrap();
    assert!(inferred.starts_with("<?xml"), "{inferred}");
}

/// Wait until `dir` holds an entry whose name starts with `prefix`, or `limit` passes.
fn wait_for_entry(dir: &Path, prefix: &str, limit: Duration) -> bool {
    let started = Instant::now();
    while started.elapsed() < limit {
        if names_in(dir).iter().any(|n| n.starts_with(prefix)) {
            return true;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    false
}

#[test]
fn a_killed_figures_run_leaves_nothing() {
    for signal in ["INT", "TERM"] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("figures");
        let mut child = Command::new(env!("CARGO_BIN_EXE_afford"))
            .args(["figures", "--trials", "2", "--episodes", "1", "--out-dir"])
            .arg(&out)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        // Once its staging folder exists, the run is under way.
        let staged = wait_for_entry(dir.path(), ".tmp.figures", Duration::from_secs(300));
        let killed = output_within(
            Command::new("kill").args([&format!("-{signal}"), &child.id().to_string()]),
            CHILD_TIMEOUT,
        );
        assert!(killed.status.success());
        let started = Instant::now();
        let status = loop {
            if let Some(status) = child.try_wait().unwrap() {
                break status;
            }
            if started.elapsed() > Duration::from_secs(60) {
                let _ = child.kill();
                panic!("figures did not stop on SIG{signal}");
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        assert!(staged, "figures never staged its folder");
        assert_eq!(status.code(), Some(130), "SIG{signal}");
        assert!(
            names_in(dir.path()).is_empty(),
            "{:?}",
            names_in(dir.path())
        );
    }
}

#[test]
fn figures_check_of_a_missing_folder_errs_before_any_work() {
    let run = afford(&["figures", "--check", "nosuchdir"]);
    assert_eq!(run.status, 2, "{}", run.stderr);
    assert_eq!(run.stdout, "");
    assert_eq!(
        run.stderr.trim(),
        "afford: figures --check nosuchdir: no such folder: expected a folder written by afford figures"
    );
}

#[test]
fn a_catalogue_of_one_object_is_refused_a_curve() {
    let run = afford(&[
        "experiment",
        "--trials",
        "2",
        "--objects",
        &data("two_litre_bottle.ttl"),
    ]);
    assert_eq!(run.status, 2, "{}", run.stderr);
    assert_eq!(
        run.stderr.trim(),
        "afford: a learning curve needs at least 2 objects (the first visit learns, the mean is \
         over positions 2 to the last), and the catalogue visited has 1"
    );
}
