//! `--endpoint` against a real SPARQL 1.1 server: `oxigraph serve` (pip install oxigraph) on
//! 127.0.0.1, a free port and a temporary location, stopped by its process id. Without
//! `oxigraph` on PATH each test prints why and passes, unless AFFORD_REQUIRE_OXIGRAPH is set
//! (.ci/run installs it and sets it, so that in CI they run).

use super::util::{CHILD_TIMEOUT, Outputs, afford, curve_rows, wait_within};
use std::net::{TcpListener, TcpStream};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A running `oxigraph serve`, stopped when dropped.
struct Server {
    child: Child,
    port: u16,
    location: std::path::PathBuf,
    _dir: Option<tempfile::TempDir>,
}

fn oxigraph_found() -> bool {
    // Bounded like every child of a test; a missing program is "not found", not a failure.
    let found = Command::new("oxigraph")
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .is_ok_and(|child| wait_within(child, CHILD_TIMEOUT).status.success());
    if !found {
        assert!(
            std::env::var_os("AFFORD_REQUIRE_OXIGRAPH").is_none(),
            "AFFORD_REQUIRE_OXIGRAPH is set but `oxigraph` is not on PATH"
        );
        eprintln!("SKIP: `oxigraph` is not on PATH (pip install oxigraph); endpoint test not run");
    }
    found
}

fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

impl Server {
    /// A server on a fresh location, or None (with a message) when oxigraph is not installed.
    fn start() -> Option<Server> {
        if !oxigraph_found() {
            return None;
        }
        let dir = tempfile::tempdir().unwrap();
        let location = dir.path().join("store");
        Some(Server::at(&location, free_port(), Some(dir)))
    }

