//! What is sent to a server: a query's variables given values by a one-row VALUES block put in
//! its algebra, and the graphs it reads as its own FROM and FROM NAMED clauses, then written
//! back as SPARQL by spargebra, so a value is never pasted into text.
//!
//! The block is joined at the start of the WHERE group (before its BINDs and FILTERs see the
//! variable), not appended after the query: a trailing VALUES joins the projected rows only, so
//! `BIND (?typeShape = ?shape AS ?sameShape)` would have run with `?shape` unbound. That is what
//! oxigraph's `substitute_variable` gives the in-memory store.
//!
//! The graphs go in the query rather than as the Protocol's `default-graph-uri` and
//! `named-graph-uri`, which mean the same: Virtuoso echoes each of those in a response header,
//! and over a few dozen graphs the headers outgrow what an HTTP client reads (8 KiB for oxhttp).

use crate::store::{Query, StoreError};
use oxigraph::model::{NamedNode, Term, Variable};
use spargebra::algebra::{GraphPattern, QueryDataset};
use spargebra::term::GroundTerm;

/// The text to send: the query as written when nothing is bound and no graph named, else its
/// algebra with the bindings joined in and `dataset` as both its default graph (merged) and
/// its named graphs (replacing any FROM of its own, as the Protocol's parameters would), as
/// SPARQL.
pub fn bound_text(
    query: &Query,
    bindings: &[(&str, Term)],
    dataset: &[NamedNode],
) -> Result<String, StoreError> {
    if bindings.is_empty() && dataset.is_empty() {
        return Ok(query.text.clone());
    }
    let mut parsed = spargebra::SparqlParser::new()
        .parse_query(&query.text)
        .map_err(|e| StoreError::syntax(&query.source_name, &query.text, &e))?;
    let (pattern, graphs) = match &mut parsed {
        spargebra::Query::Select {
            pattern, dataset, ..
        }
        | spargebra::Query::Construct {
            pattern, dataset, ..
        }
        | spargebra::Query::Describe {
            pattern, dataset, ..
        }
        | spargebra::Query::Ask {
            pattern, dataset, ..
        } => (pattern, dataset),
    };
    if !dataset.is_empty() {
        *graphs = Some(QueryDataset {
            default: dataset.to_vec(),
            named: Some(dataset.to_vec()),
        });
    }
    if bindings.is_empty() {
        return Ok(parsed.to_string());
    }
    let mut variables = Vec::new();
    let mut row = Vec::new();
    for (name, term) in bindings {
        let value = GroundTerm::try_from(term.clone()).map_err(|_| StoreError::Evaluation {
            source_name: query.source_name.clone(),
            message: format!("?{name}: a blank node cannot be bound in a query sent to a server"),
        })?;
        variables.push(Variable::new_unchecked(*name));
        row.push(Some(value));
    }
    let values = GraphPattern::Values {
        variables,
        bindings: vec![row],
    };
    let taken = std::mem::replace(pattern, GraphPattern::Bgp { patterns: vec![] });
    *pattern = inject(taken, values, true);
    Ok(parsed.to_string())
}

/// True for CONSTRUCT and DESCRIBE, whose answer is a graph.
pub fn is_graph_query(query: &Query) -> bool {
    let text = query.text.to_ascii_uppercase();
    // The parsed form decides; the text is only a fallback for a query spargebra refuses.
    match spargebra::SparqlParser::new().parse_query(&query.text) {
        Ok(spargebra::Query::Construct { .. } | spargebra::Query::Describe { .. }) => true,
        Ok(_) => false,
        Err(_) => text.contains("CONSTRUCT") || text.contains("DESCRIBE"),
    }
}

