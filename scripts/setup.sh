#!/usr/bin/env bash
# Set-up shared by scripts/test.sh and scripts/paper.sh, safe to run again:
#  - libclang (Debian: libclang-dev), which the `fmi` crate's bindgen needs to build the master;
#  - the Python virtualenv .venv with tests/requirements.txt (fmpy, pytest, numpy).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

have_libclang() {
    ls /usr/lib/llvm-*/lib/libclang*.so* /usr/lib/x86_64-linux-gnu/libclang*.so* >/dev/null 2>&1
}

if ! command -v cargo >/dev/null 2>&1; then
    echo "setup: cargo not found: install the Rust toolchain (https://rustup.rs) first" >&2
    exit 1
fi

if ! have_libclang; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
        echo "setup: installing libclang-dev (needed by bindgen in the fmi crate)"
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -qq
        apt-get install -y -qq libclang-dev >/dev/null
    else
        echo "setup: libclang is missing; install it as root: apt-get install libclang-dev" >&2
        exit 1
    fi
fi

VENV="$ROOT/.venv"
REQ="$ROOT/tests/requirements.txt"
STAMP="$VENV/.requirements.sha256"
want="$(sha256sum "$REQ" | cut -d' ' -f1)"
if [ ! -x "$VENV/bin/python" ] || [ "$(cat "$STAMP" 2>/dev/null)" != "$want" ]; then
    echo "setup: creating the Python virtualenv $VENV from tests/requirements.txt"
    python3 -m venv "$VENV"
    "$VENV/bin/python" -m pip install -q --upgrade pip
    "$VENV/bin/python" -m pip install -q -r "$REQ"
    echo "$want" > "$STAMP"
fi
