//! A command's output files: checked before any work, the knowledge and inferred graphs of a
//! store as files in the format their extension names, and writing all of a command's outputs
//! or none (`-` is standard output), through [`afford::output`].

use afford::Error;
use afford::knowledge::knowledge_base_header;
use afford::ontology::load::Document;
use afford::ontology::vocab::{LEARNED_ONTOLOGY, OWL};
use afford::output::{FileFormat, format_for};
use afford::store::Graph;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use oxigraph::io::RdfFormat;
use oxigraph::model::{NamedNode, Triple};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

pub use afford::output::{check_output_dir, is_stdout};

/// Check, before any work, that every output can be written (see [`afford::output::check_outputs`]).
pub fn check_outputs(paths: &[&Path]) -> Result<(), Error> {
    Ok(afford::output::check_outputs(paths).map(drop)?)
}

/// The formats a saved graph (`--save-kb`, `--save-inferred`, `dataset --ttl`) is written in, by
/// extension: Turtle first, for `-` and a name with no known extension. Not OWL functional
/// syntax: a learned graph alone lacks the declarations of the ontology it imports, which
/// horned-owl needs to read it (`afford export --data KB -o FILE.ofn` writes both).
pub const GRAPH_FORMATS: [FileFormat; 3] =
    [FileFormat::Turtle, FileFormat::NTriples, FileFormat::RdfXml];

/// Check, before any work, that a saved graph's extension names a format it is written in.
pub fn check_graph_output(path: &Path, what: &'static str) -> Result<(), Error> {
    format_for(path, what, &GRAPH_FORMATS)?;
    Ok(())
}

/// The file of one approach when a run has several (`kb.ttl` → `kb-voting.ttl`); the path
/// itself for one approach, and for standard output.
pub fn per_approach(path: &Path, approach: &str, several: bool) -> PathBuf {
    if !several || is_stdout(path) {
        return path.to_path_buf();
    }
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = match path.extension() {
        Some(extension) => format!("{stem}-{approach}.{}", extension.to_string_lossy()),
        None => format!("{stem}-{approach}"),
    };
    path.with_file_name(name)
}

/// Triples as the bytes of a saved graph, in the format its extension names (checked before
/// any work by [`check_graph_output`]).
fn graph_bytes(triples: &[Triple], path: &Path, what: &'static str) -> Result<Vec<u8>, Error> {
    let rdf = match format_for(path, what, &GRAPH_FORMATS)? {
        FileFormat::NTriples => RdfFormat::NTriples,
        FileFormat::RdfXml => RdfFormat::RdfXml,
        _ => RdfFormat::Turtle,
    };
    Ok(afford::store::serialize_triples(triples, rdf)?)
}

/// The inferred graph of a store (what the rules concluded, the graph the policies read).
pub fn inferred_bytes(
    store: &afford::store::KnowledgeStore,
    path: &Path,
) -> Result<Vec<u8>, Error> {
    let mut triples =
        afford::store::export::one_ontology_header(store.triples(&[Graph::Inferred])?);
    afford::store::sort_triples(&mut triples);
    graph_bytes(&triples, path, "the inferred graph")
}

/// The learned graph of a store as a file whose header imports every ontology it was learned
/// with (the grasping ontology, the catalogues, a new object's file), so that read again it finds
/// them, or says which is missing.
pub fn knowledge_bytes(
    store: &afford::store::KnowledgeStore,
    path: &Path,
    ontologies: &[Document],
) -> Result<Vec<u8>, Error> {
    let mut header = knowledge_base_header();
    let learned = NamedNode::new_unchecked(LEARNED_ONTOLOGY);
    let imports = NamedNode::new_unchecked(format!("{OWL}imports"));
    for iri in ontologies.iter().filter_map(|d| d.ontology_iri.as_deref()) {
        let triple = Triple::new(
            learned.clone(),
            imports.clone(),
            NamedNode::new_unchecked(iri),
        );
        if !header.contains(&triple) {
            // Beside the grasping ontology's import, so the header lists them together.
            header.insert(2, triple);
        }
    }
    let at = header.len();
    let mut triples = header;
    triples.extend(store.triples(&[Graph::Learned, Graph::Counts])?);
    afford::store::sort_triples(&mut triples[at..]);
    graph_bytes(&triples, path, "the knowledge base")
}

/// A chart of `series` as the file at `path` asks: PNG for .png (1200 × 750), else SVG.
pub fn chart_bytes(
    path: &Path,
    title: &str,
    axis: &afford::report::XAxis,
    series: &[afford::report::Series],
) -> Result<Vec<u8>, Error> {
    if path.extension().and_then(|e| e.to_str()) == Some("png") {
        return afford::report::plot_png_with(title, axis, series, 1200, 750).map_err(|e| {
            afford::failure::EngineError::Chart {
                figure: path.display().to_string(),
                message: e.to_string(),
            }
            .into()
        });
    }
    Ok(afford::report::plot_svg_with(title, axis, series).into_bytes())
}

