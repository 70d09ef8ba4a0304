//! SPARQL 1.1 servers for the `--endpoint` tests, each started on 127.0.0.1, free ports and a
//! folder of its own, and stopped by its process id: Oxigraph's (`oxigraph serve`, pip install
//! oxigraph) and Virtuoso 7 (Debian's virtuoso-opensource: `virtuoso-t`, `isql-vt`). A server
//! that is not installed makes its tests print SKIP and pass, unless AFFORD_REQUIRE_OXIGRAPH or
//! AFFORD_REQUIRE_VIRTUOSO is set (.ci/run installs both and sets both).

use super::util::{CHILD_TIMEOUT, output_within};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// How long a server may take to answer after it was started (Virtuoso builds its database
/// first: about 40 s on a loaded 2-core machine, a few seconds from the copied template).
const START_TIMEOUT: Duration = Duration::from_secs(240);

/// Which server.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Oxigraph,
    Virtuoso,
}

/// Settings of a Virtuoso server beyond the tests' defaults.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    /// `[SPARQL] ResultSetMaxRows`: the rows (and Graph Store triples) an answer is cut at.
    pub max_rows: usize,
}

impl Default for Limits {
    fn default() -> Self {
        // Virtuoso's shipped figure.
        Limits { max_rows: 10_000 }
    }
}

/// A running server, stopped when dropped.
pub struct Server {
    pub kind: Kind,
    child: Child,
    /// The HTTP port.
    pub port: u16,
    /// Virtuoso's SQL port (isql-vt's).
    sql_port: u16,
    limits: Limits,
    dir: tempfile::TempDir,
}

fn installed(program: &str, version_flag: &str) -> bool {
    // Bounded like every child of a test; a program that cannot be started is not installed.
    Command::new(program)
        .arg(version_flag)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .map(|child| super::util::wait_within(child, CHILD_TIMEOUT))
        .is_ok()
}

impl Kind {
    fn found(self) -> bool {
        let (found, variable, how) = match self {
            Kind::Oxigraph => (
                installed("oxigraph", "--version"),
                "AFFORD_REQUIRE_OXIGRAPH",
                "`oxigraph` is not on PATH (pip install oxigraph)",
            ),
            Kind::Virtuoso => (
                installed("virtuoso-t", "-?") && installed("isql-vt", "-?"),
                "AFFORD_REQUIRE_VIRTUOSO",
                "`virtuoso-t` and `isql-vt` are not on PATH (apt-get install virtuoso-opensource)",
            ),
        };
        if !found {
            assert!(
                std::env::var_os(variable).is_none(),
                "{variable} is set but {how}"
            );
            eprintln!("SKIP: {how}; endpoint test not run against {self:?}");
        }
        found
    }
}

pub fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

impl Server {
    /// A fresh server of that kind, or None (with a message) when it is not installed.
    pub fn start(kind: Kind) -> Option<Server> {
        Server::start_with(kind, Limits::default())
    }

    /// A fresh server with these limits (Virtuoso's; Oxigraph has none).
    pub fn start_with(kind: Kind, limits: Limits) -> Option<Server> {
        if !kind.found() {
            return None;
        }
        let dir = tempfile::tempdir().unwrap();
        if kind == Kind::Virtuoso {
            let template = virtuoso_template();
            for file in ["virtuoso.db", "virtuoso.trx"] {
                let from = template.join(file);
                if from.exists() {
                    std::fs::copy(&from, dir.path().join(file)).unwrap();
                }
            }
        }
        Some(Server::at(kind, dir, free_port(), free_port(), limits))
    }

    fn at(kind: Kind, dir: tempfile::TempDir, port: u16, sql_port: u16, limits: Limits) -> Server {
        let child = spawn(kind, dir.path(), port, sql_port, limits);
        let server = Server {
            kind,
            child,
            port,
            sql_port,
            limits,
            dir,
        };
        server.wait_until_answering();
        server
    }

