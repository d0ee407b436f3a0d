#!/usr/bin/env bash
# Instructions per FMI doStep through the C ABI (controller: set 12 + doStep + get 3, and the
# library call alone; plant: set 3 + doStep + get 6), counted by callgrind, which repeats where
# wall-clock benchmarks on a shared VM do not. Compare two commits by running it in each.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
command -v valgrind >/dev/null || { echo "valgrind is missing: apt-get install valgrind" >&2; exit 1; }
cargo build --release -q -p fmu-controller --example abi_count -p fmu-plant --example plant_count
. "$ROOT/scripts/target_dir.sh"
EX="$TARGET_DIR/release/examples"
N=20000
count() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 >/dev/null | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'; }
per_step() { local a b; a=$(count "$1" 0 ${2:-}); b=$(count "$1" "$N" ${2:-}); echo $(( (b - a) / N )); }
echo "controller doStep via C ABI: $(per_step "$EX/abi_count") instructions per step"
echo "controller library sample:   $(per_step "$EX/abi_count" direct) instructions per step"
echo "plant doStep via C ABI:      $(per_step "$EX/plant_count") instructions per step"
