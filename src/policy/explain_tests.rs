//! `explain` cannot disagree with `choose`: over many knowledge bases, each written attempt by
//! attempt with the real knowledge writer from a seeded random sequence, every policy's
//! explanation names the grasp `choose` picks from the same RNG state, takes as many draws, and
//! is consistent with its own evidence.

use super::test_kb::{Kb, object};
use super::{Choice, Perceived, Policy, Situation};
use crate::domain::{Grasp, Outcome};
use crate::policy::PolicyError;
use crate::policy::hybrid::{self, HybridPolicy};
use crate::policy::ontology::{self, OntologyPolicy};
use crate::policy::thompson::ThompsonPolicy;
use crate::policy::voting::{Terms, Ties, VotingPolicy};
use rand::prelude::*;
use rand::rngs::StdRng;

const SHAPES: [&str; 3] = ["cylinder", "box", "complex"];
const SIZES: [&str; 3] = ["small", "medium", "large"];
const OUTCOMES: [Outcome; 4] = [
    Outcome::Success,
    Outcome::PositionError,
    Outcome::GraspError,
    Outcome::LiftError,
];

/// A knowledge base of `attempts` random attempts (successes one in three).
fn random_kb(seed: u64, attempts: usize) -> Kb {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut kb = Kb::empty();
    for _ in 0..attempts {
        let shape = SHAPES.choose(&mut rng).unwrap();
        let size = SIZES.choose(&mut rng).unwrap();
        let grasp = *Grasp::ALL.choose(&mut rng).unwrap();
        let outcome = if rng.random_bool(1.0 / 3.0) {
            Outcome::Success
        } else {
            *OUTCOMES[1..].choose(&mut rng).unwrap()
        };
        kb.record(shape, size, grasp, outcome);
    }
    kb
}

/// A policy under test: its `choose`, and its `explain` reduced to the choice, with a check of
/// the explanation against its own evidence.
type Explain = Box<dyn Fn(&Situation<'_>, &mut StdRng) -> Result<Choice, PolicyError>>;

fn policies(kb: &Kb) -> Vec<(Box<dyn Policy>, Explain)> {
    let queries = &kb.queries;
    let mut out: Vec<(Box<dyn Policy>, Explain)> = Vec::new();
    for literal in [false, true] {
        let policy = OntologyPolicy::new(queries, literal).unwrap();
        let explainer = policy.clone();
        out.push((
            Box::new(policy),
            Box::new(move |situation, rng| {
                let e = explainer.explanation(situation, rng)?;
                let (step, candidates) = ontology::plan(&e.evidence, literal);
                assert_eq!(
                    (step, &candidates),
                    (e.decision.step, &e.decision.candidates)
                );
                assert!(candidates.contains(&e.decision.grasp));
                Ok(e.choice())
            }),
        ));
    }
    for (terms, ties, no_repeat) in [
        (Terms::EQ1, Ties::Random, false),
        (Terms::EQ1, Ties::Random, true),
        ("G+ShSz".parse().unwrap(), Ties::First, false),
        ("Sh".parse().unwrap(), Ties::Random, false),
    ] {
        let policy = VotingPolicy::new(queries, terms, ties, no_repeat).unwrap();
        let explainer = policy.clone();
        out.push((
            Box::new(policy),
            Box::new(move |situation, rng| {
                let e = explainer.explanation(situation, rng)?;
                assert_eq!(e.votes.len(), 16);
                let row = e.votes[e.decision.grasp.index()];
                assert_eq!(row.vote, e.decision.best);
                assert!(e.decision.tied.contains(&e.decision.grasp));
                Ok(e.choice())
            }),
        ));
    }
    for (switch, diagnosis) in [(hybrid::DEFAULT_SWITCH, true), (0, true), (8, false)] {
        let policy = HybridPolicy::new(queries, switch, diagnosis).unwrap();
        let explainer = policy.clone();
        out.push((
            Box::new(policy),
            Box::new(move |situation, rng| {
                let e = explainer.explanation(situation, rng)?;
                let step = hybrid::plan(&e.evidence, &e.diagnosis, situation.tried, e.switch);
                let planned = match &step {
                    hybrid::Step::Known(c) | hybrid::Step::Rules(_, c) | hybrid::Step::Votes(c) => {
                        c
                    }
                };
                assert_eq!(planned, e.decision.candidates());
                assert!(planned.contains(&e.decision.grasp()));
                Ok(e.choice())
            }),
        ));
    }
    let policy = ThompsonPolicy::new(queries).unwrap();
    let explainer = policy.clone();
    out.push((
        Box::new(policy),
        Box::new(move |situation, rng| {
            let e = explainer.explanation(situation, rng)?;
            assert_eq!(e.decision.draws.len(), 16);
            for (draw, evidence) in e.decision.draws.iter().zip(&e.evidence) {
                assert_eq!(draw.posterior, evidence.posterior());
            }
            Ok(e.choice())
        }),
    ));
    out
}

#[test]
fn explain_names_the_grasp_choose_picks_with_the_same_rng() {
    let mut checked = 0;
    for kb_seed in 0..12u64 {
        let kb = random_kb(kb_seed, (kb_seed as usize * 3) % 25);
        let mut situations = StdRng::seed_from_u64(100 + kb_seed);
        for (mut policy, explain) in policies(&kb) {
            for _ in 0..4 {
                let object: Perceived = object(
                    SHAPES.choose(&mut situations).unwrap(),
                    SIZES.choose(&mut situations).unwrap(),
                );
                let mut tried: Vec<Grasp> = Grasp::ALL.to_vec();
                tried.shuffle(&mut situations);
                tried.truncate(situations.random_range(0..=16));
                let situation = Situation {
                    store: &kb.store,
                    object: &object,
                    tried: &tried,
                };
                let seed = situations.random();
                let (mut by_choose, mut by_explain) =
                    (StdRng::seed_from_u64(seed), StdRng::seed_from_u64(seed));
                let chosen = policy.choose(&situation, &mut by_choose).unwrap();
                let explained = explain(&situation, &mut by_explain).unwrap();
                let name = policy.name();
                assert_eq!(chosen, explained, "{name}, knowledge base {kb_seed}");
                assert_eq!(
                    by_choose.random::<u64>(),
                    by_explain.random::<u64>(),
                    "{name}: as many draws"
                );
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 12 * 10 * 4);
}
