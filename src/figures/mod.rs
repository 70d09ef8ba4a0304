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
use crate::session::Session;
use crate::simulation::EpisodeConfig;
use std::collections::HashMap;
use std::path::Path;

mod check;
mod plan;
mod readme;
mod render;

pub use check::{Checked, CurveCheck, Rerun, Verdict, check};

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

/// What one curve's run gave: its curve, summary and wall time (`None` when re-derived from its
/// trials, which do not record it).
struct Run {
    curve: Curve,
    summary: Summary,
    seconds: Option<f64>,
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
                seconds: Some(seconds),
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
    let table = worlds.get(&WorldKey::Table).map(Visits::describe);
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
        for spec in figure_curves(figure) {
            context.run(&spec, &mut done, &mut worlds)?;
        }
    }
    let rendered = context.render(plan, &done, table.as_deref())?;
    for chart in &rendered.charts {
        write_atomically(
            &out_dir.join(format!("{}.svg", chart.name)),
            chart.svg.as_bytes(),
        )?;
        write_atomically(&out_dir.join(format!("{}.png", chart.name)), &chart.png)?;
    }
    write_atomically(&out_dir.join("report.md"), rendered.report.as_bytes())?;
    Ok(rendered.report)
}

/// A figure's curves in the order they are drawn: each sweep point of each curve in turn.
fn figure_curves(figure: &Figure) -> Vec<CurveSpec> {
    match &figure.sweep {
        None => figure.curves.clone(),
        Some(sweep) => figure
            .curves
            .iter()
            .flat_map(|spec| (0..sweep.len()).map(move |i| sweep.at(spec, i).0))
            .collect(),
    }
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
