//! `afford figures --check DIR`: committed figures re-derived. Each curve CSV in DIR must be the
//! curve its trials file (`trials/<curve>.txt`) gives, and the first trials of each curve, run
//! again at the committed seed, must give the same attempts as the trials file's first lines.
//! A CI can afford a few trials per curve; the full count re-derives every trial.

use super::{Context, CurveSpec, Figure, Settings, WorldKey, trials_path};
use crate::error::Error;
use crate::experiment::curve::Curve;
use crate::experiment::{self, Visits};
use crate::session::Session;
use std::collections::{HashMap, HashSet};
use std::path::Path;

/// What the check found for one curve.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Verdict {
    /// The curve is its trials' curve, and the trials re-run gave the same attempts.
    Same {
        /// Trials of the file.
        trials: usize,
        /// Trials run again.
        rerun: usize,
    },
    /// It differs: how.
    Differs(String),
    /// No CSV of this curve in the folder.
    NotCommitted,
}

/// One curve's check.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CurveCheck {
    /// The curve's file stem.
    pub stem: String,
    /// What was found.
    pub verdict: Verdict,
}

/// Every distinct curve of the plan (sweep points included), as `run` makes them.
fn curves(context: &Context<'_>, plan: &[Figure]) -> Vec<CurveSpec> {
    let mut seen = HashSet::new();
    let mut all = Vec::new();
    for figure in plan {
        let specs: Vec<CurveSpec> = match &figure.sweep {
            None => figure.curves.clone(),
            Some(sweep) => figure
                .curves
                .iter()
                .flat_map(|spec| (0..sweep.len()).map(move |i| sweep.at(spec, i).0))
                .collect(),
        };
        for spec in specs {
            let spec = context.normalised(&spec);
            if seen.insert(spec.key()) {
                all.push(spec);
            }
        }
    }
    all
}

/// How much of the committed figures to run again.
#[derive(Debug, Clone, Copy)]
pub struct Rerun {
    /// The first trials of each curve run again.
    pub trials: usize,
    /// Only the nominal world's curves (noisy worlds are costly to simulate).
    pub nominal_only: bool,
}

/// Check the curves of `plan` committed in `dir`, running the first trials of each again.
pub fn check(
    session: &Session,
    mut worlds: HashMap<WorldKey, Visits>,
    plan: &[Figure],
    settings: &Settings,
    dir: &Path,
    rerun: Rerun,
) -> Result<Vec<CurveCheck>, Error> {
    let progress = &|_| {};
    let context = Context {
        session,
        seed: settings.seed,
        cap: settings.cap,
        episodes: settings.episodes,
        hand: &settings.hand,
        out_dir: dir,
        progress,
    };
    let mut checks = Vec::new();
    for spec in curves(&context, plan) {
        let stem = spec.file_stem();
        let csv_path = dir.join(format!("{stem}.csv"));
        let Ok(committed) = std::fs::read_to_string(&csv_path) else {
            checks.push(CurveCheck {
                stem,
                verdict: Verdict::NotCommitted,
            });
            continue;
        };
        let verdict = check_one(&context, &spec, &committed, dir, rerun, &mut worlds)?;
        checks.push(CurveCheck { stem, verdict });
    }
    Ok(checks)
}

fn check_one(
    context: &Context<'_>,
    spec: &CurveSpec,
    committed: &str,
    dir: &Path,
    rerun: Rerun,
    worlds: &mut HashMap<WorldKey, Visits>,
) -> Result<Verdict, Error> {
    let path = trials_path(dir, spec);
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(Verdict::Differs(format!(
            "no trials file {}",
            path.display()
        )));
    };
    let records = match experiment::trials::parse(&path.display().to_string(), &text) {
        Ok(records) => records,
        Err(error) => return Ok(Verdict::Differs(error.to_string())),
    };
    if records.len() != spec.trials {
        return Ok(Verdict::Differs(format!(
            "{} trials in {}, the plan runs {}",
            records.len(),
            path.display(),
            spec.trials
        )));
    }
    if Curve::from_trials(&records, context.cap).to_csv() != committed {
        return Ok(Verdict::Differs(
            "the committed curve is not the one its trials give".to_owned(),
        ));
    }
    let count = if rerun.nominal_only && spec.world != WorldKey::NOMINAL {
        0
    } else {
        rerun.trials.min(spec.trials)
    };
    if count > 0 {
        let result = context.experiment(spec, count, worlds)?;
        for (index, (again, kept)) in result.trials.iter().zip(&records).enumerate() {
            if again.attempts != kept.attempts || again.capped != kept.capped {
                return Ok(Verdict::Differs(format!(
                    "trial {index} re-run: attempts {:?}, committed {:?}",
                    again.attempts, kept.attempts
                )));
            }
        }
    }
    Ok(Verdict::Same {
        trials: records.len(),
        rerun: count,
    })
}
