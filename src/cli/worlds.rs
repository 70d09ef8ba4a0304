//! The world a command runs in, from its flags: the simulated catalogue (nominal or noisy) or an
//! outcome table; and how hard a world is, printed.

use super::CliError;
use afford::Error;
use afford::domain::Grasp;
use afford::experiment::Visits;
use afford::experiment::difficulty::Difficulty;
use afford::outcomes::ValueNames;
use afford::policy::Perceived;
use afford::session::Session;
use afford::simulation::EpisodeConfig;
use afford::world::TableWorld;
use std::path::Path;

/// An outcome table, its shape and size names resolved against the session's ontology.
pub fn read_table(session: &Session, path: &Path) -> Result<TableWorld, Error> {
    let names = ValueNames::read(&session.store, &session.queries)?;
    Ok(TableWorld::read(path, &names)?)
}

/// The visits of `experiment` and `figures`: an outcome table when one is given, else the
/// simulated catalogue at the noise level (the bank's time printed).
pub fn visits(
    session: &Session,
    outcomes: Option<&Path>,
    config: &EpisodeConfig,
    level: u8,
    (episodes, seed): (usize, u64),
    verbose: bool,
) -> Result<Visits, CliError> {
    if let Some(path) = outcomes {
        if level > 0 {
            return Err(CliError::OutcomesWithNoise {
                path: path.to_path_buf(),
                level,
            });
        }
        return Ok(Visits::table(read_table(session, path)?));
    }
    let started = std::time::Instant::now();
    let total = session.catalogue.objects.len() * Grasp::ALL.len() * episodes;
    // The bar shows only for a noisy world's bank (a nominal world is simulated in a moment).
    let bar = super::outputs::progress_bar(if level > 0 { total } else { 0 }, "noisy episodes");
    let visits =
        Visits::simulated_with(&session.catalogue, config, level, (episodes, seed), &|| {
            bar.inc(1)
        })?;
    bar.finish_and_clear();
    if level > 0 && verbose {
        eprintln!(
            "afford: noise {level}: {} episodes simulated in {:.2} s",
            visits.ids.len() * Grasp::ALL.len() * episodes,
            started.elapsed().as_secs_f64()
        );
    }
    Ok(visits)
}

/// The object with this identifier, as the policies perceive it: from the table when one is
/// given, else among the objects `--objects` names (every loaded object by default).
pub fn perceived_object(
    session: &Session,
    outcomes: Option<&Path>,
    lookup: &super::args::ObjectLookup,
    id: &str,
) -> Result<Perceived, Error> {
    let Some(path) = outcomes else {
        let (index, entry) = super::visit::find_object(session, lookup, id)?;
        return afford::experiment::perceive(entry, index);
    };
    let visits = Visits::table(read_table(session, path)?);
    let index = visits.ids.iter().position(|o| o == id).ok_or_else(|| {
        afford::domain::UnknownName::new("object", id, visits.ids.iter().map(String::as_str))
    })?;
    Ok(visits.perceived[index].clone())
}

/// A stochastic table's success probabilities, one line per object.
pub fn probability_grid(table: &TableWorld) -> String {
    let Some(p) = &table.p_success else {
        return afford::dataset::outcome_summary(&table.table);
    };
    let mut out = format!("{:<16}", "object");
    for grasp in Grasp::ALL {
        out += &format!(
            " {:>4}",
            format!("{}{}", &grasp.region.name()[..1], grasp.force.index())
        );
    }
    out.push('\n');
    for (id, row) in table.table.objects.iter().zip(p) {
        out += &format!("{id:<16}");
        for value in row {
            out += &format!(" {:>4}", format!("{value:.2}").trim_start_matches('0'));
        }
        out.push('\n');
    }
    out += "success probability of each grasp; columns: region (b m t a) and force (0 none, 1 small, 2 medium, 3 large)\n";
    out
}

/// Per object: the grasps that can succeed, the failure kinds, random's expected attempts; then
/// the mean.
pub fn difficulty_text(difficulty: &Difficulty) -> String {
    let mut out = String::from(
        "\nhow hard: successes of 16, failures by kind, and random without replacement's expected attempts\n\
         (17 / (s + 1) for s certain successes; exact for success probabilities too)\n",
    );
    out += &format!(
        "{:<16} {:>9}  {:<44} {:>7}\n",
        "object", "can lift", "failures", "random"
    );
    for object in &difficulty.objects {
        let failures: Vec<String> = object
            .failures
            .iter()
            .map(|(kind, n)| format!("{} {n}", kind.name()))
            .collect();
        let random = match object.random_attempts {
            Some(value) => format!("{value:.3}"),
            None => "never".to_owned(),
        };
        out += &format!(
            "{:<16} {:>6}/16  {:<44} {:>7}\n",
            object.id,
            object.successes.len(),
            failures.join(", "),
            random
        );
    }
    let (mean, never) = difficulty.mean_random_attempts();
    out += &format!(
        "{:<16} {:>9}  {:<44} {:>7}\n",
        "mean",
        "",
        if never > 0 {
            format!("({never} object(s) no grasp lifts left out)")
        } else {
            String::new()
        },
        mean.map_or("never".to_owned(), |m| format!("{m:.3}"))
    );
    out
}

/// Per object: successes of 16, failures by kind and random's expected attempts, as records
/// (`--format csv|json`).
pub fn difficulty_records(difficulty: &Difficulty) -> super::records::Records {
    use super::records::{Cell, Records};
    let mut records = Records::new(["object", "successes", "failures", "random_attempts"]);
    for object in &difficulty.objects {
        let failures: Vec<String> = object
            .failures
            .iter()
            .map(|(kind, n)| format!("{} {n}", kind.name()))
            .collect();
        records.push(vec![
            Cell::text(object.id.clone()),
            Cell::count(object.successes.len() as u64),
            Cell::text(failures.join(", ")),
            Cell::maybe(object.random_attempts, 3),
        ]);
    }
    records
}
