//! The store's error: every variant names its source (a file or a query's name), and tells bad
//! input from a failure of the store or a server.

use super::syntax;
use crate::ontology::load::Position;

/// What went wrong in the store. Every variant names its source (a file or a query's name).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StoreError {
    /// A SPARQL text is not valid SPARQL.
    #[error("{source_name}{}: SPARQL syntax error: {message}", position_text(.position))]
    Syntax {
        /// The query file or name.
        source_name: String,
        /// Where, when the parser says.
        position: Option<Position>,
        /// What was expected.
        message: String,
    },
    /// A query or update failed while running.
    #[error("{source_name}: SPARQL evaluation failed: {message}")]
    Evaluation {
        /// The query file or name.
        source_name: String,
        /// The cause.
        message: String,
    },
    /// A rule file would do what rules may not (delete, or write outside the `next` graph).
    #[error("{source_name}: {message}")]
    RuleRefused {
        /// The rule file.
        source_name: String,
        /// What it does and what was expected.
        message: String,
    },
    /// A query returned a value of the wrong kind.
    #[error("{source_name}: unexpected result: {message}")]
    UnexpectedResult {
        /// The query file or name.
        source_name: String,
        /// What was expected.
        message: String,
    },
    /// The store itself failed.
    #[error("store: {0}")]
    Storage(#[from] oxigraph::store::StorageError),
    /// A query file could not be read.
    #[error("{source_name}: cannot read: {error}")]
    Read {
        /// The file.
        source_name: String,
        /// The cause.
        error: std::io::Error,
    },
    /// A SPARQL server failed or could not be reached: the request's URL and what happened (the
    /// server's error body, on one line).
    #[error("{url}: {message}")]
    Remote {
        /// The service's URL.
        url: String,
        /// What went wrong.
        message: String,
    },
    /// A server's URL that cannot be used.
    #[error("endpoint {url}: {message}")]
    BadEndpoint {
        /// The URL given.
        url: String,
        /// What was expected.
        message: String,
    },
    /// A run identifier that cannot go into IRIs.
    #[error("run identifier {run:?}: expected 1 to 64 letters, digits, '-' or '_'")]
    BadRunId {
        /// The identifier given.
        run: String,
    },
    /// A run identifier whose graphs a server already holds.
    #[error(
        "run identifier {run:?}: the server already holds this run's graphs (expected a new identifier)"
    )]
    RunExists {
        /// The identifier given.
        run: String,
    },
    /// A run identifier a reading command names that the server holds no graphs of.
    #[error(
        "run identifier {run:?}: the server holds no graphs of this run (expected one of: {known})"
    )]
    NoSuchRun {
        /// The identifier given.
        run: String,
        /// The runs the server's index lists.
        known: String,
    },
    /// Saved knowledge that cannot be read as afford wrote it (an action without its count, a
    /// count that is no positive integer).
    #[error("{source_name}: {message}")]
    Knowledge {
        /// The file (or what was read).
        source_name: String,
        /// What is wrong and what was expected.
        message: String,
    },
    /// Serialising the store failed.
    #[error("{source_name}: cannot write: {error}")]
    Io {
        /// The target.
        source_name: String,
        /// The cause.
        error: std::io::Error,
    },
}

fn position_text(position: &Option<Position>) -> String {
    position.map(|p| format!(":{p}")).unwrap_or_default()
}

impl StoreError {
    /// True when the user's input is at fault (a query, a file, an endpoint, a run id: exit
    /// status 2), false when the store or the server failed (1).
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            StoreError::Syntax { .. }
                | StoreError::RuleRefused { .. }
                | StoreError::Read { .. }
                | StoreError::Io { .. }
                | StoreError::UnexpectedResult { .. }
                | StoreError::BadEndpoint { .. }
                | StoreError::BadRunId { .. }
                | StoreError::RunExists { .. }
                | StoreError::NoSuchRun { .. }
                | StoreError::Knowledge { .. }
        )
    }

    /// A syntax error from oxigraph's SPARQL parser, with the position taken out of its message
    /// and its list of expected tokens made short (what stands there, and what could).
    pub fn syntax(
        source_name: &str,
        text: &str,
        error: &oxigraph::sparql::SparqlSyntaxError,
    ) -> Self {
        let shown = error.to_string();
        // The parser's message reads "error at LINE:COLUMN: expected ...".
        let (position, message) = match shown.strip_prefix("error at ") {
            Some(rest) => match rest.split_once(": ") {
                Some((place, message)) => {
                    let position = place.split_once(':').and_then(|(line, column)| {
                        Some(Position {
                            line: line.parse().ok()?,
                            column: column.parse().ok()?,
                        })
                    });
                    (position, message.to_owned())
                }
                None => (None, shown.clone()),
            },
            None => (None, shown.clone()),
        };
        // One line: the parser's list of expected tokens spans lines and can run long.
        let message = message.split_whitespace().collect::<Vec<_>>().join(" ");
        let found = position.map(|p| found_at(text, p));
        let mut message = syntax::short_expectation(&message, found.as_deref());
        if message.chars().count() > 160 {
            message = message.chars().take(160).collect::<String>() + " …";
        }
        StoreError::Syntax {
            source_name: source_name.to_owned(),
            position,
            message,
        }
    }

    pub(super) fn evaluation(source_name: &str, error: impl std::fmt::Display) -> Self {
        StoreError::Evaluation {
            source_name: source_name.to_owned(),
            message: error.to_string(),
        }
    }
}

/// What stands at a place of a text: a word, one character, or the end.
fn found_at(text: &str, position: Position) -> String {
    let Some(line) = text.lines().nth(position.line.saturating_sub(1) as usize) else {
        return "the end of the text".to_owned();
    };
    let rest: String = line
        .chars()
        .skip(position.column.saturating_sub(1) as usize)
        .collect();
    let rest = rest.trim_start();
    let word: String = rest
        .chars()
        .take_while(|c| c.is_alphanumeric() || matches!(c, '_' | ':' | '?' | '$'))
        .collect();
    match (word.is_empty(), rest.chars().next()) {
        (false, _) => format!("'{word}'"),
        (true, Some(c)) => format!("'{c}'"),
        (true, None) if text.lines().count() <= position.line as usize => {
            "the end of the text".to_owned()
        }
        (true, None) => "the end of the line".to_owned(),
    }
}
