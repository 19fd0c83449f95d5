#!/bin/sh
# The full stability sweep (ten times the CI rays, finer difficulty steps),
# then its charts and table: docs/stability/{stability.csv,*.png,failure_points.md}.
# Usage: tools/stability/run_full_sweep.sh [BUILD_DIR]   (default: build)
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-"$root/build"}
RT_STABILITY_SWEEP=full RT_STABILITY_CSV="$root/docs/stability/stability.csv" \
    "$build/tests/stability/test_stability"
# Debian python3-matplotlib lives with the system interpreter, not a pyenv one.
/usr/bin/python3 "$root/tools/stability/plot_stability.py" "$root/docs/stability/stability.csv" "$root/docs/stability"
