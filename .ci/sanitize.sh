#!/bin/sh
# Builds the host code with AddressSanitizer + UndefinedBehaviorSanitizer in
# build-asan/ and runs the whole ctest suite there; any report fails a test
# (-fno-sanitize-recover=all, halt_on_error, LSan at exit).
# Env: BUILD_DIR (default build-asan).
set -eu
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build-asan}

cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRT_SANITIZE=ON
ninja -C "$build" -j2

# LeakSanitizer runs at every exit; leaks inside the Vulkan driver itself
# (lavapipe and its LLVM) are suppressed, see .ci/lsan.supp.
# intercept_tls_get_addr=0: ASan's record of dynamic TLS blocks went stale
# once glibc resized a thread's DTV (many dlopen'ed modules with TLS: the
# validation layer, lavapipe, the image module), and LSan's tracer died reading
# it ("Tracer caught signal 11", "LeakSanitizer has encountered a fatal
# error"), failing robustness.degenerate_renders on lights_on_surfaces. Static
# TLS, stacks and globals are still scanned.
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:intercept_tls_get_addr=0"
export LSAN_OPTIONS="suppressions=$(pwd)/.ci/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir "$build" -j2 --output-on-failure
