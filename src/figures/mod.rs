//! `afford figures`: the paper's Fig. 4 (a-c) and Fig. 7 regenerated from the protocol, with the
//! variants the paper leaves open (tie rule, repeats), and beyond the paper every approach in the
//! nominal world, the hybrid's switch, and every approach against noise; each as SVG, PNG and CSV,
//! and report.md setting our figures beside the paper's statements.

use crate::approach::Approach;
use crate::error::Error;
use crate::experiment::curve::Curve;
use crate::experiment::runner::RunnerFactory;
use crate::experiment::{self, ExperimentConfig, TrialRecord, Visits};
use crate::failure::EngineError;
use crate::hands::Hand;
use crate::output::write_atomically;
use crate::report::{self, Series, XAxis};
use crate::session::Session;
use crate::simulation::EpisodeConfig;
use std::collections::HashMap;
use std::path::Path;

mod check;
mod plan;

pub use check::{CurveCheck, Rerun, Verdict, check};

pub use plan::{CurveSpec, Figure, Sweep, WorldKey, plan, total_trials};

/// The mean attempts over positions 2 to the last of a set of trials (each trial's mean over
/// those positions, averaged; positions 2-9 in the lab), with its 95% bootstrap interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// Mean.
    pub mean: f64,
    /// Lower end of the interval.
    pub low: f64,
    /// Upper end.
    pub high: f64,
}

impl Summary {
    /// Over positions 2 to the last; for several blocks (a transfer), over the last block.
    pub fn of_visits(trials: &[TrialRecord], protocol: &experiment::protocol::Protocol) -> Summary {
        if protocol.blocks.len() < 2 {
            return Summary::of(trials);
        }
        let last = protocol.block_positions(protocol.blocks.len() - 1);
        let block = experiment::protocol::block_summary(trials, last);
        Summary {
            mean: block.mean,
            low: block.ci95_low,
            high: block.ci95_high,
        }
    }

    /// Over positions 2 to the last (2-9 in the lab's nine-object world).
    pub fn of(trials: &[TrialRecord]) -> Summary {
        let per_trial: Vec<f64> = trials
            .iter()
            .filter(|t| t.attempts.len() >= 2)
            .map(|t| {
                let window = &t.attempts[1..];
                window.iter().sum::<usize>() as f64 / window.len() as f64
            })
            .collect();
        if per_trial.is_empty() {
            return Summary {
                mean: f64::NAN,
                low: f64::NAN,
                high: f64::NAN,
            };
        }
        let (mean, low, high) = crate::experiment::curve::mean_and_ci95(&per_trial);
        Summary { mean, low, high }
    }

    /// Whether the two intervals overlap.
    pub fn overlaps(&self, other: &Summary) -> bool {
        self.low <= other.high && other.low <= self.high
    }
}

/// How every curve of a run is made.
#[derive(Debug, Clone)]
pub struct Settings {
    /// Master seed (also the episode banks').
    pub seed: u64,
    /// Attempt cap.
    pub cap: usize,
    /// Noisy episodes per object and grasp in a noisy world.
    pub episodes: usize,
    /// The hand every world is simulated with (the nominal world given to [`run`] too).
    pub hand: Hand,
}

/// What one curve's run gave.
struct Run {
    curve: Curve,
    summary: Summary,
    seconds: f64,
}

/// What every curve's run shares.
struct Context<'a> {
    session: &'a Session,
    seed: u64,
    cap: usize,
    episodes: usize,
    hand: &'a Hand,
    out_dir: &'a Path,
    progress: &'a (dyn Fn(usize) + Sync),
}

