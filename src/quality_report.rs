//! How well the grasp quality of a dataset's episodes predicts their outcome: the ROC AUC of
//! epsilon against the lift's success, and the episodes where force closure (epsilon > 0) and
//! the outcome disagree, each with the reason epsilon cannot see.

use crate::catalogue::Catalogue;
use crate::dataset::{Dataset, Instance};
use crate::domain::Outcome;
use crate::simulation::quality::roc_auc;

const GRAVITY: f64 = 9.81;

/// Why epsilon and the outcome disagree on an episode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Disagreement {
    /// Force closure, but two pads at the commanded force carry less than the object's weight
    /// by friction: epsilon counts unit normal forces, blind to force and weight.
    TooLittleForce,
    /// Force closure, held on the table, lost in the lift (slip, turn or contact lost):
    /// epsilon is static, blind to the lift's acceleration.
    LostInLift,
    /// Force closure and enough friction for the weight, yet the object never left the table
    /// or the squeeze failed (on the bottles, the pads slid up the shoulder or neck while the
    /// table bore the object): epsilon ignores the table.
    TableBore,
    /// A success whose wrench space misses the origin: lifting needs only the wrench against
    /// gravity resisted, epsilon asks for every direction.
    HeldWithoutClosure,
}

impl Disagreement {
    /// Every kind, in report order.
    pub const ALL: [Disagreement; 4] = [
        Disagreement::TooLittleForce,
        Disagreement::LostInLift,
        Disagreement::TableBore,
        Disagreement::HeldWithoutClosure,
    ];

    /// One line: what happened and why epsilon cannot see it.
    pub fn explanation(self) -> &'static str {
        match self {
            Disagreement::TooLittleForce => {
                "failed with too little force for the weight (2 µ F < m g): epsilon counts unit normal forces, blind to how hard the hand squeezes and how heavy the object is"
            }
            Disagreement::LostInLift => {
                "failed in the lift (slip, turn or contact lost): epsilon is static, blind to the lift's acceleration"
            }
            Disagreement::TableBore => {
                "failed though friction could carry the weight (the pads slid up a tapered part while the table bore the object): epsilon ignores the table and weighs no force, so it is small there, not 0"
            }
            Disagreement::HeldWithoutClosure => {
                "succeeded with epsilon 0: the lift needs only the wrench against gravity resisted, epsilon every direction"
            }
        }
    }
}

/// The figures of one dataset.
#[derive(Debug, Clone, PartialEq)]
pub struct QualityReport {
    /// Episodes in the dataset.
    pub episodes: usize,
    /// Of them, successes.
    pub successes: usize,
    /// ROC AUC of epsilon for success over every episode (`None` without both classes).
    pub auc: Option<f64>,
    /// Episodes that reached the squeeze (have contacts).
    pub squeezed: usize,
    /// ROC AUC over those alone.
    pub auc_squeezed: Option<f64>,
    /// Each disagreeing episode: its instance index and why.
    pub disagreements: Vec<(usize, Disagreement)>,
}

impl QualityReport {
    /// The report of `dataset`, simulated from `catalogue`.
    pub fn of(dataset: &Dataset, catalogue: &Catalogue) -> QualityReport {
        let instances = &dataset.instances;
        let scores: Vec<f64> = instances
            .iter()
            .map(|i| i.quality.map_or(f64::NAN, |q| q.epsilon))
            .collect();
        let labels: Vec<bool> = instances
            .iter()
            .map(|i| i.episode.outcome.is_success())
            .collect();
        let squeezed: Vec<usize> = (0..instances.len())
            .filter(|&i| !instances[i].episode.squeeze_contacts.is_empty())
            .collect();
        let pick = |values: &[f64]| squeezed.iter().map(|&i| values[i]).collect::<Vec<_>>();
        let squeezed_labels: Vec<bool> = squeezed.iter().map(|&i| labels[i]).collect();
        let disagreements = instances
            .iter()
            .enumerate()
            .filter_map(|(index, instance)| {
                disagreement(instance, catalogue).map(|kind| (index, kind))
            })
            .collect();
        QualityReport {
            episodes: instances.len(),
            successes: labels.iter().filter(|s| **s).count(),
            auc: roc_auc(&scores, &labels),
            squeezed: squeezed.len(),
            auc_squeezed: roc_auc(&pick(&scores), &squeezed_labels),
            disagreements,
        }
    }

