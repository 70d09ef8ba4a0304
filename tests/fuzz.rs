//! A brief, deterministic fuzz run of the document loader on the stable toolchain: the real files
//! (and a few in the OWL syntaxes no file here uses), mutated byte-wise by a seeded RNG, each given
//! to the loader the CLI uses. No input may panic, and every error must be one line naming the
//! file. `fuzz/` holds the open-ended libFuzzer target for the same entry point.

use crate::util::root;
use afford::ontology::load::{SourceFormat, detect_format, parse_document};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

/// Mutated inputs per run; `AFFORD_FUZZ_ITERATIONS` runs longer.
const ITERATIONS: usize = 20_000;

const OFN_SEED: &str = "Prefix(:=<http://e.org/o#>)
Prefix(owl:=<http://www.w3.org/2002/07/owl#>)
Ontology(<http://e.org/o> <http://e.org/o/1.0>
Import(<http://e.org/p>)
Declaration(Class(:A))
Declaration(ObjectProperty(:r))
SubClassOf(:A ObjectSomeValuesFrom(:r :B))
EquivalentClasses(:C ObjectIntersectionOf(:A ObjectHasValue(:r :i)))
DataPropertyAssertion(:mass :i \"0.25\"^^<http://www.w3.org/2001/XMLSchema#double>)
)";

const OWX_SEED: &str = r#"<?xml version="1.0"?>
<Ontology xmlns="http://www.w3.org/2002/07/owl#" ontologyIRI="http://e.org/o">
    <Import>http://e.org/p</Import>
    <Declaration><Class IRI="http://e.org/o#A"/></Declaration>
    <SubClassOf><Class IRI="http://e.org/o#A"/><Class IRI="http://e.org/o#B"/></SubClassOf>
    <ClassAssertion><Class IRI="http://e.org/o#A"/><NamedIndividual IRI="http://e.org/o#i"/></ClassAssertion>
</Ontology>"#;

const NT_SEED: &str = "<http://e.org/o> <http://www.w3.org/1999/02/22-rdf-syntax-ns#type> <http://www.w3.org/2002/07/owl#Ontology> .
<http://e.org/o#i> <http://e.org/o#mass> \"0.25\"^^<http://www.w3.org/2001/XMLSchema#double> .
_:b <http://e.org/o#label> \"caf\\u00E9\"@fr .
";

/// Bytes that matter to some syntax, so mutations reach the parsers' rarer branches.
const SPECIAL: &[u8] = b"<>\"'\\\n\r\t @:.;,()[]{}#^_=&?/\x00\xff\xc3\xe2";

/// xorshift64*: a tiny RNG, so the run is the same everywhere with no dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

fn files_under(folder: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(folder)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            files_under(&path, out);
        } else {
            out.push(path);
        }
    }
}

/// The seeds: (file name, bytes).
fn seeds() -> Vec<(String, Vec<u8>)> {
    let mut files = Vec::new();
    files_under(&root().join("ontology"), &mut files);
    files_under(&root().join("tests/data"), &mut files);
    let mut seeds: Vec<(String, Vec<u8>)> = files
        .iter()
        .map(|path| {
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(path).unwrap())
        })
        .collect();
    for (name, text) in [
        ("seed.ofn", OFN_SEED),
        ("seed.owx", OWX_SEED),
        ("seed.nt", NT_SEED),
    ] {
        seeds.push((name.to_owned(), text.as_bytes().to_vec()));
    }
    seeds
}

/// One to four byte-level edits: flip, overwrite, insert, delete, splice, duplicate, truncate.
fn mutate(rng: &mut Rng, input: &mut Vec<u8>, seeds: &[(String, Vec<u8>)]) {
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(input.len() + 1);
        match rng.below(7) {
            0 if !input.is_empty() => {
                let i = at.min(input.len() - 1);
                input[i] ^= 1 << rng.below(8);
            }
            1 if !input.is_empty() => {
                let i = at.min(input.len() - 1);
                input[i] = SPECIAL[rng.below(SPECIAL.len())];
            }
            2 => {
                let byte = if rng.below(2) == 0 {
                    SPECIAL[rng.below(SPECIAL.len())]
                } else {
                    rng.next() as u8
                };
                input.insert(at, byte);
            }
            3 => {
                let end = (at + 1 + rng.below(64)).min(input.len());
                input.drain(at.min(end)..end);
            }
            4 => {
                let other = &seeds[rng.below(seeds.len())].1;
                let from = rng.below(other.len());
                let to = (from + 1 + rng.below(256)).min(other.len());
                input.splice(at..at, other[from..to].iter().copied());
            }
            5 if at < input.len() => {
                let end = (at + 1 + rng.below(128)).min(input.len());
                let chunk = input[at..end].to_vec();
                input.splice(end..end, chunk);
            }
            _ => input.truncate(at),
        }
    }
}

