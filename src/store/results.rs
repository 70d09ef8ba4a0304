//! Writing query answers for people (an aligned table) and programs (the W3C SPARQL 1.1 CSV, TSV and
//! JSON results formats, and Turtle for graphs).

use super::{Answer, Solutions, StoreError};
use oxigraph::io::RdfFormat;
use oxigraph::model::Term;
use oxigraph::sparql::results::{QueryResultsFormat, QueryResultsSerializer};

/// How to print an answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputFormat {
    /// An aligned text table with prefixed names.
    Table,
    /// W3C SPARQL 1.1 CSV results.
    Csv,
    /// W3C SPARQL 1.1 TSV results.
    Tsv,
    /// W3C SPARQL 1.1 JSON results.
    Json,
}

/// A term as a person reads it: prefixed IRIs, plain literal values.
pub fn show_term(term: &Term) -> String {
    match term {
        Term::NamedNode(node) => compact_iri(node.as_str()),
        Term::BlankNode(node) => format!("_:{}", node.as_str()),
        Term::Literal(literal) => literal.value().to_owned(),
    }
}

pub use crate::ontology::vocab::compact_iri;

/// Write an answer in the given format.
pub fn write_answer(answer: &Answer, format: OutputFormat) -> Result<Vec<u8>, StoreError> {
    match answer {
        Answer::Graph(triples) => {
            let mut sorted = triples.clone();
            super::sort_triples(&mut sorted);
            super::serialize_triples(&sorted, RdfFormat::Turtle)
        }
        Answer::Boolean(value) => match results_format(format) {
            None => Ok(format!("{value}\n").into_bytes()),
            Some(results_format) => QueryResultsSerializer::from_format(results_format)
                .serialize_boolean_to_writer(Vec::new(), *value)
                .map_err(io_error),
        },
        Answer::Solutions(solutions) => match results_format(format) {
            None => Ok(table(solutions).into_bytes()),
            Some(results_format) => {
                let mut writer = QueryResultsSerializer::from_format(results_format)
                    .serialize_solutions_to_writer(Vec::new(), solutions.variables.clone())
                    .map_err(io_error)?;
                for row in &solutions.rows {
                    writer.serialize(row).map_err(io_error)?;
                }
                writer.finish().map_err(io_error)
            }
        },
    }
}

fn io_error(error: std::io::Error) -> StoreError {
    StoreError::Io {
        source_name: "standard output".to_owned(),
        error,
    }
}

fn results_format(format: OutputFormat) -> Option<QueryResultsFormat> {
    match format {
        OutputFormat::Table => None,
        OutputFormat::Csv => Some(QueryResultsFormat::Csv),
        OutputFormat::Tsv => Some(QueryResultsFormat::Tsv),
        OutputFormat::Json => Some(QueryResultsFormat::Json),
    }
}

/// An aligned table of the solutions, a header line first and a count last.
pub fn table(solutions: &Solutions) -> String {
    let header: Vec<String> = solutions
        .variables
        .iter()
        .map(|v| v.as_str().to_owned())
        .collect();
    let rows: Vec<Vec<String>> = solutions
        .rows
        .iter()
        .map(|row| {
            solutions
                .variables
                .iter()
                .map(|v| row.get(v).map(show_term).unwrap_or_default())
                .collect()
        })
        .collect();
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in &rows {
        for (width, cell) in widths.iter_mut().zip(row) {
            *width = (*width).max(cell.chars().count());
        }
    }
    let line = |cells: &[String]| {
        let padded: Vec<String> = cells
            .iter()
            .zip(&widths)
            .map(|(cell, width)| format!("{cell:<width$}"))
            .collect();
        padded.join("  ").trim_end().to_owned() + "\n"
    };
    let mut out = line(&header);
    out += &(widths
        .iter()
        .map(|w| "-".repeat(*w))
        .collect::<Vec<_>>()
        .join("  ")
        + "\n");
    for row in &rows {
        out += &line(row);
    }
    out += &format!(
        "({} row{})\n",
        rows.len(),
        if rows.len() == 1 { "" } else { "s" }
    );
    out
}