    /// The report for people: the AUCs, then each kind of disagreement with its count and up to
    /// four examples.
    pub fn to_text(&self, dataset: &Dataset, catalogue: &Catalogue) -> String {
        let auc = |a: Option<f64>| a.map_or("undefined".to_owned(), |a| format!("{a:.3}"));
        let mut out = String::from(
            "grasp quality: Ferrari-Canny epsilon of the squeeze's contacts (L1 wrench space, 8-edge friction cones, torques over the object's largest radius)\n",
        );
        out += &format!(
            "epsilon predicts the lift: ROC AUC {} over {} episodes ({} successes); {} over the {} that reached the squeeze\n",
            auc(self.auc),
            self.episodes,
            self.successes,
            auc(self.auc_squeezed),
            self.squeezed
        );
        out += &format!(
            "force closure (epsilon > 0) and the outcome disagree in {} episodes:\n",
            self.disagreements.len()
        );
        for kind in Disagreement::ALL {
            let of_kind: Vec<usize> = self
                .disagreements
                .iter()
                .filter(|(_, k)| *k == kind)
                .map(|(i, _)| *i)
                .collect();
            if of_kind.is_empty() {
                continue;
            }
            let examples: Vec<String> = of_kind
                .iter()
                .take(4)
                .map(|&i| {
                    let instance = &dataset.instances[i];
                    let epsilon = instance.quality.map_or(f64::NAN, |q| q.epsilon);
                    let epsilon = if epsilon >= 1e-3 {
                        format!("{epsilon:.4}")
                    } else {
                        format!("{epsilon:.1e}")
                    };
                    format!(
                        "{} {} (ε {epsilon})",
                        catalogue.objects[instance.object].id, instance.grasp
                    )
                })
                .collect();
            let more = if of_kind.len() > 4 { ", ..." } else { "" };
            out += &format!(
                "  {:>3} {}\n      e.g. {}{more}\n",
                of_kind.len(),
                kind.explanation(),
                examples.join(", ")
            );
        }
        out
    }
}

/// Why `instance`'s epsilon and outcome disagree, if they do.
fn disagreement(instance: &Instance, catalogue: &Catalogue) -> Option<Disagreement> {
    let object = &catalogue.objects[instance.object];
    let (mass, friction) = (object.mass.unwrap_or(0.0), object.friction.unwrap_or(0.0));
    classify(
        instance.quality.map_or(f64::NAN, |q| q.epsilon),
        instance.episode.outcome,
        2.0 * friction * instance.episode.force_newtons,
        mass * GRAVITY,
    )
}

/// The disagreement of an episode with this epsilon and outcome, whose two pads carry
/// `carried_n` by friction against a weight of `weight_n`.
fn classify(epsilon: f64, outcome: Outcome, carried_n: f64, weight_n: f64) -> Option<Disagreement> {
    match (epsilon > 0.0, outcome) {
        (false, Outcome::Success) => Some(Disagreement::HeldWithoutClosure),
        (true, Outcome::Success) | (false, _) => None,
        (true, Outcome::LiftError) => Some(Disagreement::LostInLift),
        (true, _) if carried_n < weight_n => Some(Disagreement::TooLittleForce),
        (true, _) => Some(Disagreement::TableBore),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_closure_and_the_outcome_disagree_for_a_reason() {
        // Agreement: closure and success, no closure and failure.
        assert_eq!(classify(0.1, Outcome::Success, 20.0, 10.0), None);
        assert_eq!(classify(0.0, Outcome::PositionError, 0.0, 10.0), None);
        // The Barrett's 0.2 N "none" on a 1.34 kg bottle at µ 0.5.
        assert_eq!(
            classify(0.03, Outcome::GraspError, 0.2, 13.1),
            Some(Disagreement::TooLittleForce)
        );
        assert_eq!(
            classify(0.03, Outcome::GraspError, 20.0, 13.1),
            Some(Disagreement::TableBore)
        );
        assert_eq!(
            classify(0.1, Outcome::LiftError, 12.0, 10.0),
            Some(Disagreement::LostInLift)
        );
        assert_eq!(
            classify(0.0, Outcome::Success, 12.0, 10.0),
            Some(Disagreement::HeldWithoutClosure)
        );
    }
}
