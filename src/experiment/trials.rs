//! Each trial's attempts as text, one line a trial: what a learning curve is computed from, kept
//! beside a committed curve so that the curve can be re-derived from it and its first trials re-run
//! and compared (`afford figures --check`).

use super::TrialRecord;

/// The first line of a trials file.
const HEADER: &str = "# afford trials: one line per trial, the attempts at each object position \
                      in order; a + marks a visit that ended at the attempt cap";

/// A trials file that cannot be read.
#[derive(Debug, thiserror::Error)]
#[error("{source_name}:{line}: {message}")]
pub struct TrialsError {
    /// The file.
    pub source_name: String,
    /// The line, from 1.
    pub line: usize,
    /// What was expected.
    pub message: String,
}

/// The trials as text (their orders are not kept: a curve needs the attempts by position only,
/// and the orders follow from the seed).
pub fn to_text(trials: &[TrialRecord]) -> String {
    let mut out = String::from(HEADER);
    out.push('\n');
    for trial in trials {
        let line: Vec<String> = trial
            .attempts
            .iter()
            .zip(&trial.capped)
            .map(|(attempts, capped)| format!("{attempts}{}", if *capped { "+" } else { "" }))
            .collect();
        out += &line.join(" ");
        out.push('\n');
    }
    out
}

/// Read trials written by [`to_text`].
pub fn parse(source_name: &str, text: &str) -> Result<Vec<TrialRecord>, TrialsError> {
    let error = |line: usize, message: String| TrialsError {
        source_name: source_name.to_owned(),
        line,
        message,
    };
    let mut trials = Vec::new();
    for (index, line) in text.lines().enumerate() {
        let line_number = index + 1;
        if line.starts_with('#') || line.trim().is_empty() {
            continue;
        }
        let mut attempts = Vec::new();
        let mut capped = Vec::new();
        for word in line.split_whitespace() {
            let (number, cap) = match word.strip_suffix('+') {
                Some(number) => (number, true),
                None => (word, false),
            };
            let value: usize = number.parse().ok().filter(|v| *v >= 1).ok_or_else(|| {
                error(
                    line_number,
                    format!(
                        "expected a number of attempts (1 or more, + if capped), found `{word}`"
                    ),
                )
            })?;
            attempts.push(value);
            capped.push(cap);
        }
        trials.push(TrialRecord {
            order: Vec::new(),
            attempts,
            capped,
        });
    }
    Ok(trials)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trials_read_back_as_written() {
        let trials = vec![
            TrialRecord {
                order: vec![],
                attempts: vec![2, 1, 64],
                capped: vec![false, false, true],
            },
            TrialRecord {
                order: vec![],
                attempts: vec![1, 3, 1],
                capped: vec![false; 3],
            },
        ];
        let text = to_text(&trials);
        assert!(text.ends_with("2 1 64+\n1 3 1\n"), "{text}");
        assert_eq!(parse("t.txt", &text).unwrap(), trials);
    }

    #[test]
    fn a_bad_count_names_its_line() {
        let error = parse("t.txt", "# header\n1 2\n1 x 3\n").unwrap_err();
        assert_eq!(
            error.to_string(),
            "t.txt:3: expected a number of attempts (1 or more, + if capped), found `x`"
        );
    }
}
