//! The vote table as text, for `afford vote` and `afford explain`.

use super::terms::{TERM_NAMES, Terms};
use super::votes::VoteRow;
use crate::domain::Grasp;
use std::fmt::Write as _;

/// The vote table as text for `afford vote`: each grasp's k/n and term for G, Sh, Sz and ShSz,
/// and V over `terms`; the chosen grasp is marked with `*`, terms not in V are in parentheses.
pub fn vote_table_text(rows: &[VoteRow], chosen: Grasp, terms: Terms) -> String {
    let mut text = String::new();
    let _ = writeln!(
        text,
        "V = product of {terms}; a term is k/n (successes/attempts), 0.001 if k = 0, 0.5 if n = 0"
    );
    // Each term's column is "k/n p": its name stands over the k/n.
    let _ = write!(text, "  {:<14}", "grasp");
    for (name, used) in TERM_NAMES.iter().zip(terms.flags()) {
        let header = if used {
            (*name).to_owned()
        } else {
            format!("({name})")
        };
        let _ = write!(text, " {header:>7}      ");
    }
    let _ = writeln!(text, " {:>10}", "V");
    for row in rows {
        let mark = if row.grasp == chosen { '*' } else { ' ' };
        let _ = write!(text, "{mark} {:<14}", row.grasp.to_string());
        for term in row.terms() {
            let count = format!("{}/{}", term.successes, term.attempts);
            let _ = write!(text, " {count:>7} {:.3}", term.probability);
        }
        let _ = writeln!(text, " {:>10}", vote_number(row.vote));
    }
    if !terms.flags().iter().all(|used| *used) {
        let _ = writeln!(text, "(terms in parentheses are not in V)");
    }
    text
}

/// V as a reader expects it: six decimals, and scientific notation only below 10⁻⁶ (a product
/// of four terms at m = 0.001 reaches 10⁻¹²).
pub fn vote_number(v: f64) -> String {
    if v == 0.0 || v.abs() >= 1e-6 {
        format!("{v:.6}")
    } else {
        format!("{v:.2e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ontology::vocab::grasping;
    use crate::policy::test_kb::{Kb, TOP_MEDIUM};
    use crate::policy::voting::VoteQuery;

    #[test]
    fn vote_table_marks_the_choice() {
        let kb = Kb::paper_like();
        let set: Terms = "G+Sh".parse().unwrap();
        let rows = VoteQuery::new(&kb.queries, set)
            .unwrap()
            .read(&kb.store, &grasping("cylinder"), &grasping("small"))
            .unwrap();
        let text = vote_table_text(&rows, TOP_MEDIUM, set);
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines[0].contains("G+Sh"), "{text}");
        assert!(
            lines[1].contains("(Sz)") && lines[1].contains("(ShSz)"),
            "{text}"
        );
        let grasp_lines: Vec<&&str> = lines
            .iter()
            .filter(|l| {
                Grasp::ALL
                    .iter()
                    .any(|g| l[2..].starts_with(&g.to_string()))
            })
            .collect();
        assert_eq!(grasp_lines.len(), 16, "{text}");
        let marked: Vec<&&str> = grasp_lines
            .iter()
            .filter(|l| l.starts_with('*'))
            .copied()
            .collect();
        assert_eq!(marked.len(), 1, "{text}");
        assert!(marked[0].contains("top/medium"), "{text}");
        assert!(
            marked[0].contains("3/4 0.750") && marked[0].contains("2/3 0.667"),
            "{text}"
        );
        assert!(text.contains("not in V"), "{text}");
    }
}
