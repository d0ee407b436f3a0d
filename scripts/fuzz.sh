#!/usr/bin/env bash
# Fuzzes the C ABI of every FMU (cargo-fuzz targets in fuzz/: controller_api, plant_api,
# trajectory_api) for SECONDS_PER_TARGET seconds each (default 60), one after the other,
# starting from the checked-in corpus fuzz/corpus/<target>/ (new inputs go to a scratch folder,
# so the checked-in corpus stays small). Installs the nightly toolchain and cargo-fuzz if
# missing. Fails if a target finds a crash; libFuzzer leaves it in fuzz/artifacts/<target>/.
#
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SECONDS_PER_TARGET="${1:-60}"
TARGETS=(controller_api plant_api trajectory_api)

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
echo "== fuzz: build (nightly, AddressSanitizer, optimized)"
cargo +nightly fuzz build -O

failed=()
summary=()
for target in "${TARGETS[@]}"; do
    mkdir -p "corpus/$target" "artifacts/$target"
    scratch="$(mktemp -d)"
    log="$scratch.log"
    echo "== fuzz: $target for ${SECONDS_PER_TARGET} s"
    set +e
    cargo +nightly fuzz run -O "$target" "$scratch" "corpus/$target" -- \
        -max_total_time="$SECONDS_PER_TARGET" -max_len=4096 -timeout=60 -rss_limit_mb=4096 \
        -print_final_stats=1 >"$log" 2>&1
    rc=$?
    set -e
    executions="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
    grep -E '^(#[0-9]+ +DONE|Done [0-9]+ runs)' "$log" | tail -1 || true
    if [ "$rc" -ne 0 ]; then
        tail -n 60 "$log"
        echo "fuzz: $target FAILED (exit $rc); the crashing input is in fuzz/artifacts/$target/" >&2
        failed+=("$target")
    fi
    outcome="ok"
    if [ "$rc" -ne 0 ]; then outcome="CRASH"; fi
    summary+=("$target: ${executions:-?} executions in ${SECONDS_PER_TARGET} s, $outcome")
    rm -rf "$scratch" "$log"
done

echo "== fuzz: summary"
printf '  %s\n' "${summary[@]}"
if [ "${#failed[@]}" -gt 0 ]; then
    echo "fuzz: crashes in: ${failed[*]}" >&2
    exit 1
fi
echo "fuzz: no crash"
