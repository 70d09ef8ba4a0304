//! `--endpoint` against real SPARQL 1.1 servers: every test runs against `oxigraph serve` and
//! against Virtuoso 7 (tests/servers.rs starts and stops them; a server that is not installed
//! makes its tests print SKIP and pass, unless AFFORD_REQUIRE_OXIGRAPH or AFFORD_REQUIRE_VIRTUOSO
//! is set, as .ci/run sets both). Every child process is bounded by the tests' timeout.

use super::servers::{Kind, Limits, Server, free_port};
use super::util::{CHILD_TIMEOUT, Outputs, afford, curve_rows, output_within};
use std::process::Command;
use std::time::{Duration, Instant};

/// Each test as two tests, one per server: `oxigraph::NAME` and `virtuoso::NAME`.
macro_rules! against_both {
    ($($name:ident),* $(,)?) => {
        mod oxigraph {
            $(#[test]
            fn $name() {
                super::$name(super::Kind::Oxigraph)
            })*
        }
        mod virtuoso {
            $(#[test]
            fn $name() {
                super::$name(super::Kind::Virtuoso)
            })*
        }
    };
}

against_both!(
    the_curve_is_the_in_memory_one_and_every_attempt_is_on_the_server,
    a_robot_reading_the_server_learns_as_in_memory_and_a_fleet_shares,
    four_concurrent_processes_lose_no_attempt,
    a_server_killed_mid_run_stops_the_run_and_leaves_whole_attempts,
    a_pushed_knowledge_base_answers_as_the_file_does,
    the_training_set_pushed_votes_as_the_file_does,
    a_lifetime_on_the_server_is_the_in_memory_one_and_a_fleet_shares_it,
);

/// `afford ARGS` as a command, run from the project root.
fn afford_command(args: &[String]) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_afford"));
    command.args(args).current_dir(super::util::root());
    command
}

