//! Attempts per second of 1, 2 and 4 robots learning at once into `oxigraph serve` over loopback,
//! beside the same robots in memory: `cargo bench --bench endpoint_bench` (needs `oxigraph` on
//! PATH: pip install oxigraph). Each robot is an `afford experiment --threads 1` process (the
//! release binary); attempts are counted from each curve (mean × trials, summed over positions)
//! and divided by the wall time from the first start to the last exit.

use std::net::{TcpListener, TcpStream};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const TRIALS: &str = "40";

fn attempts(csv: &str) -> f64 {
    csv.lines()
        .skip(1)
        .map(|line| {
            let cells: Vec<&str> = line.split(',').collect();
            cells[1].parse::<f64>().unwrap() * cells[4].parse::<f64>().unwrap()
        })
        .sum::<f64>()
        .round()
}

/// `robots` processes at once; (attempts, seconds).
fn run(robots: usize, endpoint: Option<&str>, dir: &std::path::Path, tag: &str) -> (f64, f64) {
    let started = Instant::now();
    let children: Vec<_> = (0..robots)
        .map(|robot| {
            let out = dir.join(format!("{tag}-{robot}.csv"));
            let mut command = Command::new(env!("CARGO_BIN_EXE_afford"));
            command
                .args(["experiment", "--approach", "ontology", "--trials", TRIALS])
                .args([
                    "--seed",
                    &(robot + 1).to_string(),
                    "--threads",
                    "1",
                    "--out",
                ])
                .arg(&out)
                .current_dir(env!("CARGO_MANIFEST_DIR"))
                .stdout(Stdio::null())
                .stderr(Stdio::null());
            if let Some(url) = endpoint {
                command.args(["--endpoint", url, "--run-id", &format!("{tag}-{robot}")]);
            }
            (out, command.spawn().expect("afford runs"))
        })
        .collect();
    let mut total = 0.0;
    for (out, mut child) in children {
        assert!(child.wait().unwrap().success(), "a robot failed");
        total += attempts(&std::fs::read_to_string(out).unwrap());
    }
    (total, started.elapsed().as_secs_f64())
}

fn main() {
    if Command::new("oxigraph").arg("--version").output().is_err() {
        eprintln!("SKIP: `oxigraph` is not on PATH (pip install oxigraph)");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let port = TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let mut server = Command::new("oxigraph")
        .args(["serve", "--location"])
        .arg(dir.path().join("store"))
        .args(["--bind", &format!("127.0.0.1:{port}")])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("oxigraph serve starts");
    while TcpStream::connect(("127.0.0.1", port)).is_err() {
        std::thread::sleep(Duration::from_millis(50));
    }
    let url = format!("http://127.0.0.1:{port}/query");
    println!("robots  in-memory attempts/s  oxigraph serve attempts/s  ({TRIALS} trials each)");
    for robots in [1, 2, 4] {
        let (a, s) = run(robots, None, dir.path(), &format!("memory{robots}"));
        let (b, t) = run(robots, Some(&url), dir.path(), &format!("server{robots}"));
        println!("{robots:>6}  {:>20.0}  {:>25.0}", a / s, b / t);
    }
    let _ = server.kill();
    let _ = server.wait();
}
