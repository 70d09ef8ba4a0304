//! The figures' charts and report.md from their curves' runs: a pure function of the curves, so
//! that `figures --check` can draw them again from the committed trials and compare.

use super::{Context, Figure, Run, comparisons};
use crate::error::Error;
use crate::experiment::curve::{Curve, Point};
use crate::failure::EngineError;
use crate::report::{self, Series, XAxis};
use std::collections::HashMap;

/// One figure's chart, as SVG and PNG.
pub(super) struct Chart {
    /// The figure's name, the files' stem.
    pub name: String,
    pub svg: String,
    pub png: Vec<u8>,
}

/// Every chart and the report.
pub(super) struct Rendered {
    pub charts: Vec<Chart>,
    pub report: String,
}

/// The header of report.md's tables of curves, whose last column (wall time) no trial records.
pub(super) const CURVES_HEADER: &str =
    "| curve | mean from position 2 [95% CI] | capped visits | seconds |";

impl Context<'_> {
    /// The charts and report.md of `plan` from the runs in `done` (every curve of the plan run);
    /// `table` describes the outcome table's world when one was given.
    pub(super) fn render(
        &self,
        plan: &[Figure],
        done: &HashMap<String, Run>,
        table: Option<&str>,
    ) -> Result<Rendered, Error> {
        let key = |spec: &super::CurveSpec| self.normalised(spec).key();
        let (seed, cap, episodes, hand_id) = (self.seed, self.cap, self.episodes, &self.hand.id);
        let mut report = String::from("# afford: the paper's figures regenerated\n\n");
        report += &format!(
            "Each curve: the mean attempts until success at each object position, with its 95% \
             confidence interval, seed {seed}, attempt cap {cap} (a capped visit counts as the cap), \
             on the simulated world of the shipped catalogue with the hand {hand_id}: nominal unless a \
             noise level is named \
             (level L: object position off by L × 5 mm, yaw by L × 5°, friction by L × 10 %, as \
             standard deviations; {episodes} noisy episodes per object and grasp, one drawn \
             per attempt). \"Mean 2-9\" averages each trial's attempts over positions 2-9, with the \
             95% interval over trials. Regenerate with `afford figures --trials N --seed {seed} --hand {hand_id}`.\n\n"
        );
        if let Some(table) = table {
            report += &format!("The figure \"table\" runs in another world: {table}.\n\n");
        }
        let mut charts = Vec::new();
        for figure in plan {
            let mut series = Vec::new();
            let mut rows = Vec::new();
            match &figure.sweep {
                None => {
                    for spec in &figure.curves {
                        let key = key(spec);
                        rows.push((spec.label.clone(), key.clone()));
                        series.push(Series {
                            label: spec.label.clone(),
                            curve: done[&key].curve.clone(),
                        });
                    }
                }
                Some(sweep) => {
                    for spec in &figure.curves {
                        let mut points = Vec::new();
                        for index in 0..sweep.len() {
                            let (at, value) = sweep.at(spec, index);
                            let key = key(&at);
                            let run = &done[&key];
                            rows.push((format!("{}, {value}", spec.label), key.clone()));
                            points.push(Point {
                                position: index + 1,
                                mean: run.summary.mean,
                                ci95_low: run.summary.low,
                                ci95_high: run.summary.high,
                                trials: spec.trials,
                                cap_hits: run.curve.cap_hits(),
                            });
                        }
                        series.push(Series {
                            label: spec.label.clone(),
                            curve: Curve { points, cap },
                        });
                    }
                }
            }
            if figure.align_ends {
                let longest = series
                    .iter()
                    .map(|s| s.curve.points.len())
                    .max()
                    .unwrap_or(0);
                for s in &mut series {
                    let shift = longest - s.curve.points.len();
                    for p in &mut s.curve.points {
                        p.position += shift;
                    }
                }
            }
            let axis = match &figure.sweep {
                None => XAxis::positions(),
                Some(sweep) => {
                    let (label, first) = sweep.axis_label();
                    XAxis {
                        label,
                        first,
                        step: 1,
                    }
                }
            };
            let png =
                report::plot_png_with(&figure.title, &axis, &series, 1200, 750).map_err(|e| {
                    EngineError::Chart {
                        figure: figure.name.to_string(),
                        message: e.to_string(),
                    }
                })?;
            charts.push(Chart {
                name: figure.name.to_string(),
                svg: report::plot_svg_with(&figure.title, &axis, &series),
                png,
            });
            report += &format!(
                "## {}\n\n![{}]({}.png)\n\n",
                figure.title, figure.name, figure.name
            );
            report += &format!("The paper: {}\n\n", figure.paper);
            if figure.sweep.is_none() {
                report += &report::markdown_table(&series);
                report += "\n";
            }
            report += CURVES_HEADER;
            report += "\n| --- | --- | --- | --- |\n";
            for (label, key) in &rows {
                let run = &done[key];
                let seconds = run
                    .seconds
                    .map_or_else(|| "–".to_owned(), |s| format!("{s:.1}"));
                report += &format!(
                    "| {} | {:.3} [{:.3}, {:.3}] | {} | {seconds} |\n",
                    label,
                    run.summary.mean,
                    run.summary.low,
                    run.summary.high,
                    run.curve.cap_hits(),
                );
            }
            report += "\n";
        }
        report += &comparisons(plan, done);
        Ok(Rendered { charts, report })
    }
}
