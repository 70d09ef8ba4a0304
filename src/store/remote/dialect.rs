//! What a server's answer means in SPARQL, where a server writes it its own way.
//!
//! Virtuoso 7 answers every boolean value (a comparison, `&&`, even the literal `true`) as the
//! integer 1 or 0 (`"1"^^xsd:integer`), or as `"1"^^xsd:boolean`. A reader that looks for
//! `"true"` would then read every flag as false, and a policy decide on wrong evidence without an
//! error. The query's own algebra says which variables are booleans (those a BIND or a SELECT
//! expression gives a boolean-valued expression); their values are read back as `xsd:boolean`
//! `true` or `false`, and any other value there is an error.

use oxigraph::model::{Literal, Term};
use spargebra::algebra::{Expression, Function, GraphPattern};
use std::collections::HashSet;

const XSD_BOOLEAN: &str = "http://www.w3.org/2001/XMLSchema#boolean";
const XSD_INTEGER: &str = "http://www.w3.org/2001/XMLSchema#integer";

/// The variables of a query whose values are booleans by the query's algebra (none for a
/// query spargebra cannot parse: its text then goes as written, and its answer is read as sent).
pub fn boolean_variables(text: &str) -> HashSet<String> {
    let mut found = HashSet::new();
    if let Ok(query) = spargebra::SparqlParser::new().parse_query(text) {
        let pattern = match &query {
            spargebra::Query::Select { pattern, .. }
            | spargebra::Query::Construct { pattern, .. }
            | spargebra::Query::Describe { pattern, .. }
            | spargebra::Query::Ask { pattern, .. } => pattern,
        };
        collect(pattern, &mut found);
    }
    found
}

fn collect(pattern: &GraphPattern, found: &mut HashSet<String>) {
    match pattern {
        GraphPattern::Extend {
            inner,
            variable,
            expression,
        } => {
            collect(inner, found);
            if is_boolean(expression, found) {
                found.insert(variable.as_str().to_owned());
            }
        }
        GraphPattern::Join { left, right }
        | GraphPattern::LeftJoin { left, right, .. }
        | GraphPattern::Union { left, right }
        | GraphPattern::Minus { left, right } => {
            collect(left, found);
            collect(right, found);
        }
        GraphPattern::Filter { inner, .. }
        | GraphPattern::Graph { inner, .. }
        | GraphPattern::OrderBy { inner, .. }
        | GraphPattern::Project { inner, .. }
        | GraphPattern::Distinct { inner }
        | GraphPattern::Reduced { inner }
        | GraphPattern::Slice { inner, .. }
        | GraphPattern::Group { inner, .. }
        | GraphPattern::Service { inner, .. } => collect(inner, found),
        _ => {}
    }
}

/// Whether an expression's value is a boolean (`known`: variables already found to be).
fn is_boolean(expression: &Expression, known: &HashSet<String>) -> bool {
    match expression {
        Expression::Literal(literal) => literal.datatype().as_str() == XSD_BOOLEAN,
        Expression::Variable(variable) => known.contains(variable.as_str()),
        Expression::Or(..)
        | Expression::And(..)
        | Expression::Equal(..)
        | Expression::SameTerm(..)
        | Expression::Greater(..)
        | Expression::GreaterOrEqual(..)
        | Expression::Less(..)
        | Expression::LessOrEqual(..)
        | Expression::In(..)
        | Expression::Not(..)
        | Expression::Exists(..)
        | Expression::Bound(..) => true,
        Expression::If(_, then, otherwise) => {
            is_boolean(then, known) && is_boolean(otherwise, known)
        }
        Expression::FunctionCall(function, _) => matches!(
            function,
            Function::IsIri
                | Function::IsBlank
                | Function::IsLiteral
                | Function::IsNumeric
                | Function::Regex
                | Function::Contains
                | Function::StrStarts
                | Function::StrEnds
                | Function::LangMatches
        ),
        _ => false,
    }
}

/// A boolean variable's value as SPARQL gives it: `true` or `false` as `xsd:boolean`, from a
/// boolean in any lexical form or a server's integer 1 or 0; None for any other value.
pub fn boolean(term: &Term) -> Option<Term> {
    let Term::Literal(literal) = term else {
        return None;
    };
    let value = match (literal.datatype().as_str(), literal.value()) {
        (XSD_BOOLEAN, "true" | "1") | (XSD_INTEGER, "1") => true,
        (XSD_BOOLEAN, "false" | "0") | (XSD_INTEGER, "0") => false,
        _ => return None,
    };
    Some(Literal::from(value).into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_algebra_says_which_variables_are_booleans() {
        let text = "PREFIX g: <http://e/> SELECT ?n ?same ?both ?either ?iri (?n > 1 AS ?many) \
                    WHERE { ?s g:p ?n BIND (?s = g:a AS ?same) BIND (?same && true AS ?both) \
                    BIND (IF(?n = 1, ?same, false) AS ?either) BIND (STR(?s) AS ?iri) }";
        let mut found: Vec<String> = boolean_variables(text).into_iter().collect();
        found.sort();
        assert_eq!(found, ["both", "either", "many", "same"]);
        assert!(boolean_variables("not SPARQL").is_empty());
    }

    #[test]
    fn a_servers_integers_are_read_as_booleans() {
        let integer = |v: i64| Term::from(Literal::from(v));
        assert_eq!(boolean(&integer(1)), Some(Literal::from(true).into()));
        assert_eq!(boolean(&integer(0)), Some(Literal::from(false).into()));
        let one = Literal::new_typed_literal("1", oxigraph::model::vocab::xsd::BOOLEAN);
        assert_eq!(boolean(&one.into()), Some(Literal::from(true).into()));
        assert_eq!(
            boolean(&Literal::from(true).into()),
            Some(Literal::from(true).into())
        );
        assert_eq!(boolean(&integer(2)), None);
        assert_eq!(boolean(&Literal::new_simple_literal("true").into()), None);
    }
}
