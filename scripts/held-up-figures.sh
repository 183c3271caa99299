#!/usr/bin/env bash
# A playback on the simulated lab while helmcal's process is stopped (SIGSTOP, as Ctrl-Z does)
# for HOLD_S seconds at random moments, STOPS times: whether a sample wait the process slept through
# is reported as a stalled stream (docs/reliability.md, "Flush and read").
# The simulated supply's watchdog (1 s) is set to 6 s in a copy of the lab config, so that the
# stops do not trip it: with its own 1 s, any stop over a second ends the run with "watchdog
# expired", the coils off, which is that safety working and hides what this measures.
#   scripts/held-up-figures.sh [OUT_DIR] [STOPS] [HOLD_S]   (default: a new /tmp folder, 20, 2.5;
#                                            HELMCAL=path/to/helmcal to choose the binary)
set -euo pipefail
cd "$(dirname "$0")/.."
helmcal=${HELMCAL:-build/src/app/helmcal}
out=${1:-$(mktemp -d /tmp/held-up-XXXXXX)}
stops=${2:-20}
hold_s=${3:-2.5}
mkdir -p "$out"
rm -rf "$out/config" "$out/run"
cp -r config "$out/config"
sed -i 's|^  register_map: presets/simulated-supply.yaml$|&\n  watchdog: {timeout_ms: 6000}|' "$out/config/simulated.yaml"
grep -q 'timeout_ms: 6000' "$out/config/simulated.yaml" || { echo "held-up-figures.sh: could not set the watchdog" >&2; exit 1; }
printf '%s\n%s\n' "1 25544U 98067A   18304.35926896  .00001207  00000-0  25703-4 0  9995" \
  "2 25544  51.6420  60.1332 0004268 356.0118  61.1534 15.53880871139693" > "$out/iss.tle"
"$helmcal" orbit --tle "$out/iss.tle" --start 2018-10-31T09:00:00Z --duration-s 600 --step-s 1 --attitude lvlh \
  --out "$out/orbit10.csv" > /dev/null

# 601 updates at ten times the profile's pace: a minute.
"$helmcal" play "$out/orbit10.csv" --config "$out/config/simulated.yaml" --speed 10 --yes --out "$out/run" \
  > "$out/play.log" 2>&1 &
pid=$!
sleep 8  # past the earth_field step, into the updates
n=0
while [ "$n" -lt "$stops" ] && kill -0 "$pid" 2> /dev/null; do
  sleep "$(python3 -c 'import random; print(round(random.uniform(0.5, 2.0), 3))')"
  kill -STOP "$pid" 2> /dev/null || break
  n=$((n + 1))
  sleep "$hold_s"
  kill -CONT "$pid" 2> /dev/null || true
done
status=0
wait "$pid" || status=$?
rows=$(($(wc -l < "$out/run/playback.csv") - 1))
echo "helmcal play: exit $status after $n stops of $hold_s s; $rows of 601 updates in playback.csv"
grep -m1 'failed:' "$out/play.log" || true
