//! The paper's vocabulary as plain Rust values: grasp regions, grip forces, grasps and outcomes.
//!
//! These are the values a policy chooses between and a simulation executes. They carry no store or
//! physics state, so every module may use them.

use std::fmt;
use std::str::FromStr;

/// Where a grasp is applied (paper, Section I.B): three side grasps at the centres of three height
/// segments of the object's bounding box, and a top grasp from above.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Region {
    /// Side grasp at the centre of the lowest third (ontology: LowRegion).
    Bottom,
    /// Side grasp at the centre of the middle third (ontology: MiddleRegion).
    Middle,
    /// Side grasp at the centre of the top third (ontology: HighRegion).
    Top,
    /// Top grasp, fingers closing from above (ontology: FromTop).
    Above,
}

/// The grip force level (paper, Section I.B: 1 = no force, 3 = small, 4 = medium, 5 = large).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Force {
    /// Close to contact without squeezing (ontology: NoForce, level 1).
    NoForce,
    /// Level 3 of 5 (ontology: LowForce).
    Small,
    /// Level 4 of 5 (ontology: MiddleForce).
    Medium,
    /// Level 5 of 5, the gripper's maximum (ontology: HighForce).
    Large,
}

/// What a grasp attempt led to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Outcome {
    /// The object reached the lift height with the hand, contact held through the hold.
    Success,
    /// The grasp pose cannot be reached.
    PositionError,
    /// No contact, or no hold, after closing.
    GraspError,
    /// Contact lost, or the object slipped or fell, before the lift height.
    LiftError,
    /// The physics became invalid.
    SimulationError,
}

/// A grasp action G = {R, F}.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Grasp {
    /// The grasp region.
    pub region: Region,
    /// The grip force.
    pub force: Force,
}

impl Region {
    /// All regions, bottom to above (the grasp order of the design).
    pub const ALL: [Region; 4] = [Region::Bottom, Region::Middle, Region::Top, Region::Above];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Region::Bottom => "bottom",
            Region::Middle => "middle",
            Region::Top => "top",
            Region::Above => "above",
        }
    }

    /// The local name of the value's class in the grasping ontology.
    pub fn class_name(self) -> &'static str {
        match self {
            Region::Bottom => "LowRegion",
            Region::Middle => "MiddleRegion",
            Region::Top => "HighRegion",
            Region::Above => "FromTop",
        }
    }

    /// The local name of the value's individual in the grasping ontology.
    pub fn individual_name(self) -> &'static str {
        self.name()
    }

    /// Index in [`Region::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }
}

impl Force {
    /// All forces, none to large (the grasp order of the design).
    pub const ALL: [Force; 4] = [Force::NoForce, Force::Small, Force::Medium, Force::Large];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Force::NoForce => "none",
            Force::Small => "small",
            Force::Medium => "medium",
            Force::Large => "large",
        }
    }

    /// The local name of the value's class in the grasping ontology.
    pub fn class_name(self) -> &'static str {
        match self {
            Force::NoForce => "NoForce",
            Force::Small => "LowForce",
            Force::Medium => "MiddleForce",
            Force::Large => "HighForce",
        }
    }

    /// The local name of the value's individual in the grasping ontology.
    pub fn individual_name(self) -> &'static str {
        match self {
            Force::NoForce => "noForce",
            Force::Small => "smallForce",
            Force::Medium => "mediumForce",
            Force::Large => "largeForce",
        }
    }

    /// The paper's level on its 1..5 scale.
    pub fn level(self) -> u8 {
        match self {
            Force::NoForce => 1,
            Force::Small => 3,
            Force::Medium => 4,
            Force::Large => 5,
        }
    }

    /// Index in [`Force::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }
}

impl Outcome {
    /// All outcomes.
    pub const ALL: [Outcome; 5] = [
        Outcome::Success,
        Outcome::PositionError,
        Outcome::GraspError,
        Outcome::LiftError,
        Outcome::SimulationError,
    ];

