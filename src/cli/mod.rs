//! The thin command line: turns arguments into library calls and prints what they return.

pub mod args;
mod commands;
mod explain;
mod outputs;
mod trust;
mod visit;
mod worlds;

use afford::Error;
use afford::ontology::check;
use afford::session::{Session, SessionOptions};
use afford::store::queries::{self, QuerySource};
use afford::store::results::{OutputFormat, write_answer};
use afford::store::{Graph, Query};
use args::{Cli, Command, Format, Inputs};
use oxigraph::io::RdfFormat;
use std::io::Write;
use std::path::Path;

/// Run a parsed command line; the exit status comes from the error's kind.
pub fn run(cli: Cli) -> Result<(), Error> {
    match cli.command {
        Command::Check { paths } => run_check(&paths),
        Command::Verify(args) => trust::verify(&args),
        Command::Query {
            file,
            expression,
            data,
            format,
            list,
            inputs,
        } => run_query(
            file.as_deref(),
            expression.as_deref(),
            &data,
            format,
            list,
            &inputs,
        ),
        Command::Export {
            out,
            data,
            without_inferred,
            only_inferred,
            inputs,
        } => {
            let graphs: &[Graph] = if only_inferred {
                &[Graph::Inferred]
            } else if without_inferred {
                &[Graph::Ontology, Graph::Learned]
            } else {
                &[Graph::Ontology, Graph::Learned, Graph::Inferred]
            };
            run_export(&out, &data, graphs, &inputs)
        }
        Command::Simulate {
            object,
            region,
            force,
            render,
            world,
            inputs,
        } => commands::simulate(&object, &region, &force, render.as_deref(), &world, &inputs),
        Command::Dataset {
            out,
            ttl,
            outcomes,
            world,
            objects,
            inputs,
        } => commands::dataset(
            out.as_deref(),
            ttl.as_deref(),
            outcomes.as_deref(),
            &world,
            &objects,
            &inputs,
        ),
        Command::Experiment {
            approaches,
            protocol,
            threads,
            literal,
            voting,
            noise,
            visit,
            outcomes,
            hand,
            out,
            save_kb,
            save_inferred,
            hybrid,
            inputs,
        } => commands::experiment(
            commands::ExperimentArgs {
                approaches,
                trials: protocol.trials,
                seed: protocol.seed,
                cap: protocol.cap,
                threads,
                literal,
                voting,
                hybrid,
                noise,
                visit: visit::visit_choices(&visit),
                outcomes,
                hand: hand.hand,
                out,
                save_kb,
                save_inferred,
            },
            &inputs,
        ),
        Command::Vote {
            object,
            data,
            voting,
            seed,
            outcomes,
            inputs,
        } => commands::vote(&object, &data, &voting, seed, outcomes.as_deref(), &inputs),
        Command::Explain {
            object,
            data,
            approach,
            voting,
            seed,
            format,
            outcomes,
            inputs,
        } => explain::explain(
            explain::ExplainArgs {
                object: &object,
                data: &data,
                approach,
                voting: &voting,
                seed,
                format,
                outcomes: outcomes.as_deref(),
            },
            &inputs,
        ),
        Command::Figures {
            out_dir,
            protocol,
            episodes,
            outcomes,
            objects,
            hand,
            inputs,
        } => commands::figures(
            &out_dir,
            &protocol,
            episodes,
            outcomes.as_deref(),
            &objects,
            hand.hand.as_deref(),
            &inputs,
        ),
    }
}

pub(crate) fn options(inputs: &Inputs, data: &[std::path::PathBuf]) -> SessionOptions {
    SessionOptions {
        ontology: inputs.ontology.clone(),
        queries: inputs.queries.clone(),
        data: data.to_vec(),
        ..SessionOptions::default()
    }
}

pub(crate) fn print(bytes: &[u8]) {
    let mut stdout = std::io::stdout().lock();
    // A closed pipe (afford ... | head) is not an error worth reporting.
    let _ = stdout.write_all(bytes);
    let _ = stdout.flush();
}

