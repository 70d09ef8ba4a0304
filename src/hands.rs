//! The hands as the ontology states them (ontology/hands.ttl), read with
//! queries/catalogue/hands.rq, and the adapter that turns one into the simulator's [`Gripper`],
//! checking every figure. The simulation never reads the store: this is its only way in.

use crate::domain::UnknownName;
use crate::ontology::vocab::local_name;
use crate::simulation::Gripper;
use crate::store::queries::QuerySource;
use crate::store::{KnowledgeStore, StoreError};
use oxigraph::model::{NamedNode, Term};

/// The hand used when none is named: the paper's Barrett pinch.
pub const DEFAULT_HAND: &str = "barrett-bh8-282";

/// One figure a hand must state: its property (local name in the grasping namespace), what is
/// expected of it, its range and where it goes in a [`Gripper`].
struct Figure {
    property: &'static str,
    expected: &'static str,
    max: f64,
    set: fn(&mut Gripper, f64),
}

const fn figure(
    property: &'static str,
    expected: &'static str,
    max: f64,
    set: fn(&mut Gripper, f64),
) -> Figure {
    Figure {
        property,
        expected,
        max,
        set,
    }
}

/// Every figure, in the order of the query's columns and of [`HandEntry::figures`]. Each must be
/// above zero and at most `max`; the touch force also at most the maximum force, the finger at
/// least as long as its pad.
const FIGURES: [Figure; 12] = [
    figure(
        "maxOpening",
        "an opening in metres in (0, 1]",
        1.0,
        |g, v| g.max_opening_m = v,
    ),
    figure(
        "maxForce",
        "newtons per finger in (0, 10000]",
        1e4,
        |g, v| g.max_force_n = v,
    ),
    figure(
        "touchForce",
        "newtons per finger in (0, g:maxForce]",
        1e4,
        |g, v| g.touch_force_n = v,
    ),
    figure("padLength", "a length in metres in (0, 1]", 1.0, |g, v| {
        g.pad_length_m = v
    }),
    figure("padWidth", "a length in metres in (0, 1]", 1.0, |g, v| {
        g.pad_width_m = v
    }),
    figure(
        "padThickness",
        "a length in metres in (0, 1]",
        1.0,
        |g, v| g.pad_thickness_m = v,
    ),
    figure(
        "fingerLength",
        "a length in metres in (0, 1], at least g:padLength",
        1.0,
        |g, v| g.finger_length_m = v,
    ),
    figure("palmHeight", "a length in metres in (0, 2]", 2.0, |g, v| {
        g.palm_height_m = v
    }),
    figure("palmWidth", "a length in metres in (0, 2]", 2.0, |g, v| {
        g.palm_width_m = v
    }),
    figure("palmDepth", "a length in metres in (0, 2]", 2.0, |g, v| {
        g.palm_depth_m = v
    }),
    figure("fingerMass", "a mass in kg in (0, 100]", 100.0, |g, v| {
        g.finger_mass_kg = v
    }),
    figure(
        "closingSpeed",
        "a speed in metres per second in (0, 10]",
        10.0,
        |g, v| g.closing_speed_m_s = v,
    ),
];

