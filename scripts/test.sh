#!/usr/bin/env bash
# Runs every test of the project on a fresh machine: set-up, formatting and lints, the Rust
# tests (release profile, shared with the FMU build), packing the FMUs, the leak check of the
# FMU libraries under valgrind (release and packed), a short AddressSanitizer fuzz campaign of
# every FMU target from the checked-in corpus, and the Python suite in tests/ that drives the
# packed FMUs with fmpy, ecos and libcosim.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
. "$ROOT/scripts/target_dir.sh"

scripts/setup.sh

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets --release -- -D warnings
echo "== cargo test"
cargo test --workspace --release
echo "== pack the FMUs, build the master"
cargo run --release -q -p fmu-pack -- "$ROOT/target/fmu"
# The test-only Model Exchange FMU (tests/test_model_exchange.py), apart from the shipped FMUs.
cargo run --release -q -p fmu-pack -- --only events "$ROOT/target/fmu-test"
cargo build --release -q -p master
cargo build --release -q -p it2-fuzzy --example fis_batch
echo "== leak check (valgrind): release libraries, then the packed FMUs"
scripts/leaks.sh 1000
scripts/leaks.sh --packed 1000
echo "== fuzz (AddressSanitizer, ${FUZZ_SECONDS:=20} s per target)"
scripts/fuzz.sh --jobs 2 "$FUZZ_SECONDS"
echo "== pytest (fmpy)"
FMU_DIR="$ROOT/target/fmu" FMU_TEST_DIR="$ROOT/target/fmu-test" MASTER_BIN="$TARGET_DIR/release/master" FIS_BATCH_BIN="$TARGET_DIR/release/examples/fis_batch" .venv/bin/python -m pytest tests -q -p no:cacheprovider
