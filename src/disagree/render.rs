//! A disagreement report as a reader sees it (a block per disagreement), as TSV (a row each) and
//! as JSON.

use super::{Axiom, Disagreement, Report, Source};
use crate::ontology::vocab::local_name;

impl Report {
    /// A block per disagreement, worst first, with an empty line between: the claim, the
    /// evidence, the axioms and their files. Nothing for an empty report.
    pub fn to_table(&self) -> String {
        let mut out = String::new();
        for (index, d) in self.disagreements.iter().enumerate() {
            let (low, high) = d.interval();
            if index > 0 {
                out.push('\n');
            }
            out += &format!(
                "{} {} {} ({})\n",
                d.level().name(),
                d.kind.name(),
                d.claim(),
                d.kind.description()
            );
            out += &format!(
                "  evidence: {} of {} attempts succeeded, 95 % Wilson interval [{low:.3}, {high:.3}]\n",
                d.counts.successes, d.counts.attempts
            );
            if !d.sources.is_empty() {
                out += &format!("  generalised from: {}\n", sources_text(&d.sources));
            }
            for (index, axiom) in d.axioms.iter().enumerate() {
                let label = if index == 0 { "  axiom:" } else { "  and:  " };
                out += &format!("{label}    {}    in {}\n", axiom.text, axiom.location);
            }
        }
        out
    }

    /// The report as TSV: a header and a row per disagreement, worst first; the first axiom in
    /// its own columns, the others in `also` (`axiom [file]`, joined by "; ").
    pub fn to_tsv(&self) -> String {
        let mut out = String::from(
            "level\tkind\tclaim\tobject_type\tgrasp\tattempts\tsuccesses\tinterval_low\tinterval_high\tgeneralised_from\taxiom\taxiom_in\talso\n",
        );
        for d in &self.disagreements {
            let (low, high) = d.interval();
            let (first, rest) = split(d);
            out += &format!(
                "{}\t{}\t{}\t{}\t{}\t{}\t{}\t{low:.3}\t{high:.3}\t{}\t{}\t{}\t{}\n",
                d.level().name(),
                d.kind.name(),
                d.claim(),
                d.object_type.as_str(),
                d.grasp,
                d.counts.attempts,
                d.counts.successes,
                sources_text(&d.sources),
                first.map_or("", |a| a.text.as_str()),
                first.map_or("", |a| a.location.as_str()),
                rest.iter()
                    .map(|a| format!("{} [{}]", a.text, a.location))
                    .collect::<Vec<_>>()
                    .join("; ")
            );
        }
        out
    }

    /// The report as JSON: the counts per level and the rows, worst first.
    pub fn to_json(&self) -> String {
        let (errors, warnings, infos) = self.counts();
        let rows: Vec<serde_json::Value> = self
            .disagreements
            .iter()
            .map(|d| {
                let (low, high) = d.interval();
                serde_json::json!({
                    "level": d.level().name(),
                    "kind": d.kind.name(),
                    "claim": d.claim(),
                    "object_type": d.object_type.as_str(),
                    "region": d.grasp.region.name(),
                    "force": d.grasp.force.name(),
                    "attempts": d.counts.attempts,
                    "successes": d.counts.successes,
                    "interval": [round3(low), round3(high)],
                    "generalised_from": d.sources.iter().map(|s| serde_json::json!({
                        "object_type": s.object_type.as_str(),
                        "attempts": s.counts.attempts,
                        "successes": s.counts.successes,
                    })).collect::<Vec<_>>(),
                    "axioms": d.axioms.iter().map(|a| serde_json::json!({
                        "axiom": a.text,
                        "subject": a.subject.as_str(),
                        "in": a.location,
                    })).collect::<Vec<_>>(),
                })
            })
            .collect();
        let value = serde_json::json!({
            "disagreements": self.disagreements.len(),
            "counts": { "ERROR": errors, "WARN": warnings, "INFO": infos },
            "rows": rows,
        });
        let mut text = serde_json::to_string_pretty(&value).unwrap_or_default();
        text.push('\n');
        text
    }
}

fn split(d: &Disagreement) -> (Option<&Axiom>, &[Axiom]) {
    match d.axioms.split_first() {
        Some((first, rest)) => (Some(first), rest),
        None => (None, &[]),
    }
}

/// "BoxLarge 1/1, BoxMedium 1/1": each type generalised from, successes of attempts.
fn sources_text(sources: &[Source]) -> String {
    sources
        .iter()
        .map(|s| {
            format!(
                "{} {}/{}",
                local_name(s.object_type.as_str()),
                s.counts.successes,
                s.counts.attempts
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}
