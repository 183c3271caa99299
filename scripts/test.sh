#!/usr/bin/env bash
# Installs the dependencies, builds everything and runs the whole test suite through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j"$(nproc)"
# Three tests per core: the suite waits on simulated physics, serial timeouts and sub-processes,
# not on the CPU (at -j2 it kept the two cores 18 % busy), so more jobs shorten it without
# loading the machine; docs/reliability.md has the measurement.
ctest --test-dir build --output-on-failure -j"$((3 * $(nproc)))"
