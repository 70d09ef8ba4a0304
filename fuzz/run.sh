#!/bin/sh
# Fuzz the document loader with libFuzzer for a minute (more with: fuzz/run.sh -max_total_time=600).
# Seeds are the project's own ontology and test files; new inputs go to fuzz/corpus, crashes to
# fuzz/artifacts (neither is committed).
set -eu
cd "$(dirname "$0")/.."
if ! command -v cargo-fuzz >/dev/null 2>&1 || ! rustup run nightly rustc --version >/dev/null 2>&1; then
    echo "fuzz/run.sh needs cargo-fuzz and a nightly toolchain:"
    echo "  rustup toolchain install nightly"
    echo "  cargo install cargo-fuzz"
    echo "(the stable test 'cargo test --test integration fuzz::' runs a brief seeded fuzz instead)"
    exit 0
fi
mkdir -p fuzz/corpus/load_document
if [ "$#" -eq 0 ]; then
    set -- -max_total_time=60
fi
exec cargo +nightly fuzz run load_document fuzz/corpus/load_document ontology tests/data -- "$@"
