//! What a write changed in the store's learned, inferred and counts graphs: the quads it added
//! and the counts it replaced. The rules know both at the end of an attempt's transaction
//! (`RuleSet::insert_marked_and_saturate`, in the rules layer above), so a store linked to a
//! server sends exactly that, never rescanning its graphs.

use oxigraph::model::Quad;

/// Quads added and quads removed by one write (or by several, merged in order).
#[derive(Debug, Default, Clone, PartialEq, Eq)]
pub struct Delta {
    /// Quads added, in the order written.
    pub added: Vec<Quad>,
    /// Quads removed (a replaced count): each was added by an earlier write.
    pub removed: Vec<Quad>,
}

impl Delta {
    /// Nothing added or removed.
    pub fn is_empty(&self) -> bool {
        self.added.is_empty() && self.removed.is_empty()
    }

    /// This delta followed by `later`: a quad `later` removes that this one added is dropped
    /// from both (it was never sent, so nothing is to be deleted).
    pub fn then(&mut self, later: Delta) {
        for quad in later.removed {
            match self.added.iter().position(|q| *q == quad) {
                Some(index) => {
                    self.added.remove(index);
                }
                None => self.removed.push(quad),
            }
        }
        self.added.extend(later.added);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use oxigraph::model::{GraphName, Literal, NamedNode};

    fn count(n: i64) -> Quad {
        Quad::new(
            NamedNode::new_unchecked("urn:a"),
            NamedNode::new_unchecked("urn:count"),
            Literal::from(n),
            GraphName::DefaultGraph,
        )
    }

    #[test]
    fn a_count_replaced_before_it_was_sent_is_not_deleted() {
        let mut pending = Delta {
            added: vec![count(1)],
            removed: vec![],
        };
        pending.then(Delta {
            added: vec![count(2)],
            removed: vec![count(1)],
        });
        assert_eq!(
            pending,
            Delta {
                added: vec![count(2)],
                removed: vec![],
            }
        );
        // Once sent, the next replacement deletes the count the server holds.
        let mut next = Delta::default();
        next.then(Delta {
            added: vec![count(3)],
            removed: vec![count(2)],
        });
        assert_eq!(next.removed, vec![count(2)]);
        assert!(!next.is_empty() && Delta::default().is_empty());
    }
}
