# Sourced by the scripts (after they set ROOT): TARGET_DIR, Cargo's build folder, is
# $CARGO_TARGET_DIR (relative to the workspace, where the scripts run cargo) or target/.
TARGET_DIR="${CARGO_TARGET_DIR:-target}"
case "$TARGET_DIR" in /*) ;; *) TARGET_DIR="$ROOT/$TARGET_DIR" ;; esac
