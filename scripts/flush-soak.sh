#!/usr/bin/env bash
# The flush-and-read soak docs/reliability.md quotes: through the project's driver, again and
# again, take the sensor's next sample after a moment at a random phase of its stream, on the
# simulated bridge (SOAK_SIM_CYCLES, default 100000, at SOAK_SIM_RATE_HZ, default the chip's own
# 75 Hz: the simulator takes up to 1000 Hz) and on the bridge firmware in simavr (SOAK_AVR_CYCLES,
# default 10000, at the chip's 75 Hz), through each serial backend (asio, serialport). SOAK_SELECT:
# after (default: the first sample whose line began after that moment, what sweeps and playback
# do) or flush (discard the input, then read). Prints two lines per run: the reads longer than two
# sample periods, the timeouts, and the latency (mean, median, p99, max); then how many of the
# slow reads the stall canary (hardware/sim_avr/tool/stall_canary.hpp) puts on the machine, and
# the worst read it does not. Exit 1 if any run had a timeout or a read over two periods that was
# not the machine's. SOAK_SIM_FIFO=N runs the
# simulated-sensor runs at real-time priority N (`chrt -f N`, root), so that other work on the
# machine weighs less in their figures (the emulator's runs stay at normal priority: it can take
# a whole core).
#   scripts/flush-soak.sh [BUILD_DIR]     (default build)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
SIM_CYCLES="${SOAK_SIM_CYCLES:-100000}"
SIM_RATE="${SOAK_SIM_RATE_HZ:-75}"
AVR_CYCLES="${SOAK_AVR_CYCLES:-10000}"
SELECT="${SOAK_SELECT:-after}"
SIM_PREFIX=()
if [[ -n "${SOAK_SIM_FIFO:-}" ]]; then SIM_PREFIX=(chrt -f "$SOAK_SIM_FIFO"); fi
cmake --build "$BUILD" -j1 --target helmcal-flush-soak > /dev/null
SOAK="$BUILD/hardware/helmcal-flush-soak"
status=0
for backend in asio serialport; do
  "${SIM_PREFIX[@]}" "$SOAK" --device sim --backend "$backend" --cycles "$SIM_CYCLES" --rate-hz "$SIM_RATE" --select "$SELECT" || status=1
done
for backend in asio serialport; do
  # simavr says what it loaded on stdout: not a figure.
  "$SOAK" --device avr --backend "$backend" --cycles "$AVR_CYCLES" --select "$SELECT" | grep -v '^Loaded' || status=1
done
exit $status