    /// The command-line and CSV name.
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Success => "success",
            Outcome::PositionError => "position_error",
            Outcome::GraspError => "grasp_error",
            Outcome::LiftError => "lift_error",
            Outcome::SimulationError => "simulation_error",
        }
    }

    /// The local name of the value's class in the grasping ontology.
    pub fn class_name(self) -> &'static str {
        match self {
            Outcome::Success => "Success",
            Outcome::PositionError => "PositionError",
            Outcome::GraspError => "GraspError",
            Outcome::LiftError => "LiftError",
            Outcome::SimulationError => "SimulationError",
        }
    }

    /// The local name of the value's individual in the grasping ontology.
    pub fn individual_name(self) -> &'static str {
        match self {
            Outcome::Success => "success",
            Outcome::PositionError => "positionError",
            Outcome::GraspError => "graspError",
            Outcome::LiftError => "liftError",
            Outcome::SimulationError => "simulationError",
        }
    }

    /// True for [`Outcome::Success`].
    pub fn is_success(self) -> bool {
        self == Outcome::Success
    }
}

impl Grasp {
    /// The 16 grasps in the design's order: region-major, bottom to above, then none to large.
    pub const ALL: [Grasp; 16] = {
        let mut all = [Grasp {
            region: Region::Bottom,
            force: Force::NoForce,
        }; 16];
        let mut i = 0;
        while i < 16 {
            all[i] = Grasp {
                region: Region::ALL[i / 4],
                force: Force::ALL[i % 4],
            };
            i += 1;
        }
        all
    };

    /// A grasp from its parts.
    pub fn new(region: Region, force: Force) -> Self {
        Grasp { region, force }
    }

    /// Index in [`Grasp::ALL`].
    pub fn index(self) -> usize {
        self.region.index() * 4 + self.force.index()
    }
}

impl fmt::Display for Region {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Display for Force {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Display for Grasp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.region, self.force)
    }
}

/// A name that is not one of a value set's names.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown {kind} '{given}': expected one of {expected}{}", suggestion_text(.suggestion))]
pub struct UnknownName {
    /// What kind of value was expected ("region", "force", "outcome", "object").
    pub kind: &'static str,
    /// What was given.
    pub given: String,
    /// The accepted names, comma separated.
    pub expected: String,
    /// The nearest accepted name, when one is close.
    pub suggestion: Option<String>,
}

fn suggestion_text(suggestion: &Option<String>) -> String {
    match suggestion {
        Some(name) => format!(" (did you mean '{name}'?)"),
        None => String::new(),
    }
}

impl UnknownName {
    /// An error for `given` among `names`, suggesting the nearest name by edit distance.
    pub fn new<'a>(
        kind: &'static str,
        given: &str,
        names: impl IntoIterator<Item = &'a str>,
    ) -> Self {
        let names: Vec<&str> = names.into_iter().collect();
        let suggestion = nearest(given, &names).map(str::to_owned);
        UnknownName {
            kind,
            given: given.to_owned(),
            expected: names.join(", "),
            suggestion,
        }
    }
}

/// The name in `names` nearest to `given`, if within a third of its length in edits; else the
/// one name whose leading hyphen-separated words `given` is (`franka` for `franka-hand`).
pub fn nearest<'a>(given: &str, names: &[&'a str]) -> Option<&'a str> {
    let given = given.to_lowercase();
    let close = names
        .iter()
        .map(|name| (levenshtein(&given, &name.to_lowercase()), *name))
        .filter(|(distance, name)| *distance <= (name.len().max(3) / 3).max(1))
        .min_by_key(|(distance, _)| *distance)
        .map(|(_, name)| name);
    if close.is_some() || given.is_empty() {
        return close;
    }
    let starting: Vec<&str> = names
        .iter()
        .filter(|name| {
            let name = name.to_lowercase();
            name.strip_prefix(&given)
                .is_some_and(|rest| rest.starts_with(['-', '_']))
        })
        .copied()
        .collect();
    match starting.as_slice() {
        [one] => Some(one),
        _ => None,
    }
}

