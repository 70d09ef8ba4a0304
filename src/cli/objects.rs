//! `afford objects`: the catalogue's objects with what the ontology states, which hands open
//! wide enough for them and which reach them, per region; and object identifiers as users
//! paste them.

use super::args::{Inputs, ReportFormat};
use super::records::{Cell, Records};
use super::{options, report};
use afford::Error;
use afford::catalogues::CatalogueChoice;
use afford::domain::Region;
use afford::session::SessionOptions;

/// The identifier an object argument names: `coke-small`, or the same object as query output
/// shows it (`obj:coke-small`, `<https://w3id.org/afford/objects#coke-small>`).
pub fn object_id(given: &str) -> String {
    let trimmed = given.trim();
    let iri = trimmed
        .strip_prefix('<')
        .and_then(|t| t.strip_suffix('>'))
        .unwrap_or(trimmed);
    if iri.contains("://") {
        return iri[iri.rfind(['#', '/']).map_or(0, |i| i + 1)..].to_owned();
    }
    match iri.split_once(':') {
        // A prefixed name: afford's prefixes (obj:, ycb:, ...) or any other.
        Some((prefix, local))
            if !local.is_empty() && prefix.chars().all(|c| c.is_ascii_alphanumeric()) =>
        {
            local.to_owned()
        }
        _ => iri.to_owned(),
    }
}

/// List the objects of a catalogue (or all) in the chosen format.
pub fn list(objects: &str, format: ReportFormat, inputs: &Inputs) -> Result<(), Error> {
    let choice = (objects != "all").then(|| CatalogueChoice::parse(objects));
    let session = super::open(&SessionOptions {
        visit: choice.iter().cloned().collect(),
        ..options(inputs, &[])
    })?;
    let shown = if choice.is_some() {
        &session.catalogue
    } else {
        &session.objects
    };
    let rows = afford::listing::listing(shown, &session.memberships, &session.hands)?;
    let hands: Vec<String> = rows
        .first()
        .map(|r| r.fits.iter().map(|(h, _)| h.clone()).collect())
        .unwrap_or_default();
    let mut records = Records::new([
        "object",
        "catalogue",
        "shape",
        "size",
        "width_m",
        "depth_m",
        "height_m",
        "mass_kg",
        "friction",
    ]);
    for hand in &hands {
        records.columns.push(format!("opens_{hand}"));
        records.columns.push(format!("reaches_{hand}"));
    }
    for row in &rows {
        let mut cells = vec![
            Cell::text(row.id.clone()),
            Cell::text(row.catalogues.join(" ")),
            Cell::text(row.shape.clone().unwrap_or_default()),
            Cell::text(row.size.clone().unwrap_or_default()),
            Cell::maybe(row.dimensions[0], 3),
            Cell::maybe(row.dimensions[1], 3),
            Cell::maybe(row.dimensions[2], 3),
            Cell::maybe(row.mass, 3),
            Cell::maybe(row.friction, 2),
        ];
        for ((_, opens), (_, reaches)) in row.fits.iter().zip(&row.reaches) {
            cells.push(regions_cell(opens));
            cells.push(regions_cell(reaches));
        }
        records.push(cells);
    }
    let mut text = records.render(format);
    if format == ReportFormat::Table {
        text += &format!(
            "{} object(s); opens_HAND: the grasp regions at which the hand opens wide enough for the object; reaches_HAND: those at which no grasp of the hand's dataset ends in a position error (yes: all four, no: none)\n",
            rows.len()
        );
    }
    report(&text, false);
    Ok(())
}

/// Grasp regions as a cell: "yes" for all four, "no" for none, else their names.
fn regions_cell(regions: &[Region]) -> Cell {
    let text = match regions.len() {
        0 => "no".to_owned(),
        n if n == Region::ALL.len() => "yes".to_owned(),
        _ => regions
            .iter()
            .map(|r| r.name())
            .collect::<Vec<_>>()
            .join(" "),
    };
    Cell {
        text,
        json: serde_json::json!(regions.iter().map(|r| r.name()).collect::<Vec<_>>()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_object_as_query_output_shows_it_is_its_identifier() {
        assert_eq!(object_id("coke-small"), "coke-small");
        assert_eq!(object_id("obj:coke-small"), "coke-small");
        assert_eq!(
            object_id("<https://w3id.org/afford/objects#coke-small>"),
            "coke-small"
        );
        assert_eq!(object_id("https://w3id.org/afford/ycb#mug"), "mug");
    }
}