/// The names an input is loaded under: the file name only breaks ties, so other names are tried
/// only when the content does not tell its syntax (or says Turtle, which `.nt` narrows).
fn names_for(name: &str, bytes: &[u8]) -> Vec<String> {
    let mut names = vec![name.to_owned()];
    let extensions: &[&str] = match detect_format(None, bytes) {
        None => &["ttl", "nt", "rdf", "ofn", "owx"],
        Some(SourceFormat::Turtle) => &["nt"],
        Some(_) => &[],
    };
    names.extend(extensions.iter().map(|e| format!("input.{e}")));
    names
}

/// Load one input; describe what went wrong, if anything.
fn load(name: &str, bytes: &[u8]) -> Option<String> {
    let result = catch_unwind(AssertUnwindSafe(|| {
        parse_document(name, Some(Path::new(name)), bytes)
    }));
    match result {
        Err(_) => Some(format!("{name}: the loader panicked")),
        Ok(Ok(_)) => None,
        Ok(Err(error)) => {
            let message = error.to_string();
            if message.contains(['\n', '\r']) {
                Some(format!("{name}: error on several lines: {message:?}"))
            } else if !message.starts_with(name) {
                Some(format!("{name}: error not naming the file: {message:?}"))
            } else {
                None
            }
        }
    }
}

#[test]
fn mutated_documents_load_or_fail_in_one_line() {
    let iterations = std::env::var("AFFORD_FUZZ_ITERATIONS")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(ITERATIONS);
    let seeds = seeds();
    assert!(seeds.len() > 10, "seeds: {}", seeds.len());
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fuzz-failures");
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut failures = Vec::new();
    let mut inputs: Vec<(String, Vec<u8>)> = seeds.clone();
    for _ in 0..iterations {
        let (name, seed) = &seeds[rng.below(seeds.len())];
        let mut input = seed.clone();
        mutate(&mut rng, &mut input, &seeds);
        inputs.push((name.clone(), input));
    }
    for (index, (name, input)) in inputs.iter().enumerate() {
        for name in names_for(name, input) {
            if let Some(failure) = load(&name, input) {
                // Keep the input, so it can become a fixture and be fed to the libFuzzer target.
                std::fs::create_dir_all(&out).unwrap();
                let kept = out.join(format!("{index:05}-{name}"));
                std::fs::write(&kept, input).unwrap();
                failures.push(format!("{failure} (input kept in {})", kept.display()));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} inputs failed:\n{}",
        failures.len(),
        inputs.len(),
        failures.join("\n")
    );
}

/// `fuzz/run.sh` without its tools fuzzes nothing, so it must fail, saying what is missing (run
/// with a PATH that has the shell's `dirname` and neither rustup nor cargo-fuzz).
#[test]
fn fuzz_script_fails_when_it_cannot_fuzz() {
    let bin = tempfile::tempdir().unwrap();
    let dirname = ["/usr/bin/dirname", "/bin/dirname"]
        .into_iter()
        .find(|p| Path::new(p).exists())
        .expect("dirname");
    std::os::unix::fs::symlink(dirname, bin.path().join("dirname")).unwrap();
    let output = crate::util::output_within(
        std::process::Command::new("/bin/sh")
            .arg(root().join("fuzz/run.sh"))
            .env("PATH", bin.path()),
        crate::util::CHILD_TIMEOUT,
    );
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert_eq!(
        stderr.lines().next(),
        Some("fuzz/run.sh: cannot fuzz, missing: cargo-fuzz nightly"),
        "{stderr}"
    );
    assert!(output.stdout.is_empty());
}
