//! Reading a policy's evidence from the store, written once: the perceived shape and size bound
//! through oxigraph's API, a row's grasp decoded from its ?region and ?force, and per-grasp
//! queries (votes, Thompson's counts) checked to give one row for each of the 16 grasps.

use crate::domain::{Force, Grasp, Region};
use crate::policy::PolicyError;
use crate::store::{KnowledgeStore, Query, StoreError};
use oxigraph::model::{NamedNode, Term};
use oxigraph::sparql::QuerySolution;

/// The region a grasping-ontology individual stands for.
pub fn region_of(term: &Term) -> Option<Region> {
    let Term::NamedNode(node) = term else {
        return None;
    };
    Region::ALL
        .into_iter()
        .find(|r| crate::ontology::vocab::region_individual(*r) == *node)
}

/// The force a grasping-ontology individual stands for.
pub fn force_of(term: &Term) -> Option<Force> {
    let Term::NamedNode(node) = term else {
        return None;
    };
    Force::ALL
        .into_iter()
        .find(|f| crate::ontology::vocab::force_individual(*f) == *node)
}

/// The grasp of a row, from its ?region and ?force; `None` when either is not a grasp value.
pub fn grasp_of(solution: &QuerySolution) -> Option<Grasp> {
    let region = solution.get("region").and_then(region_of)?;
    let force = solution.get("force").and_then(force_of)?;
    Some(Grasp::new(region, force))
}

/// Run `query` about an object of this shape and size (?shape and ?size bound), with any further
/// bindings, and return its rows.
pub(crate) fn rows_about(
    store: &KnowledgeStore,
    query: &Query,
    shape: &NamedNode,
    size: &NamedNode,
    more: &[(&str, Term)],
) -> Result<Vec<QuerySolution>, PolicyError> {
    let mut bindings = vec![
        ("shape", shape.clone().into()),
        ("size", size.clone().into()),
    ];
    bindings.extend(more.iter().cloned());
    Ok(store.select(query, &bindings)?.rows)
}

/// One solution of a per-grasp query while it is decoded: its grasp, and the query's name for
/// errors.
pub(crate) struct GraspRow<'a> {
    /// The row's grasp.
    pub grasp: Grasp,
    solution: &'a QuerySolution,
    source_name: &'a str,
}

impl GraspRow<'_> {
    /// An error naming the query and the row's grasp.
    pub fn unexpected(&self, message: impl std::fmt::Display) -> StoreError {
        unexpected(self.source_name, format!("grasp {}: {message}", self.grasp))
    }

    /// The literal text of ?name.
    fn literal(&self, name: &str) -> Result<&str, StoreError> {
        match self.solution.get(name) {
            Some(Term::Literal(literal)) => Ok(literal.value()),
            other => Err(self.unexpected(format!(
                "expected a number in ?{name}, found {}",
                other.map_or("nothing".to_owned(), Term::to_string)
            ))),
        }
    }

    /// ?name as a count.
    pub fn count(&self, name: &str) -> Result<u64, StoreError> {
        let text = self.literal(name)?;
        text.parse()
            .map_err(|_| self.unexpected(format!("expected a count in ?{name}, found {text}")))
    }

    /// ?name as a number.
    pub fn real(&self, name: &str) -> Result<f64, StoreError> {
        let text = self.literal(name)?;
        text.parse()
            .map_err(|_| self.unexpected(format!("expected a number in ?{name}, found {text}")))
    }
}

fn unexpected(source_name: &str, message: String) -> StoreError {
    StoreError::UnexpectedResult {
        source_name: source_name.to_owned(),
        message,
    }
}

/// The rows of a per-grasp query, one per grasp, in grasp order; `decode` reads a row's other
/// columns. An error names the query and what is wrong, so an edited query that lost a grasp,
/// repeated one or lost a column says so.
pub(crate) fn rows_by_grasp<T>(
    source_name: &str,
    solutions: &[QuerySolution],
    mut decode: impl FnMut(&GraspRow<'_>) -> Result<T, StoreError>,
) -> Result<Vec<T>, StoreError> {
    let mut rows: Vec<Option<T>> = Grasp::ALL.iter().map(|_| None).collect();
    for solution in solutions {
        let Some(grasp) = grasp_of(solution) else {
            return Err(unexpected(
                source_name,
                format!(
                    "expected ?region and ?force to be region and force values, found {:?} and {:?}",
                    solution.get("region").map(Term::to_string),
                    solution.get("force").map(Term::to_string)
                ),
            ));
        };
        let row = GraspRow {
            grasp,
            solution,
            source_name,
        };
        let value = decode(&row)?;
        if rows[grasp.index()].replace(value).is_some() {
            return Err(row.unexpected("more than one row"));
        }
    }
    Grasp::ALL
        .iter()
        .zip(rows)
        .map(|(grasp, row)| {
            row.ok_or_else(|| unexpected(source_name, format!("no row for grasp {grasp}")))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ontology::vocab::grasping;

    fn solution(pairs: &[(&str, Term)]) -> QuerySolution {
        let variables: Vec<oxigraph::sparql::Variable> = pairs
            .iter()
            .map(|(name, _)| oxigraph::sparql::Variable::new_unchecked(*name))
            .collect();
        let values: Vec<Option<Term>> = pairs.iter().map(|(_, t)| Some(t.clone())).collect();
        QuerySolution::from((variables, values))
    }

    fn grasp_solution(grasp: Grasp, n: &str) -> QuerySolution {
        solution(&[
            (
                "region",
                crate::ontology::vocab::region_individual(grasp.region).into(),
            ),
            (
                "force",
                crate::ontology::vocab::force_individual(grasp.force).into(),
            ),
            ("n", oxigraph::model::Literal::new_simple_literal(n).into()),
        ])
    }

    fn decode_all(solutions: &[QuerySolution]) -> Result<Vec<u64>, String> {
        rows_by_grasp("q.rq", solutions, |row| row.count("n")).map_err(|e| e.to_string())
    }

    #[test]
    fn per_grasp_rows_come_back_in_grasp_order_or_say_what_is_wrong() {
        let mut solutions: Vec<QuerySolution> = Grasp::ALL
            .iter()
            .rev()
            .map(|g| grasp_solution(*g, &g.index().to_string()))
            .collect();
        assert_eq!(
            decode_all(&solutions).unwrap(),
            (0..16).collect::<Vec<u64>>()
        );
        solutions.pop();
        let missing = decode_all(&solutions).unwrap_err();
        assert!(
            missing.contains("no row for grasp bottom/none"),
            "{missing}"
        );
        solutions.push(grasp_solution(Grasp::ALL[0], "0"));
        solutions.push(grasp_solution(Grasp::ALL[0], "0"));
        let twice = decode_all(&solutions).unwrap_err();
        assert!(
            twice.contains("grasp bottom/none: more than one row"),
            "{twice}"
        );
        solutions.pop();
        solutions[0] = grasp_solution(Grasp::ALL[15], "x");
        let bad = decode_all(&solutions).unwrap_err();
        assert!(
            bad.contains("q.rq") && bad.contains("expected a count in ?n, found x"),
            "{bad}"
        );
        let no_grasp = solution(&[("region", grasping("cylinder").into())]);
        let error = decode_all(&[no_grasp]).unwrap_err();
        assert!(error.contains("expected ?region and ?force"), "{error}");
    }
}
