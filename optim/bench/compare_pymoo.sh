#!/usr/bin/env bash
# NSGA-II time per generation, evaluation excluded, population 200, 4 variables, 2 objectives:
# ours (criterion) beside pymoo's, measured one after the other on this machine, with the ratio.
# Creates a throwaway virtualenv for pymoo (optim/bench/requirements.txt) in target/pymoo-venv.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
VENV="$ROOT/target/pymoo-venv"
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
    "$VENV/bin/python" -m pip install -q -r optim/bench/requirements.txt
fi
ours=$(cargo bench -q -p optim --bench nsga2 -- --warm-up-time 2 --measurement-time 5 2>/dev/null \
    | awk '/time:/ { gsub(/\[|\]/, ""); print $4, $5; exit }')
echo "ours:  median ${ours} per generation (criterion estimate)"
theirs=$("$VENV/bin/python" optim/bench/pymoo_per_generation.py)
echo "$theirs"
python3 - "$ours" "$theirs" <<'PY'
import re, sys
value, unit = sys.argv[1].split()
ours = float(value) * {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}[unit]
theirs = float(re.search(r"median ([0-9.]+) ms", sys.argv[2]).group(1)) * 1e-3
print(f"ratio ours / pymoo = 1/{theirs / ours:.1f} (target <= 1/20)")
PY
