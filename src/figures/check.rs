//! `afford figures --check DIR`: committed figures re-derived. Each curve CSV in DIR must be the
//! curve its trials file (`trials/<curve>.txt`) gives, and the first trials of each curve, run
//! again at the committed seed in its own world (every hand, noise level and transfer: a noisy
//! world's bank is simulated again), must give the same attempts as the trials file's first
//! lines. A curve of the plan without a readable CSV fails, as does a re-run that gives fewer
//! trials than asked. A CI can afford one trial per curve; the full count re-derives every trial.

use super::render::CURVES_HEADER;
use super::{Context, CurveSpec, Figure, Run, Settings, Summary, WorldKey, trials_path};
use crate::error::Error;
use crate::experiment::curve::Curve;
use crate::experiment::{self, TrialRecord, Visits};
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
    /// The plan makes this curve and the folder has no readable CSV of it: why.
    Missing(String),
}

impl Verdict {
    /// Whether the check passed.
    pub fn passed(&self) -> bool {
        matches!(self, Verdict::Same { .. })
    }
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
        for spec in super::figure_curves(figure) {
            let spec = context.normalised(&spec);
            if seen.insert(spec.key()) {
                all.push(spec);
            }
        }
    }
    all
}

/// How much of the committed figures to run again.
#[derive(Debug, Clone)]
pub struct Rerun {
    /// The first trials of each curve run again (at least one is).
    pub trials: usize,
    /// Only the curves of these file stems (every curve of the plan when empty).
    pub only: Vec<String>,
    /// A README whose table of every approach against noise is drawn again from the curves.
    pub readme: Option<std::path::PathBuf>,
}

/// Check the curves of `plan` committed in `dir`, running the first trials of each again.
pub fn check(
    session: &Session,
    mut worlds: HashMap<WorldKey, Visits>,
    plan: &[Figure],
    settings: &Settings,
    dir: &Path,
    rerun: Rerun,
) -> Result<Checked, Error> {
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
    let specs = curves(&context, plan);
    let mut checks = Vec::new();
    for stem in &rerun.only {
        if !specs.iter().any(|spec| spec.file_stem() == *stem) {
            checks.push(CurveCheck {
                stem: stem.clone(),
                verdict: Verdict::Missing("no curve of the plan has this name".to_owned()),
            });
        }
    }
    for spec in specs {
        let stem = spec.file_stem();
        if !rerun.only.is_empty() && !rerun.only.contains(&stem) {
            continue;
        }
        let csv_path = dir.join(format!("{stem}.csv"));
        let committed = match std::fs::read_to_string(&csv_path) {
            Ok(text) => text,
            Err(error) => {
                checks.push(CurveCheck {
                    stem,
                    verdict: Verdict::Missing(format!("{}: {error}", csv_path.display())),
                });
                continue;
            }
        };
        let verdict = check_one(&context, &spec, &committed, dir, &rerun, &mut worlds)?;
        checks.push(CurveCheck { stem, verdict });
    }
    let files = if rerun.only.is_empty() {
        outputs(
            &context,
            plan,
            dir,
            &checks,
            &worlds,
            rerun.readme.as_deref(),
        )?
    } else {
        Vec::new()
    };
    Ok(Checked {
        curves: checks,
        files,
    })
}

/// What `check` found: each curve, and each file drawn from the curves (every chart's SVG and
/// PNG, report.md, a README's table), which are checked only when every curve is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Checked {
    /// Each curve's check.
    pub curves: Vec<CurveCheck>,
    /// Each chart's and report.md's, named by file.
    pub files: Vec<CurveCheck>,
}

/// The charts and report.md drawn again from the committed trials, compared with the files in
/// `dir`; report.md's wall times (the "seconds" column) are no trial's and are not compared.
fn outputs(
    context: &Context<'_>,
    plan: &[Figure],
    dir: &Path,
    curves: &[CurveCheck],
    worlds: &HashMap<WorldKey, Visits>,
    readme: Option<&Path>,
) -> Result<Vec<CurveCheck>, Error> {
    let names = std::iter::once("report.md".to_owned())
        .chain(
            plan.iter()
                .flat_map(|f| ["svg", "png"].map(|e| format!("{}.{e}", f.name))),
        )
        .chain(readme.map(|r| r.display().to_string()));
    let not_drawn = |why: String| -> Vec<CurveCheck> {
        names
            .clone()
            .map(|stem| CurveCheck {
                stem,
                verdict: Verdict::Missing(why.clone()),
            })
            .collect()
    };
    if let Some(bad) = curves.iter().find(|c| !c.verdict.passed()) {
        return Ok(not_drawn(format!(
            "not drawn again: the curve {} is not its trials'",
            bad.stem
        )));
    }
    let mut done = HashMap::new();
    for spec in self::curves(context, plan) {
        let path = trials_path(dir, &spec);
        let name = path.display().to_string();
        let records = match std::fs::read_to_string(&path)
            .map_err(|e| e.to_string())
            .and_then(|text| experiment::trials::parse(&name, &text).map_err(|e| e.to_string()))
        {
            Ok(records) => records,
            Err(why) => return Ok(not_drawn(format!("not drawn again: {name}: {why}"))),
        };
        let summary = Summary::of_visits(&records, &worlds[&spec.world].protocol);
        done.insert(
            spec.key(),
            Run {
                curve: Curve::from_trials(&records, context.cap),
                summary,
                seconds: None,
            },
        );
    }
    let table = worlds.get(&WorldKey::Table).map(Visits::describe);
    let rendered = context.render(plan, &done, table.as_deref())?;
    let mut checks = vec![CurveCheck {
        stem: "report.md".to_owned(),
        verdict: compare_report(&dir.join("report.md"), &rendered.report),
    }];
    for chart in &rendered.charts {
        for (extension, bytes) in [("svg", chart.svg.as_bytes()), ("png", &chart.png[..])] {
            let stem = format!("{}.{extension}", chart.name);
            let verdict = match std::fs::read(dir.join(&stem)) {
                Ok(committed) if committed == bytes => Verdict::Same {
                    trials: 0,
                    rerun: 0,
                },
                Ok(_) => Verdict::Differs("not the chart its curves' trials give".to_owned()),
                Err(error) => Verdict::Missing(format!("{}: {error}", dir.join(&stem).display())),
            };
            checks.push(CurveCheck { stem, verdict });
        }
    }
    if let Some(readme) = readme {
        checks.push(super::readme::check(context, plan, &done, readme));
    }
    Ok(checks)
}

