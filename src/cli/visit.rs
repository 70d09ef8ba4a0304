//! Which catalogues a command visits (`--objects`, `--train`, `--test`).

use super::args::{Inputs, ObjectLookup, ObjectsArgs, VisitArgs};
use super::options;
use afford::Error;
use afford::catalogues::CatalogueChoice;
use afford::session::{Session, SessionOptions};

/// The catalogues named by `--objects`, or `--train` then `--test` (none: the lab's).
pub fn visit_choices(visit: &VisitArgs) -> Vec<CatalogueChoice> {
    [&visit.objects, &visit.train, &visit.test]
        .into_iter()
        .flatten()
        .map(|text| CatalogueChoice::parse(text))
        .collect()
}

/// The catalogue `--objects` names for a command looking at one object (none: every object).
pub fn lookup_choices(lookup: &ObjectLookup) -> Vec<CatalogueChoice> {
    lookup
        .objects
        .iter()
        .map(|t| CatalogueChoice::parse(t))
        .collect()
}

/// The object `id` among those `--objects` names when given, else among every loaded object.
pub fn find_object<'s>(
    session: &'s Session,
    lookup: &ObjectLookup,
    id: &str,
) -> Result<(usize, &'s afford::catalogue::CatalogueObject), Error> {
    let catalogue = if lookup.objects.is_some() {
        &session.catalogue
    } else {
        &session.objects
    };
    let entry = catalogue.find(id)?;
    let index = catalogue
        .objects
        .iter()
        .position(|o| o.id == entry.id)
        .unwrap_or(0);
    Ok((index, entry))
}

/// The session with the `--objects` catalogue as the visited one.
pub fn session_visiting(inputs: &Inputs, objects: &ObjectsArgs) -> Result<Session, Error> {
    super::open(&SessionOptions {
        visit: objects
            .objects
            .iter()
            .map(|t| CatalogueChoice::parse(t))
            .collect(),
        ..options(inputs, &[])
    })
}
