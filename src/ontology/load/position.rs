//! Where in a file a parser stopped, and its message made fit for one line of a terminal.

use std::fmt;

/// A place in a file, 1-based.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Position {
    /// Line, from 1.
    pub line: u64,
    /// Column, from 1.
    pub column: u64,
}

impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// A position as a message suffix (`:line:column`), or nothing.
pub(super) fn at(position: &Option<Position>) -> String {
    position.map(|p| format!(":{p}")).unwrap_or_default()
}

/// The line and column of a byte offset (columns count characters).
pub(super) fn position_at(bytes: &[u8], offset: u64) -> Position {
    let offset = usize::try_from(offset)
        .unwrap_or(usize::MAX)
        .min(bytes.len());
    let before = &bytes[..offset];
    let line_start = before
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |newline| newline + 1);
    Position {
        line: before.iter().filter(|&&b| b == b'\n').count() as u64 + 1,
        column: String::from_utf8_lossy(&before[line_start..])
            .chars()
            .count() as u64
            + 1,
    }
}

/// Longest parser message kept: some quote the offending text, which can be a whole file.
pub(super) const MESSAGE_LIMIT: usize = 300;

/// A parser's message as one line: pest draws the line and a caret under it (its summary, after
/// `= `, is kept), RDF/XML quotes text with its newlines, and control characters from the input
/// must not reach a terminal.
pub(super) fn one_line(message: &str) -> String {
    let summary = message
        .lines()
        .rev()
        .find_map(|line| line.trim().strip_prefix("= "))
        .filter(|_| message.contains('\n'))
        .unwrap_or(message);
    let mut text = String::new();
    for word in summary.split_whitespace() {
        if !text.is_empty() {
            text.push(' ');
        }
        for c in word.chars() {
            if c.is_control() {
                text.extend(c.escape_default());
            } else {
                text.push(c);
            }
        }
    }
    if let Some((cut, _)) = text.char_indices().nth(MESSAGE_LIMIT) {
        text.truncate(cut);
        text.push_str("...");
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ontology::load::parse_document;

    #[test]
    fn parser_messages_become_one_line_without_control_characters() {
        let text = b"<?xml version=\"1.0\"?>
<rdf:RDF xmlns:rdf=\"http://www.w3.org/1999/02/22-rdf-syntax-ns#\">
some
text\x1b[31m
</rdf:RDF>";
        let message = parse_document("t.rdf", None, text).unwrap_err().to_string();
        assert!(!message.contains(['\n', '\x1b']), "{message:?}");
        assert!(message.contains("some text\\u{1b}[31m"), "{message:?}");
        assert_eq!(one_line(&"x".repeat(1000)).len(), MESSAGE_LIMIT + 3);
    }
}
