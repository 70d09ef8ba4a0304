//! Knowledge bases for the policies' tests, written with the real knowledge writer and rules.

use crate::domain::{Force, Grasp, Outcome, Region};
use crate::knowledge::KnowledgeWriter;
use crate::ontology::vocab::grasping;
use crate::policy::Perceived;
use crate::store::KnowledgeStore;
use crate::store::queries::QuerySource;

pub const TOP_MEDIUM: Grasp = Grasp {
    region: Region::Top,
    force: Force::Medium,
};
pub const BOTTOM_LARGE: Grasp = Grasp {
    region: Region::Bottom,
    force: Force::Large,
};
pub const ABOVE_SMALL: Grasp = Grasp {
    region: Region::Above,
    force: Force::Small,
};

/// A store, the writer that filled it, and the embedded queries.
pub struct Kb {
    pub store: KnowledgeStore,
    pub writer: KnowledgeWriter,
    pub queries: QuerySource,
}

impl Kb {
    /// The ontology and no attempt.
    pub fn empty() -> Self {
        let (store, writer) = crate::knowledge::empty_for_tests();
        Kb {
            store,
            writer,
            queries: QuerySource::embedded(),
        }
    }

    /// Attempts as (shape, size, grasp, outcome), shape and size local names of the grasping
    /// ontology.
    pub fn with(attempts: &[(&str, &str, Grasp, Outcome)]) -> Self {
        let mut kb = Kb::empty();
        for (shape, size, grasp, outcome) in attempts {
            kb.record(shape, size, *grasp, *outcome);
        }
        kb
    }

    /// Record one attempt.
    pub fn record(&mut self, shape: &str, size: &str, grasp: Grasp, outcome: Outcome) {
        self.writer
            .record(
                &self.store,
                &grasping(shape),
                &grasping(size),
                grasp,
                outcome,
            )
            .unwrap();
    }

    /// The knowledge base the voting tests use; counts for a small cylinder worked out by hand:
    ///   top/medium    G 3/4 = 0.75  Sh 2/3  Sz 3/3 = 1  ShSz 2/2 = 1
    ///   bottom/large  G 0/2         Sh 0/1  Sz 0/1      ShSz 0/1      (all 0.001)
    ///   above/small   G 1/1 = 1     Sh 0/0  Sz 1/1 = 1  ShSz 0/0      (Sh, ShSz 0.5)
    ///   the rest      no attempt: every term 0.5
    pub fn paper_like() -> Self {
        use Outcome::*;
        Kb::with(&[
            ("cylinder", "small", TOP_MEDIUM, Success),
            ("cylinder", "small", TOP_MEDIUM, Success),
            ("cylinder", "small", BOTTOM_LARGE, PositionError),
            ("cylinder", "medium", TOP_MEDIUM, GraspError),
            ("box", "small", TOP_MEDIUM, Success),
            ("box", "small", ABOVE_SMALL, Success),
            ("box", "medium", BOTTOM_LARGE, LiftError),
        ])
    }
}

/// An object of this shape and size, as perceived.
pub fn object(shape: &str, size: &str) -> Perceived {
    Perceived {
        index: 0,
        shape: grasping(shape),
        size: grasping(size),
    }
}
