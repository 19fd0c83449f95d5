#!/bin/sh
# Bounded libFuzzer runs over the scene loader (bytes -> parseScene ->
# packScene), the OBJ mesh loader (bytes -> appendObjMesh -> packScene) and
# the mesh reader module (bytes -> appendLibraryMesh -> packScene).
# Fails on any crash, sanitizer report, leak or timeout of this run.
# Needs: apt-get install -y clang-14 libfuzzer-14-dev libclang-rt-14-dev
# Env: FUZZ_SECONDS per target (default 60), BUILD_DIR (default build-fuzz).
set -eu
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build-fuzz}
seconds=${FUZZ_SECONDS:-60}

CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DRT_FUZZ=ON -DRT_BUILD_TESTS=ON
ninja -C "$build" -j2 scene_fuzzer obj_fuzzer mesh_fuzzer

# Small consistent pieces of a large OBJ: its first 300 vertices and normals
# and the faces that use only those (libFuzzer would cut the whole file at
# -max_len, before any face).
obj_head() {
  awk -v n=300 '
    /^v /  { if (++v <= n) print; next }
    /^vn / { if (++vn <= n) print; next }
    /^f /  { ok = 1
             for (i = 2; i <= NF; i++) { split($i, idx, "/"); if (idx[1] > n || idx[3] > n) ok = 0 }
             if (ok) print; next }
    { print }' "$1"
}

# fuzz NAME SEED_FILES...: libFuzzer writes new inputs into the first corpus
# directory, so the seeds in the tree stay read-only in a scratch copy. Each
# target gets its dictionary (tests/fuzz/NAME.dict): JSON syntax and the
# scene's keys, OBJ tags and indices past 2^32, so mutations keep structure.
# Leaks inside libraries that are not ours (assimp on malformed files) are
# suppressed by name, as in .ci/sanitize.sh.
LSAN_OPTIONS="suppressions=$(pwd)/.ci/lsan.supp:print_suppressions=0"
export LSAN_OPTIONS

fuzz() {
  name=$1
  shift
  corpus="$build/fuzz-corpus/$name"
  artifacts="$build/fuzz-artifacts/$name"
  mkdir -p "$corpus"
  # Only this run's findings count: a crash kept from an earlier run would fail every later one.
  rm -rf "$artifacts"
  mkdir -p "$artifacts"
  cp "$@" "$corpus/"
  bin="$build/tests/fuzz/${name}_fuzzer"
  [ -x "$bin" ] || bin="$build/${name}_fuzzer"  # beside the module it loads
  dict=""
  if [ -f "tests/fuzz/$name.dict" ]; then dict="-dict=tests/fuzz/$name.dict"; fi
  # shellcheck disable=SC2086 # $dict is one word or none
  "$bin" "$corpus" $dict -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=5 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts/" 2>&1 | tee "$build/fuzz-$name.log"
  # tee hides the fuzzer's exit status from `set -e`; a failure leaves an artifact.
  # (One test per kind: `ls a* b*` fails when any one pattern matches nothing.)
  for found in "$artifacts"/crash-* "$artifacts"/leak-* "$artifacts"/timeout-* "$artifacts"/oom-*; do
    if [ -e "$found" ]; then
      echo "fuzz.sh: the $name fuzzer found a failing input: $found" >&2
      exit 1
    fi
  done
  grep -E "stat::number_of_executed_units" "$build/fuzz-$name.log"
}

# tests/fuzz/scene_corpus: hostile seeds for the range reader of large scenes
# (names that look like a cut, 400-digit and float-overflowing numbers, an
# entry nested past the limit, escapes, lists of objects, a trailing comma).
fuzz scene scenes/*.json tests/scene/corpus/good/*.json tests/scene/corpus/bad/*.json tests/robustness/scenes/*.json \
  tests/fuzz/scene_corpus/*.json

mkdir -p "$build/obj-seeds"
for obj in scenes/models/*.obj scenes/stress/*.obj; do
  obj_head "$obj" > "$build/obj-seeds/head-$(basename "$obj")"
done
fuzz obj scenes/models/*.obj scenes/stress/*.obj tests/fuzz/obj_corpus/*.obj "$build"/obj-seeds/*.obj

fuzz mesh tests/fuzz/mesh_corpus/*.seed
