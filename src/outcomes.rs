//! Outcome tables as worlds: a CSV of grasp outcomes (the paper's Table I, the project's own
//! columns, or what `afford dataset` writes) replaces the simulator, so the approaches can be run
//! on a training set recorded in GraspIt! or on a real robot. The approaches, the store and the
//! SPARQL do not change: only where an attempt's outcome comes from.
//!
//! The formats are told apart by their header (names case-insensitive, cells trimmed, commas or
//! tabs):
//! - Table I: `Shape, Size, Grasp Region, Grip Force, Error`, with the paper's spellings
//!   (`rectangle` for a box, `no force`, `fail: no contact`, ...);
//! - `shape,size,region,force,outcome` with the project's names;
//! - the dataset CSV (`object,shape,size,region,force,...,outcome,...`).
//!
//! An optional `p_success` column (0 to 1) makes the table stochastic. Without an `object`
//! column, each (shape, size) pair is one object, named `shape-size`; with one, each object is.

use crate::domain::{Force, Grasp, Outcome, Region, UnknownName};
use crate::ontology::vocab::{GRASPING, local_name};
use crate::policy::Perceived;
use crate::store::queries::QuerySource;
use crate::store::{KnowledgeStore, StoreError};
use crate::world::{OutcomeTable, TableObject, TableWorld};
use oxigraph::model::{NamedNode, Term};
use std::collections::HashMap;
use std::path::Path;

/// Free-text outcome labels and the outcome kind each means: the one table the README documents.
/// A label is matched case-insensitively, with or without a `fail:` prefix; the project's own
/// names (`grasp_error`, ...) are accepted as well.
pub const OUTCOME_LABELS: &[(&str, Outcome)] = &[
    ("success", Outcome::Success),
    ("fail: no contact", Outcome::GraspError),
    ("fail: no hold", Outcome::GraspError),
    ("fail: not lifted", Outcome::GraspError),
    ("fail: cannot reach object", Outcome::PositionError),
    ("fail: unreachable", Outcome::PositionError),
    ("fail: collision", Outcome::PositionError),
    ("fail: dropped", Outcome::LiftError),
    ("fail: slipped", Outcome::LiftError),
    ("fail: lost during lift", Outcome::LiftError),
    ("fail: simulation error", Outcome::SimulationError),
];

/// Shape names a table may use besides the ontology's own (the paper writes `rectangle`).
const SHAPE_ALIASES: &[(&str, &str)] = &[("rectangle", "box"), ("cuboid", "box")];

/// Force names a table may use besides the project's (`none small medium large`).
const FORCE_ALIASES: &[(&str, Force)] =
    &[("no force", Force::NoForce), ("noforce", Force::NoForce)];

/// The outcome a failure label names.
pub fn outcome_of_label(label: &str) -> Result<Outcome, UnknownName> {
    let wanted = label.trim().to_lowercase();
    let bare = wanted
        .strip_prefix("fail:")
        .map(str::trim)
        .unwrap_or(&wanted);
    let by_label = OUTCOME_LABELS.iter().find(|(name, _)| {
        let name_bare = name.strip_prefix("fail: ").unwrap_or(name);
        *name == wanted || name_bare == bare
    });
    if let Some((_, outcome)) = by_label {
        return Ok(*outcome);
    }
    bare.parse::<Outcome>().map_err(|_| {
        let names = OUTCOME_LABELS
            .iter()
            .map(|(name, _)| *name)
            .chain(Outcome::ALL.map(Outcome::name));
        UnknownName::new("outcome", label.trim(), names)
    })
}

/// Why an outcome table cannot be used: the file, the line (when one is to blame) and what was
/// expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{source_name}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct TableError {
    /// The file.
    pub source_name: String,
    /// The 1-based line, when one row is at fault.
    pub line: Option<u64>,
    /// What is wrong and what was expected.
    pub message: String,
}

/// The shape and size values of the loaded ontology, by the names a table may use.
#[derive(Debug, Clone, Default)]
pub struct ValueNames {
    shapes: Vec<(String, NamedNode)>,
    sizes: Vec<(String, NamedNode)>,
}

impl ValueNames {
    /// Read them from the store's ontology graph (queries/catalogue/values.rq).
    pub fn read(store: &KnowledgeStore, queries: &QuerySource) -> Result<Self, StoreError> {
        let query = queries.query("catalogue/values.rq")?;
        let mut names = ValueNames::default();
        for row in store.select(&query, &[])?.rows {
            let (Some(Term::NamedNode(value)), Some(Term::NamedNode(kind))) =
                (row.get("value"), row.get("kind"))
            else {
                continue;
            };
            let list = if kind.as_str() == format!("{GRASPING}Shape") {
                &mut names.shapes
            } else {
                &mut names.sizes
            };
            list.push((local_name(value.as_str()).to_lowercase(), value.clone()));
            if let Some(Term::Literal(label)) = row.get("label") {
                list.push((label.value().to_lowercase(), value.clone()));
            }
        }
        Ok(names)
    }