    fn at(location: &std::path::Path, port: u16, dir: Option<tempfile::TempDir>) -> Server {
        let child = Command::new("oxigraph")
            .args(["serve", "--location"])
            .arg(location)
            .args(["--bind", &format!("127.0.0.1:{port}")])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("oxigraph serve starts");
        let started = Instant::now();
        while TcpStream::connect(("127.0.0.1", port)).is_err() {
            assert!(
                started.elapsed() < Duration::from_secs(60),
                "oxigraph serve did not listen on port {port}"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
        Server {
            child,
            port,
            location: location.to_path_buf(),
            _dir: dir,
        }
    }

    fn url(&self) -> String {
        format!("http://127.0.0.1:{}/query", self.port)
    }

    /// Kill it (by its process id) and wait for it to be gone.
    fn kill(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }

    /// Start it again on the same location and port.
    fn restart(mut self) -> Server {
        self.kill();
        let dir = self._dir.take();
        Server::at(&self.location.clone(), self.port, dir)
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.kill();
    }
}

/// Rows of `queries/remote/attempts.rq` as (graph, attempts, indexed attempts).
fn attempts(url: &str) -> Vec<(String, usize, usize)> {
    let run = afford(&[
        "query",
        "queries/remote/attempts.rq",
        "--endpoint",
        url,
        "--format",
        "csv",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    run.stdout
        .lines()
        .skip(1)
        .map(|line| {
            let cells: Vec<&str> = line.trim().split(',').collect();
            (
                cells[0].to_owned(),
                cells[1].parse().unwrap(),
                cells[2].parse().unwrap(),
            )
        })
        .collect()
}

/// The attempts a curve CSV counts: the sum over positions of mean × trials.
fn counted(csv: &str) -> usize {
    curve_rows(csv)
        .iter()
        .map(|row| row.mean * row.trials as f64)
        .sum::<f64>()
        .round() as usize
}

fn experiment(url: &str, run_id: &str, trials: &str, out: &str, extra: &[&str]) -> Vec<String> {
    experiment_seeded(url, run_id, trials, "1", out, extra)
}

fn experiment_seeded(
    url: &str,
    run_id: &str,
    trials: &str,
    seed: &str,
    out: &str,
    extra: &[&str],
) -> Vec<String> {
    let mut args: Vec<String> = [
        "experiment",
        "--approach",
        "ontology",
        "--trials",
        trials,
        "--seed",
        seed,
        "--out",
        out,
        "--endpoint",
        url,
        "--run-id",
        run_id,
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    args.extend(extra.iter().map(|s| s.to_string()));
    args
}

#[test]
fn the_curve_is_the_in_memory_one_and_every_attempt_is_on_the_server() {
    let Some(server) = Server::start() else {
        return;
    };
    let outputs = Outputs::new();
    let (memory, remote) = (outputs.path("memory.csv"), outputs.path("remote.csv"));
    let run = afford(&[
        "experiment",
        "--approach",
        "ontology",
        "--trials",
        "20",
        "--seed",
        "1",
        "--out",
        &memory,
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let args = experiment(&server.url(), "same", "20", &remote, &[]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let run = afford(&args);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let (memory, remote) = (
        std::fs::read_to_string(&memory).unwrap(),
        std::fs::read_to_string(&remote).unwrap(),
    );
    assert_eq!(memory, remote, "--endpoint changed the curve");
    let graphs = attempts(&server.url());
    assert_eq!(graphs.len(), 20, "{graphs:?}");
    assert!(
        graphs.iter().all(|(_, a, indexed)| a == indexed),
        "{graphs:?}"
    );
    let held: usize = graphs.iter().map(|(_, a, _)| a).sum();
    assert_eq!(held, counted(&remote));
    // A run identifier already on the server is refused before any work.
    let again = outputs.path("again.csv");
    let args = experiment(&server.url(), "same", "20", &again, &[]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let run = afford(&args);
    assert_eq!(run.status, 2, "{}", run.stderr);
    assert!(run.stderr.contains("already holds"), "{}", run.stderr);
    assert!(!std::path::Path::new(&again).exists());
}

#[test]
fn a_robot_reading_the_server_learns_as_in_memory_and_a_fleet_shares() {
    let Some(server) = Server::start() else {
        return;
    };
    let outputs = Outputs::new();
    let one = outputs.path("one.csv");
    let args = experiment(&server.url(), "one", "12", &one, &["--robots", "1"]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let run = afford(&args);
    assert_eq!(run.status, 0, "{}", run.stderr);
    // The fleet of one (its queries answered by the server, over VALUES bindings) beside the
    // lone robot in memory: the same numbers.
    let rows = curve_rows(&std::fs::read_to_string(&one).unwrap());
    let (fleet, lone): (Vec<_>, Vec<_>) = rows.iter().partition(|r| r.approach.contains("fleet"));
    assert_eq!(fleet.len(), lone.len());
    for (f, l) in fleet.iter().zip(&lone) {
        assert_eq!(
            (f.position, f.mean, f.low, f.high),
            (l.position, l.mean, l.low, l.high)
        );
    }
    let four = outputs.path("four.csv");
    let args = experiment(&server.url(), "four", "12", &four, &["--robots", "4"]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let run = afford(&args);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let csv = std::fs::read_to_string(&four).unwrap();
    let fleet: Vec<_> = curve_rows(&csv)
        .into_iter()
        .filter(|r| r.approach == "ontology-fleet4")
        .collect();
    assert_eq!(fleet[0].trials, 48);
    let graphs: Vec<_> = attempts(&server.url())
        .into_iter()
        .filter(|(g, _, _)| g.contains("/run/four/"))
        .collect();
    assert_eq!(graphs.len(), 12, "one shared graph per trial: {graphs:?}");
    let held: usize = graphs.iter().map(|(_, a, _)| a).sum();
    let fleet_attempts: f64 = fleet.iter().map(|r| r.mean * r.trials as f64).sum();
    assert_eq!(held, fleet_attempts.round() as usize);
}

#[test]
fn four_concurrent_processes_lose_no_attempt() {
    let Some(server) = Server::start() else {
        return;
    };
    let outputs = Outputs::new();
    let children: Vec<(String, Child)> = (0..4)
        .map(|robot| {
            let out = outputs.path(&format!("robot{robot}.csv"));
            let seed = (robot + 10).to_string();
            let run_id = format!("robot{robot}");
            let args = experiment_seeded(
                &server.url(),
                &run_id,
                "25",
                &seed,
                &out,
                &["--threads", "1"],
            );
            let child = Command::new(env!("CARGO_BIN_EXE_afford"))
                .args(&args)
                .current_dir(super::util::root())
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap();
            (out, child)
        })
        .collect();
    let mut reported = 0;
    for (out, child) in children {
        let output = wait_within(child, CHILD_TIMEOUT);
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        reported += counted(&std::fs::read_to_string(out).unwrap());
    }
    let graphs = attempts(&server.url());
    assert_eq!(graphs.len(), 100);
    assert!(
        graphs.iter().all(|(_, a, indexed)| a == indexed),
        "{graphs:?}"
    );
    assert_eq!(graphs.iter().map(|(_, a, _)| a).sum::<usize>(), reported);
}

#[test]
fn a_server_killed_mid_run_stops_the_run_and_leaves_whole_attempts() {
    let Some(mut server) = Server::start() else {
        return;
    };
    let outputs = Outputs::new();
    let out = outputs.path("curve.csv");
    let args = experiment(&server.url(), "killed", "100000", &out, &["--threads", "2"]);
    let child = Command::new(env!("CARGO_BIN_EXE_afford"))
        .args(&args)
        .current_dir(super::util::root())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the server holds some attempts, then kill it.
    let started = Instant::now();
    while attempts(&server.url()).len() < 3 {
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no attempts arrived"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    server.kill();
    // With its server gone the run must stop within its retries (3 tries, 0.2 s and 0.4 s
    // apart, a refused connection failing at once); one that swallowed publish errors would run
    // its 100,000 trials, and fails here instead of stalling CI.
    let output = wait_within(child, Duration::from_secs(120));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("cannot connect") || stderr.contains("request failed"),
        "{stderr}"
    );
    assert!(!std::path::Path::new(&out).exists(), "a curve was written");
    // Every attempt the server acknowledged is whole: its axioms and the rules' conclusions
    // (in the union: g:Grasp, four restrictions, and Successful or FailedAction).
    let server = server.restart();
    let graphs = attempts(&server.url());
    assert!(!graphs.is_empty());
    assert!(
        graphs.iter().all(|(_, a, indexed)| a == indexed && *a > 0),
        "{graphs:?}"
    );
    let run = afford(&[
        "query",
        "-e",
        "PREFIX g: <https://w3id.org/afford/grasping#> \
         PREFIX rdfs: <http://www.w3.org/2000/01/rdf-schema#> \
         SELECT ?a (COUNT(?c) AS ?n) WHERE { ?a rdfs:subClassOf g:Grasp ; rdfs:subClassOf ?c } \
         GROUP BY ?a HAVING (COUNT(?c) != 6)",
        "--endpoint",
        &server.url(),
        "--format",
        "csv",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert_eq!(run.stdout.trim(), "a,n", "attempts with missing axioms");
}

#[test]
fn a_server_that_is_down_is_reported_before_any_work() {
    let outputs = Outputs::new();
    let out = outputs.path("curve.csv");
    let url = format!("http://127.0.0.1:{}/query", free_port());
    let args = experiment(&url, "down", "5", &out, &[]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let started = Instant::now();
    let run = afford(&args);
    assert_eq!(run.status, 1, "{}", run.stderr);
    let lines: Vec<&str> = run.stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{}", run.stderr);
    assert!(
        lines[0].contains(&url) && lines[0].contains("cannot connect"),
        "{}",
        lines[0]
    );
    assert!(started.elapsed() < Duration::from_secs(10));
    outputs.assert_empty();
}

#[test]
fn a_pushed_knowledge_base_answers_as_the_file_does() {
    let Some(server) = Server::start() else {
        return;
    };
    let outputs = Outputs::new();
    let kb = outputs.path("kb.ttl");
    super::util::save_trial("ontology", &kb);
    let run = afford(&["push", &kb, "--endpoint", &server.url()]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(
        run.stdout.contains("https://w3id.org/afford/graph/learned"),
        "{}",
        run.stdout
    );
    for query in [
        "queries/examples/successful_grasps_by_object_type.rq",
        "queries/examples/success_rate_by_force.rq",
        "queries/examples/failures_by_kind.rq",
    ] {
        let local = afford(&["query", query, "--data", &kb, "--format", "csv"]);
        let remote = afford(&[
            "query",
            query,
            "--endpoint",
            &server.url(),
            "--format",
            "csv",
        ]);
        assert_eq!(local.status, 0, "{}", local.stderr);
        assert_eq!(remote.status, 0, "{}", remote.stderr);
        let sorted = |text: &str| {
            let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
            lines.sort();
            lines
        };
        assert_eq!(sorted(&local.stdout), sorted(&remote.stdout), "{query}");
    }
    // vote and explain read the server's knowledge as they read the file.
    for command in ["vote", "explain"] {
        let local = afford(&[command, "--object", "coke-small", "--data", &kb]);
        let remote = afford(&[
            command,
            "--object",
            "coke-small",
            "--endpoint",
            &server.url(),
        ]);
        assert_eq!(local.status, 0, "{}", local.stderr);
        assert_eq!(local.stdout, remote.stdout, "{command}: {}", remote.stderr);
    }
    // A server's error status and body reach the user.
    let wrong = format!("http://127.0.0.1:{}/nothing/query", server.port);
    let run = afford(&["query", "-e", "ASK {}", "--endpoint", &wrong]);
    assert_eq!(run.status, 1, "{}", run.stderr);
    assert!(run.stderr.contains("HTTP 4"), "{}", run.stderr);
    // And export reads the server's graphs back.
    let exported = outputs.path("export.ttl");
    let run = afford(&[
        "export",
        "-o",
        &exported,
        "--without-inferred",
        "--endpoint",
        &server.url(),
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(
        std::fs::read_to_string(&exported)
            .unwrap()
            .contains("kb:Attempt00001")
    );
}
