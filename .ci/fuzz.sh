#!/bin/sh
# Bounded libFuzzer run over the scene loader (bytes -> parseScene ->
# packScene). Fails on any crash, sanitizer report, leak or timeout.
# Needs: apt-get install -y clang-14 libfuzzer-14-dev libclang-rt-14-dev
# Env: FUZZ_SECONDS (default 60), BUILD_DIR (default build-fuzz).
set -eu
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build-fuzz}
seconds=${FUZZ_SECONDS:-60}

CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DRT_FUZZ=ON -DRT_BUILD_TESTS=ON
ninja -C "$build" -j2 scene_fuzzer

# libFuzzer writes new inputs into the first corpus directory: keep the seeds
# in the tree read-only by copying them into a scratch corpus.
corpus="$build/fuzz-corpus"
mkdir -p "$corpus"
cp scenes/*.json tests/scene/corpus/good/*.json tests/scene/corpus/bad/*.json tests/robustness/scenes/*.json "$corpus/"

"$build/tests/fuzz/scene_fuzzer" "$corpus" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=5 \
  -max_len=65536 -print_final_stats=1 -artifact_prefix="$build/" 2>&1 | tee "$build/fuzz.log"
# tee hides the fuzzer's exit status from `set -e`; a crash leaves an artifact.
if ls "$build"/crash-* "$build"/leak-* "$build"/timeout-* "$build"/oom-* >/dev/null 2>&1; then
  echo "fuzz.sh: the fuzzer found a failing input (see $build/)" >&2
  exit 1
fi
grep -E "stat::number_of_executed_units" "$build/fuzz.log"
