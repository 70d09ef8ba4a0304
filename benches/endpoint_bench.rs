//! Attempts per second of 1, 2 and 4 robots learning at once into `oxigraph serve` over loopback,
//! beside the same robots in memory: `cargo bench --bench endpoint_bench` (needs `oxigraph` on
//! PATH: pip install oxigraph). Each robot is an `afford experiment --threads 1` process (the
//! release binary), all started at once; a robot's rate is its attempts (from its curve: mean ×
//! trials, summed over positions) over the seconds its trials took (the time it prints, which
//! leaves out opening the ontology and simulating the world), and the figure is their sum.

use std::net::{TcpListener, TcpStream};
use std::process::{Command, Stdio};
use std::time::Duration;

const TRIALS: &str = "100";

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

/// The seconds a run's trials took: the last figure of its `mean over positions …· 2.66 s` line.
fn seconds(stdout: &str) -> f64 {
    let line = stdout
        .lines()
        .find(|l| l.starts_with("mean over positions"))
        .expect("the curve's summary line");
    let text = line.rsplit(" · ").next().unwrap().trim_end_matches(" s");
    text.parse().unwrap()
}

/// `robots` processes at once; the sum of their attempts per second.
fn run(robots: usize, endpoint: Option<&str>, dir: &std::path::Path, tag: &str) -> f64 {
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
                .stdout(Stdio::piped())
                .stderr(Stdio::null());
            if let Some(url) = endpoint {
                command.args(["--endpoint", url, "--run-id", &format!("{tag}-{robot}")]);
            }
            (out, command.spawn().expect("afford runs"))
        })
        .collect();
    let mut rate = 0.0;
    for (out, child) in children {
        let output = child.wait_with_output().unwrap();
        assert!(output.status.success(), "a robot failed");
        let took = seconds(&String::from_utf8_lossy(&output.stdout));
        rate += attempts(&std::fs::read_to_string(out).unwrap()) / took;
    }
    rate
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
        let memory = run(robots, None, dir.path(), &format!("memory{robots}"));
        let server = run(robots, Some(&url), dir.path(), &format!("server{robots}"));
        println!("{robots:>6}  {memory:>20.0}  {server:>25.0}");
    }
    let _ = server.kill();
    let _ = server.wait();
}