/// report.md against the one the trials give, line by line, the seconds column aside.
fn compare_report(path: &Path, derived: &str) -> Verdict {
    let committed = match std::fs::read_to_string(path) {
        Ok(text) => text,
        Err(error) => return Verdict::Missing(format!("{}: {error}", path.display())),
    };
    let (committed, derived) = (without_seconds(&committed), without_seconds(derived));
    for (index, (kept, again)) in committed.iter().zip(&derived).enumerate() {
        if kept != again {
            return Verdict::Differs(format!(
                "line {}: committed `{kept}`, the trials give `{again}`",
                index + 1
            ));
        }
    }
    if committed.len() != derived.len() {
        return Verdict::Differs(format!(
            "{} lines committed, the trials give {}",
            committed.len(),
            derived.len()
        ));
    }
    Verdict::Same {
        trials: 0,
        rerun: 0,
    }
}

/// The report's lines with the last cell of each row of a table of curves blanked.
fn without_seconds(text: &str) -> Vec<String> {
    let mut in_table = false;
    text.lines()
        .map(|line| {
            if line == CURVES_HEADER {
                in_table = true;
            } else if !line.starts_with('|') {
                in_table = false;
            } else if in_table && !line.starts_with("| ---") {
                let cut = line.trim_end_matches('|').trim_end().rfind('|');
                if let Some(cut) = cut {
                    return format!("{}| |", &line[..cut]);
                }
            }
            line.to_owned()
        })
        .collect()
}

fn check_one(
    context: &Context<'_>,
    spec: &CurveSpec,
    committed: &str,
    dir: &Path,
    rerun: &Rerun,
    worlds: &mut HashMap<WorldKey, Visits>,
) -> Result<Verdict, Error> {
    let path = trials_path(dir, spec);
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(error) => return Ok(Verdict::Missing(format!("{}: {error}", path.display()))),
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
    let count = rerun.trials.clamp(1, spec.trials);
    let result = context.experiment(spec, count, worlds)?;
    if let Some(how) = rerun_differs(&result.trials, &records, count) {
        return Ok(Verdict::Differs(how));
    }
    Ok(Verdict::Same {
        trials: records.len(),
        rerun: count,
    })
}

/// How the first `asked` trials run again differ from those kept, if they do: a re-run that
/// gave fewer trials than asked differs too (it would otherwise compare nothing).
fn rerun_differs(again: &[TrialRecord], kept: &[TrialRecord], asked: usize) -> Option<String> {
    if again.len() != asked {
        return Some(format!(
            "the re-run gave {} trials, {asked} asked",
            again.len()
        ));
    }
    again
        .iter()
        .zip(kept)
        .enumerate()
        .find(|(_, (again, kept))| again.attempts != kept.attempts || again.capped != kept.capped)
        .map(|(index, (again, kept))| {
            format!(
                "trial {index} re-run: attempts {:?}, committed {:?}",
                again.attempts, kept.attempts
            )
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trial(attempts: &[usize]) -> TrialRecord {
        TrialRecord {
            order: (0..attempts.len()).collect(),
            attempts: attempts.to_vec(),
            capped: vec![false; attempts.len()],
        }
    }

    #[test]
    fn a_rerun_with_fewer_trials_than_asked_or_other_attempts_differs() {
        let kept = [trial(&[2, 1, 1]), trial(&[1, 3, 1])];
        assert_eq!(rerun_differs(&kept[..1], &kept, 1), None);
        assert_eq!(
            rerun_differs(&[], &kept, 1).as_deref(),
            Some("the re-run gave 0 trials, 1 asked")
        );
        assert_eq!(
            rerun_differs(&kept[..1], &kept, 2).as_deref(),
            Some("the re-run gave 1 trials, 2 asked")
        );
        assert_eq!(
            rerun_differs(&[trial(&[2, 1, 1]), trial(&[1, 2, 1])], &kept, 2).as_deref(),
            Some("trial 1 re-run: attempts [1, 2, 1], committed [1, 3, 1]")
        );
    }
}
