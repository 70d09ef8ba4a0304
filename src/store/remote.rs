//! A SPARQL 1.1 server over HTTP: queries and updates by the SPARQL 1.1 Protocol, whole graphs by
//! the Graph Store Protocol. Any server that speaks both works (Oxigraph's `oxigraph serve`,
//! Apache Jena Fuseki); the engine's own knowledge stays in memory and is sent here.
//!
//! Waits and retries are bounded and stated once ([`TIMEOUT`], [`TRIES`], [`BACKOFF`]). A query
//! (which changes nothing) is retried after any failure of the connection; an update or a graph
//! load only when the connection was refused, so that a request the server may have applied is
//! never sent twice. The server's error body is kept in the error, on one line.

pub mod bind;
pub mod dialect;
pub mod index;
pub mod publish;
pub mod skolem;

use super::{Answer, Query, Solutions, StoreError};
use oxhttp::model::{Body, Method, Request, StatusCode, header};
use oxigraph::io::{RdfFormat, RdfParser};
use oxigraph::model::{NamedNode, Term, Triple};
use oxigraph::sparql::QuerySolution;
use oxigraph::sparql::results::{
    QueryResultsFormat, QueryResultsParser, SliceQueryResultsParserOutput,
};
use std::io::ErrorKind;
use std::time::Duration;

/// How long one request may take to connect, send or receive (each, not in total).
pub const TIMEOUT: Duration = Duration::from_secs(30);
/// How many times a request is tried before its error is reported.
pub const TRIES: usize = 3;
/// The wait before the second try; doubled before each later one (0.2 s, then 0.4 s).
pub const BACKOFF: Duration = Duration::from_millis(200);
/// At most this much of an error body is shown.
const BODY_SHOWN: usize = 400;

/// A server's three services. With one URL given, a URL ending in `/query` (Oxigraph's layout)
/// gives `/update` and `/store` beside it; one ending in `/sparql` (Virtuoso's) takes updates
/// there and has its Graph Store at `/sparql-graph-crud`; any other URL serves all three
/// (Fuseki's dataset URL).
pub struct Endpoint {
    /// The SPARQL 1.1 Protocol query service.
    pub query: String,
    /// The update service.
    pub update: String,
    /// The Graph Store Protocol service.
    pub store: String,
    client: oxhttp::Client,
}

/// Whether a failed request may be tried again.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Retry {
    /// After any failure of the connection: the request changes nothing.
    Safe,
    /// Only when the connection was refused: nothing was sent.
    Refused,
}

impl Endpoint {
    /// The services at `query`, with the update and Graph Store services given or derived.
    pub fn new(query: &str, update: Option<&str>, store: Option<&str>) -> Result<Self, StoreError> {
        for url in [Some(query), update, store].into_iter().flatten() {
            check_url(url)?;
        }
        let (update_beside, store_beside) =
            match (query.strip_suffix("/query"), query.strip_suffix("/sparql")) {
                (Some(base), _) => (format!("{base}/update"), format!("{base}/store")),
                (None, Some(_)) => (query.to_owned(), format!("{query}-graph-crud")),
                (None, None) => (query.to_owned(), query.to_owned()),
            };
        Ok(Endpoint {
            query: query.to_owned(),
            update: update.map_or(update_beside, str::to_owned),
            store: store.map_or(store_beside, str::to_owned),
            client: oxhttp::Client::new()
                .with_global_timeout(TIMEOUT)
                .with_user_agent(concat!("afford/", env!("CARGO_PKG_VERSION")))
                .expect("the user agent is a valid header"),
        })
    }

    /// Check that the server answers a query (`alive`, queries/remote/alive.rq): called before
    /// any work, so that a server that is down is reported at once.
    pub fn check(&self, alive: &Query) -> Result<(), StoreError> {
        match self.query(alive, &[], &[])? {
            Answer::Boolean(_) => Ok(()),
            _ => Err(StoreError::UnexpectedResult {
                source_name: alive.source_name.clone(),
                message: "expected an ASK query".to_owned(),
            }),
        }
    }

