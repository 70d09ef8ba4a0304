//! What an experiment concludes, per approach: the mean over positions 2 to the last, the capped
//! visits, and for a transfer the test block's mean beside the same objects' alone, with the
//! difference said as better or worse. One record, printed as text, in `--format json` and a
//! JSON `--out`, and written alone by `--summary`.

use afford::experiment::curve::Curve;
use afford::experiment::protocol::{BlockSummary, TransferResult};
use serde_json::{Value, json};
use std::path::Path;

/// A transfer's comparison: the test block after the training block, and alone.
#[derive(Debug, Clone)]
pub struct Transfer {
    /// The training catalogue.
    pub train: String,
    /// The test catalogue.
    pub test: String,
    /// The test block's positions in a transfer trial, 1-based, inclusive.
    pub positions: (usize, usize),
    /// The test block's mean attempts per visit after the training block.
    pub after: BlockSummary,
    /// The same objects' mean attempts per visit from an empty knowledge base.
    pub alone: BlockSummary,
}

impl Transfer {
    /// The comparison of a transfer run whose catalogues were visited in `visits`' order.
    pub fn of(visits: &[(String, std::ops::Range<usize>)], result: &TransferResult) -> Self {
        Transfer {
            train: visits[0].0.clone(),
            test: visits[visits.len() - 1].0.clone(),
            positions: (result.test_positions.start + 1, result.test_positions.end),
            after: result.test_block,
            alone: result.test_alone,
        }
    }

    /// Attempts per visit after transfer less alone: positive is worse (more attempts).
    pub fn difference(&self) -> f64 {
        self.after.mean - self.alone.mean
    }

    /// Which way the difference goes, for a reader: fewer attempts is better.
    pub fn verdict(&self) -> &'static str {
        let d = self.difference();
        if d > 0.0 {
            "worse"
        } else if d < 0.0 {
            "better"
        } else {
            "the same"
        }
    }

    /// The comparison's lines.
    pub fn text(&self) -> String {
        let interval =
            |s: &BlockSummary| format!("{:.3} [{:.3}, {:.3}]", s.mean, s.ci95_low, s.ci95_high);
        let d = self.difference();
        let change = if d == 0.0 {
            "as many attempts per visit as alone".to_owned()
        } else {
            let more = if d > 0.0 { "more" } else { "fewer" };
            format!("{:.3} {more} attempts per visit than alone", d.abs())
        };
        format!(
            "test block {} (positions {}-{}): mean attempts {} over {} trials\n\
             {} alone from an empty knowledge base: mean attempts {}\n\
             transfer from {}: {change} ({})\n\n",
            self.test,
            self.positions.0,
            self.positions.1,
            interval(&self.after),
            self.after.trials,
            self.test,
            interval(&self.alone),
            self.train,
            self.verdict(),
        )
    }

    fn json(&self) -> Value {
        let block = |s: &BlockSummary| {
            json!({
                "mean_attempts": s.mean,
                "ci95_low": s.ci95_low,
                "ci95_high": s.ci95_high,
                "trials": s.trials,
            })
        };
        json!({
            "train": self.train,
            "test": self.test,
            "test_positions": [self.positions.0, self.positions.1],
            "test_block_after_transfer": block(&self.after),
            "test_block_alone": block(&self.alone),
            "difference_after_less_alone": self.difference(),
            "transfer_is": self.verdict(),
        })
    }
}

/// One approach's results.
#[derive(Debug, Clone)]
pub struct Summary {
    /// The approach (or curve) name.
    pub approach: String,
    /// Trials run.
    pub trials: usize,
    /// The run's seed.
    pub seed: u64,
    /// Attempts per visit at most.
    pub cap: usize,
    /// Wall time of the approach's run, in seconds.
    pub seconds: f64,
    /// A transfer's comparison, if the run was one.
    pub transfer: Option<Transfer>,
}

impl Summary {
    /// The summary's fields of a curve, as JSON (the mean over positions 2 to the last, its
    /// range, the capped visits, the transfer).
    fn fields(&self, curve: &Curve) -> serde_json::Map<String, Value> {
        let last = curve.points.len();
        let mut fields = serde_json::Map::new();
        fields.insert("approach".into(), json!(self.approach));
        fields.insert("trials".into(), json!(self.trials));
        fields.insert("seed".into(), json!(self.seed));
        fields.insert("cap".into(), json!(self.cap));
        fields.insert(
            "mean_over_positions_2_to_last".into(),
            json!(curve.mean_over(2, last)),
        );
        fields.insert("positions".into(), json!([2, last]));
        fields.insert("cap_hits".into(), json!(curve.cap_hits()));
        fields.insert("seconds".into(), json!(self.seconds));
        if let Some(transfer) = &self.transfer {
            fields.insert("transfer".into(), transfer.json());
        }
        fields
    }
}

