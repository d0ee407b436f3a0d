#!/usr/bin/env bash
# Fuzzes the C ABI of every FMU and the .fis reader (every cargo-fuzz target of fuzz/Cargo.toml:
# one per FMU, the test-only Model Exchange FMU events included, and fis_reader), starting
# from the checked-in corpus fuzz/corpus/<target>/ (new inputs go to a
# scratch folder, so the checked-in corpus stays small). Installs the nightly toolchain and
# cargo-fuzz if missing. Fails if a target finds a crash; libFuzzer leaves it in
# fuzz/artifacts/<target>/.
#
# Usage: scripts/fuzz.sh [options] [SECONDS_PER_TARGET]
#   SECONDS_PER_TARGET   wall-clock limit per target (default 60)
#   --runs N             stop each target after N executions instead (no time limit)
#   --sanitizer S        address (default: catches invalid memory access in the unsafe FMI layer)
#                        or none (about 5 to 10 times the executions per second, for volume)
#   --jobs J             fuzz J targets at once (default 1; at most one per core is useful)
#   --targets "A B"      a subset of the targets (default: all of fuzz/Cargo.toml)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

SECONDS_PER_TARGET=60
RUNS=""
SANITIZER=address
JOBS=1
# Default: every target of fuzz/Cargo.toml (`cargo fuzz list`, once cargo-fuzz is there).
TARGETS=()
while [ "$#" -gt 0 ]; do
    case "$1" in
        --runs) RUNS="$2"; shift 2 ;;
        --sanitizer) SANITIZER="$2"; shift 2 ;;
        --jobs) JOBS="$2"; shift 2 ;;
        --targets) read -r -a TARGETS <<<"$2"; shift 2 ;;
        -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
        -*) echo "fuzz: unknown option $1 (see --help)" >&2; exit 2 ;;
        *) SECONDS_PER_TARGET="$1"; shift ;;
    esac
done
case "$SANITIZER" in
    address|none) ;;
    *) echo "fuzz: --sanitizer must be address or none, not '$SANITIZER'" >&2; exit 2 ;;
esac
if [ -n "$RUNS" ]; then
    LIMIT=(-runs="$RUNS")
    LIMIT_TEXT="$RUNS executions"
else
    LIMIT=(-max_total_time="$SECONDS_PER_TARGET")
    LIMIT_TEXT="${SECONDS_PER_TARGET} s"
fi

if ! command -v rustup >/dev/null 2>&1; then
    echo "fuzz: rustup not found: install the Rust toolchain with rustup (https://rustup.rs) first" >&2
    exit 1
fi
if ! rustup toolchain list | grep -q '^nightly'; then
    echo "fuzz: installing the nightly toolchain (cargo-fuzz needs it for the sanitizers)"
    rustup toolchain install nightly --profile minimal
fi
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
    echo "fuzz: installing cargo-fuzz"
    cargo +nightly install cargo-fuzz --locked
fi

cd "$ROOT/fuzz"
if [ "${#TARGETS[@]}" -eq 0 ]; then
    mapfile -t TARGETS < <(cargo +nightly fuzz list)
    if [ "${#TARGETS[@]}" -eq 0 ]; then
        echo "fuzz: cargo fuzz list found no target in fuzz/Cargo.toml" >&2
        exit 1
    fi
fi
# One build folder per sanitizer, so campaigns with both can run side by side.
BUILD=(-O -s "$SANITIZER" --target-dir "$ROOT/fuzz/target/$SANITIZER")
echo "== fuzz: build (nightly, sanitizer $SANITIZER, optimized)"
cargo +nightly fuzz build "${BUILD[@]}"

WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

# Fuzzes one target; writes its summary line to $WORK/<target>.summary, its log to .log.
fuzz_one() {
    local target="$1" scratch="$WORK/$1.corpus" log="$WORK/$1.log" rc start end
    mkdir -p "corpus/$target" "artifacts/$target" "$scratch"
    echo "== fuzz: $target for $LIMIT_TEXT"
    start=$(date +%s)
    set +e
    cargo +nightly fuzz run "${BUILD[@]}" "$target" "$scratch" "corpus/$target" -- \
        "${LIMIT[@]}" -max_len=4096 -timeout=60 -rss_limit_mb=4096 \
        -print_final_stats=1 >"$log" 2>&1
    rc=$?
    set -e
    end=$(date +%s)
    local executions
    executions="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
    local outcome="ok"
    if [ "$rc" -eq 72 ]; then
        outcome="interrupted (Ctrl-C or SIGINT; no crash)"
        rc=0
    elif [ "$rc" -ne 0 ]; then
        outcome="CRASH (exit $rc)"
    fi
    echo "$target: ${executions:-?} executions in $((end - start)) s, sanitizer $SANITIZER, $outcome" \
        >"$WORK/$target.summary"
    echo "$rc" >"$WORK/$target.rc"
}

running=0
for target in "${TARGETS[@]}"; do
    fuzz_one "$target" &
    running=$((running + 1))
    if [ "$running" -ge "$JOBS" ]; then
        wait -n || true
        running=$((running - 1))
    fi
done
wait

failed=()
echo "== fuzz: summary"
for target in "${TARGETS[@]}"; do
    echo "  $(cat "$WORK/$target.summary")"
    if [ "$(cat "$WORK/$target.rc")" -ne 0 ]; then
        tail -n 60 "$WORK/$target.log"
        echo "fuzz: $target FAILED; the crashing input is in fuzz/artifacts/$target/" >&2
        failed+=("$target")
    fi
done
if [ "${#failed[@]}" -gt 0 ]; then
    echo "fuzz: crashes in: ${failed[*]}" >&2
    exit 1
fi
echo "fuzz: no crash"
