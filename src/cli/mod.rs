//! The thin command line: turns arguments into library calls and prints what they return.

pub mod args;
mod commands;
mod error;
mod explain;
pub mod flags;
mod init;
mod inspect;
mod lifelong;
mod manual;
mod objects;
pub mod outputs;
mod records;
mod results;
pub(crate) mod server;
mod setup;
mod sources;
mod trust;
mod visit;
mod worlds;

use afford::Error;
use afford::session::{Session, SessionOptions};
use afford::store::queries;
use afford::store::results::{OutputFormat, write_answer};
use afford::store::{Answer, Graph, Query};
use args::{Cli, Command, Format, Inputs, QueryArgs};
use clap::CommandFactory;
pub use error::CliError;
use oxigraph::io::RdfFormat;
use std::io::Write;
use std::path::Path;

/// Run a parsed command line; the exit status comes from the error's kind.
pub fn run(cli: Cli, given: &flags::Given) -> Result<(), CliError> {
    for note in flags::check(&cli.command, given)? {
        eprintln!("afford: note: {note}");
    }
    let verbose = cli.verbose;
    let result = dispatch(cli.command, verbose);
    if result.is_ok()
        && let Some(line) = sources::take()
    {
        eprintln!("afford: {line}");
    }
    result
}

fn dispatch(command: Command, verbose: bool) -> Result<(), CliError> {
    match command {
        Command::Check { paths } => run_check(&paths),
        Command::Verify(args) => trust::verify(&args),
        Command::Disagree(args) => trust::disagree(&args),
        Command::Query(args) => match &args.show {
            Some(name) => show_query(name, &args.inputs),
            None => run_query(&args),
        },
        Command::Export {
            out,
            data,
            without_inferred,
            only_inferred,
            server,
            inputs,
        } => {
            outputs::check_outputs(&[&out])?;
            let graphs: &[Graph] = if only_inferred {
                &[Graph::Inferred]
            } else if without_inferred {
                &[Graph::Ontology, Graph::Learned, Graph::Counts]
            } else {
                &[
                    Graph::Ontology,
                    Graph::Learned,
                    Graph::Counts,
                    Graph::Inferred,
                ]
            };
            run_export(&out, &data, graphs, &server, &inputs)
        }
        Command::Push {
            files,
            graph,
            run_id,
            server,
            inputs,
        } => server::push(
            &files,
            graph.as_deref(),
            run_id.as_deref(),
            &server,
            &inputs,
        ),
        Command::Simulate {
            object,
            region,
            force,
            render,
            format,
            world,
            objects: lookup,
            inputs,
        } => inspect::simulate(
            &objects::object_id(&object),
            &region,
            &force,
            render.as_deref(),
            format,
            (&world, &lookup),
            &inputs,
        )
        .map_err(CliError::from),
        Command::Dataset(args) => commands::dataset(&args),
        Command::Experiment(mut args) => {
            args.verbose = verbose;
            commands::experiment(args)
        }
        Command::Vote {
            object,
            data,
            voting,
            seed,
            outcomes,
            objects: lookup,
            format,
            server,
            inputs,
        } => inspect::vote(
            &objects::object_id(&object),
            server::Knowledge {
                data: &data,
                server: &server,
                lookup: &lookup,
            },
            &voting,
            seed,
            outcomes.as_deref(),
            format,
            &inputs,
        )
        .map_err(CliError::from),
        Command::Explain {
            object,
            data,
            approach,
            voting,
            seed,
            format,
            outcomes,
            objects: lookup,
            server,
            inputs,
        } => explain::explain(
            explain::ExplainArgs {
                object: &objects::object_id(&object),
                knowledge: server::Knowledge {
                    data: &data,
                    server: &server,
                    lookup: &lookup,
                },
                approach,
                voting: &voting,
                seed,
                format,
                outcomes: outcomes.as_deref(),
            },
            &inputs,
        )
        .map_err(CliError::from),
        Command::Figures {
            out_dir,
            protocol,
            episodes,
            outcomes,
            check,
            rerun,
            only,
            readme,
            objects,
            hand,
            inputs,
        } => commands::figures(
            match check.as_deref() {
                Some(dir) => commands::FiguresTarget::Check(
                    dir,
                    afford::figures::Rerun {
                        trials: rerun,
                        only: only.clone(),
                        readme: readme.clone(),
                    },
                ),
                None => commands::FiguresTarget::Write(&out_dir),
            },
            &protocol,
            episodes,
            outcomes.as_deref(),
            &objects,
            hand.hand.as_deref(),
            &inputs,
        ),
        Command::Objects {
            objects,
            format,
            inputs,
        } => objects::list(&objects, format, &inputs).map_err(CliError::from),
        Command::Completions { shell } => {
            let mut out = Vec::new();
            clap_complete::generate(shell, &mut Cli::command(), "afford", &mut out);
            print(&out);
            Ok(())
        }
        Command::Man {
            subcommand,
            out_dir,
        } => manual::man(subcommand.as_deref(), out_dir.as_deref()),
        Command::Init { dir } => init::init(&dir),
    }
}