    /// Run a query over the merge of `dataset`'s graphs (the server's default graph when empty),
    /// with variables bound by a VALUES block ([`bind`]), never by pasting text.
    pub fn query(
        &self,
        query: &Query,
        bindings: &[(&str, Term)],
        dataset: &[NamedNode],
    ) -> Result<Answer, StoreError> {
        // The graphs are both the default graph (merged) and the named ones, as the in-memory
        // store's queries read the union and may still name a graph.
        let text = bind::bound_text(query, bindings, dataset)?;
        let mut form = form_urlencoded::Serializer::new(String::new());
        form.append_pair("query", &text);
        let form = form.finish();
        let accept = if bind::is_graph_query(query) {
            "application/n-triples"
        } else {
            "application/sparql-results+json"
        };
        let request = || {
            Request::builder()
                .method(Method::POST)
                .uri(&self.query)
                .header(header::CONTENT_TYPE, "application/x-www-form-urlencoded")
                .header(header::ACCEPT, accept)
                .body(Body::from(form.clone()))
        };
        let reply = self.send(&self.query, request, Retry::Safe)?;
        let unexpected = |message: String| StoreError::Remote {
            url: self.query.clone(),
            message: format!("{}: {message}", query.source_name),
        };
        let answer = if reply.content_type.starts_with("application/n-triples")
            || accept == "application/n-triples"
        {
            Answer::Graph(
                parse_n_triples(&reply.body)
                    .map_err(|e| unexpected(format!("unreadable N-Triples answer: {e}")))?,
            )
        } else {
            match QueryResultsParser::from_format(QueryResultsFormat::Json)
                .for_slice(&reply.body)
                .map_err(|e| unexpected(format!("unreadable SPARQL JSON results: {e}")))?
            {
                SliceQueryResultsParserOutput::Boolean(value) => Answer::Boolean(value),
                SliceQueryResultsParserOutput::Solutions(solutions) => {
                    let variables = solutions.variables().to_vec();
                    let booleans = dialect::boolean_variables(&query.text);
                    let mut rows = Vec::new();
                    for row in solutions {
                        let row = row.map_err(|e| {
                            unexpected(format!("unreadable SPARQL JSON results: {e}"))
                        })?;
                        let mut values = Vec::with_capacity(variables.len());
                        for (variable, value) in variables.iter().zip(row.values()) {
                            let value = value.clone().map(skolem::unskolemised_term);
                            values.push(match value {
                                Some(term) if booleans.contains(variable.as_str()) => {
                                    Some(dialect::boolean(&term).ok_or_else(|| {
                                        unexpected(format!(
                                            "?{}: expected a boolean, the server answered {term}",
                                            variable.as_str()
                                        ))
                                    })?)
                                }
                                other => other,
                            });
                        }
                        rows.push(QuerySolution::from((variables.clone(), values)));
                    }
                    Answer::Solutions(Solutions { variables, rows })
                }
            }
        };
        // A server that cuts answers at a row limit (Virtuoso's ResultSetMaxRows, which it
        // reports in X-SPARQL-MaxRows) would give a wrong answer without an error.
        let rows = match &answer {
            Answer::Solutions(solutions) => solutions.rows.len(),
            Answer::Graph(triples) => triples.len(),
            Answer::Boolean(_) => 0,
        };
        if let Some(limit) = reply.max_rows.filter(|limit| rows >= *limit) {
            return Err(unexpected(format!(
                "the server cut the answer at its limit of {limit} rows (X-SPARQL-MaxRows): \
                 raise the limit (Virtuoso: ResultSetMaxRows in virtuoso.ini) or ask for less"
            )));
        }
        Ok(answer)
    }

    /// Check that the server answers a query over exactly the graphs given: the `probe`
    /// (queries/remote/dataset_probe.rq) must be true over `dataset`, which includes the
    /// ontology's graph and not the index's. A server that ignored the dataset (reading its own
    /// default graph, or the union of every graph) would answer every query over other graphs
    /// than asked, without an error.
    pub fn check_dataset(&self, probe: &Query, dataset: &[NamedNode]) -> Result<(), StoreError> {
        match self.query(probe, &[], dataset)? {
            Answer::Boolean(true) => Ok(()),
            Answer::Boolean(false) => Err(StoreError::Remote {
                url: self.query.clone(),
                message: format!(
                    "{}: the server does not read the graphs a query names (FROM, FROM NAMED): \
                     its answers would be over other graphs",
                    probe.source_name
                ),
            }),
            _ => Err(StoreError::UnexpectedResult {
                source_name: probe.source_name.clone(),
                message: "expected an ASK query".to_owned(),
            }),
        }
    }

    /// Send one SPARQL update request: the server applies it whole or not at all.
    pub fn update(&self, text: &str) -> Result<(), StoreError> {
        let request = || {
            Request::builder()
                .method(Method::POST)
                .uri(&self.update)
                .header(header::CONTENT_TYPE, "application/sparql-update")
                .body(Body::from(text.to_owned()))
        };
        self.send(&self.update, request, Retry::Refused).map(drop)
    }

