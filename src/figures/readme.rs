//! The README's table of every approach against noise (`| approach | nominal | noise 1 | ...`),
//! drawn again from the curves: each row's figures from the noise figure's curve whose label
//! starts with the row's first word (the oracle's from its nominal curve), the best of each
//! column in bold.

use super::{Context, CurveCheck, Figure, Run, Sweep, Verdict};
use crate::approach::Approach;
use std::collections::HashMap;
use std::path::Path;

/// The table's header, as the README writes it.
const HEADER: &str = "| approach | nominal | noise 1 | noise 2 | noise 3 |";

/// The README at `path` against the curves in `done`: one check, named by the file.
pub(super) fn check(
    context: &Context<'_>,
    plan: &[Figure],
    done: &HashMap<String, Run>,
    path: &Path,
) -> CurveCheck {
    let stem = path.display().to_string();
    let verdict = match std::fs::read_to_string(path) {
        Ok(text) => compare(context, plan, done, &text),
        Err(error) => Verdict::Missing(format!("{stem}: {error}")),
    };
    CurveCheck { stem, verdict }
}

fn compare(
    context: &Context<'_>,
    plan: &[Figure],
    done: &HashMap<String, Run>,
    text: &str,
) -> Verdict {
    let lines: Vec<&str> = text.lines().collect();
    let Some(start) = lines.iter().position(|l| *l == HEADER) else {
        return Verdict::Differs(format!("no table headed `{HEADER}`"));
    };
    let rows: Vec<(usize, &str)> = lines
        .iter()
        .enumerate()
        .skip(start + 2)
        .take_while(|(_, l)| l.starts_with('|'))
        .map(|(i, l)| (i, *l))
        .collect();
    let Some(noise) = plan
        .iter()
        .find(|f| matches!(f.sweep, Some(Sweep::Noise(_))))
    else {
        return Verdict::Differs("the plan has no figure against noise".to_owned());
    };
    let Some(Sweep::Noise(levels)) = &noise.sweep else {
        unreachable!("found as a noise sweep")
    };
    let summary = |spec: &super::CurveSpec, level: u8| {
        done.get(&context.normalised(&spec.at_noise(level)).key())
            .map(|run| run.summary)
    };
    // The best mean of each column, as printed, among the learning approaches' curves.
    let best: Vec<Option<String>> = levels
        .iter()
        .map(|level| {
            noise
                .curves
                .iter()
                .filter_map(|spec| summary(spec, *level))
                .map(|s| s.mean)
                .min_by(f64::total_cmp)
                .map(|m| format!("{m:.3}"))
        })
        .collect();
    let bold = |mean: f64, column: usize| {
        let printed = format!("{mean:.3}");
        if best[column].as_deref() == Some(printed.as_str()) {
            format!("**{printed}**")
        } else {
            printed
        }
    };
    for (index, row) in rows {
        let label = row
            .trim_start_matches('|')
            .split('|')
            .next()
            .unwrap_or("")
            .trim();
        let first = label.split(' ').next().unwrap_or("");
        let expected = if first == Approach::Oracle.name() {
            let oracle = plan
                .iter()
                .flat_map(|f| &f.curves)
                .find(|spec| spec.approach == Approach::Oracle)
                .and_then(|spec| done.get(&context.normalised(spec).key()));
            match oracle {
                Some(run) => format!("| {label} | {:.3} | | | |", run.summary.mean),
                None => return Verdict::Differs(format!("line {}: no oracle curve", index + 1)),
            }
        } else {
            let Some(spec) = noise
                .curves
                .iter()
                .find(|spec| spec.label.split(' ').next() == Some(first))
            else {
                return Verdict::Differs(format!(
                    "line {}: no curve of the noise figure for `{label}`",
                    index + 1
                ));
            };
            let mut cells = vec![label.to_owned()];
            for (column, level) in levels.iter().enumerate() {
                let Some(s) = summary(spec, *level) else {
                    return Verdict::Differs(format!(
                        "line {}: no curve at noise {level}",
                        index + 1
                    ));
                };
                cells.push(if *level == 0 {
                    format!("{} [{:.3}, {:.3}]", bold(s.mean, column), s.low, s.high)
                } else {
                    bold(s.mean, column)
                });
            }
            format!("| {} |", cells.join(" | "))
        };
        if row != expected {
            return Verdict::Differs(format!(
                "line {}: `{row}`, the trials give `{expected}`",
                index + 1
            ));
        }
    }
    Verdict::Same {
        trials: 0,
        rerun: 0,
    }
}
