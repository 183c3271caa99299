#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (and LeakSanitizer),
# in build-asan. Leaks inside third-party libraries only are suppressed by fuzz/lsan.supp (each
# entry says why); our own code is never suppressed.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -DHELMCAL_SANITIZE=ON -DHELMCAL_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build-asan -j"$(nproc)"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/fuzz/lsan.supp}"
ctest --test-dir build-asan --output-on-failure -j"$(nproc)"
