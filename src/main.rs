//! The `afford` binary: parse the command line, run it, map errors to exit statuses
//! (2 for bad input, 1 for a failure of the engine). Every error is one line with one prefix,
//! `afford: `, clap's own included.

mod cli;

use clap::error::ErrorKind;
use clap::{CommandFactory, FromArgMatches};
use std::process::ExitCode;

fn main() -> ExitCode {
    let parsed = cli::args::Cli::command()
        .try_get_matches()
        .and_then(|matches| {
            let arguments = cli::args::Cli::from_arg_matches(&matches)?;
            Ok((arguments, cli::flags::Given::of(&matches)))
        });
    let (arguments, given) = match parsed {
        Ok(parsed) => parsed,
        Err(error)
            if matches!(
                error.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) =>
        {
            error.exit()
        }
        Err(error) => {
            eprintln!("afford: {}", cli::usage_error_line(&error));
            return ExitCode::from(2);
        }
    };
    match cli::run(arguments, &given) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            cli::outputs::exit_if_interrupted();
            eprintln!("afford: {error}");
            if error.is_bad_input() {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}
