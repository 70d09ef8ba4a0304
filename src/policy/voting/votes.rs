//! Approach I's evidence: the vote table, each grasp's four terms of Eq. 1 and V, from one
//! aggregate query, queries/voting/votes.rq, over the same attempt triples the ontology policy
//! reads (there is no second record of attempts).

use super::terms::Terms;
use crate::domain::Grasp;
use crate::policy::PolicyError;
use crate::policy::evidence::{GraspRow, rows_about, rows_by_grasp};
use crate::store::queries::QuerySource;
use crate::store::{KnowledgeStore, Query, StoreError};
use oxigraph::model::{Literal, NamedNode, Term};
use oxigraph::sparql::QuerySolution;

/// The paper's estimate for a probability that is zero (successes = 0 < attempts).
pub const ZERO_ESTIMATE: f64 = 0.001;
/// The paper's estimate for a probability that is undefined (no attempt to divide by).
pub const UNDEFINED_ESTIMATE: f64 = 0.5;

/// One term of Eq. 1 for one grasp: the matching attempts and what the query made of them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TermCount {
    /// Matching attempts (n).
    pub attempts: u64,
    /// Matching successful attempts (k).
    pub successes: u64,
    /// The term: k / n, [`ZERO_ESTIMATE`] where k = 0 < n, [`UNDEFINED_ESTIMATE`] where n = 0.
    pub probability: f64,
}

/// The paper's estimate of a term from its counts: k / n, 0.001 if that is zero, 0.5 if undefined.
/// The same arithmetic as queries/voting/votes.rq, in doubles.
pub fn estimate(successes: u64, attempts: u64) -> f64 {
    if attempts == 0 {
        UNDEFINED_ESTIMATE
    } else if successes == 0 {
        ZERO_ESTIMATE
    } else {
        successes as f64 / attempts as f64
    }
}

/// One grasp's row of the vote table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VoteRow {
    /// The grasp.
    pub grasp: Grasp,
    /// Term 1, every attempt with the grasp.
    pub g: TermCount,
    /// Term 2, attempts on object types of the object's shape.
    pub sh: TermCount,
    /// Term 3, attempts on object types of the object's size.
    pub sz: TermCount,
    /// Term 4, attempts on object types of the object's shape and size.
    pub shsz: TermCount,
    /// V, as the query computed it for the policy's terms.
    pub vote: f64,
}

impl VoteRow {
    /// The four terms in Eq. 1's order.
    pub fn terms(&self) -> [&TermCount; 4] {
        [&self.g, &self.sh, &self.sz, &self.shsz]
    }

    /// V recomputed in Rust from the counts, for the given terms (a term not used counts as 1;
    /// multiplied in Eq. 1's order, as the query does).
    pub fn vote_from_counts(&self, terms: Terms) -> f64 {
        self.terms()
            .iter()
            .zip(terms.flags())
            .map(|(term, used)| {
                if used {
                    estimate(term.successes, term.attempts)
                } else {
                    1.0
                }
            })
            .fold(1.0, |product, factor| product * factor)
    }
}

/// Reads the vote table: queries/voting/votes.rq with the object's shape and size and the terms
/// V multiplies bound (the voting and the hybrid policies both read it).
#[derive(Clone)]
pub struct VoteQuery {
    query: Query,
    /// Which terms V multiplies.
    pub terms: Terms,
}

impl VoteQuery {
    /// The reader with queries/voting/votes.rq.
    pub fn new(queries: &QuerySource, terms: Terms) -> Result<Self, PolicyError> {
        Ok(VoteQuery {
            query: queries.query("voting/votes.rq")?,
            terms,
        })
    }

    /// The vote table for an object of this shape and size: counts, terms and V for each of the
    /// 16 grasps, in grasp order.
    pub fn read(
        &self,
        store: &KnowledgeStore,
        shape: &NamedNode,
        size: &NamedNode,
    ) -> Result<Vec<VoteRow>, PolicyError> {
        let flag = |used: bool| Term::from(Literal::from(used));
        let rows = rows_about(
            store,
            &self.query,
            shape,
            size,
            &[
                ("useG", flag(self.terms.g)),
                ("useSh", flag(self.terms.sh)),
                ("useSz", flag(self.terms.sz)),
                ("useShSz", flag(self.terms.shsz)),
            ],
        )?;
        rows_from_solutions(&self.query.source_name, &rows).map_err(PolicyError::from)
    }
}

