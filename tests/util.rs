//! Running the real `afford` binary from the project root.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::thread;
use std::time::{Duration, Instant};

/// What a run printed and returned.
pub struct Run {
    pub status: i32,
    pub stdout: String,
    pub stderr: String,
}

/// The project root (tests run the binary there, as a user would).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A file under tests/data.
pub fn data(name: &str) -> String {
    root().join("tests/data").join(name).display().to_string()
}

/// How long any child process of a test may run before it is killed and the test fails: a
/// regression that hangs (a server that never answers, a loop that never ends) fails CI instead of
/// stalling it.
pub const CHILD_TIMEOUT: Duration = Duration::from_secs(600);

/// Run a command to its end with its output captured, killing it and failing the test if it runs
/// longer than `limit`.
pub fn output_within(command: &mut Command, limit: Duration) -> Output {
    output_with_input(command, None, limit)
}

/// [`output_within`], with `input` written to the command's standard input (closed after it).
pub fn output_with_input(command: &mut Command, input: Option<&[u8]>, limit: Duration) -> Output {
    let mut child = command
        .stdin(if input.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the command starts");
    if let (Some(input), Some(mut stdin)) = (input, child.stdin.take()) {
        use std::io::Write;
        let input = input.to_vec();
        // Its own thread: a child that does not read cannot block the test past its limit.
        thread::spawn(move || stdin.write_all(&input));
    }
    wait_within(child, limit)
}

/// Wait for a started child (its stdout and stderr piped or not) to end, killing it and failing
/// the test if it runs longer than `limit` from now.
pub fn wait_within(mut child: Child, limit: Duration) -> Output {
    // Read both pipes on their own threads, so a child that fills one never blocks on it.
    let read = |pipe: Option<Box<dyn Read + Send>>| {
        thread::spawn(move || {
            let mut bytes = Vec::new();
            if let Some(mut pipe) = pipe {
                pipe.read_to_end(&mut bytes).map(|_| bytes)
            } else {
                Ok(bytes)
            }
        })
    };
    let out = read(
        child
            .stdout
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
    );
    let err = read(
        child
            .stderr
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
    );
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("the child can be waited on") {
            break status;
        }
        if started.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("a child process ran longer than {limit:?} and was killed");
        }
        thread::sleep(Duration::from_millis(20));
    };
    Output {
        status,
        stdout: out.join().unwrap().expect("stdout is read"),
        stderr: err.join().unwrap().expect("stderr is read"),
    }
}

#[test]
#[should_panic(expected = "ran longer than 200ms and was killed")]
fn a_child_past_its_limit_is_killed_and_fails_the_test() {
    output_within(Command::new("sleep").arg("30"), Duration::from_millis(200));
}
#[test]
fn every_child_a_test_starts_is_waited_on_within_a_limit() {
    // Only this file waits on children (within a limit); elsewhere a wait is allowed only right
    // after a kill.
    let unbounded = [".output()", ".wait_with_output()", ".status()"];
    let mut found = Vec::new();
    for entry in std::fs::read_dir(root().join("tests")).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if !name.ends_with(".rs") || name == "util.rs" {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        for (index, line) in lines.iter().enumerate() {
            let after_kill = index > 0 && lines[index - 1].contains(".kill()");
            if unbounded.iter().any(|call| line.contains(call))
                || (line.contains(".wait()") && !after_kill)
            {
                found.push(format!("tests/{name}:{}: {}", index + 1, line.trim()));
            }
        }
    }
    assert!(found.is_empty(), "unbounded waits:\n{}", found.join("\n"));
}

#[test]
fn ci_installs_pinned_tools_into_a_venv_on_the_path_either_way() {
    let script = std::fs::read_to_string(root().join(".ci/run")).unwrap();
    let installs: Vec<&str> = script
        .lines()
        .filter(|l| {
            (l.contains("pip install") || l.contains("pip\" install")) && !l.contains("apt-get")
        })
        .collect();
    assert!(!installs.is_empty());
    for line in installs {
        // Every package named is pinned: `name==version` (or a variable holding one).
        let packages = line
            .split_whitespace()
            .skip_while(|w| *w != "install")
            .skip(1)
            .filter(|w| !w.starts_with('-'));
        for package in packages {
            assert!(package.contains("=="), "{package} is not pinned: {line}");
        }
    }
    // The venv goes on the PATH unconditionally, not only when a tool is missing.
    let export = script
        .lines()
        .find(|l| l.starts_with("export PATH=") && l.contains("venv"))
        .expect("the venv is put on the PATH at the top level of .ci/run");
    assert!(!export.starts_with(' '), "{export}");
    assert!(
        !script.contains("command -v oxigraph"),
        "the install must not depend on it"
    );
}

/// Run `afford` with arguments, from `dir`.
pub fn afford_in(dir: &Path, args: &[&str]) -> Run {
    let output = output_within(
        Command::new(env!("CARGO_BIN_EXE_afford"))
            .args(args)
            .current_dir(dir),
        CHILD_TIMEOUT,
    );
    Run {
        status: output.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
    }
}

