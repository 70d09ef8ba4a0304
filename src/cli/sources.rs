//! The line a run ends with on standard error: which ontology files and which SPARQL folder it
//! used (stdout's formats stay as they are). Recorded when a command opens its session.

use super::args::Inputs;
use afford::session::Sources;
use afford::store::queries::QuerySource;
use std::sync::Mutex;

static LINE: Mutex<Option<String>> = Mutex::new(None);

/// The SPARQL a command runs, as every command decides it (`afford::session::query_source`):
/// the one place the command line turns `--queries` and `--ontology` into a source.
pub fn queries(inputs: &Inputs) -> Result<QuerySource, afford::Error> {
    Ok(afford::session::query_source(
        inputs.queries.as_deref(),
        &inputs.ontology,
    )?)
}

/// Remember the sources of the session a command opened (the first one opened is reported).
pub fn record(sources: &Sources) {
    let mut line = LINE.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    if line.is_none() {
        *line = Some(describe(sources));
    }
}

/// The recorded line, if a session was opened.
pub fn take() -> Option<String> {
    LINE.lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
        .take()
}

const EMBEDDED: &str = "embedded:ontology/";

/// `ontology embedded (grasping.ttl, ...) · queries embedded`, with the user's files named as
/// given and what each replaced.
pub fn describe(sources: &Sources) -> String {
    let all_embedded = sources.ontology.iter().all(|n| n.starts_with(EMBEDDED));
    let ontology = if all_embedded {
        let names: Vec<&str> = sources
            .ontology
            .iter()
            .map(|n| n.trim_start_matches(EMBEDDED))
            .collect();
        format!("embedded ({})", names.join(", "))
    } else {
        let names: Vec<String> = sources
            .ontology
            .iter()
            .map(|name| match name.strip_prefix(EMBEDDED) {
                Some(shipped) => format!("embedded {shipped}"),
                None => match sources.replaced.iter().find(|(user, _)| user == name) {
                    Some((_, shipped)) => format!(
                        "{name} (in place of {})",
                        shipped.strip_prefix("embedded:").unwrap_or(shipped)
                    ),
                    None => name.clone(),
                },
            })
            .collect();
        names.join(", ")
    };
    let queries = match &sources.queries {
        Some(folder) => format!("{}/ (over the embedded)", folder.display()),
        None => "embedded".to_owned(),
    };
    let mut line = format!("ontology {ontology} · queries {queries}");
    if let Some(skipped) = &sources.skipped {
        line += &format!(" · {skipped}");
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_replaced_shipped_file_is_named_with_the_file_in_its_place() {
        let sources = Sources {
            ontology: vec![
                "embedded:ontology/grasping.ttl".to_owned(),
                "copy/objects.ttl".to_owned(),
            ],
            replaced: vec![(
                "copy/objects.ttl".to_owned(),
                "embedded:ontology/objects.ttl".to_owned(),
            )],
            queries: None,
            skipped: None,
        };
        assert_eq!(
            describe(&sources),
            "ontology embedded grasping.ttl, copy/objects.ttl (in place of ontology/objects.ttl) · queries embedded"
        );
    }
}