    fn resolve(&self, kind: &'static str, given: &str) -> Result<NamedNode, UnknownName> {
        let list = if kind == "shape" {
            &self.shapes
        } else {
            &self.sizes
        };
        let wanted = given.trim().to_lowercase();
        let aliased = SHAPE_ALIASES
            .iter()
            .filter(|_| kind == "shape")
            .find(|(alias, _)| *alias == wanted)
            .map_or(wanted.as_str(), |(_, name)| name);
        list.iter()
            .find(|(name, _)| name == aliased)
            .map(|(_, value)| value.clone())
            .ok_or_else(|| {
                let mut known: Vec<&str> = list.iter().map(|(n, _)| n.as_str()).collect();
                if kind == "shape" {
                    known.extend(SHAPE_ALIASES.iter().map(|(alias, _)| *alias));
                }
                known.dedup();
                UnknownName::new(kind, given.trim(), known)
            })
    }
}

fn force_of(given: &str) -> Result<Force, UnknownName> {
    let wanted = given.trim().to_lowercase();
    if let Some((_, force)) = FORCE_ALIASES.iter().find(|(alias, _)| *alias == wanted) {
        return Ok(*force);
    }
    wanted.parse()
}

/// The columns of a table, by position in its header.
struct Columns {
    object: Option<usize>,
    shape: usize,
    size: usize,
    region: usize,
    force: usize,
    outcome: usize,
    p_success: Option<usize>,
}

const FORMATS: &str = "'Shape, Size, Grasp Region, Grip Force, Error' (the paper's Table I), \
                       'shape,size,region,force,outcome' or the dataset CSV \
                       (object,shape,size,region,force,...,outcome), each with an optional p_success";

impl Columns {
    fn of(header: &[String]) -> Option<Columns> {
        let find = |name: &str| header.iter().position(|h| h == name);
        let object = find("object");
        let p_success = find("p_success");
        let project = (
            find("shape"),
            find("size"),
            find("region"),
            find("force"),
            find("outcome"),
        );
        if let (Some(shape), Some(size), Some(region), Some(force), Some(outcome)) = project {
            return Some(Columns {
                object,
                shape,
                size,
                region,
                force,
                outcome,
                p_success,
            });
        }
        let paper = (
            find("shape"),
            find("size"),
            find("grasp region"),
            find("grip force"),
            find("error"),
        );
        if let (Some(shape), Some(size), Some(region), Some(force), Some(outcome)) = paper {
            return Some(Columns {
                object: None,
                shape,
                size,
                region,
                force,
                outcome,
                p_success,
            });
        }
        None
    }
}

/// One parsed row.
struct Row {
    line: u64,
    object: TableObject,
    grasp: Grasp,
    outcome: Outcome,
    p_success: Option<f64>,
}

impl TableWorld {
    /// Read a table file.
    pub fn read(path: &Path, names: &ValueNames) -> Result<TableWorld, TableError> {
        let source_name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| TableError {
            source_name: source_name.clone(),
            line: None,
            message: format!("cannot read: {e}"),
        })?;
        TableWorld::parse(&source_name, &bytes, names)
    }

    /// Parse a table's bytes; `source_name` names it in errors.
    pub fn parse(
        source_name: &str,
        bytes: &[u8],
        names: &ValueNames,
    ) -> Result<TableWorld, TableError> {
        let error = |line: Option<u64>, message: String| TableError {
            source_name: source_name.to_owned(),
            line,
            message,
        };
        let first_line = bytes
            .split(|b| *b == b'\n')
            .find(|line| !line.starts_with(b"#"))
            .unwrap_or_default();
        let delimiter = if first_line.contains(&b'\t') && !first_line.contains(&b',') {
            b'\t'
        } else {
            b','
        };
        let mut reader = csv::ReaderBuilder::new()
            .delimiter(delimiter)
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_reader(bytes);
        let header: Vec<String> = reader
            .headers()
            .map_err(|e| error(Some(1), format!("unreadable header: {e}")))?
            .iter()
            .map(str::to_lowercase)
            .collect();
        let columns = Columns::of(&header).ok_or_else(|| {
            error(
                Some(1),
                format!("unknown header '{}': expected {FORMATS}", header.join(",")),
            )
        })?;
        let mut rows = Vec::new();
        for record in reader.records() {
            let record = record.map_err(|e| {
                let line = e.position().map(|p| p.line());
                error(line, format!("unreadable row: {e}"))
            })?;
            let line = record.position().map_or(0, |p| p.line());
            rows.push(parse_row(&record, &columns, names).map_err(|m| error(Some(line), m))?);
        }
        if rows.is_empty() {
            return Err(error(None, "no rows: expected 16 grasps per object".into()));
        }
        assemble(source_name, rows)
    }

    /// How policies perceive each object, in table order.
    pub fn perceived(&self) -> Vec<Perceived> {
        self.objects
            .iter()
            .enumerate()
            .map(|(index, o)| Perceived {
                index,
                shape: o.shape.clone(),
                size: o.size.clone(),
            })
            .collect()
    }
}