/// An empty folder outside the repository, to run the binary from as a new user would.
pub fn outside() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

/// Assert a run succeeded, showing what it printed if not.
pub fn ok(run: &Run) {
    assert_eq!(
        run.status, 0,
        "stdout:\n{}\nstderr:\n{}",
        run.stdout, run.stderr
    );
}

/// Run `afford` from the project root.
pub fn afford(args: &[&str]) -> Run {
    afford_in(&root(), args)
}

/// Assert a bad-input failure: exit 2, no panic, stderr exactly `lines` (one line for an error;
/// `afford check` lists each problem, then its count), and none of `outputs` written, nor a
/// temporary file left beside one.
pub fn assert_bad_input(run: &Run, lines: &[&str], outputs: &[&str]) {
    assert_eq!(run.status, 2, "stderr: {}", run.stderr);
    assert!(!run.stderr.contains("panicked"), "{}", run.stderr);
    let found: Vec<&str> = run.stderr.lines().collect();
    assert_eq!(found, lines, "stderr:\n{}", run.stderr);
    for output in outputs {
        let output = Path::new(output);
        assert!(!output.exists(), "{} was written", output.display());
        let Some(folder) = output.parent().filter(|f| f.is_dir()) else {
            continue;
        };
        for entry in std::fs::read_dir(folder).unwrap() {
            let name = entry.unwrap().file_name().to_string_lossy().into_owned();
            assert!(
                !name.starts_with(".tmp"),
                "{name} left in {}",
                folder.display()
            );
        }
    }
}

/// Paths for a command's outputs in a fresh folder, which must stay empty when the command fails.
pub struct Outputs {
    dir: tempfile::TempDir,
}

impl Outputs {
    pub fn new() -> Self {
        Outputs {
            dir: tempfile::tempdir().unwrap(),
        }
    }

    /// A path in the folder, as an argument.
    pub fn path(&self, name: &str) -> String {
        self.dir.path().join(name).display().to_string()
    }

    /// Assert that the folder is still empty.
    pub fn assert_empty(&self) {
        let left: Vec<_> = std::fs::read_dir(self.dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert!(left.is_empty(), "written: {left:?}");
    }
}

/// Save the knowledge of one trial (seed 3, cap 16) of an approach to `kb`.
pub fn save_trial(approach: &str, kb: &str) {
    let run = afford(&[
        "experiment",
        "--approach",
        approach,
        "--trials",
        "1",
        "--seed",
        "3",
        "--cap",
        "16",
        "--save-kb",
        kb,
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
}

/// One row of a learning-curve CSV (`position,mean_attempts,ci95_low,ci95_high,trials,cap_hits,
/// approach`).
#[derive(Debug, Clone, PartialEq)]
pub struct CurveRow {
    pub position: usize,
    pub mean: f64,
    pub low: f64,
    pub high: f64,
    pub trials: usize,
    pub cap_hits: usize,
    pub approach: String,
}

/// The rows of a learning-curve CSV, in file order.
pub fn curve_rows(csv: &str) -> Vec<CurveRow> {
    let mut lines = csv.lines();
    let header = lines.next().expect("a header");
    assert_eq!(
        header,
        "position,mean_attempts,ci95_low,ci95_high,trials,cap_hits,approach"
    );
    lines
        .map(|line| {
            let cells: Vec<&str> = line.split(',').collect();
            assert_eq!(cells.len(), 7, "{line}");
            CurveRow {
                position: cells[0].parse().unwrap(),
                mean: cells[1].parse().unwrap(),
                low: cells[2].parse().unwrap(),
                high: cells[3].parse().unwrap(),
                trials: cells[4].parse().unwrap(),
                cap_hits: cells[5].parse().unwrap(),
                approach: cells[6].to_owned(),
            }
        })
        .collect()
}

/// An independent check of a curve's figures: each row must be the mean and a 95% bootstrap
/// percentile interval of n whole attempt counts. The sum n × mean must then be a whole number
/// (to the CSV's four decimals); the interval must hold the mean and lie within the counts' range
/// (at least 1 attempt); a zero width means every count equalled the mean.
pub fn assert_rows_are_whole_attempt_counts(rows: &[CurveRow]) {
    for row in rows {
        let n = row.trials as f64;
        let where_ = format!("{} position {}", row.approach, row.position);
        let sum = n * row.mean;
        assert!(
            (sum - sum.round()).abs() < n * 1e-4,
            "{where_}: {n} × {} is not a whole number of attempts",
            row.mean
        );
        assert!(
            row.low <= row.mean + 1e-4 && row.mean <= row.high + 1e-4,
            "{where_}: the interval does not hold the mean: {row:?}"
        );
        assert!(
            row.low >= 1.0 - 1e-9,
            "{where_}: an interval below one attempt: {row:?}"
        );
        if row.high == row.low {
            assert_eq!(
                row.mean.fract(),
                0.0,
                "{where_}: zero width, fractional mean"
            );
        }
        assert!(row.mean >= 1.0, "{where_}: fewer than one attempt");
    }
}
