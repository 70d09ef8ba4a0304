//! `afford man`: the manual pages, afford(1) and one per subcommand (afford-experiment(1), ...,
//! the pages the top page refers to), from the same definitions as --help.

use super::args::Cli;
use super::error::CliError;
use super::outputs::{check_output_dir, check_outputs};
use afford::Error;
use clap::CommandFactory;
use std::path::{Path, PathBuf};

/// Every page: (file name, roff), the top page first.
fn pages() -> Result<Vec<(String, Vec<u8>)>, Error> {
    // The top page lists the subcommands' pages; `help` is --help's, and has none.
    let mut top = Cli::command().disable_help_subcommand(true);
    top.build();
    let mut pages = Vec::new();
    for command in std::iter::once(&top).chain(top.get_subcommands()) {
        let man = clap_mangen::Man::new(command.clone());
        let mut roff = Vec::new();
        man.render(&mut roff)
            .map_err(|error| afford::output::OutputError::Write {
                path: "standard output".to_owned(),
                error,
            })?;
        pages.push((man.get_filename(), roff));
    }
    Ok(pages)
}

/// Print the top page or a subcommand's, or write them all into `out_dir`.
pub fn man(subcommand: Option<&str>, out_dir: Option<&Path>) -> Result<(), CliError> {
    let pages = pages()?;
    if let Some(dir) = out_dir {
        check_output_dir(dir)?;
        std::fs::create_dir_all(dir).map_err(|error| afford::output::OutputError::Write {
            path: dir.display().to_string(),
            error,
        })?;
        let paths: Vec<PathBuf> = pages.iter().map(|(name, _)| dir.join(name)).collect();
        check_outputs(&paths.iter().map(PathBuf::as_path).collect::<Vec<_>>())?;
        let files: Vec<(&Path, &[u8])> = paths
            .iter()
            .zip(&pages)
            .map(|(path, (_, roff))| (path.as_path(), roff.as_slice()))
            .collect();
        afford::output::write_all_atomically(&files)?;
        eprintln!(
            "afford: wrote {} manual pages into {} (afford.1, afford-experiment.1, ...)",
            pages.len(),
            dir.display()
        );
        return Ok(());
    }
    let wanted = match subcommand {
        None => "afford.1".to_owned(),
        Some(name) => format!("afford-{}.1", name.trim_start_matches("afford-")),
    };
    match pages.iter().find(|(file, _)| *file == wanted) {
        Some((_, roff)) => {
            super::print(roff);
            Ok(())
        }
        None => {
            let names: Vec<&str> = pages
                .iter()
                .skip(1)
                .map(|(file, _)| file.trim_start_matches("afford-").trim_end_matches(".1"))
                .collect();
            Err(CliError::UnknownPage(afford::domain::UnknownName::new(
                "subcommand",
                subcommand.unwrap_or_default(),
                names,
            )))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_page_the_top_page_refers_to_exists() {
        let pages = pages().unwrap();
        let top = String::from_utf8(pages[0].1.clone()).unwrap();
        let names: Vec<&str> = pages.iter().map(|(name, _)| name.as_str()).collect();
        let mut referred = 0;
        // roff writes a hyphen as `\-`: afford\-check(1).
        for word in top.replace("\\-", "-").split_whitespace() {
            if let Some(page) = word.strip_suffix("(1)") {
                referred += 1;
                let file = format!("{page}.1");
                assert!(
                    names.contains(&file.as_str()),
                    "{word}: no page {file} in {names:?}"
                );
            }
        }
        assert!(referred >= 10, "{top}");
        assert!(names.contains(&"afford-experiment.1"), "{names:?}");
    }
}