    /// Replace a named graph with these triples (Graph Store Protocol PUT).
    pub fn put_graph(&self, graph: &NamedNode, triples: &[Triple]) -> Result<(), StoreError> {
        self.load_graph(Method::PUT, graph, triples)
    }

    /// Add these triples to a named graph, keeping what it holds (Graph Store Protocol POST).
    pub fn post_graph(&self, graph: &NamedNode, triples: &[Triple]) -> Result<(), StoreError> {
        self.load_graph(Method::POST, graph, triples)
    }

    /// The triples of a named graph (Graph Store Protocol GET).
    pub fn get_graph(&self, graph: &NamedNode) -> Result<Vec<Triple>, StoreError> {
        let url = self.graph_url(graph);
        let request = || {
            Request::builder()
                .method(Method::GET)
                .uri(&url)
                .header(header::ACCEPT, "application/n-triples")
                .body(Body::empty())
        };
        let reply = self.send(&url, request, Retry::Safe)?;
        parse_n_triples(&reply.body).map_err(|e| StoreError::Remote {
            url: url.clone(),
            message: format!("unreadable N-Triples answer: {e}"),
        })
    }

    fn load_graph(
        &self,
        method: Method,
        graph: &NamedNode,
        triples: &[Triple],
    ) -> Result<(), StoreError> {
        let url = self.graph_url(graph);
        let mut body = String::new();
        for triple in triples {
            // N-Triples: oxigraph's Display of a triple is its N-Triples form. Blank nodes go as
            // skolem IRIs, so that graphs sent in several requests keep their links.
            body.push_str(&skolem::skolemised(triple).to_string());
            body.push_str(" .\n");
        }
        let request = || {
            Request::builder()
                .method(method.clone())
                .uri(&url)
                .header(header::CONTENT_TYPE, "application/n-triples")
                .body(Body::from(body.clone()))
        };
        self.send(&url, request, Retry::Refused).map(drop)
    }

    fn graph_url(&self, graph: &NamedNode) -> String {
        let mut query = form_urlencoded::Serializer::new(String::new());
        query.append_pair("graph", graph.as_str());
        let separator = if self.store.contains('?') { '&' } else { '?' };
        format!("{}{separator}{}", self.store, query.finish())
    }

    /// Send a request, tried again as `retry` allows; the server's reply.
    fn send<F>(&self, url: &str, request: F, retry: Retry) -> Result<Reply, StoreError>
    where
        F: Fn() -> Result<Request<Body>, oxhttp::model::Error>,
    {
        let remote = |message: String| StoreError::Remote {
            url: url.to_owned(),
            message,
        };
        let mut wait = BACKOFF;
        let mut tries = 0;
        loop {
            tries += 1;
            let built = request().map_err(|e| remote(format!("cannot build the request: {e}")))?;
            let error = match self.client.request(built) {
                Ok(response) => {
                    let status = response.status();
                    let text_of = |name: &str| {
                        response
                            .headers()
                            .get(name)
                            .and_then(|v| v.to_str().ok())
                            .map(str::to_owned)
                    };
                    let content_type = text_of(header::CONTENT_TYPE.as_str()).unwrap_or_default();
                    let max_rows = text_of("x-sparql-maxrows").and_then(|v| v.trim().parse().ok());
                    let body = response.into_body().to_vec();
                    match body {
                        Ok(body) if status.is_success() => {
                            return Ok(Reply {
                                content_type,
                                max_rows,
                                body,
                            });
                        }
                        Ok(body) => {
                            let message = status_message(status, &body);
                            // A server busy or restarting may answer 503 before it applied anything.
                            if status == StatusCode::SERVICE_UNAVAILABLE && tries < TRIES {
                                std::thread::sleep(wait);
                                wait *= 2;
                                continue;
                            }
                            return Err(remote(message));
                        }
                        Err(error) => error,
                    }
                }
                Err(error) => error,
            };
            let again = match retry {
                Retry::Safe => true,
                Retry::Refused => error.kind() == ErrorKind::ConnectionRefused,
            };
            if !again || tries >= TRIES {
                let after = if tries > 1 {
                    format!(" (after {tries} tries)")
                } else {
                    String::new()
                };
                let what = match error.kind() {
                    ErrorKind::ConnectionRefused => "cannot connect (is the server running?)",
                    ErrorKind::WouldBlock | ErrorKind::TimedOut => {
                        "no answer within the timeout of 30 s"
                    }
                    _ => "request failed",
                };
                return Err(remote(format!("{what}: {error}{after}")));
            }
            std::thread::sleep(wait);
            wait *= 2;
        }
    }
}

