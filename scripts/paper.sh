#!/usr/bin/env bash
# Runs the whole paper on the embedded defaults (the settings of docs/model.md sections 3.3-3.6:
# alpha sweep step 0.05, NSGA-II population 200 x 200 generations, PSO-tuned PID, type-1 FLC) and
# writes every table and figure into results/ (results/report.md sets the paper's numbers beside
# ours).
# Extra arguments go to `master paper` (e.g. --threads 2, --out DIR).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
scripts/setup.sh
cargo run --release -q -p fmu-pack -- "$ROOT/target/fmu"
cargo run --release -q -p master -- paper --fmu-dir "$ROOT/target/fmu" --out "$ROOT/results" "$@"
