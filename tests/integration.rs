//! Integration tests: the real binary on real files.

mod util;

// The library's modules import downwards, as ARCHITECTURE.md's layers draw them.
mod layers;

// Bad input leaves nothing: whole error lines, no outputs.
mod bad_input;
// `afford check` on the shipped ontology, and its bad inputs.
mod check;
// The document loader on mutated files: no panic, one-line errors.
mod fuzz;
// `afford query` and `afford export`.
mod query;
// `afford simulate`, `dataset` and `experiment` end to end.
mod run;
// Learning asserted statistically against random and random's exact expectation.
mod learning;
// Outcome tables as worlds.
mod tables;
// Reproducible exports.
mod export;
// explain and vote as a reader sees them.
mod explain;
// Catalogues (`--objects`), the YCB objects and the transfer protocol (`--train`, `--test`).
mod catalogues;
// `--hand`: the shipped hands, unknown and bad ones.
mod hands;
// Physics at its stated tolerance, on the catalogue's objects through the adapter.
mod physics;
// A new user's first runs from a folder outside the repository (issue 14).
mod new_user;
// Completions, man page, --version, --format, -o, OFN export, error prefix (issue 14).
mod conventions;
// The committed figures re-derived, and report.md's statements asserted.
mod figures;
// Grasp quality from contacts: epsilon and volume in `dataset` and `simulate`.
mod quality;
// `afford verify`: claims re-tested in physics.
mod verify;
// `afford disagree`: inferred claims the evidence contradicts, with the axioms to change.
mod disagree;
// Evidence as triples in saved knowledge, and its example query.
mod evidence;
// `--endpoint` against `oxigraph serve` and Virtuoso: curves, fleets, concurrent runs, a killed
// server, push, `--run`, reads the server cuts short.
mod endpoint;
// The SPARQL servers the endpoint tests start: Oxigraph and Virtuoso.
mod servers;
// The reference curves of every approach, byte for byte.
mod reference;
// Outputs that never destroy: links, FIFOs, devices, one file per output, extensions, staged figures.
mod outputs;
// Results in every output: transfer summaries in JSON and --summary, reach per hand and region.
mod results;
// One shape for every command, the ontology's source, init, query --show, man pages (issue 25).
mod shape;
// The lifelong protocol: windows, its first order, save and resume.
mod lifelong;