/// clap's error as one line: its message, the arguments it lists (those missing), and its tip
/// when it has one (a similar name).
pub fn usage_error_line(error: &clap::Error) -> String {
    let text = error.render().to_string();
    let mut lines = text.lines();
    let first = lines
        .next()
        .unwrap_or_default()
        .trim_start_matches("error: ")
        .to_owned();
    let mut line = first;
    let mut listed: Vec<&str> = Vec::new();
    let mut tips: Vec<&str> = Vec::new();
    for raw in lines {
        let rest = raw.trim();
        if rest.starts_with("[possible values") {
            line = format!("{line} {rest}");
        } else if let Some(tip) = rest.strip_prefix("tip: ") {
            tips.push(tip);
        } else if raw.starts_with("  ") && !rest.is_empty() && tips.is_empty() {
            // The indented list after "the following required arguments were not provided:".
            listed.push(rest);
        } else if rest.starts_with("Usage:") {
            break;
        }
    }
    if !listed.is_empty() {
        line = format!("{} {}", line, listed.join(", "));
    }
    if tips.is_empty() {
        line
    } else {
        format!("{line} ({})", tips.join("; "))
    }
}

/// Print a shipped query's text (`afford query --show NAME`): an override's under --queries.
fn show_query(name: &str, inputs: &Inputs) -> Result<(), CliError> {
    let shipped = name.strip_prefix("queries/").unwrap_or(name);
    let source = sources::queries(inputs)?;
    if !queries::EMBEDDED.iter().any(|(path, _)| *path == shipped) {
        return Err(Error::from(afford::domain::UnknownName::new(
            "shipped query",
            name,
            queries::EMBEDDED.iter().map(|(path, _)| *path),
        ))
        .into());
    }
    let (_, text) = source.text(shipped)?;
    print(text.as_bytes());
    Ok(())
}

/// Open the engine's session, its sources remembered for the run's last line.
pub(crate) fn open(options: &SessionOptions) -> Result<Session, Error> {
    let session = Session::open(options)?;
    sources::record(&session.sources);
    Ok(session)
}

pub(crate) fn options(inputs: &Inputs, data: &[std::path::PathBuf]) -> SessionOptions {
    SessionOptions {
        ontology: inputs.ontology.clone(),
        queries: inputs.queries.clone(),
        data: data.to_vec(),
        ..SessionOptions::default()
    }
}

/// Print `text` where the report goes: standard output, or standard error when an output file
/// is standard output (`--out -`), so that the file's bytes are alone there.
pub(crate) fn report(text: &str, stdout_taken: bool) {
    if stdout_taken {
        eprint!("{text}");
    } else {
        print(text.as_bytes());
    }
}

pub(crate) fn print(bytes: &[u8]) {
    let mut stdout = std::io::stdout().lock();
    // A closed pipe (afford ... | head) is not an error worth reporting.
    let _ = stdout.write_all(bytes);
    let _ = stdout.flush();
}

fn run_check(paths: &[std::path::PathBuf]) -> Result<(), CliError> {
    // Opened unchecked: check reports every problem itself.
    let session = open(&SessionOptions {
        ontology: paths.to_vec(),
        unchecked: true,
        ..SessionOptions::default()
    })?;
    let report = session.check();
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
        Err(CliError::CheckFailed {
            problems: report.problems.len(),
        })
    }
}