fn run_check(paths: &[std::path::PathBuf]) -> Result<(), Error> {
    let session = Session::open(&SessionOptions {
        ontology: paths.to_vec(),
        ..SessionOptions::default()
    })?;
    let report = check::check(&session.documents, &session.objects, &session.hands);
    let mut out = String::new();
    for (name, format, triples) in &report.files {
        out += &format!("{name}: {format}, {triples} triples\n");
    }
    let c = &report.counts;
    out += &format!(
        "{} classes, {} object properties, {} data properties, {} annotation properties, {} individuals, {} axioms, {} objects, {} hands\n",
        c.classes,
        c.object_properties,
        c.data_properties,
        c.annotation_properties,
        c.individuals,
        c.axioms,
        c.objects,
        c.hands
    );
    let per_catalogue: Vec<String> = session
        .memberships
        .names()
        .into_iter()
        .filter_map(|name| {
            let objects = session.memberships.select(&session.objects, name).ok()?;
            Some(format!("{name} {}", objects.objects.len()))
        })
        .collect();
    out += &format!("catalogues: {}\n", per_catalogue.join(", "));
    print(out.as_bytes());
    if report.is_clean() {
        print(b"ok: the engine can run on this ontology\n");
        Ok(())
    } else {
        for problem in &report.problems {
            eprintln!("afford: {problem}");
        }
        Err(Error::Invalid(format!(
            "check found {} problem(s)",
            report.problems.len()
        )))
    }
}

fn run_query(
    file: Option<&Path>,
    expression: Option<&str>,
    data: &[std::path::PathBuf],
    format: Format,
    list: bool,
    inputs: &Inputs,
) -> Result<(), Error> {
    if list {
        let source = inputs
            .queries
            .clone()
            .map(QuerySource::from_folder)
            .unwrap_or_default();
        let mut out = String::new();
        for (path, _) in queries::EMBEDDED {
            if path.ends_with(".rq") {
                // The first comment line of the file that would run (an override's, if any).
                let (_, text) = source.text(path)?;
                out += &format!("queries/{path:<45} {}\n", queries::summary(&text));
            }
        }
        print(out.as_bytes());
        return Ok(());
    }
    let (name, text) = match (file, expression) {
        (Some(path), None) => queries::read_named(&path.display().to_string())?,
        (None, Some(text)) => ("-e".to_owned(), text.to_owned()),
        _ => {
            return Err(Error::Invalid(
                "query: expected a query file or -e TEXT".to_owned(),
            ));
        }
    };
    // Parse first: a syntax error is reported before any file is loaded.
    let query = Query::parse(&name, &text).map_err(|error| {
        if looks_like_update(&text) {
            Error::Invalid(format!(
                "{name}: this is a SPARQL update; afford query is read-only (expected SELECT, ASK, CONSTRUCT or DESCRIBE)"
            ))
        } else {
            error.into()
        }
    })?;
    let session = Session::open(&options(inputs, data))?;
    let answer = session.store.run(&query, &[])?;
    let output = match format {
        Format::Table => OutputFormat::Table,
        Format::Csv => OutputFormat::Csv,
        Format::Tsv => OutputFormat::Tsv,
        Format::Json => OutputFormat::Json,
    };
    print(&write_answer(&answer, output)?);
    Ok(())
}

fn looks_like_update(text: &str) -> bool {
    let upper = text.to_ascii_uppercase();
    ["INSERT", "DELETE", "LOAD ", "CLEAR ", "DROP ", "CREATE "]
        .iter()
        .any(|word| upper.contains(word))
}

fn run_export(
    out: &Path,
    data: &[std::path::PathBuf],
    graphs: &[Graph],
    inputs: &Inputs,
) -> Result<(), Error> {
    let format = match out.extension().and_then(|e| e.to_str()) {
        Some("ttl") => RdfFormat::Turtle,
        Some("nt") => RdfFormat::NTriples,
        Some("owl") | Some("rdf") | Some("xml") => RdfFormat::RdfXml,
        _ => {
            return Err(Error::Invalid(format!(
                "{}: unknown output format: expected .ttl (Turtle), .nt (N-Triples), .owl or .rdf (RDF/XML)",
                out.display()
            )));
        }
    };
    let session = Session::open(&options(inputs, data))?;
    let bytes = session.store.serialize(graphs, format)?;
    afford::error::write_atomically(out, &bytes)?;
    eprintln!("afford: wrote {}", out.display());
    Ok(())
}