/// The 16 rows of a vote query's solutions, in grasp order.
fn rows_from_solutions(
    source_name: &str,
    solutions: &[QuerySolution],
) -> Result<Vec<VoteRow>, StoreError> {
    rows_by_grasp(source_name, solutions, |row: &GraspRow<'_>| {
        let term = |suffix: &str| -> Result<TermCount, StoreError> {
            Ok(TermCount {
                attempts: row.count(&format!("n{suffix}"))?,
                successes: row.count(&format!("k{suffix}"))?,
                probability: row.real(&format!("p{suffix}"))?,
            })
        };
        Ok(VoteRow {
            grasp: row.grasp,
            g: term("G")?,
            sh: term("Sh")?,
            sz: term("Sz")?,
            shsz: term("ShSz")?,
            vote: row.real("vote")?,
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ontology::vocab::grasping;
    use crate::policy::test_kb::{ABOVE_SMALL, BOTTOM_LARGE, Kb, TOP_MEDIUM};

    fn counts(term: &TermCount) -> (u64, u64) {
        (term.successes, term.attempts)
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1e-300)
    }

    fn terms(name: &str) -> Terms {
        name.parse().unwrap()
    }

    fn votes(kb: &Kb, terms: Terms, shape: &str, size: &str) -> Vec<VoteRow> {
        VoteQuery::new(&kb.queries, terms)
            .unwrap()
            .read(&kb.store, &grasping(shape), &grasping(size))
            .unwrap()
    }

    #[test]
    fn undefined_probability_uses_m_one_half() {
        let kb = Kb::empty();
        let rows = votes(&kb, Terms::EQ1, "cylinder", "small");
        assert_eq!(rows.len(), 16);
        for (row, grasp) in rows.iter().zip(Grasp::ALL) {
            assert_eq!(row.grasp, grasp);
            for term in row.terms() {
                assert_eq!(counts(term), (0, 0));
                assert_eq!(term.probability, UNDEFINED_ESTIMATE);
            }
            assert_eq!(row.vote, 0.0625);
        }
        let rows = votes(&kb, terms("G+Sz"), "cylinder", "small");
        assert!(rows.iter().all(|row| row.vote == 0.25));
    }

    #[test]
    fn counts_and_votes_match_the_hand_computation() {
        let kb = Kb::paper_like();
        let rows = votes(&kb, Terms::EQ1, "cylinder", "small");
        let top = &rows[TOP_MEDIUM.index()];
        assert_eq!(
            top.terms().map(counts),
            [(3, 4), (2, 3), (3, 3), (2, 2)],
            "top/medium"
        );
        assert_eq!(top.g.probability, 0.75);
        assert!(close(top.sh.probability, 2.0 / 3.0));
        assert_eq!((top.sz.probability, top.shsz.probability), (1.0, 1.0));
        assert!(close(top.vote, 0.5));
        let above = &rows[ABOVE_SMALL.index()];
        assert_eq!(above.terms().map(counts), [(1, 1), (0, 0), (1, 1), (0, 0)]);
        assert_eq!(above.vote, 0.25);
        for (index, row) in rows.iter().enumerate() {
            if ![TOP_MEDIUM, BOTTOM_LARGE, ABOVE_SMALL].contains(&Grasp::ALL[index]) {
                assert_eq!(row.terms().map(counts), [(0, 0); 4], "{}", row.grasp);
                assert_eq!(row.vote, 0.0625);
            }
        }
        // Another object sees the same attempts through other terms: a medium box.
        let rows = votes(&kb, Terms::EQ1, "box", "medium");
        let top = &rows[TOP_MEDIUM.index()];
        // G 3/4; Sh (box) 1/1; Sz (medium) 0/1 → 0.001; ShSz (box medium) none → 0.5.
        assert_eq!(top.terms().map(counts), [(3, 4), (1, 1), (0, 1), (0, 0)]);
        assert!(close(top.vote, 0.75 * 1.0 * 0.001 * 0.5));
    }

    #[test]
    fn zero_probability_uses_m_one_thousandth() {
        let kb = Kb::paper_like();
        let rows = votes(&kb, Terms::EQ1, "cylinder", "small");
        let bottom = &rows[BOTTOM_LARGE.index()];
        assert_eq!(bottom.terms().map(counts), [(0, 2), (0, 1), (0, 1), (0, 1)]);
        for term in bottom.terms() {
            assert_eq!(term.probability, ZERO_ESTIMATE);
        }
        assert!(close(bottom.vote, 1e-12));
    }

    #[test]
    fn sparql_vote_equals_rust_vote_for_every_term_set() {
        let kb = Kb::paper_like();
        for (shape, size) in [
            ("cylinder", "small"),
            ("box", "medium"),
            ("complex", "large"),
        ] {
            for set in Terms::ALL {
                for row in votes(&kb, set, shape, size) {
                    for term in row.terms() {
                        assert_eq!(
                            term.probability,
                            estimate(term.successes, term.attempts),
                            "{set} {shape} {size} {}",
                            row.grasp
                        );
                    }
                    assert_eq!(
                        row.vote,
                        row.vote_from_counts(set),
                        "{set} {shape} {size} {}",
                        row.grasp
                    );
                }
            }
        }
    }

    #[test]
    fn by_hand_without_bindings_only_g_sees_attempts() {
        let kb = Kb::paper_like();
        let query = kb.queries.query("voting/votes.rq").unwrap();
        let solutions = kb.store.select(&query, &[]).unwrap();
        let rows = rows_from_solutions("votes", &solutions.rows).unwrap();
        let top = &rows[TOP_MEDIUM.index()];
        assert_eq!(top.terms().map(counts), [(3, 4), (0, 0), (0, 0), (0, 0)]);
        // Unbound flags mean every term is used.
        assert_eq!(top.vote, 0.75 * 0.5 * 0.5 * 0.5);
    }

    #[test]
    fn by_hand_values_line_gives_what_afford_binds() {
        let kb = Kb::paper_like();
        let (_, text) = kb.queries.text("voting/votes.rq").unwrap();
        let blank = "{ (UNDEF UNDEF UNDEF UNDEF UNDEF UNDEF) }";
        assert_eq!(
            text.matches(blank).count(),
            1,
            "the VALUES line the file documents"
        );
        let edited = text.replace(blank, "{ (g:box g:medium UNDEF false UNDEF UNDEF) }");
        let query = Query::parse("edited votes.rq", &edited).unwrap();
        let solutions = kb.store.select(&query, &[]).unwrap();
        let by_hand = rows_from_solutions("edited votes.rq", &solutions.rows).unwrap();
        assert_eq!(by_hand, votes(&kb, terms("G+Sz+ShSz"), "box", "medium"));
    }
}
