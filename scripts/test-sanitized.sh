#!/usr/bin/env bash
# The whole test suite with AddressSanitizer and UndefinedBehaviorSanitizer (NBV_SANITIZE=ON):
# configures and builds BUILD (default build-asan; the benchmarks left out), then runs CTest there.
#   scripts/test-sanitized.sh [BUILD] [CTEST ARGS...]     e.g. scripts/test-sanitized.sh build-asan -R Web
# A sanitizer's report ends the process that made it (no recovery), so it fails its test.
# Leak checking is off: with GCC 12 and glibc 2.36 LeakSanitizer cannot check a process that drew
# with Mesa's EGL (docs/FUZZING.md); ASAN_OPTIONS=detect_leaks=1 turns it on for the tests that
# do not draw (-E 'Render|Snapshot|Export|Review|Web|StationJournal'). About 20 min to build and
# 80 min to run on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-asan}
shift $(( $# >= 1 ? 1 : 0 ))
jobs="$(nproc)"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DNBV_SANITIZE=ON -DNBV_BUILD_BENCHMARKS=OFF \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG"
cmake --build "$build" -j"$jobs"
export ASAN_OPTIONS="detect_leaks=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
ctest --test-dir "$build" --output-on-failure -j"$jobs" "$@"
