//! Which catalogues a command visits (`--objects`, `--train`, `--test`) and how a transfer's
//! comparison is printed.

use super::args::{Inputs, ObjectLookup, ObjectsArgs, VisitArgs};
use super::options;
use afford::Error;
use afford::catalogues::CatalogueChoice;
use afford::experiment;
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

/// A transfer's test block against the same catalogue visited alone from an empty knowledge base.
pub fn transfer_lines(
    visits: &[(String, std::ops::Range<usize>)],
    result: &experiment::protocol::TransferResult,
) -> String {
    let (block, alone) = (&result.test_block, &result.test_alone);
    let (train, test) = (&visits[0].0, &visits[visits.len() - 1].0);
    let interval = |s: &experiment::BlockSummary| {
        format!("{:.3} [{:.3}, {:.3}]", s.mean, s.ci95_low, s.ci95_high)
    };
    format!(
        "test block {} (positions {}-{}): mean attempts {} over {} trials\n\
         {} alone from an empty knowledge base: mean attempts {}\n\
         transfer from {}: {:+.3} attempts per visit\n\n",
        test,
        result.test_positions.start + 1,
        result.test_positions.end,
        interval(block),
        block.trials,
        test,
        interval(alone),
        train,
        block.mean - alone.mean
    )
}
