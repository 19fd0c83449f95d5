#!/bin/sh
# Run every benchmark and regenerate its CSV, charts and stamped markdown, then
# the README section that collects them and the README's headline figures.
# Full size writes docs/bench/; --quick (small images, one round, fewer method
# sets and variants) writes build/bench-quick/ so a smoke run never overwrites
# the committed numbers. Each step's running time is printed, and the whole run's.
#
# Running time on the 2-core development machine, with other builds running
# (load average 2-4): --quick took 6 min (359 s), once af48b2c was built
# (about 2 min with a warm ccache, more without). The full run, measured:
# 67 min (4020 s) on 2026-12-21 and 72 min (4308 s) on 2026-12-22 (peer 395 s,
# speed_vs_accuracy 2141 s with its pilot, scaling 744 s, loading 113 s,
# antialiasing 364 s, ablation 392 s, the other four 8-73 s each), the nine old
# revisions of the ablation already built (the first time, 2-5 min each more).
# speed_vs_accuracy picks the largest size its pilot says fits 25 min; on a
# slow day that is its smallest, 320x180, and the run takes longer than 25 min.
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

started=$(date +%s)
step() {  # step NAME TOOL ARGS...: run one benchmark, print how long it took
    name=$1; shift
    begin=$(date +%s)
    echo "== $name" >&2
    "$python" "$@"
    echo "== $name took $(( $(date +%s) - begin )) s" >&2
}

# The old binary that startup.py and progress.py compare with: the ablation's
# baseline (af48b2c, main before the speed work), built once into build/ablation/.
step "build the old revisions" "$here/ablation.py" --build-only $([ $quick = 1 ] && echo --variant baseline)
old="$repo/build/ablation/baseline/raytrace"

if [ $quick = 1 ]; then
    small="--width 160 --height 90"
    step peer "$here/peer.py" --rounds 1 --width 320 --height 180 --out-dir "$out"
    step speed_vs_accuracy "$here/speed_vs_accuracy.py" --runs 1 $small --vary offset --vary precision \
        --out-dir "$out"
    step scaling "$here/scaling.py" --size 160x90 --counts 10 100 1000 --rounds 1 --out-dir "$out"
    step specialization "$here/specialization.py" --rounds 1 $small --out-dir "$out"
    step profile "$here/profile.py" --rounds 1 --width 320 --height 180 --out-dir "$out"
    step startup "$here/startup.py" --old "$old" --rounds 1 $small --out-dir "$out"
    step loading "$here/loading.py" --rounds 1 --count 20000 --out-dir "$out"
    step antialiasing "$here/antialiasing.py" --rounds 1 $small --reference-samples 4 --out-dir "$out"
    step progress "$here/progress.py" --old "$old" --rounds 1 $small --out-dir "$out"
    step ablation "$here/ablation.py" --rounds 1 --warmup 0 --variant baseline --variant this-tree --size 160x90 \
        --out-dir "$out"
else
    step peer "$here/peer.py" --out-dir "$out"
    step speed_vs_accuracy "$here/speed_vs_accuracy.py" --out-dir "$out"
    step scaling "$here/scaling.py" --out-dir "$out"
    step specialization "$here/specialization.py" --out-dir "$out"
    step profile "$here/profile.py" --out-dir "$out"
    step startup "$here/startup.py" --old "$old" --out-dir "$out"
    step loading "$here/loading.py" --out-dir "$out"
    step antialiasing "$here/antialiasing.py" --out-dir "$out"
    step progress "$here/progress.py" --old "$old" --out-dir "$out"
    step ablation "$here/ablation.py" --out-dir "$out"
fi
step "README section" "$here/readme_section.py" --out-dir "$out" $([ $quick = 1 ] || echo --readme "$repo/README.md")
echo "run_all.sh took $(( $(date +%s) - started )) s" >&2
