//! The learning curve: mean attempts at each position with a 95% confidence interval.

use super::TrialRecord;

/// One position of the curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Position in the order, from 1.
    pub position: usize,
    /// Mean attempts.
    pub mean: f64,
    /// Lower end of the 95% confidence interval of the mean (normal approximation).
    pub ci95_low: f64,
    /// Upper end.
    pub ci95_high: f64,
    /// Trials.
    pub trials: usize,
    /// Visits at this position that hit the cap.
    pub cap_hits: usize,
}

/// A learning curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// One point per position.
    pub points: Vec<Point>,
    /// The attempt cap used.
    pub cap: usize,
}

impl Curve {
    /// The curve of a set of trials.
    pub fn from_trials(trials: &[TrialRecord], cap: usize) -> Self {
        let positions = trials.iter().map(|t| t.attempts.len()).max().unwrap_or(0);
        let points = (0..positions)
            .map(|position| {
                let values: Vec<f64> = trials
                    .iter()
                    .filter_map(|t| t.attempts.get(position).map(|&a| a as f64))
                    .collect();
                let (mean, half_width) = mean_and_ci95(&values);
                Point {
                    position: position + 1,
                    mean,
                    ci95_low: mean - half_width,
                    ci95_high: mean + half_width,
                    trials: values.len(),
                    cap_hits: trials
                        .iter()
                        .filter(|t| t.capped.get(position).copied().unwrap_or(false))
                        .count(),
                }
            })
            .collect();
        Curve { points, cap }
    }

    /// Total capped visits.
    pub fn cap_hits(&self) -> usize {
        self.points.iter().map(|p| p.cap_hits).sum()
    }

    /// The CSV of the design: `position,mean_attempts,ci95_low,ci95_high,trials,cap_hits`.
    pub fn to_csv(&self) -> String {
        let mut out = String::from("position,mean_attempts,ci95_low,ci95_high,trials,cap_hits\n");
        for p in &self.points {
            out += &format!(
                "{},{:.4},{:.4},{:.4},{},{}\n",
                p.position, p.mean, p.ci95_low, p.ci95_high, p.trials, p.cap_hits
            );
        }
        out
    }

    /// The mean of the means over positions `from..=to` (1-based).
    pub fn mean_over(&self, from: usize, to: usize) -> f64 {
        let selected: Vec<f64> = self
            .points
            .iter()
            .filter(|p| p.position >= from && p.position <= to)
            .map(|p| p.mean)
            .collect();
        selected.iter().sum::<f64>() / selected.len().max(1) as f64
    }
}

/// Several curves in one CSV: the design's columns, then `approach`.
pub fn curves_csv(curves: &[(String, Curve)]) -> String {
    let mut out =
        String::from("position,mean_attempts,ci95_low,ci95_high,trials,cap_hits,approach\n");
    for (label, curve) in curves {
        for p in &curve.points {
            out += &format!(
                "{},{:.4},{:.4},{:.4},{},{},{}\n",
                p.position, p.mean, p.ci95_low, p.ci95_high, p.trials, p.cap_hits, label
            );
        }
    }
    out
}

/// The mean of `values` and the half-width of its 95% confidence interval (normal approximation,
/// sample variance; 0 for a single value).
pub fn mean_and_ci95(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let variance = if values.len() > 1 {
        values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    (mean, 1.96 * (variance / n).sqrt())
}
