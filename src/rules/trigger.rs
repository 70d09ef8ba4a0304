//! The rules' triggers: which predicates an operation's `GRAPH afford:delta` patterns need, read
//! from its SPARQL algebra at load, and whether a round's new triples can match them.

use super::Trigger;
use crate::store::StoreError;
use oxigraph::model::NamedNode;
use oxigraph::store::Transaction;
use spargebra::algebra::GraphPattern;
use spargebra::term::{NamedNodePattern, TermPattern};
use std::collections::HashSet;

/// Whether an operation can match anything given the predicates now in the delta.
pub(super) fn fires(
    trigger: &Trigger,
    predicates: &HashSet<&NamedNode>,
    transaction: &Transaction<'_>,
) -> Result<bool, StoreError> {
    if predicates.is_empty() {
        return Ok(false);
    }
    if !trigger.analysed {
        return Ok(true);
    }
    if !trigger.predicates.iter().all(|p| predicates.contains(p)) {
        return Ok(false);
    }
    for (constant, subject) in &trigger.joins {
        let mut any = false;
        for predicate in predicates {
            let term = oxigraph::model::NamedOrBlankNodeRef::from(predicate.as_ref());
            let mut found = if *subject {
                transaction.quads_for_pattern(Some(term), Some(constant.as_ref()), None, None)
            } else {
                transaction.quads_for_pattern(
                    None,
                    Some(constant.as_ref()),
                    Some(predicate.as_ref().into()),
                    None,
                )
            };
            if found.next().transpose()?.is_some() {
                any = true;
                break;
            }
        }
        if !any {
            return Ok(false);
        }
    }
    Ok(true)
}

/// The delta patterns of a WHERE clause, as a trigger.
pub(super) fn trigger_of(pattern: &GraphPattern, delta: &NamedNode) -> Trigger {
    let mut inside = Vec::new();
    let mut outside = Vec::new();
    let mut analysed = true;
    collect(
        pattern,
        delta,
        false,
        true,
        &mut inside,
        &mut outside,
        &mut analysed,
    );
    if inside.is_empty() {
        // A rule that reads no delta would be re-run for nothing; run it whenever there is news.
        return Trigger::default();
    }
    let mut trigger = Trigger {
        analysed,
        ..Trigger::default()
    };
    for (_, predicate, _) in &inside {
        match predicate {
            NamedNodePattern::NamedNode(p) => {
                if !trigger.predicates.contains(p) {
                    trigger.predicates.push(p.clone());
                }
            }
            NamedNodePattern::Variable(variable) => {
                for (s, p, o) in &outside {
                    let NamedNodePattern::NamedNode(constant) = p else {
                        continue;
                    };
                    let is =
                        |t: &TermPattern| matches!(t, TermPattern::Variable(v) if v == variable);
                    if is(s) {
                        trigger.joins.push((constant.clone(), true));
                    } else if is(o) {
                        trigger.joins.push((constant.clone(), false));
                    }
                }
            }
        }
    }
    trigger
}

type Pattern = (TermPattern, NamedNodePattern, TermPattern);

/// Sort a WHERE clause's triple patterns into those inside `GRAPH delta` and the rest; only
/// patterns every solution must match (joined, filtered) count.
fn collect(
    pattern: &GraphPattern,
    delta: &NamedNode,
    in_delta: bool,
    required: bool,
    inside: &mut Vec<Pattern>,
    outside: &mut Vec<Pattern>,
    analysed: &mut bool,
) {
    match pattern {
        GraphPattern::Bgp { patterns } => {
            if required {
                let target = if in_delta { inside } else { outside };
                target.extend(
                    patterns
                        .iter()
                        .map(|t| (t.subject.clone(), t.predicate.clone(), t.object.clone())),
                );
            } else if in_delta {
                *analysed = false;
            }
        }
        GraphPattern::Path { .. } => {}
        GraphPattern::Graph { name, inner } => {
            let is_delta = matches!(name, NamedNodePattern::NamedNode(n) if n == delta);
            if is_delta && !required {
                *analysed = false;
            }
            collect(inner, delta, is_delta, required, inside, outside, analysed);
        }
        GraphPattern::Join { left, right } => {
            collect(left, delta, in_delta, required, inside, outside, analysed);
            collect(right, delta, in_delta, required, inside, outside, analysed);
        }
        GraphPattern::Filter { inner, .. }
        | GraphPattern::Extend { inner, .. }
        | GraphPattern::Distinct { inner }
        | GraphPattern::Reduced { inner }
        | GraphPattern::Project { inner, .. } => {
            collect(inner, delta, in_delta, required, inside, outside, analysed)
        }
        GraphPattern::LeftJoin { left, right, .. } | GraphPattern::Minus { left, right } => {
            collect(left, delta, in_delta, required, inside, outside, analysed);
            collect(right, delta, in_delta, false, inside, outside, analysed);
        }
        GraphPattern::Union { left, right } => {
            collect(left, delta, in_delta, false, inside, outside, analysed);
            collect(right, delta, in_delta, false, inside, outside, analysed);
        }
        GraphPattern::Values { .. } => {}
        GraphPattern::OrderBy { inner, .. } | GraphPattern::Slice { inner, .. } => {
            collect(inner, delta, in_delta, required, inside, outside, analysed)
        }
        // An aggregate yields a row even over no match: what is under it is not required.
        GraphPattern::Group { inner, .. } => {
            collect(inner, delta, in_delta, false, inside, outside, analysed)
        }
        // A service, or anything newer: no claim.
        _ => *analysed = false,
    }
}