impl Context<'_> {
    /// Simulate a world a curve needs: the visited catalogue with a hand at a noise level, or
    /// named catalogues in turn.
    fn world(&self, key: &WorldKey, label: &str) -> Result<Visits, Error> {
        let config = |hand: &Hand| EpisodeConfig {
            gripper: hand.gripper.clone(),
            ..EpisodeConfig::default()
        };
        match key {
            WorldKey::Simulated { noise, hand } => {
                let hand = match hand {
                    Some(id) => self.session.hands.select(Some(id))?,
                    None => self.hand.clone(),
                };
                Visits::simulated(
                    &self.session.catalogue,
                    &config(&hand),
                    *noise,
                    self.episodes,
                    self.seed,
                )
            }
            WorldKey::Catalogues(names) => {
                let chosen = names
                    .iter()
                    .map(|n| self.session.memberships.select(&self.session.objects, n))
                    .collect::<Result<Vec<_>, _>>()?;
                let sizes: Vec<usize> = chosen.iter().map(|c| c.objects.len()).collect();
                let all = crate::catalogues::concatenate(&chosen);
                Ok(
                    Visits::simulated(&all, &config(self.hand), 0, self.episodes, self.seed)?
                        .in_blocks(&sizes),
                )
            }
            WorldKey::Table => Err(EngineError::NoTable {
                curve: label.to_owned(),
            }
            .into()),
        }
    }

    /// The hand figures was given, named, is the same world as no hand named: one key for both.
    fn normalised(&self, spec: &CurveSpec) -> CurveSpec {
        match &spec.world {
            WorldKey::Simulated {
                noise,
                hand: Some(h),
            } if *h == self.hand.id => spec.clone().in_world(WorldKey::Simulated {
                noise: *noise,
                hand: None,
            }),
            _ => spec.clone(),
        }
    }

    /// Run the first `trials` trials of a curve (building its world the first time it is met).
    fn experiment(
        &self,
        spec: &CurveSpec,
        trials: usize,
        worlds: &mut HashMap<WorldKey, Visits>,
    ) -> Result<experiment::ExperimentResult, Error> {
        if !worlds.contains_key(&spec.world) {
            let visits = self.world(&spec.world, &spec.label)?;
            worlds.insert(spec.world.clone(), visits);
        }
        let visits = &worlds[&spec.world];
        let factory = RunnerFactory {
            documents: &self.session.documents,
            queries: &self.session.queries,
            oracle: &visits.oracle,
            approach: spec.approach,
            options: spec.options.clone(),
        };
        let config = ExperimentConfig {
            keep_first_trial: false,
            trials,
            seed: self.seed,
            cap: self.cap,
        };
        experiment::run_protocol(
            &config,
            &visits.protocol,
            &visits.perceived,
            visits.world(),
            || factory.runner(),
            &|| (self.progress)(1),
        )
    }

    /// Run a curve unless it ran already, and write its CSV and trials; its key in `done`.
    fn run(
        &self,
        spec: &CurveSpec,
        done: &mut HashMap<String, Run>,
        worlds: &mut HashMap<WorldKey, Visits>,
    ) -> Result<String, Error> {
        let spec = &self.normalised(spec);
        let key = spec.key();
        if done.contains_key(&key) {
            return Ok(key);
        }
        let started = std::time::Instant::now();
        let result = self.experiment(spec, spec.trials, worlds)?;
        let seconds = started.elapsed().as_secs_f64();
        write_atomically(
            &self.out_dir.join(format!("{}.csv", spec.file_stem())),
            result.curve.to_csv().as_bytes(),
        )?;
        // Each trial's attempts beside the curve: `figures --check` re-derives the curve from
        // them and re-runs the first trials.
        write_atomically(
            &trials_path(self.out_dir, spec),
            experiment::trials::to_text(&result.trials).as_bytes(),
        )?;
        done.insert(
            key.clone(),
            Run {
                summary: Summary::of_visits(&result.trials, &visits_protocol(worlds, spec)),
                curve: result.curve,
                seconds,
            },
        );
        Ok(key)
    }
}

/// The protocol of the world a curve ran in.
fn visits_protocol(
    worlds: &HashMap<WorldKey, Visits>,
    spec: &CurveSpec,
) -> experiment::protocol::Protocol {
    worlds[&spec.world].protocol.clone()
}

/// Where a curve's trials are kept: `trials/<curve>.txt` in the figures' folder.
pub fn trials_path(out_dir: &Path, spec: &CurveSpec) -> std::path::PathBuf {
    out_dir
        .join("trials")
        .join(format!("{}.txt", spec.file_stem()))
}

