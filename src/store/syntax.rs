//! A SPARQL parser's list of expected tokens made short: what stands at the place, and what
//! could stand there, in words when the list is every start of a term.

/// `expected one of "$", "(", ...` as `found '}': expected a term (...)`, or the first few
/// tokens; any other message is kept.
pub fn short_expectation(message: &str, found: Option<&str>) -> String {
    let list = message
        .strip_prefix("expected one of ")
        .or_else(|| message.strip_prefix("expected "));
    let Some(list) = list else {
        return message.to_owned();
    };
    let tokens: Vec<String> = list
        .split(", ")
        .filter(|t| t.len() >= 3 && t.starts_with('"') && t.ends_with('"'))
        .map(|t| t[1..t.len() - 1].replace("\\\"", "\""))
        .collect();
    let has = |token: &str| tokens.iter().any(|t| t == token);
    let expected = if has("?") && has("<") && (has("\"") || has("'")) {
        "a term: a variable, an IRI, a prefixed name, a literal or a blank node".to_owned()
    } else if tokens.is_empty() {
        // Only character classes: keep the parser's words, which say more than nothing.
        list.to_owned()
    } else {
        let mut words: Vec<String> = tokens.iter().take(6).map(|t| format!("'{t}'")).collect();
        if tokens.len() > words.len() {
            words.push(format!("or {} more", tokens.len() - words.len()));
        }
        words.join(", ")
    };
    match found {
        Some(found) => format!("found {found}: expected {expected}"),
        None => format!("expected {expected}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_start_of_a_term_reads_as_a_term() {
        let message = r#"expected one of "$", "'", "'''", "(", "*", "+", "-", ".", "/", ":", "<", "<<", "?", "[", "\"", "_:", "false", "true", ['0'..='9']"#;
        assert_eq!(
            short_expectation(message, Some("'}'")),
            "found '}': expected a term: a variable, an IRI, a prefixed name, a literal or a blank node"
        );
    }

    #[test]
    fn a_short_list_is_kept_and_a_long_one_cut() {
        assert_eq!(
            short_expectation(r#"expected one of "{", "WHERE""#, Some("'?x'")),
            "found '?x': expected '{', 'WHERE'"
        );
        let long = r#"expected one of "a", "b", "c", "d", "e", "f", "g", "h""#;
        assert_eq!(
            short_expectation(long, None),
            "expected 'a', 'b', 'c', 'd', 'e', 'f', or 2 more"
        );
        assert_eq!(
            short_expectation("unknown prefix x", None),
            "unknown prefix x"
        );
    }
}
