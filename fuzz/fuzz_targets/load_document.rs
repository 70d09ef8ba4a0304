//! Arbitrary bytes to the loader `afford` runs on a file of unknown format.

#![no_main]

use afford::ontology::load::{SourceFormat, detect_format, parse_document};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|bytes: &[u8]| {
    // The file name only breaks ties, so other names are tried only when the content does not
    // tell its syntax (or says Turtle, which `.nt` narrows).
    let names: &[&str] = match detect_format(None, bytes) {
        None => &[
            "input",
            "input.ttl",
            "input.nt",
            "input.rdf",
            "input.ofn",
            "input.owx",
        ],
        Some(SourceFormat::Turtle) => &["input", "input.nt"],
        Some(_) => &["input"],
    };
    for name in names {
        if let Err(error) = parse_document(name, Some(Path::new(name)), bytes) {
            let message = error.to_string();
            assert!(!message.contains(['\n', '\r']), "{message:?}");
            assert!(message.starts_with(name), "{message:?}");
        }
    }
});