/// Edit distance counting a swap of two neighbouring letters as one edit (optimal string
/// alignment), so that a transposed typo (`frist`) is as near as a dropped letter.
fn levenshtein(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut rows = vec![(0..=b.len()).collect::<Vec<usize>>()];
    for i in 0..a.len() {
        let mut current = vec![i + 1; b.len() + 1];
        for j in 0..b.len() {
            let previous = &rows[i];
            let mut best = (previous[j] + usize::from(a[i] != b[j]))
                .min(previous[j + 1] + 1)
                .min(current[j] + 1);
            if i > 0 && j > 0 && a[i] == b[j - 1] && a[i - 1] == b[j] {
                best = best.min(rows[i - 1][j - 1] + 1);
            }
            current[j + 1] = best;
        }
        rows.push(current);
    }
    rows[a.len()][b.len()]
}

impl FromStr for Region {
    type Err = UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Region::ALL
            .into_iter()
            .find(|r| r.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| UnknownName::new("region", s, Region::ALL.map(Region::name)))
    }
}

impl FromStr for Force {
    type Err = UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Force::ALL
            .into_iter()
            .find(|f| f.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| UnknownName::new("force", s, Force::ALL.map(Force::name)))
    }
}

impl FromStr for Outcome {
    type Err = UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Outcome::ALL
            .into_iter()
            .find(|o| o.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| UnknownName::new("outcome", s, Outcome::ALL.map(Outcome::name)))
    }
}

/// splitmix64's finaliser (Steele, Lea and Flood 2014): a bijection of u64 whose outputs pass as
/// independent for inputs that differ in few bits. Every seed of a run is derived through it.
pub fn splitmix_finalise(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of item `index` (a trial, an episode, a robot) of a run with `seed`: splitmix64 of
/// the pair, so streams are independent and do not depend on which thread draws them.
pub fn derive_seed(seed: u64, index: u64) -> u64 {
    splitmix_finalise(
        (seed ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15)).wrapping_add(0x9E37_79B9_7F4A_7C15),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_transposed_typo_is_suggested() {
        assert_eq!(nearest("frist", &["random", "first"]), Some("first"));
        assert_eq!(nearest("smal", &["small", "medium"]), Some("small"));
        assert_eq!(levenshtein("abc", "abc"), 0);
        assert_eq!(levenshtein("ab", "ba"), 1);
        assert_eq!(levenshtein("", "abc"), 3);
    }

    #[test]
    fn a_name_cut_at_a_hyphen_is_suggested_when_only_one_starts_so() {
        let hands = ["barrett-bh8-282", "robotiq-2f-85", "franka-hand"];
        assert_eq!(nearest("franka", &hands), Some("franka-hand"));
        assert_eq!(nearest("robotiq", &hands), Some("robotiq-2f-85"));
        assert_eq!(nearest("fran", &hands), None);
        assert_eq!(nearest("coke", &["coke-small", "coke-large"]), None);
    }

    #[test]
    fn grasp_order_is_region_major() {
        assert_eq!(Grasp::ALL[0], Grasp::new(Region::Bottom, Force::NoForce));
        assert_eq!(Grasp::ALL[5], Grasp::new(Region::Middle, Force::Small));
        assert_eq!(Grasp::ALL[15], Grasp::new(Region::Above, Force::Large));
        for (i, grasp) in Grasp::ALL.iter().enumerate() {
            assert_eq!(grasp.index(), i);
        }
    }

    #[test]
    fn names_parse_back() {
        for region in Region::ALL {
            assert_eq!(region.name().parse::<Region>().unwrap(), region);
        }
        for force in Force::ALL {
            assert_eq!(force.name().parse::<Force>().unwrap(), force);
        }
        for outcome in Outcome::ALL {
            assert_eq!(outcome.name().parse::<Outcome>().unwrap(), outcome);
        }
    }

    #[test]
    fn unknown_name_suggests_nearest() {
        let error = "midle".parse::<Region>().unwrap_err();
        assert_eq!(error.suggestion.as_deref(), Some("middle"));
        assert!(error.to_string().contains("did you mean 'middle'"));
        let error = "sideways".parse::<Region>().unwrap_err();
        assert_eq!(error.suggestion, None);
    }
}
