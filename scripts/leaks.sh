#!/usr/bin/env bash
# Leak and memory-error check of the FMUs' shared libraries: builds them and the driver
# fmi2-leak-check (fmi2-calls), which dlopens each library like an importer and runs CYCLES
# instance life cycles (instantiate, set up, initialize, steps, get/set FMU state,
# serialize/deserialize, terminate, free; Co-Simulation for all, Model Exchange for the plant
# and the test-only events FMU)
# plus a few thousand seeded random calls, under valgrind. Fails on any definitely or
# indirectly lost byte and on any invalid access.
#
# Usage: scripts/leaks.sh [--packed] [CYCLES]
#   --packed  check the libraries inside target/fmu/<id>.fmu (packs them first with fmu-pack,
#             which needs scripts/setup.sh), the FIS FMUs included; default: the release
#             cdylibs target/release/lib<id>.so
#   CYCLES    life cycles per interface and FMU (default 1000)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
. "$ROOT/scripts/target_dir.sh"
PACKED=0
CYCLES=1000
RANDOM_CALLS="${RANDOM_CALLS:-5000}"
for arg in "$@"; do
    case "$arg" in
        --packed) PACKED=1 ;;
        *[!0-9]*|'') echo "usage: scripts/leaks.sh [--packed] [CYCLES]" >&2; exit 2 ;;
        *) CYCLES="$arg" ;;
    esac
done
FMUS=(it2flc_controller delta_robot delta_trajectory)
# The test-only Model Exchange FMU with events (fmu-events, docs/model-exchange.md 6): the only
# one whose event indicators, event iteration and step events go through the export layer's
# Model Exchange calls. Not shipped, so checked as a release library only.
if [ "$PACKED" = 0 ]; then
    FMUS+=(events)
fi
# The FIS FMUs (fmu-fis) read their .fis file from the archive's resources/ folder, so they are
# checked from their packed archives only (the driver extracts resources/ and passes its URI).
if [ "$PACKED" = 1 ]; then
    FMUS+=(fis_paper_it2 fis_tipper fis_mamdani_prod_sum fis_sugeno_wtsum)
fi

if ! command -v valgrind >/dev/null 2>&1; then
    how="apt-get install valgrind"
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
        echo "leaks: valgrind not found; installing it"
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -qq
        apt-get install -y -qq valgrind >/dev/null
    else
        echo "leaks: valgrind is missing; install it as root: $how" >&2
        exit 1
    fi
fi

echo "== leaks: build the FMU libraries and the driver (release)"
cargo build --release -q -p fmu-controller -p fmu-plant -p fmu-trajectory -p fmu-events
cargo build --release -q -p fmi2-calls --bin fmi2-leak-check
if [ "$PACKED" = 1 ]; then
    scripts/setup.sh
    cargo run --release -q -p fmu-pack -- "$ROOT/target/fmu"
fi
DRIVER="$TARGET_DIR/release/fmi2-leak-check"

failed=()
summary=()
for id in "${FMUS[@]}"; do
    if [ "$PACKED" = 1 ]; then
        args=(--fmu "$ROOT/target/fmu/$id.fmu")
    else
        args=(--library "$TARGET_DIR/release/lib$id.so" --model-description "$ROOT/modelDescription/$id.xml")
    fi
    log="$(mktemp)"
    echo "== leaks: $id, $CYCLES cycles per interface, $RANDOM_CALLS random calls, under valgrind"
    set +e
    valgrind --leak-check=full --errors-for-leak-kinds=definite,indirect --error-exitcode=1 \
        "$DRIVER" "${args[@]}" --cycles "$CYCLES" --random-calls "$RANDOM_CALLS" >"$log" 2>&1
    rc=$?
    set -e
    grep -E 'fmi2-leak-check:|definitely lost|indirectly lost|possibly lost|ERROR SUMMARY' "$log" | sed 's/^==[0-9]*== */  /'
    lost="$(sed -n 's/.*definitely lost: \([0-9,]*\) bytes.*/\1/p' "$log" | tail -1)"
    indirect="$(sed -n 's/.*indirectly lost: \([0-9,]*\) bytes.*/\1/p' "$log" | tail -1)"
    errors="$(sed -n 's/.*ERROR SUMMARY: \([0-9,]*\) errors.*/\1/p' "$log" | tail -1)"
    summary+=("$id: definitely lost ${lost:-0} B, indirectly lost ${indirect:-0} B, ${errors:-?} errors, exit $rc")
    if [ "$rc" -ne 0 ]; then
        tail -n 80 "$log"
        failed+=("$id")
    fi
    rm -f "$log"
done

echo "== leaks: summary"
printf '  %s\n' "${summary[@]}"
if [ "${#failed[@]}" -gt 0 ]; then
    echo "leaks: FAILED for ${failed[*]}" >&2
    exit 1
fi
echo "leaks: no lost byte, no invalid access"