/// The summaries alone (`--summary`): one object per approach.
pub fn summaries_json(results: &[(Summary, &Curve)]) -> String {
    let all: Vec<Value> = results
        .iter()
        .map(|(s, curve)| Value::Object(s.fields(curve)))
        .collect();
    super::records::json_text(&Value::Array(all))
}

/// The curves with their summaries (`--format json`, a JSON `--out`): each approach's summary
/// and its points.
pub fn curves_json(results: &[(Summary, &Curve)]) -> String {
    let all: Vec<Value> = results
        .iter()
        .map(|(s, curve)| {
            let mut fields = s.fields(curve);
            let points: Vec<Value> = curve
                .points
                .iter()
                .map(|p| {
                    json!({
                        "position": p.position,
                        "mean_attempts": p.mean,
                        "ci95_low": p.ci95_low,
                        "ci95_high": p.ci95_high,
                        "trials": p.trials,
                        "cap_hits": p.cap_hits,
                    })
                })
                .collect();
            fields.insert("points".into(), Value::Array(points));
            Value::Object(fields)
        })
        .collect();
    super::records::json_text(&Value::Array(all))
}

/// One approach's curve as text: the header, a line per position, the timings and the summary.
pub fn curve_text(
    args: &super::args::ExperimentArgs,
    result: &afford::experiment::ExperimentResult,
    world: &str,
    elapsed: std::time::Duration,
) -> String {
    let mut out = format!(
        "approach {} · {} trials · seed {} · cap {} · world: {world}\n",
        result.policy, args.protocol.trials, args.protocol.seed, args.protocol.cap,
    );
    out += "position  mean_attempts  ci95_low  ci95_high  cap_hits\n";
    for p in &result.curve.points {
        out += &format!(
            "{:>8}  {:>13.3}  {:>8.3}  {:>9.3}  {:>8}\n",
            p.position, p.mean, p.ci95_low, p.ci95_high, p.cap_hits
        );
    }
    let [choose, write, rules, outcome] = result.timings.micros_per_attempt();
    let last = result.curve.points.len();
    if args.verbose {
        out += &format!(
            "µs per attempt (thread time): choose {choose:.1} / write {write:.1} / rules {rules:.1} / outcome {outcome:.2}\n"
        );
    }
    out += &format!(
        "mean over positions 2-{last}: {:.3} · cap_hits {} · {:.2} s\n\n",
        result.curve.mean_over(2, last),
        result.curve.cap_hits(),
        elapsed.as_secs_f64()
    );
    out
}

/// Which objects' visits ended at the cap without a success, so a user sees an unliftable object.
pub fn capped_visits_line(trials: &[afford::experiment::TrialRecord], ids: &[String]) -> String {
    let mut counts = vec![0usize; ids.len()];
    for trial in trials {
        for (&object, &capped) in trial.order.iter().zip(&trial.capped) {
            counts[object] += usize::from(capped);
        }
    }
    let named: Vec<String> = counts
        .iter()
        .enumerate()
        .filter(|(_, n)| **n > 0)
        .map(|(i, n)| format!("{} ({n})", ids[i]))
        .collect();
    if named.is_empty() {
        String::new()
    } else {
        format!(
            "visits ended at the cap without a success: {}\n\n",
            named.join(", ")
        )
    }
}

/// What `figures` prints: each figure's title and its files, and where the whole report is.
pub fn figures_summary(report: &str, out_dir: &Path) -> String {
    let mut out = String::new();
    let mut figures = 0;
    let mut title = None;
    for line in report.lines() {
        if let Some(heading) = line.strip_prefix("## ") {
            title = Some(heading);
        } else if let (Some(heading), Some(image)) = (title, line.strip_prefix("![")) {
            // A heading followed by its chart is a figure; the comparisons' heading is not.
            if let Some((_, file)) = image.split_once("](") {
                let stem = file.trim_end_matches(')').trim_end_matches(".png");
                figures += 1;
                out += &format!("{heading}\n  {}/{stem}.svg, .png\n", out_dir.display());
                title = None;
            }
        }
    }
    out += &format!(
        "{figures} figures; the report, with each curve's table and the comparisons: {}\n",
        out_dir.join("report.md").display()
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn block(mean: f64) -> BlockSummary {
        BlockSummary {
            mean,
            ci95_low: mean - 0.1,
            ci95_high: mean + 0.1,
            trials: 10,
        }
    }

    #[test]
    fn a_transfer_says_which_way_is_better() {
        let transfer = |after, alone| Transfer {
            train: "lab".into(),
            test: "ycb".into(),
            positions: (10, 18),
            after: block(after),
            alone: block(alone),
        };
        let worse = transfer(2.615, 2.0);
        assert!(
            worse
                .text()
                .contains("transfer from lab: 0.615 more attempts per visit than alone (worse)"),
            "{}",
            worse.text()
        );
        let better = transfer(1.5, 2.0);
        assert!(
            better
                .text()
                .contains("0.500 fewer attempts per visit than alone (better)")
        );
        assert_eq!(transfer(2.0, 2.0).verdict(), "the same");
    }
}
