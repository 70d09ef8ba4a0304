//! `afford explain`: the policy's own explanation (the evidence it read and the decision it took
//! for an object) rendered; nothing is recomputed here.

use super::args::{Inputs, VotingArgs};
use super::setup::policy_options;
use super::{print, worlds};
use afford::Error;
use rand::SeedableRng;
use rand::rngs::StdRng;
use std::path::Path;

/// What `explain` was asked.
pub struct ExplainArgs<'a> {
    pub object: &'a str,
    pub knowledge: super::server::Knowledge<'a>,
    pub approach: super::args::ExplainApproach,
    pub voting: &'a VotingArgs,
    pub seed: u64,
    pub format: super::args::ExplainFormat,
    pub outcomes: Option<&'a Path>,
}

pub fn explain(args: ExplainArgs<'_>, inputs: &Inputs) -> Result<(), Error> {
    let ExplainArgs {
        object,
        knowledge,
        approach,
        voting,
        seed,
        format,
        outcomes,
    } = args;
    use afford::approach::{Approach, PolicyOptions};
    use afford::domain::Grasp;
    use afford::ontology::vocab::local_name;
    use afford::policy::{Explained, Situation};
    use serde_json::json;
    let session = knowledge.open(inputs)?;
    let object_view = &worlds::perceived_object(&session, outcomes, knowledge.lookup, object)?;
    let names = |grasps: &mut dyn Iterator<Item = &Grasp>| -> Vec<String> {
        grasps.map(|g| g.to_string()).collect()
    };
    let list = |grasps: Vec<String>| {
        if grasps.is_empty() {
            "none".to_owned()
        } else {
            grasps.join(", ")
        }
    };
    let (shape, size) = (
        local_name(object_view.shape.as_str()),
        local_name(object_view.size.as_str()),
    );
    let situation = Situation {
        store: &session.store,
        object: object_view,
        tried: &[],
    };
    // The policy as an experiment builds it, and its own explanation with this seed: the
    // evidence and the decision it chooses by.
    let options = match approach {
        super::args::ExplainApproach::Voting => policy_options(false, voting)?,
        _ => PolicyOptions::default(),
    };
    let approach = match approach {
        super::args::ExplainApproach::Ontology => Approach::Ontology,
        super::args::ExplainApproach::Voting => Approach::Voting,
        super::args::ExplainApproach::Hybrid => Approach::Hybrid,
    };
    let policy = approach.policy(&options, &session.queries, &[])?;
    let mut rng = StdRng::seed_from_u64(seed);
    let explained = policy.explain(&situation, &mut rng)?;
    let choice = explained.choice();
    let (mut text, mut value) = match &explained {
        Explained::Voting(explanation) => {
            let rows = &explanation.votes;
            let text = format!(
                "object {object} ({shape}, {size}) · voting {} · ties {}\n{}",
                options.terms,
                options.ties,
                afford::policy::voting::vote_table_text(rows, choice.grasp, options.terms)
            );
            let value = json!({
                "object": object, "shape": shape, "size": size, "approach": "voting",
                "terms": options.terms.to_string(), "ties": options.ties.to_string(),
                "grasps": super::inspect::vote_records(rows, choice.grasp).json_rows(),
            });
            (text, value)
        }
        Explained::Hybrid(explanation) => {
            let (evidence, diagnosis) = (&explanation.evidence, &explanation.diagnosis);
            let branch = explanation.decision.description();
            let candidates = explanation.decision.candidates();
            let text = format!(
                "object {object}: shape {shape}, size {size} · hybrid (switch {})\n\
                 attempts on object types of the same shape or size: {}\n\
                 failed on its object type (excluded): {}\n\
                 ruled out by the diagnosis: {}\n\
                 a grasp from above preferred: {}\n\
                 decision: {branch}\ncandidates: {}\n",
                explanation.switch,
                evidence.related_attempts,
                list(names(&mut evidence.failed.iter())),
                list(names(&mut diagnosis.ruled_out.iter())),
                if diagnosis.prefer_above { "yes" } else { "no" },
                list(names(&mut candidates.iter()))
            );
            let value = json!({
                "object": object, "shape": shape, "size": size, "approach": "hybrid",
                "switch": explanation.switch, "related_attempts": evidence.related_attempts,
                "failed": names(&mut evidence.failed.iter()),
                "ruled_out": names(&mut diagnosis.ruled_out.iter()),
                "prefer_above": diagnosis.prefer_above, "decision": branch,
                "candidates": names(&mut candidates.iter()),
            });
            (text, value)
        }
        Explained::Ontology(explanation) => {
            let (evidence, decision) = (&explanation.evidence, &explanation.decision);
            let reason = decision.step.description();
            let both: Vec<String> = names(&mut evidence.size_and_shape().iter());
            let text = format!(
                "object {object}: shape {shape}, size {size}\n\
                 known successes of its object type: {}\n\
                 failed on its object type (excluded): {}\n\
                 actionSize (successes of types of size {size}): {}\n\
                 actionShape (successes of types of shape {shape}): {}\n\
                 actionSize ∩ actionShape: {}\n\
                 decision: {reason}\ncandidates: {}\n",
                list(names(&mut evidence.known.iter())),
                list(names(&mut evidence.failed.iter())),
                list(names(&mut evidence.size.iter())),
                list(names(&mut evidence.shape.iter())),
                list(both.clone()),
                list(names(&mut decision.candidates.iter())),
            );
            let value = json!({
                "object": object, "shape": shape, "size": size, "approach": "ontology",
                "known": names(&mut evidence.known.iter()), "failed": names(&mut evidence.failed.iter()),
                "action_size": names(&mut evidence.size.iter()),
                "action_shape": names(&mut evidence.shape.iter()),
                "intersection": both, "decision": reason,
                "candidates": names(&mut decision.candidates.iter()),
            });
            (text, value)
        }
        // The approaches `explain` takes are the three above.
        Explained::Thompson(_) | Explained::Baseline(_) => (
            format!(
                "object {object}: shape {shape}, size {size} · {}\n",
                policy.name()
            ),
            json!({"object": object, "shape": shape, "size": size, "approach": approach.name()}),
        ),
    };
    text += &format!(
        "chosen (seed {seed}): {} ({})\n",
        choice.grasp, choice.reason
    );
    value["chosen"] = json!(choice.grasp.to_string());
    value["reason"] = json!(choice.reason);
    value["seed"] = json!(seed);
    match format {
        super::args::ExplainFormat::Text => print(text.as_bytes()),
        super::args::ExplainFormat::Json => print(format!("{value:#}\n").as_bytes()),
    }
    Ok(())
}