/// What a server answered.
struct Reply {
    content_type: String,
    /// The row limit the server says it applied (`X-SPARQL-MaxRows`), if it says so.
    max_rows: Option<usize>,
    body: Vec<u8>,
}

/// Triples in N-Triples, their skolem IRIs blank nodes again.
fn parse_n_triples(body: &[u8]) -> Result<Vec<Triple>, oxigraph::io::RdfSyntaxError> {
    RdfParser::from_format(RdfFormat::NTriples)
        .for_slice(body)
        .map(|quad| quad.map(|q| skolem::unskolemised(Triple::from(q))))
        .collect()
}

/// `HTTP 400 Bad Request: <the body's start, on one line>`.
fn status_message(status: StatusCode, body: &[u8]) -> String {
    let text = String::from_utf8_lossy(body);
    let mut shown = text.split_whitespace().collect::<Vec<_>>().join(" ");
    if shown.chars().count() > BODY_SHOWN {
        shown = shown.chars().take(BODY_SHOWN).collect::<String>() + " …";
    }
    let reason = status.canonical_reason().unwrap_or("");
    if shown.is_empty() {
        format!("HTTP {} {reason}", status.as_u16())
    } else {
        format!("HTTP {} {reason}: {shown}", status.as_u16())
    }
}

/// Only plain `http://host[:port]/…` URLs: the engine speaks to a server it was pointed at,
/// without TLS (a loopback or lab network server).
fn check_url(url: &str) -> Result<(), StoreError> {
    let bad = |message: &str| StoreError::BadEndpoint {
        url: url.to_owned(),
        message: message.to_owned(),
    };
    let Some(rest) = url.strip_prefix("http://") else {
        return Err(bad("expected an http:// URL (https is not supported)"));
    };
    let host = rest.split(['/', '?']).next().unwrap_or_default();
    if host.is_empty() {
        return Err(bad("expected a host after http://"));
    }
    url.parse::<oxhttp::model::Uri>()
        .map_err(|e| bad(&format!("not a URL: {e}")))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn services_are_derived_from_a_query_url() {
        let endpoint = Endpoint::new("http://127.0.0.1:7878/query", None, None).unwrap();
        assert_eq!(endpoint.update, "http://127.0.0.1:7878/update");
        assert_eq!(endpoint.store, "http://127.0.0.1:7878/store");
        let virtuoso = Endpoint::new("http://127.0.0.1:8890/sparql", None, None).unwrap();
        assert_eq!(virtuoso.update, "http://127.0.0.1:8890/sparql");
        assert_eq!(virtuoso.store, "http://127.0.0.1:8890/sparql-graph-crud");
        let fuseki = Endpoint::new("http://lab:3030/kb", None, None).unwrap();
        assert_eq!(fuseki.update, "http://lab:3030/kb");
        assert_eq!(
            fuseki.graph_url(&NamedNode::new_unchecked(
                "https://w3id.org/afford/graph/a b"
            )),
            "http://lab:3030/kb?graph=https%3A%2F%2Fw3id.org%2Fafford%2Fgraph%2Fa+b"
        );
    }

    #[test]
    fn bad_urls_are_refused() {
        for url in ["https://x/query", "ftp://x", "http://", "http:///query"] {
            assert!(
                matches!(
                    Endpoint::new(url, None, None),
                    Err(StoreError::BadEndpoint { .. })
                ),
                "{url}"
            );
        }
    }

    #[test]
    fn a_refused_connection_is_reported_after_the_stated_tries() {
        // A port nobody listens on: bind one, then free it.
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap()
            .port();
        let endpoint =
            Endpoint::new(&format!("http://127.0.0.1:{port}/query"), None, None).unwrap();
        let error = endpoint.update("INSERT DATA {}").unwrap_err().to_string();
        assert!(error.contains("cannot connect"), "{error}");
        assert!(error.contains(&format!("after {TRIES} tries")), "{error}");
    }

    #[test]
    fn error_bodies_are_shown_on_one_line() {
        let message = status_message(StatusCode::BAD_REQUEST, b"Parse error\n at 1:3");
        assert_eq!(message, "HTTP 400 Bad Request: Parse error at 1:3");
    }
}
