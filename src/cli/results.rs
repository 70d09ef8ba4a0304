//! What an experiment concludes, per approach: the mean over positions 2 to the last, the capped
//! visits, and for a transfer the test block's mean beside the same objects' alone, with the
//! difference said as better or worse. One record, printed as text, in `--format json` and a
//! JSON `--out`, and written alone by `--summary`.

use afford::experiment::curve::Curve;
use afford::experiment::protocol::{BlockSummary, TransferResult};
use serde_json::{Value, json};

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
