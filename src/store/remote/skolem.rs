//! Blank nodes on a server: every blank node afford sends is skolemised into an IRI under
//! [`GENID`], and every such IRI it reads back is the blank node again.
//!
//! Why: a server names the blank nodes of each request afresh, so a triple sent later that names
//! an earlier one loses its link; and Virtuoso refuses blank nodes in `INSERT DATA` outright
//! ("SP031 ... is not allowed in a constant clause"). A skolem IRI is one name in every request
//! and on every server. Read back, it is a blank node again, so the knowledge a command reads
//! (and an export writes: OWL 2 DL wants anonymous restrictions) is what was sent.

use oxigraph::model::{BlankNode, NamedNode, NamedOrBlankNode, Term, Triple};

/// Where skolem IRIs live (RDF 1.1 Concepts, section 3.5: `/.well-known/genid/`).
pub const GENID: &str = "https://w3id.org/afford/.well-known/genid/";

/// The skolem IRI of a blank node (its label kept, so the IRI is as deterministic as the label).
pub fn skolem_iri(blank: &BlankNode) -> NamedNode {
    NamedNode::new_unchecked(format!("{GENID}{}", blank.as_str()))
}

/// The triple with its blank nodes made skolem IRIs.
pub fn skolemised(triple: &Triple) -> Triple {
    let subject = match &triple.subject {
        NamedOrBlankNode::BlankNode(b) => NamedOrBlankNode::NamedNode(skolem_iri(b)),
        named => named.clone(),
    };
    let object = match &triple.object {
        Term::BlankNode(b) => Term::NamedNode(skolem_iri(b)),
        other => other.clone(),
    };
    Triple::new(subject, triple.predicate.clone(), object)
}

/// The blank node a skolem IRI stands for (None for any other IRI, or a label that is no blank
/// node label, which then stays an IRI rather than being made up).
pub fn blank_of(node: &NamedNode) -> Option<BlankNode> {
    let label = node.as_str().strip_prefix(GENID)?;
    BlankNode::new(label).ok()
}

/// A term read from a server: a skolem IRI is its blank node again.
pub fn unskolemised_term(term: Term) -> Term {
    match &term {
        Term::NamedNode(n) => blank_of(n).map_or(term, Term::BlankNode),
        _ => term,
    }
}

/// A triple read from a server, its skolem IRIs blank nodes again.
pub fn unskolemised(triple: Triple) -> Triple {
    let subject = match triple.subject {
        NamedOrBlankNode::NamedNode(n) => match blank_of(&n) {
            Some(b) => NamedOrBlankNode::BlankNode(b),
            None => NamedOrBlankNode::NamedNode(n),
        },
        blank => blank,
    };
    Triple::new(subject, triple.predicate, unskolemised_term(triple.object))
}

#[cfg(test)]
mod tests {
    use super::*;
    use oxigraph::model::Literal;

    #[test]
    fn a_blank_node_goes_and_comes_back_as_itself() {
        let triple = Triple::new(
            BlankNode::new_unchecked("run-1-t00002-Attempt00001-region"),
            NamedNode::new_unchecked("http://www.w3.org/2002/07/owl#hasValue"),
            BlankNode::new_unchecked("x"),
        );
        let sent = skolemised(&triple);
        assert_eq!(
            sent.to_string(),
            format!(
                "<{GENID}run-1-t00002-Attempt00001-region> \
                 <http://www.w3.org/2002/07/owl#hasValue> <{GENID}x>"
            )
        );
        assert_eq!(unskolemised(sent), triple);
    }

    #[test]
    fn other_terms_are_left_alone() {
        let triple = Triple::new(
            NamedNode::new_unchecked("https://w3id.org/afford/learned#Attempt00001"),
            NamedNode::new_unchecked("http://e/p"),
            Literal::new_simple_literal(GENID),
        );
        assert_eq!(skolemised(&triple), triple);
        assert_eq!(unskolemised(triple.clone()), triple);
        // Not a blank node label: stays the IRI it is.
        let odd = NamedNode::new_unchecked(format!("{GENID}a/b"));
        assert_eq!(blank_of(&odd), None);
    }
}