fn run_query(args: &QueryArgs) -> Result<(), CliError> {
    let QueryArgs {
        file,
        expression,
        data,
        format,
        list,
        server,
        inputs,
        ..
    } = args;
    let (file, expression, format, list) = (file.as_deref(), expression.as_deref(), *format, *list);
    if list {
        let source = sources::queries(inputs)?;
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
            return Err(CliError::NoQuery);
        }
    };
    // Parse first: a syntax error is reported before any file is loaded.
    let query = Query::parse(&name, &text).map_err(|error| {
        if looks_like_update(&text) {
            CliError::UpdateAsQuery { name: name.clone() }
        } else {
            error.into()
        }
    })?;
    let answer = match server::endpoint(&server.server)? {
        Some(_) if !data.is_empty() => return Err(data_with_endpoint()),
        Some(endpoint) => server::query(&endpoint, &query, server.run.as_deref(), inputs)?,
        None => open(&options(inputs, data))?.store.run(&query, &[])?,
    };
    let output = match format {
        Format::Table => OutputFormat::Table,
        Format::Csv => OutputFormat::Csv,
        Format::Tsv => OutputFormat::Tsv,
        Format::Json => OutputFormat::Json,
    };
    let mut bytes = match (&answer, format) {
        // A graph has no rows: Turtle for people, JSON-LD for programs, no CSV or TSV.
        (Answer::Graph(triples), Format::Json) => {
            let mut sorted = triples.clone();
            afford::store::sort_triples(&mut sorted);
            afford::store::serialize_triples(
                &sorted,
                RdfFormat::JsonLd {
                    profile: oxigraph::io::JsonLdProfileSet::empty(),
                },
            )?
        }
        (Answer::Graph(_), Format::Csv | Format::Tsv) => {
            return Err(afford::output::OutputError::GraphAsTable {
                name: name.to_owned(),
                format: if format == Format::Csv {
                    "--format csv"
                } else {
                    "--format tsv"
                },
            }
            .into());
        }
        (Answer::Solutions(solutions), Format::Table) => {
            write_answer(&Answer::Solutions(readable_numbers(solutions)), output)?
        }
        _ => write_answer(&answer, output)?,
    };
    // A text file ends in a newline; oxigraph's JSON does not.
    if bytes.last().is_some_and(|b| *b != b'\n') {
        bytes.push(b'\n');
    }
    print(&bytes);
    Ok(())
}

/// Decimal and floating-point values as a person reads them in a table (`0.6111`, not
/// `0.611111111111111111`; never `-0`); the W3C formats keep every digit.
fn readable_numbers(solutions: &afford::store::Solutions) -> afford::store::Solutions {
    use oxigraph::model::{Literal, Term};
    use oxigraph::sparql::QuerySolution;
    let xsd = afford::ontology::vocab::XSD;
    let shown = |term: &Option<Term>| -> Option<Term> {
        let Some(Term::Literal(literal)) = term else {
            return term.clone();
        };
        let datatype = literal.datatype().as_str();
        let floating = ["decimal", "double", "float"]
            .iter()
            .any(|t| datatype == format!("{xsd}{t}"));
        match literal.value().parse::<f64>() {
            Ok(value) if floating && value.is_finite() => {
                let text = if value != 0.0 && value.abs() < 0.0001 {
                    format!("{value:.3e}")
                } else {
                    records::readable(value, 4)
                };
                Some(Literal::new_simple_literal(text).into())
            }
            _ => term.clone(),
        }
    };
    afford::store::Solutions {
        variables: solutions.variables.clone(),
        rows: solutions
            .rows
            .iter()
            .map(|row| {
                let values: Vec<Option<Term>> = row.values().iter().map(shown).collect();
                QuerySolution::from((solutions.variables.clone(), values))
            })
            .collect(),
    }
}

fn looks_like_update(text: &str) -> bool {
    let upper = text.to_ascii_uppercase();
    ["INSERT", "DELETE", "LOAD ", "CLEAR ", "DROP ", "CREATE "]
        .iter()
        .any(|word| upper.contains(word))
}

fn data_with_endpoint() -> CliError {
    CliError::NotWithEndpoint {
        flags: "--data with --endpoint",
        reason: "the knowledge is read from the server (push the files there with afford push)",
    }
}

fn run_export(
    out: &Path,
    data: &[std::path::PathBuf],
    graphs: &[Graph],
    server: &args::ReadArgs,
    inputs: &Inputs,
) -> Result<(), CliError> {
    let extension = if outputs::is_stdout(out) {
        Some("ttl")
    } else {
        out.extension().and_then(|e| e.to_str())
    };
    let format = match extension {
        Some("ttl") => Some(RdfFormat::Turtle),
        Some("nt") => Some(RdfFormat::NTriples),
        Some("owl") | Some("rdf") | Some("xml") => Some(RdfFormat::RdfXml),
        Some("ofn") => None,
        _ => {
            return Err(CliError::ExportFormat {
                path: out.to_path_buf(),
            });
        }
    };
    let store = match server::endpoint(&server.server)? {
        Some(_) if !data.is_empty() => return Err(data_with_endpoint()),
        Some(endpoint) => server::store_of(&endpoint, graphs, server.run.as_deref(), inputs)?,
        None => open(&options(inputs, data))?.store,
    };
    let bytes = match format {
        Some(format) => store.serialize(graphs, format)?,
        None => {
            let mut triples = afford::store::export::one_ontology_header(store.triples(graphs)?);
            afford::store::sort_triples(&mut triples);
            afford::store::export::functional_syntax(&triples)
                .map_err(|e| afford::output::OutputError::FunctionalSyntax {
                    path: out.display().to_string(),
                    message: e.to_string(),
                })
                .map_err(Error::from)?
        }
    };
    Ok(outputs::write_outputs(&[(out, bytes)])?)
}
