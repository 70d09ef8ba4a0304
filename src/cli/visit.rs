//! Which catalogues a command visits (`--objects`, `--train`, `--test`).

use super::args::{Inputs, ObjectsArgs, VisitArgs};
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

/// The session with the `--objects` catalogue as the visited one.
pub fn session_visiting(inputs: &Inputs, objects: &ObjectsArgs) -> Result<Session, Error> {
    Session::open(&SessionOptions {
        visit: objects
            .objects
            .iter()
            .map(|t| CatalogueChoice::parse(t))
            .collect(),
        ..options(inputs, &[])
    })
}
