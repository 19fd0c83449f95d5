#!/bin/sh
# Run every benchmark and regenerate its CSV, charts and markdown, then the
# README section that collects them. Full size writes docs/bench/; --quick
# (small images, one repeat, fewer method sets and sizes) writes
# build/bench-quick/ so a smoke run never overwrites the committed numbers.
# Usage: tools/bench/run_all.sh [--quick] [--out-dir DIR]
set -eu
here=$(dirname "$0")
# Debian's interpreter: it has python3-numpy, -pil and -matplotlib.
python=${PYTHON:-/usr/bin/python3}
repo=$(cd "$here/../.." && pwd)
quick=0
out="$repo/docs/bench"
while [ $# -gt 0 ]; do
    case $1 in
        --quick) quick=1; out="$repo/build/bench-quick" ;;
        --out-dir) out=$2; shift ;;
        *) echo "usage: $0 [--quick] [--out-dir DIR]" >&2; exit 2 ;;
    esac
    shift
done
mkdir -p "$out"

if [ $quick = 1 ]; then
    "$python" "$here/peer.py" --rounds 1 --width 320 --height 180 --out-dir "$out"
    "$python" "$here/speed_vs_accuracy.py" --runs 1 --width 160 --height 90 --vary triangle --vary precision \
        --out-dir "$out"
    "$python" "$here/scaling.py" --size 160x90 --counts 10 100 1000 --rounds 1 --out-dir "$out"
    "$python" "$here/specialization.py" --rounds 1 --width 160 --height 90 --out-dir "$out"
    "$python" "$here/profile.py" --rounds 1 --width 320 --height 180 --out-dir "$out"
else
    "$python" "$here/peer.py" --out-dir "$out"
    "$python" "$here/speed_vs_accuracy.py" --out-dir "$out"
    "$python" "$here/scaling.py" --out-dir "$out"
    "$python" "$here/specialization.py" --out-dir "$out"
    "$python" "$here/profile.py" --out-dir "$out"
fi
"$python" "$here/readme_section.py" --out-dir "$out"
