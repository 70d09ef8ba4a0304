//! A verification's report: its worst level, and its rows as TSV and JSON (ROBOT's report form).

use super::*;

impl Report {
    /// The worst level of any row (`None` for an empty report).
    pub fn worst(&self) -> Option<Level> {
        self.rows.iter().map(|r| r.verdict.level()).max()
    }

    /// Rows at each level: (ERROR, WARN, INFO).
    pub fn counts(&self) -> (usize, usize, usize) {
        let count = |level| {
            self.rows
                .iter()
                .filter(|r| r.verdict.level() == level)
                .count()
        };
        (count(Level::Error), count(Level::Warn), count(Level::Info))
    }

    /// The report as TSV, a header and a row per claim and object, worst first.
    pub fn to_tsv(&self) -> String {
        let mut out = String::from(
            "level\tclaim\tobject_type\tgrasp\tobject\tepisodes\tsuccesses\tinterval_low\tinterval_high\tverdict\tkb_attempts\tkb_successes\tp_value\tforce_share\n",
        );
        for row in self.sorted_rows() {
            let claim = &self.claims[row.claim];
            out += &format!(
                "{}\t{}\t{}\t{}\t{}\t{}\t{}\t{:.3}\t{:.3}\t{}\t{}\t{}\t{}\t{}\n",
                row.verdict.level().name(),
                claim.name(),
                claim.object_type.as_str(),
                claim.grasp,
                row.object.as_deref().unwrap_or(""),
                row.episodes,
                row.successes,
                row.interval.0,
                row.interval.1,
                row.verdict.name(),
                claim.attempts,
                claim.successes,
                row.p_value.map(|p| format!("{p:.3e}")).unwrap_or_default(),
                row.force_share
                    .map(|share| format!("{share:.3}"))
                    .unwrap_or_default()
            );
        }
        out
    }

    /// The report as JSON: the options, the counts per level and the rows, worst first.
    pub fn to_json(&self) -> String {
        let (errors, warnings, infos) = self.counts();
        let rows: Vec<serde_json::Value> = self
            .sorted_rows()
            .into_iter()
            .map(|row| {
                let claim = &self.claims[row.claim];
                serde_json::json!({
                    "level": row.verdict.level().name(),
                    "claim": claim.name(),
                    "object_type": claim.object_type.as_str(),
                    "region": claim.grasp.region.name(),
                    "force": claim.grasp.force.name(),
                    "object": row.object,
                    "episodes": row.episodes,
                    "successes": row.successes,
                    "interval": [round3(row.interval.0), round3(row.interval.1)],
                    "verdict": row.verdict.name(),
                    "kb_attempts": claim.attempts,
                    "kb_successes": claim.successes,
                    "p_value": row.p_value,
                    "force_share": row.force_share.map(round3),
                })
            })
            .collect();
        let value = serde_json::json!({
            "noise": self.options.noise,
            "episodes": if self.options.noise == 0 { 1 } else { self.options.episodes },
            "seed": self.options.seed,
            "provenance": match &self.provenance {
                Provenance::Unrecorded => serde_json::Value::Null,
                Provenance::Seeds(seeds) => serde_json::json!({ "seeds": seeds }),
            },
            "test": self.test_statement(),
            "claims": self.claims.len(),
            "counts": { "ERROR": errors, "WARN": warnings, "INFO": infos },
            "rows": rows,
        });
        let mut text = serde_json::to_string_pretty(&value).unwrap_or_default();
        text.push('\n');
        text
    }

    /// How the verdicts were decided, in a sentence the report states.
    pub fn test_statement(&self) -> String {
        if self.options.noise == 0 {
            format!(
                "nominal world: one deterministic episode per object decides; a force within \
                 {:.0} % of the lift bound m (g + a) / (2 µ) is marginal",
                MARGINAL_SHARE * 100.0
            )
        } else {
            format!(
                "exact one-sided binomial tests against a rate of 1/2, family-wise {FAMILY_ALPHA} \
                 with Bonferroni's correction over {} rows: each at {:.2e}; intervals \
                 Clopper-Pearson at that level",
                self.tests,
                self.threshold()
            )
        }
    }

    fn sorted_rows(&self) -> Vec<&Row> {
        let mut rows: Vec<&Row> = self.rows.iter().collect();
        // Stable: worst level first, then the query's order.
        rows.sort_by_key(|r| std::cmp::Reverse(r.verdict.level()));
        rows
    }
}

fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}