/// Rows of `queries/remote/attempts.rq` as (graph, attempts, indexed attempts): every run's, or
/// one run's (`--run`).
fn attempts(url: &str, run: Option<&str>) -> Vec<(String, usize, usize)> {
    let mut args = vec![
        "query",
        "queries/remote/attempts.rq",
        "--endpoint",
        url,
        "--format",
        "csv",
    ];
    args.extend(run.iter().flat_map(|run| ["--run", run]));
    let run = afford(&args);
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

fn the_curve_is_the_in_memory_one_and_every_attempt_is_on_the_server(kind: Kind) {
    let Some(server) = Server::start(kind) else {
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
    let graphs = attempts(&server.url(), None);
    assert_eq!(graphs.len(), 20, "{graphs:?}");
    assert_eq!(attempts(&server.url(), Some("same")), graphs);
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

fn a_robot_reading_the_server_learns_as_in_memory_and_a_fleet_shares(kind: Kind) {
    let Some(server) = Server::start(kind) else {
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
    // `--run four` reads that run's graphs only: the index lists them, the fleet of one's
    // graphs are not among them.
    let graphs = attempts(&server.url(), Some("four"));
    assert!(graphs.iter().all(|(g, _, _)| g.contains("/run/four/")));
    assert_eq!(graphs.len(), 12, "one shared graph per trial: {graphs:?}");
    assert_eq!(attempts(&server.url(), None).len(), 24);
    let held: usize = graphs.iter().map(|(_, a, _)| a).sum();
    let fleet_attempts: f64 = fleet.iter().map(|r| r.mean * r.trials as f64).sum();
    assert_eq!(held, fleet_attempts.round() as usize);
}

fn four_concurrent_processes_lose_no_attempt(kind: Kind) {
    let Some(server) = Server::start(kind) else {
        return;
    };
    let outputs = Outputs::new();
    // Four processes at once, each waited for on a thread of its own within the timeout.
    let runs: Vec<(String, std::thread::JoinHandle<std::process::Output>)> = (0..4)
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
            let child = std::thread::spawn(move || {
                output_within(&mut afford_command(&args), CHILD_TIMEOUT)
            });
            (out, child)
        })
        .collect();
    let mut reported = 0;
    for (out, child) in runs {
        let output = child.join().unwrap();
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        reported += counted(&std::fs::read_to_string(out).unwrap());
    }
    let graphs = attempts(&server.url(), None);
    assert_eq!(graphs.len(), 100);
    assert!(
        graphs.iter().all(|(_, a, indexed)| a == indexed),
        "{graphs:?}"
    );
    assert_eq!(graphs.iter().map(|(_, a, _)| a).sum::<usize>(), reported);
}

fn a_server_killed_mid_run_stops_the_run_and_leaves_whole_attempts(kind: Kind) {
    let Some(mut server) = Server::start(kind) else {
        return;
    };
    let outputs = Outputs::new();
    let out = outputs.path("curve.csv");
    let args = experiment(&server.url(), "killed", "100000", &out, &["--threads", "2"]);
    let child =
        std::thread::spawn(move || output_within(&mut afford_command(&args), CHILD_TIMEOUT));
    // Wait until the server holds some attempts, then kill it.
    let started = Instant::now();
    while attempts(&server.url(), None).len() < 3 {
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no attempts arrived"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    server.kill();
    let output = child.join().unwrap();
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
    let graphs = attempts(&server.url(), Some("killed"));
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

fn a_pushed_knowledge_base_answers_as_the_file_does(kind: Kind) {
    let Some(server) = Server::start(kind) else {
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
    // Virtuoso divides an integer by an integer as SQL does (4 / 6 = 0, where SPARQL says
    // 0.666…): the example of rates is compared on Oxigraph only (README, "known differences").
    let mut queries = vec![
        "queries/examples/successful_grasps_by_object_type.rq",
        "queries/examples/failures_by_kind.rq",
    ];
    if kind == Kind::Oxigraph {
        queries.push("queries/examples/success_rate_by_force.rq");
    }
    for query in queries {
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
    // And export reads the server's graphs back: the same file as the knowledge base's own
    // export (its blank nodes went as skolem IRIs and came back as blank nodes).
    let (exported, local) = (outputs.path("export.ttl"), outputs.path("local.ttl"));
    let run = afford(&[
        "export",
        "-o",
        &exported,
        "--without-inferred",
        "--endpoint",
        &server.url(),
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let run = afford(&["export", "-o", &local, "--without-inferred", "--data", &kb]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let exported = std::fs::read_to_string(&exported).unwrap();
    // The learned action classes came back with their counts (in the counts graph locally).
    assert!(
        exported.contains("kb:BoxLarge-above-largeForce-success a owl:Class")
            && exported.contains("g:attemptCount 1 ."),
        "{exported}"
    );
    assert_eq!(exported, std::fs::read_to_string(&local).unwrap());
    // Pushed again under a run: `--run` reads that run's graphs, the same knowledge; a run the
    // server does not hold is refused, naming those it holds.
    let run = afford(&["push", &kb, "--run-id", "kb-1", "--endpoint", &server.url()]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(
        run.stdout
            .contains("https://w3id.org/afford/graph/run/kb-1/learned"),
        "{}",
        run.stdout
    );
    let url = server.url();
    let vote_of_run = |run: &str| {
        afford(&[
            "vote",
            "--object",
            "coke-small",
            "--endpoint",
            &url,
            "--run",
            run,
        ])
    };
    let local = afford(&["vote", "--object", "coke-small", "--data", &kb]);
    let remote = vote_of_run("kb-1");
    assert_eq!(remote.status, 0, "{}", remote.stderr);
    assert_eq!(local.stdout, remote.stdout);
    let run = vote_of_run("kb-2");
    assert_eq!(run.status, 2, "{}", run.stderr);
    assert_eq!(
        run.stderr.trim(),
        "afford: run identifier \"kb-2\": the server holds no graphs of this run \
         (expected one of: kb-1)"
    );
}

/// The 144 attempts of `afford dataset --ttl` (every object × 16 grasps, simulated), written
/// once for the test run.
fn training_set() -> String {
    static SET: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    SET.get_or_init(|| {
        let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("endpoint-training.ttl");
        let path = path.display().to_string();
        let run = afford(&["dataset", "--ttl", &path]);
        assert_eq!(run.status, 0, "{}", run.stderr);
        path
    })
    .clone()
}

/// The case: the 144 attempts of a dataset (`afford dataset --ttl`) pushed, then read
/// by `vote`, `explain` and a query: the same answers as from the file, on either server.
fn the_training_set_pushed_votes_as_the_file_does(kind: Kind) {
    let Some(server) = Server::start(kind) else {
        return;
    };
    let kb = training_set();
    let url = server.url();
    let run = afford(&["push", &kb, "--run-id", "training", "--endpoint", &url]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    for object in ["coke-small", "saltbox-large", "homer-medium"] {
        for command in [
            vec!["vote", "--object", object],
            vec!["explain", "--object", object, "--approach", "ontology"],
        ] {
            let mut local = command.clone();
            local.extend(["--data", kb.as_str()]);
            let local = afford(&local);
            assert_eq!(local.status, 0, "{}", local.stderr);
            let mut remote = command.clone();
            remote.extend(["--endpoint", &url, "--run", "training"]);
            let remote = afford(&remote);
            assert_eq!(remote.status, 0, "{}", remote.stderr);
            assert_eq!(local.stdout, remote.stdout, "{command:?}");
        }
    }
    // The vote's own query, run by hand on the server, counts the 144 attempts.
    let count = "PREFIX g: <https://w3id.org/afford/grasping#> \
                 SELECT (COUNT(?action) AS ?n) WHERE { ?action g:actionOutcome ?outcome }";
    let run = afford(&[
        "query",
        "-e",
        count,
        "--endpoint",
        &server.url(),
        "--run",
        "training",
        "--format",
        "csv",
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert_eq!(run.stdout.lines().collect::<Vec<_>>(), ["n", "144"]);
}

/// A Virtuoso that cuts its answers short (ResultSetMaxRows, here 200): what afford cannot read
/// whole is an error naming the limit, never a smaller answer.
#[test]
fn a_read_the_server_cuts_short_is_an_error() {
    let Some(server) = Server::start_with(Kind::Virtuoso, Limits { max_rows: 200 }) else {
        return;
    };
    let outputs = Outputs::new();
    let kb = training_set();
    let run = afford(&["push", &kb, "--endpoint", &server.url()]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let url = server.url();
    let refused = |args: &[&str], said: &str| {
        let run = afford(args);
        assert_eq!(run.status, 1, "{args:?}: {}", run.stderr);
        assert!(run.stderr.contains(said), "{args:?}: {}", run.stderr);
    };
    // The Graph Store's answer, cut without a word, against the server's own count.
    let exported = outputs.path("export.ttl");
    refused(
        &["export", "-o", &exported, "--endpoint", &url],
        "ResultSetMaxRows",
    );
    assert!(!std::path::Path::new(&exported).exists());
    refused(
        &["vote", "--object", "coke-small", "--endpoint", &url],
        "ResultSetMaxRows",
    );
    // A query's answer, cut with X-SPARQL-MaxRows said.
    refused(
        &[
            "query",
            "-e",
            "SELECT * WHERE { ?s ?p ?o }",
            "--endpoint",
            &url,
        ],
        "X-SPARQL-MaxRows",
    );
}

fn a_lifetime_on_the_server_is_the_in_memory_one_and_a_fleet_shares_it(kind: Kind) {
    let Some(server) = Server::start(kind) else {
        return;
    };
    let outputs = Outputs::new();
    let (memory, remote, fleet) = (
        outputs.path("memory.csv"),
        outputs.path("remote.csv"),
        outputs.path("fleet.csv"),
    );
    let lifelong = ["--protocol", "lifelong", "--window", "9"];
    let mut args = vec![
        "experiment",
        "--approach",
        "ontology",
        "--trials",
        "3",
        "--out",
        &memory,
    ];
    args.extend(lifelong);
    let run = afford(&args);
    assert_eq!(run.status, 0, "{}", run.stderr);
    for (run_id, out, robots) in [("life", &remote, None), ("fleet", &fleet, Some("2"))] {
        let mut args = experiment(&server.url(), run_id, "3", out, &lifelong);
        if let Some(robots) = robots {
            args.extend(["--robots".to_owned(), robots.to_owned()]);
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let run = afford(&args);
        assert_eq!(run.status, 0, "{}", run.stderr);
    }
    let read = |path: &str| std::fs::read_to_string(path).unwrap();
    // One robot: the rules and the policy run over its own copy, so the windows are the same.
    assert_eq!(
        read(&memory),
        read(&remote),
        "--endpoint changed the lifetime"
    );
    // The server holds each lifetime in one graph: every attempt the windows count.
    let counted = |csv: &str| -> usize {
        csv.lines()
            .skip(1)
            .map(|l| {
                let c: Vec<&str> = l.split(',').collect();
                c[2].parse::<f64>().unwrap() * c[5].parse::<f64>().unwrap()
            })
            .sum::<f64>()
            .round() as usize
    };
    let graphs = attempts(&server.url(), None);
    let on_server = |run: &str| -> Vec<usize> {
        graphs
            .iter()
            .filter(|(g, _, _)| g.contains(&format!("/run/{run}/")))
            .map(|(_, n, _)| *n)
            .collect()
    };
    assert_eq!(
        on_server("life"),
        vec![counted(&read(&remote))],
        "{graphs:?}"
    );
    // Two robots' lifetimes, 2 × 27 visits, in one shared graph.
    let fleet = read(&fleet);
    let visits: Vec<&str> = fleet
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(5).unwrap())
        .collect();
    assert_eq!(visits, ["18", "18", "18"], "{fleet}");
    assert_eq!(on_server("fleet"), vec![counted(&fleet)], "{graphs:?}");
}