/// Run every figure's curves (each distinct curve once), write the files, return report.md.
/// `worlds` holds the worlds given (the nominal one, an outcome table); noisy ones are simulated
/// when a curve first needs them.
pub fn run(
    session: &Session,
    mut worlds: HashMap<WorldKey, Visits>,
    plan: &[Figure],
    settings: &Settings,
    out_dir: &Path,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<String, Error> {
    let Settings {
        seed,
        cap,
        episodes,
        ref hand,
    } = *settings;
    let mut done: HashMap<String, Run> = HashMap::new();
    let mut report = String::from("# afford: the paper's figures regenerated\n\n");
    report += &format!(
        "Each curve: the mean attempts until success at each object position, with its 95% \
         confidence interval, seed {seed}, attempt cap {cap} (a capped visit counts as the cap), \
         on the simulated world of the shipped catalogue with the hand {hand_id}: nominal unless a \
         noise level is named \
         (level L: object position off by L × 5 mm, yaw by L × 5°, friction by L × 10 %, as \
         standard deviations; {episodes} noisy episodes per object and grasp, one drawn \
         per attempt). \"Mean 2-9\" averages each trial's attempts over positions 2-9, with the \
         95% interval over trials. Regenerate with `afford figures --trials N --seed {seed} --hand {hand_id}`.\n\n",
        hand_id = hand.id
    );
    if let Some(table) = worlds.get(&WorldKey::Table) {
        report += &format!(
            "The figure \"table\" runs in another world: {}.\n\n",
            table.describe()
        );
    }
    let context = Context {
        session,
        seed,
        cap,
        episodes,
        hand,
        out_dir,
        progress,
    };
    for figure in plan {
        let mut series = Vec::new();
        let mut rows = Vec::new();
        match &figure.sweep {
            None => {
                for spec in &figure.curves {
                    let key = context.run(spec, &mut done, &mut worlds)?;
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
                        let key = context.run(&at, &mut done, &mut worlds)?;
                        let run = &done[&key];
                        rows.push((format!("{}, {value}", spec.label), key.clone()));
                        points.push(crate::experiment::curve::Point {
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
        write_atomically(
            &out_dir.join(format!("{}.svg", figure.name)),
            report::plot_svg_with(&figure.title, &axis, &series).as_bytes(),
        )?;
        let png = report::plot_png_with(&figure.title, &axis, &series, 1200, 750).map_err(|e| {
            EngineError::Chart {
                figure: figure.name.to_string(),
                message: e.to_string(),
            }
        })?;
        write_atomically(&out_dir.join(format!("{}.png", figure.name)), &png)?;
        report += &format!(
            "## {}\n\n![{}]({}.png)\n\n",
            figure.title, figure.name, figure.name
        );
        report += &format!("The paper: {}\n\n", figure.paper);
        if figure.sweep.is_none() {
            report += &report::markdown_table(&series);
            report += "\n";
        }
        report += "| curve | mean from position 2 [95% CI] | capped visits | seconds |\n\
                   | --- | --- | --- | --- |\n";
        for (label, key) in &rows {
            let run = &done[key];
            report += &format!(
                "| {} | {:.3} [{:.3}, {:.3}] | {} | {:.1} |\n",
                label,
                run.summary.mean,
                run.summary.low,
                run.summary.high,
                run.curve.cap_hits(),
                run.seconds
            );
        }
        report += "\n";
    }
    report += &comparisons(plan, &done);
    write_atomically(&out_dir.join("report.md"), report.as_bytes())?;
    Ok(report)
}

/// The beyond-the-paper targets, computed from the runs: the hybrid against the ontology in the
/// nominal world, and against the best other approach at each noise level.
fn comparisons(plan: &[Figure], done: &HashMap<String, Run>) -> String {
    let Some((noise, levels)) = plan.iter().find_map(|f| match &f.sweep {
        Some(Sweep::Noise(levels)) => Some((f, levels.clone())),
        _ => None,
    }) else {
        return String::new();
    };
    let find = |approach: Approach, level: u8| {
        noise
            .curves
            .iter()
            .find(|c| c.approach == approach)
            .and_then(|c| done.get(&c.at_noise(level).key()))
            .map(|run| run.summary)
    };
    let mut out = String::from("## The hybrid against the others\n\n");
    if let (Some(hybrid), Some(ontology)) = (find(Approach::Hybrid, 0), find(Approach::Ontology, 0))
    {
        let gain = 100.0 * (ontology.mean - hybrid.mean) / ontology.mean;
        let room = 100.0 * (ontology.mean - 1.0) / ontology.mean;
        let extra = 100.0 * (ontology.mean - hybrid.mean) / (ontology.mean - 1.0);
        out += &format!(
            "- Nominal world: hybrid {:.3} against ontology {:.3} mean attempts over positions \
             2-9: {gain:.1} % lower (a policy can be at most {room:.1} % lower, since every visit \
             takes at least one attempt); {extra:.0} % fewer failed attempts.\n",
            hybrid.mean, ontology.mean
        );
    }
    for level in levels.iter().filter(|l| **l > 0) {
        let Some(hybrid) = find(Approach::Hybrid, *level) else {
            continue;
        };
        let best = noise
            .curves
            .iter()
            .filter(|c| c.approach != Approach::Hybrid)
            .filter_map(|c| find(c.approach, *level).map(|s| (c.label.clone(), s)))
            .min_by(|a, b| a.1.mean.total_cmp(&b.1.mean));
        if let Some((label, other)) = best {
            let verdict = if hybrid.mean <= other.mean {
                "no worse than"
            } else if hybrid.overlaps(&other) {
                "within the confidence interval of"
            } else {
                "worse than"
            };
            out += &format!(
                "- Noise level {level}: hybrid {:.3} [{:.3}, {:.3}], {verdict} the best other \
                 approach, {label} {:.3} [{:.3}, {:.3}].\n",
                hybrid.mean, hybrid.low, hybrid.high, other.mean, other.low, other.high
            );
        }
    }
    out + "\n"
}