/// Write a command's outputs: the files all or nothing, then devices and FIFOs in place, then
/// standard output; each file and device named once written.
pub fn write_outputs(files: &[(&Path, Vec<u8>)]) -> Result<(), Error> {
    let borrowed: Vec<(&Path, &[u8])> = files.iter().map(|(p, b)| (*p, b.as_slice())).collect();
    let stdout = afford::output::write_outputs(&borrowed)?;
    for (path, _) in files.iter().filter(|(p, _)| !is_stdout(p)) {
        eprintln!("afford: wrote {}", path.display());
    }
    if let Some(bytes) = stdout {
        super::print(bytes);
    }
    Ok(())
}

/// From now on, SIGINT or SIGTERM (Ctrl-C, `kill`) ends the process (status 130), first
/// removing the folder the guard is given ([`InterruptGuard::remove`]), so an interrupted run
/// leaves no half-written folder. Called before the folder is made, so no signal falls between.
/// The signal only sets a flag; a watcher thread does the removal, where any call is safe.
pub fn on_interrupt() -> InterruptGuard {
    use std::sync::atomic::Ordering;
    interrupt::install();
    if !interrupt::WATCHING.swap(true, Ordering::SeqCst) {
        std::thread::spawn(|| {
            loop {
                std::thread::sleep(std::time::Duration::from_millis(20));
                exit_if_interrupted();
            }
        });
    }
    InterruptGuard
}

/// After a signal, remove the staged folder and end with status 130; otherwise return. The
/// watcher calls it, and so does `main` before it reports an error: removing the folder can make
/// a worker's write fail, and that error must not win the race and exit with its own status.
pub fn exit_if_interrupted() {
    use std::sync::atomic::Ordering;
    if !interrupt::SIGNALLED.load(Ordering::SeqCst) {
        return;
    }
    let staging = interrupt::STAGING
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .take();
    if let Some(staging) = staging {
        // Workers may still be writing into it: try until it is gone.
        for _ in 0..50 {
            if std::fs::remove_dir_all(&staging).is_ok() || !staging.exists() {
                break;
            }
        }
    }
    std::process::exit(130);
}

/// Which folder an interrupt removes, until dropped.
pub struct InterruptGuard;

impl InterruptGuard {
    /// Remove `staging` on an interrupt.
    pub fn remove(&self, staging: &Path) {
        *interrupt::STAGING.lock().unwrap_or_else(|e| e.into_inner()) = Some(staging.to_path_buf());
    }
}

impl Drop for InterruptGuard {
    fn drop(&mut self) {
        *interrupt::STAGING.lock().unwrap_or_else(|e| e.into_inner()) = None;
    }
}

mod interrupt {
    use std::path::PathBuf;
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicBool, Ordering};

    pub static STAGING: Mutex<Option<PathBuf>> = Mutex::new(None);
    pub static SIGNALLED: AtomicBool = AtomicBool::new(false);
    pub static WATCHING: AtomicBool = AtomicBool::new(false);

    extern "C" fn on_signal(_: i32) {
        // Only an atomic store: what a signal handler may safely do.
        SIGNALLED.store(true, Ordering::SeqCst);
    }

    #[cfg(unix)]
    pub fn install() {
        // The C library's signal(2), which std links already: no crate for two calls.
        unsafe extern "C" {
            fn signal(signum: i32, handler: extern "C" fn(i32)) -> usize;
        }
        const SIGINT: i32 = 2;
        const SIGTERM: i32 = 15;
        // SAFETY: the handler only stores to an atomic, which is async-signal-safe.
        unsafe {
            signal(SIGINT, on_signal);
            signal(SIGTERM, on_signal);
        }
    }

    #[cfg(not(unix))]
    pub fn install() {
        let _ = on_signal;
    }
}

/// A progress bar on a terminal's standard error; hidden otherwise.
pub(super) fn progress_bar(length: usize, what: &str) -> ProgressBar {
    let bar = ProgressBar::new(length as u64);
    if std::io::stderr().is_terminal() && length > 0 {
        bar.set_draw_target(ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({eta})")
                .expect("a valid template")
                .progress_chars("=> "),
        );
        bar.set_message(what.to_owned());
    } else {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_approach_gets_its_own_file_only_when_there_are_several() {
        let kb = Path::new("out/kb.ttl");
        assert_eq!(
            per_approach(kb, "voting", true),
            Path::new("out/kb-voting.ttl")
        );
        assert_eq!(per_approach(kb, "voting", false), kb);
        assert_eq!(per_approach(Path::new("-"), "voting", true), Path::new("-"));
    }
}
