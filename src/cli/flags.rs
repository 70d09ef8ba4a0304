//! The flags a user gave (not those left at their defaults), and the checks of the parsed command
//! that clap's `requires` cannot state: a flag that would change nothing is refused, and a flag
//! of one approach among several applies to that approach alone and says so.

use super::args::{Command, ExplainApproach};
use super::error::CliError;
use afford::approach::Approach;
use clap::ArgMatches;
use clap::parser::ValueSource;

/// The arguments of the subcommand given on the command line, by clap's id (the field's name).
#[derive(Debug, Default)]
pub struct Given {
    ids: Vec<String>,
}

impl Given {
    /// What the subcommand's matches hold from the command line itself.
    pub fn of(matches: &ArgMatches) -> Self {
        let Some((_, sub)) = matches.subcommand() else {
            return Given::default();
        };
        let ids = sub
            .ids()
            .map(|id| id.as_str().to_owned())
            .filter(|id| {
                // A flattened struct's group has no value source of its own.
                sub.try_get_raw(id).is_ok()
                    && sub.value_source(id) == Some(ValueSource::CommandLine)
            })
            .collect();
        Given { ids }
    }

    /// True when the argument `id` was given on the command line.
    pub fn has(&self, id: &str) -> bool {
        self.ids.iter().any(|given| given == id)
    }
}

/// The approaches an approach's own flag applies to: (clap id, flag, approaches using it).
const APPROACH_FLAGS: [(&str, &str, &[Approach]); 6] = [
    ("literal", "--literal", &[Approach::Ontology]),
    ("terms", "--terms", &[Approach::Voting]),
    ("ties", "--ties", &[Approach::Voting]),
    ("no_repeat", "--no-repeat", &[Approach::Voting]),
    ("switch", "--switch", &[Approach::Hybrid]),
    ("no_diagnosis", "--no-diagnosis", &[Approach::Hybrid]),
];

fn names(approaches: &[Approach]) -> String {
    approaches
        .iter()
        .map(|a| a.name())
        .collect::<Vec<_>>()
        .join(",")
}

/// Check the parsed command: a flag without effect is an error (exit 2); the notes say which
/// approach a flag applies to when several run.
pub fn check(command: &Command, given: &Given) -> Result<Vec<String>, CliError> {
    let mut notes = Vec::new();
    match command {
        Command::Experiment(args) => {
            let (approaches, noise) = (&args.approaches, &args.noise);
            for (id, flag, users) in APPROACH_FLAGS {
                if !given.has(id) {
                    continue;
                }
                let run: Vec<Approach> = approaches
                    .iter()
                    .copied()
                    .filter(|a| users.contains(a))
                    .collect();
                if run.is_empty() {
                    return Err(CliError::WithoutEffect {
                        flag: format!("{flag} with --approach {}", names(approaches)),
                        reason: format!(
                            "{flag} applies to {} alone, which is not run",
                            names(users)
                        ),
                    });
                }
                if run.len() < approaches.len() {
                    let others: Vec<Approach> = approaches
                        .iter()
                        .copied()
                        .filter(|a| !users.contains(a))
                        .collect();
                    notes.push(format!(
                        "{flag} applies to {} only (not {})",
                        names(&run),
                        names(&others)
                    ));
                }
            }
            let nominal = noise.noise.trim() == "0";
            if given.has("episodes") && nominal {
                return Err(CliError::WithoutEffect {
                    flag: "--episodes without --noise 1-3".to_owned(),
                    reason: "the nominal world simulates each object and grasp once; a bank of \
                             episodes is drawn from only in a noisy world"
                        .to_owned(),
                });
            }
        }
        Command::Explain { approach, .. } if *approach != ExplainApproach::Voting => {
            for (id, flag, _) in &APPROACH_FLAGS[1..4] {
                if given.has(id) {
                    let shown = match approach {
                        ExplainApproach::Hybrid => "hybrid",
                        _ => "ontology",
                    };
                    return Err(CliError::WithoutEffect {
                        flag: format!("{flag} with --approach {shown}"),
                        reason: format!("{flag} applies to the voting approach alone"),
                    });
                }
            }
        }
        _ => {}
    }
    Ok(notes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::args::Cli;
    use clap::{CommandFactory, FromArgMatches};

    fn checked(args: &[&str]) -> Result<Vec<String>, String> {
        let matches = Cli::command()
            .try_get_matches_from(args)
            .map_err(|e| e.to_string())?;
        let cli = Cli::from_arg_matches(&matches).map_err(|e| e.to_string())?;
        check(&cli.command, &Given::of(&matches)).map_err(|e| e.to_string())
    }

    #[test]
    fn a_default_is_not_a_given_flag() {
        assert_eq!(checked(&["afford", "experiment"]), Ok(vec![]));
        assert_eq!(
            checked(&[
                "afford",
                "experiment",
                "--approach",
                "voting",
                "--terms",
                "G"
            ]),
            Ok(vec![])
        );
    }

    #[test]
    fn a_flag_of_an_approach_not_run_is_refused() {
        let error = checked(&["afford", "experiment", "--terms", "G"]).unwrap_err();
        assert_eq!(
            error,
            "--terms with --approach ontology: --terms applies to voting alone, which is not run"
        );
        let error =
            checked(&["afford", "experiment", "--approach", "voting", "--literal"]).unwrap_err();
        assert!(
            error.starts_with("--literal with --approach voting"),
            "{error}"
        );
    }

    #[test]
    fn a_flag_of_one_approach_among_several_says_so() {
        let notes = checked(&[
            "afford",
            "experiment",
            "--approach",
            "ontology,voting",
            "--ties",
            "first",
        ])
        .unwrap();
        assert_eq!(notes, ["--ties applies to voting only (not ontology)"]);
    }

    #[test]
    fn episodes_in_the_nominal_world_are_refused() {
        let error = checked(&["afford", "experiment", "--episodes", "4"]).unwrap_err();
        assert!(
            error.starts_with("--episodes without --noise 1-3"),
            "{error}"
        );
        assert_eq!(
            checked(&["afford", "experiment", "--noise", "1", "--episodes", "4"]),
            Ok(vec![])
        );
    }
}