/// Join `values` at the left-most place of the WHERE group: through the outer query's solution
/// modifiers (`outer`), then through the group's own left-hand sides, stopping at a sub-select.
fn inject(pattern: GraphPattern, values: GraphPattern, outer: bool) -> GraphPattern {
    let boxed = |p: GraphPattern| Box::new(p);
    match pattern {
        GraphPattern::Project { inner, variables } if outer => GraphPattern::Project {
            inner: boxed(inject(*inner, values, false)),
            variables,
        },
        GraphPattern::Slice {
            inner,
            start,
            length,
        } if outer => GraphPattern::Slice {
            inner: boxed(inject(*inner, values, true)),
            start,
            length,
        },
        GraphPattern::Distinct { inner } if outer => GraphPattern::Distinct {
            inner: boxed(inject(*inner, values, true)),
        },
        GraphPattern::Reduced { inner } if outer => GraphPattern::Reduced {
            inner: boxed(inject(*inner, values, true)),
        },
        GraphPattern::OrderBy { inner, expression } => GraphPattern::OrderBy {
            inner: boxed(inject(*inner, values, outer)),
            expression,
        },
        GraphPattern::Group {
            inner,
            variables,
            aggregates,
        } => GraphPattern::Group {
            inner: boxed(inject(*inner, values, false)),
            variables,
            aggregates,
        },
        GraphPattern::Extend {
            inner,
            variable,
            expression,
        } => GraphPattern::Extend {
            inner: boxed(inject(*inner, values, false)),
            variable,
            expression,
        },
        GraphPattern::Filter { expr, inner } => GraphPattern::Filter {
            expr,
            inner: boxed(inject(*inner, values, false)),
        },
        GraphPattern::Join { left, right } => GraphPattern::Join {
            left: boxed(inject(*left, values, false)),
            right,
        },
        GraphPattern::LeftJoin {
            left,
            right,
            expression,
        } => GraphPattern::LeftJoin {
            left: boxed(inject(*left, values, false)),
            right,
            expression,
        },
        GraphPattern::Minus { left, right } => GraphPattern::Minus {
            left: boxed(inject(*left, values, false)),
            right,
        },
        // An ASK or CONSTRUCT has no projection: its group is the pattern itself.
        other => GraphPattern::Join {
            left: boxed(values),
            right: boxed(other),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::store::{Answer, KnowledgeStore};
    use oxigraph::model::{Literal, NamedNode};

    fn store() -> KnowledgeStore {
        let store = KnowledgeStore::new();
        let p = NamedNode::new_unchecked("http://e/p");
        let triples: Vec<oxigraph::model::Triple> = (0..4)
            .map(|i| {
                oxigraph::model::Triple::new(
                    NamedNode::new_unchecked(format!("http://e/s{i}")),
                    p.clone(),
                    Literal::from(i % 2),
                )
            })
            .collect();
        store
            .insert_triples(&triples, crate::store::Graph::Learned)
            .unwrap();
        store
    }

    /// The text with VALUES, run in memory, gives what oxigraph's substitution gives.
    fn same_as_substitution(text: &str, bindings: &[(&str, Term)]) {
        let store = store();
        let query = Query::parse("t", text).unwrap();
        let expected = store.run(&query, bindings).unwrap();
        let bound = Query::parse("t", &bound_text(&query, bindings, &[]).unwrap()).unwrap();
        let got = store.run(&bound, &[]).unwrap();
        match (expected, got) {
            (Answer::Solutions(a), Answer::Solutions(b)) => {
                let rows = |s: crate::store::Solutions| {
                    let mut rows: Vec<String> =
                        s.rows.iter().map(|r| format!("{:?}", r.values())).collect();
                    rows.sort();
                    rows
                };
                assert_eq!(rows(a), rows(b), "{text}");
            }
            (Answer::Boolean(a), Answer::Boolean(b)) => assert_eq!(a, b, "{text}"),
            _ => panic!("different kinds of answer for {text}"),
        }
    }

    #[test]
    fn values_reach_binds_inside_the_group() {
        let one: Term = Literal::from(1).into();
        same_as_substitution(
            "SELECT ?x ?s ?same WHERE { ?s <http://e/p> ?o BIND (?o = ?x AS ?same) }",
            &[("x", one.clone())],
        );
        same_as_substitution(
            "SELECT ?x (COUNT(?s) AS ?n) WHERE { ?s <http://e/p> ?x } GROUP BY ?x",
            &[("x", one.clone())],
        );
        same_as_substitution(
            "SELECT DISTINCT ?x ?s WHERE { { SELECT ?s WHERE { ?s ?p ?o } } ?s <http://e/p> ?x } \
             ORDER BY ?s LIMIT 5",
            &[("x", one.clone())],
        );
        same_as_substitution("ASK { ?s <http://e/p> ?x }", &[("x", one)]);
    }

    #[test]
    fn a_bound_literal_cannot_break_out_of_its_quotes() {
        let query = Query::parse("t", "SELECT ?x WHERE { ?s ?p ?x }").unwrap();
        let sly: Term = Literal::new_simple_literal("\" } ; DROP ALL ; #").into();
        let text = bound_text(&query, &[("x", sly)], &[]).unwrap();
        // Still one query that parses, with the value as one literal.
        let reparsed = spargebra::SparqlParser::new().parse_query(&text).unwrap();
        assert!(
            reparsed.to_string().contains(r#""\" } ; DROP ALL ; #""#),
            "{text}"
        );
    }
}