fn parse_row(
    record: &csv::StringRecord,
    columns: &Columns,
    names: &ValueNames,
) -> Result<Row, String> {
    let cell = |index: usize| record.get(index).unwrap_or("");
    let shape = names
        .resolve("shape", cell(columns.shape))
        .map_err(|e| e.to_string())?;
    let size = names
        .resolve("size", cell(columns.size))
        .map_err(|e| e.to_string())?;
    let region: Region = cell(columns.region)
        .parse()
        .map_err(|e: UnknownName| e.to_string())?;
    let force = force_of(cell(columns.force)).map_err(|e| e.to_string())?;
    let outcome = outcome_of_label(cell(columns.outcome)).map_err(|e| e.to_string())?;
    let p_success = match columns.p_success.map(cell) {
        None | Some("") => None,
        Some(text) => match text.parse::<f64>() {
            Ok(p) if (0.0..=1.0).contains(&p) => Some(p),
            _ => {
                return Err(format!(
                    "p_success '{text}' is out of range: expected a probability from 0 to 1"
                ));
            }
        },
    };
    let id = match columns.object.map(cell) {
        Some(object) if !object.is_empty() => object.to_owned(),
        Some(_) => return Err("empty object cell: expected an object identifier".into()),
        None => format!(
            "{}-{}",
            local_name(shape.as_str()),
            local_name(size.as_str())
        ),
    };
    Ok(Row {
        line: record.position().map_or(0, |p| p.line()),
        object: TableObject { id, shape, size },
        grasp: Grasp::new(region, force),
        outcome,
        p_success,
    })
}

/// Objects in the order first named; every object with each of the 16 grasps exactly once.
fn assemble(source_name: &str, rows: Vec<Row>) -> Result<TableWorld, TableError> {
    let error = |line: Option<u64>, message: String| TableError {
        source_name: source_name.to_owned(),
        line,
        message,
    };
    let stochastic = rows.iter().any(|r| r.p_success.is_some());
    let mut objects: Vec<TableObject> = Vec::new();
    let mut lines: Vec<[Option<u64>; 16]> = Vec::new();
    let mut outcomes: Vec<[Outcome; 16]> = Vec::new();
    let mut p_success: Vec<[f64; 16]> = Vec::new();
    let mut index_of: HashMap<String, usize> = HashMap::new();
    for row in rows {
        let object = match index_of.get(&row.object.id) {
            Some(&i) => {
                let known = &objects[i];
                if known.shape != row.object.shape || known.size != row.object.size {
                    return Err(error(
                        Some(row.line),
                        format!(
                            "object {} is {} {} here but {} {} above: expected one shape and size per object",
                            row.object.id,
                            local_name(row.object.shape.as_str()),
                            local_name(row.object.size.as_str()),
                            local_name(known.shape.as_str()),
                            local_name(known.size.as_str()),
                        ),
                    ));
                }
                i
            }
            None => {
                index_of.insert(row.object.id.clone(), objects.len());
                objects.push(row.object.clone());
                lines.push([None; 16]);
                outcomes.push([Outcome::SimulationError; 16]);
                p_success.push([0.0; 16]);
                objects.len() - 1
            }
        };
        let g = row.grasp.index();
        if let Some(first) = lines[object][g] {
            return Err(error(
                Some(row.line),
                format!(
                    "repeated row for {} {} (first at line {first}): expected each grasp once per object",
                    row.object.id, row.grasp
                ),
            ));
        }
        if stochastic && row.p_success.is_none() {
            return Err(error(
                Some(row.line),
                "empty p_success: expected a probability on every row of a table that has one"
                    .into(),
            ));
        }
        lines[object][g] = Some(row.line);
        // A stochastic row fails with its own kind; a success row's failure is a grasp error.
        outcomes[object][g] = match (stochastic, row.outcome) {
            (true, Outcome::Success) => Outcome::GraspError,
            (_, outcome) => outcome,
        };
        p_success[object][g] = match row.p_success {
            Some(p) => p,
            None => f64::from(u8::from(row.outcome.is_success())),
        };
    }
    for (object, seen) in objects.iter().zip(&lines) {
        let missing: Vec<String> = Grasp::ALL
            .into_iter()
            .filter(|g| seen[g.index()].is_none())
            .map(|g| g.to_string())
            .collect();
        if !missing.is_empty() {
            return Err(error(
                None,
                format!(
                    "object {} has no row for {} of the 16 grasps ({}): expected every region × force",
                    object.id,
                    missing.len(),
                    missing.join(", ")
                ),
            ));
        }
    }
    let table = OutcomeTable {
        objects: objects.iter().map(|o| o.id.clone()).collect(),
        outcomes,
    };
    Ok(TableWorld {
        source_name: source_name.to_owned(),
        objects,
        table,
        p_success: stochastic.then_some(p_success),
    })
}

#[cfg(test)]
mod tests;
