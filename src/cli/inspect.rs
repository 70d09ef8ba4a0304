//! The commands that look at one object: one simulated episode, and its voting table.

use super::args::{Inputs, ObjectLookup, ReportFormat, VotingArgs, WorldArgs};
use super::outputs::{check_outputs, is_stdout, write_outputs};
use super::records::{Cell, Records, fixed, json_text};
use super::{options, report, worlds};
use afford::Error;
use afford::domain::{Force, Grasp, Region};
use afford::simulation;
use rand::SeedableRng;
use rand::rngs::StdRng;
use std::path::Path;

pub fn simulate(
    object: &str,
    region: &str,
    force: &str,
    render: Option<&Path>,
    format: ReportFormat,
    (world, lookup): (&WorldArgs, &ObjectLookup),
    inputs: &Inputs,
) -> Result<(), Error> {
    let region: Region = region.parse()?;
    let force: Force = force.parse()?;
    if let Some(path) = render {
        let svg = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
        if !svg && !is_stdout(path) {
            return Err(afford::output::OutputError::NotSvg {
                path: path.display().to_string(),
            }
            .into());
        }
        check_outputs(&[path])?;
    }
    let session = super::open(&afford::session::SessionOptions {
        visit: super::visit::lookup_choices(lookup),
        ..options(inputs, &[])
    })?;
    let (_, entry) = super::visit::find_object(&session, lookup, object)?;
    let model = entry.model()?;
    let hand = session.hands.select(world.hand.hand.as_deref())?;
    let mut config = super::setup::episode_config(world, &hand);
    config.record_frames = render.is_some();
    let episode =
        simulation::simulate(&model, Grasp::new(region, force), &config).map_err(|e| {
            afford::catalogue::CatalogueError {
                iri: entry.iri.as_str().to_owned(),
                message: e.to_string(),
            }
        })?;
    let quality = simulation::quality::grasp_quality(
        &episode.squeeze_contacts,
        simulation::quality::characteristic_length(&model),
    )
    .map_err(|e| afford::failure::EngineError::Quality {
        iri: entry.iri.as_str().to_owned(),
        grasp: Grasp::new(region, force).to_string(),
        message: e.to_string(),
    })
    .map_err(Error::from)?;
    let stdout_taken = render.is_some_and(is_stdout);
    let text = match format {
        ReportFormat::Table => format!(
            "object         {object}\nhand           {}\ngrasp          {region} / {force}\nforce          {} N per finger\noutcome        {}\ncause          {}\nlift height    {} m\nslip           {} m\npeak force     {} N\nsteps          {}\nquality        epsilon {} · volume {} ({} contacts at the squeeze)\n",
            hand.id,
            fixed(episode.force_newtons, 2),
            episode.outcome,
            episode.cause,
            fixed(episode.lift_height_m, 4),
            fixed(episode.slip_m, 4),
            fixed(episode.peak_force_n, 2),
            episode.steps,
            fixed(quality.epsilon, 4),
            fixed(quality.volume, 6),
            episode.squeeze_contacts.len()
        ),
        _ => {
            let mut records = Records::new([
                "object",
                "hand",
                "region",
                "force",
                "force_newtons",
                "outcome",
                "cause",
                "lift_height_m",
                "slip_m",
                "peak_force_n",
                "steps",
                "epsilon",
                "volume",
            ]);
            records.push(vec![
                Cell::text(object),
                Cell::text(hand.id.clone()),
                Cell::text(region.name()),
                Cell::text(force.name()),
                Cell::number(episode.force_newtons, 4),
                Cell::text(episode.outcome.name()),
                Cell::text(episode.cause.clone()),
                Cell::number(episode.lift_height_m, 6),
                Cell::number(episode.slip_m, 6),
                Cell::number(episode.peak_force_n, 4),
                Cell::count(u64::from(episode.steps)),
                Cell::number(quality.epsilon, 6),
                Cell::number(quality.volume, 8),
            ]);
            match format {
                ReportFormat::Json => {
                    let rows = records.json_rows();
                    json_text(&rows[0])
                }
                _ => records.csv(),
            }
        }
    };
    report(&text, stdout_taken);
    if let Some(path) = render {
        write_outputs(&[(path, simulation::render_svg(&model, &episode).into_bytes())])?;
    }
    Ok(())
}

pub fn vote(
    object: &str,
    knowledge: super::server::Knowledge,
    voting: &VotingArgs,
    seed: u64,
    outcomes: Option<&Path>,
    format: ReportFormat,
    inputs: &Inputs,
) -> Result<(), Error> {
    use afford::policy::voting::{VotingPolicy, vote_table_text};
    use afford::policy::{Perceived, Situation};
    let voting_options = super::setup::policy_options(false, voting)?;
    let session = knowledge.open(inputs)?;
    let perceived: &Perceived =
        &worlds::perceived_object(&session, outcomes, knowledge.lookup, object)?;
    let policy = VotingPolicy::new(
        &session.queries,
        voting_options.terms,
        voting_options.ties,
        voting_options.no_repeat,
    )?;
    let mut rng = StdRng::seed_from_u64(seed);
    // The vote table and the choice the policy makes from it, as the policy explains them.
    let explanation = policy.explanation(
        &Situation {
            store: &session.store,
            object: perceived,
            tried: &[],
        },
        &mut rng,
    )?;
    let (rows, choice) = (&explanation.votes, explanation.choice());
    let text = match format {
        ReportFormat::Table => {
            let mut out = format!(
                "object {object} · terms {} · ties {}\n",
                voting_options.terms, voting_options.ties
            );
            out += &vote_table_text(rows, choice.grasp, voting_options.terms);
            out += &format!("chosen: {} ({})\n", choice.grasp, choice.reason);
            out
        }
        _ => {
            let records = vote_records(rows, choice.grasp);
            match format {
                ReportFormat::Json => json_text(&serde_json::json!({
                    "object": object,
                    "terms": voting_options.terms.to_string(),
                    "ties": voting_options.ties.to_string(),
                    "chosen": choice.grasp.to_string(),
                    "reason": choice.reason,
                    "grasps": records.json_rows(),
                })),
                _ => records.csv(),
            }
        }
    };
    report(&text, false);
    Ok(())
}

/// The vote table as records, a grasp a row: each term's successes, attempts and probability, V,
/// and whether it is the one chosen. `vote` prints them as CSV or JSON, and `explain --approach
/// voting` puts the same JSON rows in its answer: one form for one table.
pub(super) fn vote_records(rows: &[afford::policy::voting::VoteRow], chosen: Grasp) -> Records {
    let mut records = Records::new(["region", "force"]);
    for term in ["g", "sh", "sz", "shsz"] {
        records.columns.extend([
            format!("{term}_successes"),
            format!("{term}_attempts"),
            format!("{term}_p"),
        ]);
    }
    records
        .columns
        .extend(["v".to_owned(), "chosen".to_owned()]);
    for row in rows {
        let mut cells = vec![
            Cell::text(row.grasp.region.name()),
            Cell::text(row.grasp.force.name()),
        ];
        for term in row.terms() {
            cells.extend([
                Cell::count(term.successes),
                Cell::count(term.attempts),
                Cell::number(term.probability, 6),
            ]);
        }
        cells.push(Cell {
            text: format!("{:e}", row.vote),
            json: serde_json::json!(row.vote),
        });
        let is_chosen = row.grasp == chosen;
        cells.push(Cell {
            text: is_chosen.to_string(),
            json: serde_json::Value::Bool(is_chosen),
        });
        records.push(cells);
    }
    records
}
