#!/usr/bin/env bash
# The README's first command: installs the dependencies, builds helmcal and runs the paper's
# whole calibration campaign against the built-in simulated lab (Modbus TCP on loopback, serial
# instruments on pseudo-terminals). Extra arguments go to `helmcal run` (e.g. --out DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build build -j"$(nproc)" --target helmcal
exec build/src/app/helmcal run procedures/skcube-preflight.yaml --yes "$@"