    fn wait_until_answering(&self) {
        let started = Instant::now();
        let ask = format!("{}?query=ASK%7B%7D", self.url());
        loop {
            if TcpStream::connect(("127.0.0.1", self.port)).is_ok() && answers(&ask) {
                return;
            }
            assert!(
                started.elapsed() < START_TIMEOUT,
                "{:?} did not answer on port {} within {START_TIMEOUT:?}",
                self.kind,
                self.port
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// The query URL `--endpoint` takes (the other services are derived from it).
    pub fn url(&self) -> String {
        match self.kind {
            Kind::Oxigraph => format!("http://127.0.0.1:{}/query", self.port),
            Kind::Virtuoso => format!("http://127.0.0.1:{}/sparql", self.port),
        }
    }

    /// Kill it (by its process id) and wait for it to be gone.
    pub fn kill(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }

    /// Start it again on the same folder and ports.
    pub fn restart(mut self) -> Server {
        self.kill();
        // A killed Virtuoso leaves its lock file; what it committed is in its transaction log.
        let _ = std::fs::remove_file(self.dir.path().join("virtuoso.lck"));
        self.child = spawn(
            self.kind,
            self.dir.path(),
            self.port,
            self.sql_port,
            self.limits,
        );
        self.wait_until_answering();
        self
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.kill();
    }
}

/// Whether an HTTP GET of `url` answers 200, within a second (no client crate in the tests: a
/// request by hand over a socket).
fn answers(url: &str) -> bool {
    use std::io::{Read, Write};
    let Some(rest) = url.strip_prefix("http://") else {
        return false;
    };
    let (host, path) = rest.split_at(rest.find('/').unwrap_or(rest.len()));
    let Ok(mut stream) = TcpStream::connect(host) else {
        return false;
    };
    let _ = stream.set_read_timeout(Some(Duration::from_secs(1)));
    let request = format!(
        "GET {path} HTTP/1.1\r\nHost: {host}\r\nAccept: application/sparql-results+json\r\n\
         Connection: close\r\n\r\n"
    );
    if stream.write_all(request.as_bytes()).is_err() {
        return false;
    }
    let mut head = [0u8; 12];
    stream.read_exact(&mut head).is_ok() && head.starts_with(b"HTTP/1.1 200")
}

fn spawn(kind: Kind, dir: &Path, port: u16, sql_port: u16, limits: Limits) -> Child {
    let mut command = match kind {
        Kind::Oxigraph => {
            let mut command = Command::new("oxigraph");
            command
                .args(["serve", "--location"])
                .arg(dir.join("store"))
                .args(["--bind", &format!("127.0.0.1:{port}")]);
            command
        }
        Kind::Virtuoso => {
            std::fs::write(
                dir.join("virtuoso.ini"),
                virtuoso_ini(port, sql_port, limits),
            )
            .unwrap();
            let mut command = Command::new("virtuoso-t");
            command
                .args(["+foreground", "+configfile", "virtuoso.ini"])
                .current_dir(dir);
            command
        }
    };
    command
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("{kind:?} starts: {e}"))
}

/// A virtuoso.ini for a server in its own folder, on loopback only.
fn virtuoso_ini(port: u16, sql_port: u16, limits: Limits) -> String {
    format!(
        "[Database]\n\
         DatabaseFile = virtuoso.db\nErrorLogFile = virtuoso.log\nLockFile = virtuoso.lck\n\
         TransactionFile = virtuoso.trx\nxa_persistent_file = virtuoso.pxa\nStriping = 0\n\
         TempStorage = TempDatabase\n\
         [TempDatabase]\n\
         DatabaseFile = virtuoso-temp.db\nTransactionFile = virtuoso-temp.trx\nStriping = 0\n\
         [Parameters]\n\
         ServerPort = 127.0.0.1:{sql_port}\nDisableUnixSocket = 1\nCheckpointInterval = 60\n\
         CaseMode = 2\nDirsAllowed = .\nNumberOfBuffers = 10000\nMaxDirtyBuffers = 6000\n\
         [HTTPServer]\n\
         ServerPort = 127.0.0.1:{port}\nServerRoot = .\nServerThreads = 10\nCharset = UTF-8\n\
         [SPARQL]\n\
         ResultSetMaxRows = {}\nMaxQueryExecutionTime = 120\n",
        limits.max_rows
    )
}

/// Run SQL in a Virtuoso through isql-vt (as its administrator, dba, whose password the new
/// database sets to dba), bounded by the tests' child timeout.
fn isql(sql_port: u16, sql: &str) {
    let output = output_within(
        Command::new("isql-vt").args([&sql_port.to_string(), "dba", "dba", &format!("exec={sql}")]),
        CHILD_TIMEOUT,
    );
    assert!(
        output.status.success(),
        "isql-vt {sql}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
}

/// A Virtuoso database made once (building one takes the most of a server's first start), with
/// SPARQL updates granted to the anonymous user and checkpointed, kept in the target folder's
/// test scratch space for later runs. Each server starts from a copy of it.
fn virtuoso_template() -> &'static PathBuf {
    static TEMPLATE: OnceLock<PathBuf> = OnceLock::new();
    TEMPLATE.get_or_init(|| {
        let scratch = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
        let folder = scratch.join("virtuoso-template");
        if folder.join("ready").exists() {
            return folder;
        }
        // Built aside and renamed into place, so a run stopped midway leaves no half template.
        let building = scratch.join(format!("virtuoso-template-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&building);
        std::fs::create_dir_all(&building).unwrap();
        let (port, sql_port) = (free_port(), free_port());
        let mut child = spawn(Kind::Virtuoso, &building, port, sql_port, Limits::default());
        let started = Instant::now();
        let ask = format!("http://127.0.0.1:{port}/sparql?query=ASK%7B%7D");
        while !answers(&ask) {
            assert!(
                started.elapsed() < START_TIMEOUT,
                "Virtuoso did not answer within {START_TIMEOUT:?} (building its database)"
            );
            std::thread::sleep(Duration::from_millis(200));
        }
        isql(sql_port, "GRANT SPARQL_UPDATE TO \"SPARQL\"; checkpoint;");
        let _ = child.kill();
        let _ = child.wait();
        std::fs::write(building.join("ready"), "").unwrap();
        let _ = std::fs::remove_dir_all(&folder);
        std::fs::rename(&building, &folder).unwrap();
        folder
    })
}
