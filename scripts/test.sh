#!/usr/bin/env bash
# Runs every test of the project on a fresh machine: set-up, formatting and lints, the Rust
# tests (release profile, shared with the FMU build), packing the FMUs, and the Python suite in
# tests/ that drives the packed FMUs with fmpy.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

scripts/setup.sh

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets --release -- -D warnings
echo "== cargo test"
cargo test --workspace --release
echo "== pack the FMUs, build the master"
cargo run --release -q -p fmu-pack -- "$ROOT/target/fmu"
cargo build --release -q -p master
echo "== pytest (fmpy)"
FMU_DIR="$ROOT/target/fmu" MASTER_BIN="$ROOT/target/release/master" .venv/bin/python -m pytest tests -q -p no:cacheprovider