/// Why a hand cannot be selected: no hand of that name, or its figures cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SelectError {
    /// No hand has that name.
    #[error(transparent)]
    Unknown(#[from] crate::domain::UnknownName),
    /// The hand's figures cannot be used.
    #[error(transparent)]
    Hand(#[from] HandError),
}

impl SelectError {
    /// Both are the input's fault: a name, or a hand's figures.
    pub fn is_bad_input(&self) -> bool {
        true
    }
}

/// Why a hand cannot be simulated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("hand <{iri}>: {message}")]
pub struct HandError {
    /// The hand's IRI.
    pub iri: String,
    /// What is missing or out of range, and what was expected.
    pub message: String,
}

/// One hand as stated: its figures as written (missing or malformed ones are kept so that
/// [`HandEntry::gripper`] can say what is wrong).
#[derive(Debug, Clone, PartialEq)]
pub struct HandEntry {
    /// The identifier users type: the IRI's local name (`robotiq-2f-85`).
    pub id: String,
    /// The hand's IRI.
    pub iri: NamedNode,
    /// Its rdfs:label.
    pub label: Option<String>,
    /// The value of each figure's property, in the order of the grasping ontology's list
    /// (maxOpening, maxForce, touchForce, padLength, padWidth, padThickness, fingerLength,
    /// palmHeight, palmWidth, palmDepth, fingerMass, closingSpeed).
    pub figures: Vec<Option<Term>>,
}

/// A hand chosen to run: its identifier, where it was stated, and the simulator's figures.
#[derive(Debug, Clone, PartialEq)]
pub struct Hand {
    /// The identifier (`barrett-bh8-282`).
    pub id: String,
    /// The individual it was read from; `None` for the simulator's built-in default.
    pub iri: Option<String>,
    /// What the simulator runs.
    pub gripper: Gripper,
}

impl Hand {
    /// The simulator's built-in Barrett pinch, for ontologies that state no hand of that name.
    pub fn builtin_default() -> Self {
        Hand {
            id: DEFAULT_HAND.to_owned(),
            iri: None,
            gripper: Gripper::barrett_bh8_282(),
        }
    }
}

/// Every hand the ontology describes.
#[derive(Debug, Clone, Default)]
pub struct Hands {
    /// Hands in IRI order.
    pub entries: Vec<HandEntry>,
}

impl Hands {
    /// Read the hands from the store's ontology graph.
    pub fn read(store: &KnowledgeStore, queries: &QuerySource) -> Result<Self, StoreError> {
        let query = queries.query("catalogue/hands.rq")?;
        let entries = store
            .select(&query, &[])?
            .rows
            .iter()
            .filter_map(|row| {
                let iri = match row.get("hand")? {
                    Term::NamedNode(node) => node.clone(),
                    _ => return None,
                };
                let label = match row.get("label") {
                    Some(Term::Literal(literal)) => Some(literal.value().to_owned()),
                    _ => None,
                };
                Some(HandEntry {
                    id: local_name(iri.as_str()).to_owned(),
                    figures: FIGURES
                        .iter()
                        .map(|f| row.get(f.property).cloned())
                        .collect(),
                    label,
                    iri,
                })
            })
            .collect();
        Ok(Hands { entries })
    }

    /// The hand with this identifier, or an error naming the nearest one.
    pub fn find(&self, id: &str) -> Result<&HandEntry, UnknownName> {
        self.entries
            .iter()
            .find(|h| h.id == id)
            .ok_or_else(|| UnknownName::new("hand", id, self.names()))
    }

    /// The identifiers a user can give: the ontology's hands, and the built-in default.
    fn names(&self) -> Vec<&str> {
        let mut names: Vec<&str> = self.entries.iter().map(|h| h.id.as_str()).collect();
        if !names.contains(&DEFAULT_HAND) {
            names.insert(0, DEFAULT_HAND);
        }
        names
    }

    /// The hand to run: the one named, or the default. The default is the ontology's entry of
    /// that name when there is one, else the simulator's built-in Barrett pinch (an ontology of
    /// its own objects need not state hands).
    pub fn select(&self, id: Option<&str>) -> Result<Hand, SelectError> {
        let id = id.unwrap_or(DEFAULT_HAND);
        match self.find(id) {
            Ok(entry) => Ok(Hand {
                id: entry.id.clone(),
                iri: Some(entry.iri.as_str().to_owned()),
                gripper: entry.gripper()?,
            }),
            Err(_) if id == DEFAULT_HAND => Ok(Hand::builtin_default()),
            Err(unknown) => Err(unknown.into()),
        }
    }

    /// Every entry's problems, one message each.
    pub fn problems(&self) -> Vec<HandError> {
        self.entries
            .iter()
            .filter_map(|h| h.gripper().err())
            .collect()
    }
}

impl HandEntry {
    /// The simulator's figures for this hand, checking every one.
    pub fn gripper(&self) -> Result<Gripper, HandError> {
        let error = |message: String| HandError {
            iri: self.iri.as_str().to_owned(),
            message,
        };
        let mut gripper = Gripper::barrett_bh8_282();
        gripper.name = self.label.clone().unwrap_or_else(|| self.id.clone());
        for (i, figure) in FIGURES.iter().enumerate() {
            let expected = figure.expected;
            let name = figure.property;
            let value = match self.figures.get(i).cloned().flatten() {
                None => return Err(error(format!("no g:{name}: expected {expected}"))),
                Some(Term::Literal(literal)) => {
                    let text = literal.value();
                    text.trim()
                        .parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| {
                            error(format!(
                                "g:{name} \"{text}\" is not a number: expected {expected}"
                            ))
                        })?
                }
                Some(other) => {
                    return Err(error(format!(
                        "g:{name} {other} is not a number: expected {expected}"
                    )));
                }
            };
            if !(value > 0.0 && value <= figure.max) {
                return Err(error(format!(
                    "g:{name} {value} is out of range: expected {expected}"
                )));
            }
            (figure.set)(&mut gripper, value);
        }
        if gripper.touch_force_n > gripper.max_force_n {
            return Err(error(format!(
                "g:touchForce {} is larger than g:maxForce {}: expected {}",
                gripper.touch_force_n, gripper.max_force_n, FIGURES[2].expected
            )));
        }
        if gripper.finger_length_m < gripper.pad_length_m {
            return Err(error(format!(
                "g:fingerLength {} is shorter than g:padLength {}: expected {}",
                gripper.finger_length_m, gripper.pad_length_m, FIGURES[6].expected
            )));
        }
        Ok(gripper)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ontology::load::{embedded_documents, parse_document};
    use crate::store::Graph;

    fn hands_of(extra: &str) -> Hands {
        let store = KnowledgeStore::new();
        let mut documents = embedded_documents();
        if !extra.is_empty() {
            documents.push(parse_document("test.ttl", None, extra.as_bytes()).unwrap());
        }
        store.load_documents(&documents, Graph::Ontology).unwrap();
        Hands::read(&store, &QuerySource::embedded()).unwrap()
    }

    const PREFIXES: &str = "@prefix g: <https://w3id.org/afford/grasping#> .\n\
        @prefix owl: <http://www.w3.org/2002/07/owl#> .\n\
        @prefix : <https://w3id.org/afford/test-hands#> .\n";

    /// A hand with the Barrett's figures but one property's value replaced (or dropped when
    /// `value` is empty).
    fn hand_with(property: &str, value: &str) -> String {
        let figures = [
            ("maxOpening", "0.125"),
            ("maxForce", "20.0"),
            ("touchForce", "0.2"),
            ("padLength", "0.050"),
            ("padWidth", "0.025"),
            ("padThickness", "0.012"),
            ("fingerLength", "0.125"),
            ("palmHeight", "0.090"),
            ("palmWidth", "0.150"),
            ("palmDepth", "0.060"),
            ("fingerMass", "0.1"),
            ("closingSpeed", "0.1"),
        ];
        let mut text = format!("{PREFIXES}:test-hand a owl:NamedIndividual , g:Gripper");
        for (name, default) in figures {
            let v = if name == property { value } else { default };
            if !v.is_empty() {
                text += &format!(" ;\n    g:{name} {v}");
            }
        }
        text + " .\n"
    }

    fn problem_of(text: &str) -> String {
        let hands = hands_of(text);
        let entry = hands.find("test-hand").unwrap();
        entry.gripper().unwrap_err().to_string()
    }

    #[test]
    fn the_shipped_barrett_equals_the_simulators_builtin_hand_field_for_field() {
        let hands = hands_of("");
        let shipped = hands.find(DEFAULT_HAND).unwrap().gripper().unwrap();
        assert_eq!(shipped, Gripper::barrett_bh8_282());
        let selected = hands.select(None).unwrap();
        assert_eq!(selected.gripper, Gripper::barrett_bh8_282());
        assert_eq!(
            selected.iri.as_deref(),
            Some("https://w3id.org/afford/hands#barrett-bh8-282")
        );
    }

    #[test]
    fn the_shipped_hands_are_clean_and_read_their_figures() {
        let hands = hands_of("");
        assert!(hands.problems().is_empty(), "{:?}", hands.problems());
        let ids: Vec<&str> = hands.entries.iter().map(|h| h.id.as_str()).collect();
        assert_eq!(ids, ["barrett-bh8-282", "franka-hand", "robotiq-2f-85"]);
        let robotiq = hands.select(Some("robotiq-2f-85")).unwrap().gripper;
        assert_eq!(robotiq.max_opening_m, 0.085);
        assert_eq!(robotiq.max_force_n, 235.0);
        // The 2F-85 cannot grip with less than 20 N: its "no force" is that least grip.
        assert_eq!(robotiq.touch_force_n, 20.0);
        assert_eq!(robotiq.name, "Robotiq 2F-85");
        let franka = hands.select(Some("franka-hand")).unwrap().gripper;
        assert_eq!(franka.max_force_n, 70.0);
        assert_eq!(franka.max_opening_m, 0.080);
    }

    #[test]
    fn an_ontology_without_hands_runs_the_builtin_default() {
        let hands = Hands::default();
        assert_eq!(hands.select(None).unwrap(), Hand::builtin_default());
        let unknown = hands.select(Some("franka-hand")).unwrap_err().to_string();
        assert!(unknown.contains("unknown hand 'franka-hand'"), "{unknown}");
    }

    #[test]
    fn an_unknown_hand_suggests_the_nearest() {
        let error = hands_of("").select(Some("robotiq-2f85")).unwrap_err();
        assert!(
            error
                .to_string()
                .contains("unknown hand 'robotiq-2f85': expected one of barrett-bh8-282, franka-hand, robotiq-2f-85 (did you mean 'robotiq-2f-85'?)"),
            "{error}"
        );
        assert!(error.is_bad_input());
    }

    #[test]
    fn a_missing_figure_names_the_hand_and_the_property() {
        let message = problem_of(&hand_with("padWidth", ""));
        assert_eq!(
            message,
            "hand <https://w3id.org/afford/test-hands#test-hand>: no g:padWidth: expected a length in metres in (0, 1]"
        );
    }

    #[test]
    fn a_negative_or_huge_figure_is_out_of_range() {
        let message = problem_of(&hand_with("maxForce", "-20.0"));
        assert!(
            message.ends_with(
                "g:maxForce -20 is out of range: expected newtons per finger in (0, 10000]"
            ),
            "{message}"
        );
        let message = problem_of(&hand_with("maxOpening", "12.5"));
        assert!(
            message.contains("g:maxOpening 12.5 is out of range"),
            "{message}"
        );
        let message = problem_of(&hand_with("closingSpeed", "0"));
        assert!(
            message.contains("g:closingSpeed 0 is out of range"),
            "{message}"
        );
    }

    #[test]
    fn a_figure_that_is_not_a_number_is_refused() {
        let message = problem_of(&hand_with("fingerMass", "\"heavy\""));
        assert!(
            message.ends_with(
                "g:fingerMass \"heavy\" is not a number: expected a mass in kg in (0, 100]"
            ),
            "{message}"
        );
        let message = problem_of(&hand_with("palmDepth", "g:box"));
        assert!(
            message.contains("g:palmDepth <https://w3id.org/afford/grasping#box> is not a number"),
            "{message}"
        );
    }

    #[test]
    fn figures_that_contradict_each_other_are_refused() {
        let message = problem_of(&hand_with("touchForce", "25.0"));
        assert!(
            message.contains("g:touchForce 25 is larger than g:maxForce 20"),
            "{message}"
        );
        let message = problem_of(&hand_with("fingerLength", "0.04"));
        assert!(
            message.contains("g:fingerLength 0.04 is shorter than g:padLength 0.05"),
            "{message}"
        );
        assert_eq!(
            hands_of(&hand_with("fingerLength", "0.04"))
                .problems()
                .len(),
            1
        );
    }
}
