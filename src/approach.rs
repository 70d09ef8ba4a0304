//! The approaches an experiment can run, with their options, and the policy of each.

use crate::domain::Grasp;
use crate::policy::baseline::{OraclePolicy, RandomPolicy};
use crate::policy::hybrid::HybridPolicy;
use crate::policy::ontology::OntologyPolicy;
use crate::policy::thompson::ThompsonPolicy;
use crate::policy::voting::{Terms, Ties, VotingPolicy};
use crate::policy::{Policy, PolicyError};
use crate::store::queries::QuerySource;

/// A grasp selection approach.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Approach {
    /// Approach II, the ontology (paper, Section III).
    Ontology,
    /// Approach I, the voting function (paper, Section II).
    Voting,
    /// Random without replacement.
    Random,
    /// Always a successful grasp.
    Oracle,
    /// Rules while evidence is thin, votes once it is not, with failure diagnosis (Section IV).
    Hybrid,
    /// Thompson sampling over Beta posteriors pooled across shape and size.
    Thompson,
}

impl Approach {
    /// Every approach, in the order the help lists them.
    pub const ALL: [Approach; 6] = [
        Approach::Ontology,
        Approach::Voting,
        Approach::Random,
        Approach::Oracle,
        Approach::Hybrid,
        Approach::Thompson,
    ];

    /// What the approach does, in a line (the help of `--approach`).
    pub fn summary(self) -> &'static str {
        match self {
            Approach::Ontology => "Approach II: the ontology (paper, Section III)",
            Approach::Voting => "Approach I: the voting function (paper, Section II)",
            Approach::Random => "Random without replacement",
            Approach::Oracle => "Always a successful grasp (the floor)",
            Approach::Hybrid => {
                "Rules while evidence is thin, V of Eq. 1 once it is not, with failure diagnosis"
            }
            Approach::Thompson => {
                "Thompson sampling over Beta posteriors pooled across shape and size"
            }
        }
    }

    /// The name users type.
    pub fn name(self) -> &'static str {
        match self {
            Approach::Ontology => "ontology",
            Approach::Voting => "voting",
            Approach::Random => "random",
            Approach::Oracle => "oracle",
            Approach::Hybrid => "hybrid",
            Approach::Thompson => "thompson",
        }
    }
}

impl std::str::FromStr for Approach {
    type Err = crate::domain::UnknownName;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        Approach::ALL
            .into_iter()
            .find(|a| a.name() == text)
            .ok_or_else(|| {
                crate::domain::UnknownName::new("approach", text, Approach::ALL.map(Approach::name))
            })
    }
}

/// Options that shape a policy.
#[derive(Debug, Clone)]
pub struct PolicyOptions {
    /// Ontology: read the paper literally (repeat failed grasps).
    pub literal: bool,
    /// Voting: which terms of Eq. 1 V multiplies.
    pub terms: Terms,
    /// Voting: how ties are broken.
    pub ties: Ties,
    /// Voting: exclude grasps already tried in the visit.
    pub no_repeat: bool,
    /// Hybrid: related attempts from which votes decide instead of rules.
    pub switch: usize,
    /// Hybrid: use the failure diagnosis.
    pub diagnosis: bool,
    /// The knowledge writer: a class per attempt (the paper's reading) rather than one per
    /// (object type, grasp, outcome) met; decisions are the same.
    pub class_per_attempt: bool,
}

impl Default for PolicyOptions {
    fn default() -> Self {
        PolicyOptions {
            literal: false,
            terms: Terms::EQ1,
            ties: Ties::Random,
            no_repeat: false,
            switch: crate::policy::hybrid::DEFAULT_SWITCH,
            diagnosis: true,
            class_per_attempt: false,
        }
    }
}

impl Approach {
    /// A policy for this approach with `options`, reading `queries`; the oracle takes, for each
    /// visited object, the grasps in `oracle`.
    pub fn policy(
        self,
        options: &PolicyOptions,
        queries: &QuerySource,
        oracle: &[Vec<Grasp>],
    ) -> Result<Box<dyn Policy>, PolicyError> {
        Ok(match self {
            Approach::Ontology => Box::new(OntologyPolicy::new(queries, options.literal)?),
            Approach::Voting => Box::new(VotingPolicy::new(
                queries,
                options.terms,
                options.ties,
                options.no_repeat,
            )?),
            Approach::Random => Box::new(RandomPolicy),
            Approach::Hybrid => Box::new(HybridPolicy::new(
                queries,
                options.switch,
                options.diagnosis,
            )?),
            Approach::Oracle => Box::new(OraclePolicy {
                successes: oracle.to_vec(),
            }),
            Approach::Thompson => Box::new(ThompsonPolicy::new(queries)?),
        })
    }
}
