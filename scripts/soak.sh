#!/usr/bin/env bash
# Soak: a long dry run (SOAK_POINTS points, default 2000, over four orientations) against a
# `helmcal simulate` process with random faults at a modest rate (Modbus replies dropped or late,
# serial noise and cut lines). Samples the run process's RSS (/proc/PID/status VmRSS) and open
# file descriptors (/proc/PID/fd) every SOAK_PERIOD_S seconds into build-rel/soak/samples.csv and
# prints the summary docs/reliability.md quotes. Exit 1 if the run fails, RSS grows by more than
# SOAK_MAX_RSS_GROWTH_KB during the sweeps (after the first tenth, before the final twentieth:
# combine, calibrate, report), or the fd count grows during them.
#   scripts/soak.sh [HELMCAL_BINARY]     (default build-rel/src/app/helmcal)
set -euo pipefail
cd "$(dirname "$0")/.."
HELMCAL="${1:-build-rel/src/app/helmcal}"
POINTS="${SOAK_POINTS:-2000}"
PERIOD="${SOAK_PERIOD_S:-1}"
MAX_GROWTH_KB="${SOAK_MAX_RSS_GROWTH_KB:-4096}"
OUT="${SOAK_DIR:-build-rel/soak}"
rm -rf "$OUT" && mkdir -p "$OUT"
per_sweep=$((POINTS / 4))

python3 - "$OUT" "$per_sweep" "$PWD" <<'PY'
import sys, yaml
out, n, root = sys.argv[1], int(sys.argv[2]), sys.argv[3]
c = yaml.safe_load(open(f"{root}/config/simulated.yaml"))
c["supply"]["register_map"] = f"{root}/config/presets/simulated-supply.yaml"
c["supply"]["limits"]["max_slew_a_per_s"] = 500
c["sensor"]["rate_hz"] = 500
s = c["simulation"]
s["sensor"]["rate_hz"] = 500
s["reference"]["rate_hz"] = 50
s["supply"]["slew_a_per_s"] = 2000
# Modest random faults: about one Modbus request in 200 dropped or late, one serial line in 100
# noisy or cut. Each must be absorbed by retry, checksum and skip.
s["faults"]["modbus"] = {"drop_probability": 0.005, "late_probability": 0.005, "late_ms": 250,
                         "exception_probability": 0}
s["sensor"]["faults"].update({"garbage_probability": 0.01, "partial_probability": 0.01})
s["reference"]["faults"].update({"garbage_probability": 0.01, "partial_probability": 0.01})
yaml.safe_dump(c, open(f"{out}/sim.yaml", "w"), sort_keys=False)
sweep = {"points": n, "samples": 1, "settle_s": 0, "sample_timeout_s": 1.0}
steps = [{"earth_field": {"current_a": 0.5, "samples": 4, "settle_s": 0.05, "verify_ut": [[0, 0, 0]]}}]
for o in ["initial", "z180", "y180", "x180"]:
    steps.append({"prompt": {"message": f"orientation {o}", "orientation": o}})
    steps.append({"sweep": dict(sweep, orientation=o)})
steps += [{"combine": {"use": "four_orientation_average"}}, "calibrate"]
yaml.safe_dump({"metadata": {"name": "soak"}, "steps": steps}, open(f"{out}/soak.yaml", "w"), sort_keys=False)
PY

"$HELMCAL" simulate --config "$OUT/sim.yaml" --write-config "$OUT/lab.yaml" --endpoints "$OUT/endpoints.json" \
  >"$OUT/simulate.log" 2>&1 &
sim_pid=$!
trap 'kill -INT $sim_pid 2>/dev/null || true; wait $sim_pid 2>/dev/null || true' EXIT
for _ in $(seq 200); do [ -s "$OUT/endpoints.json" ] && break; sleep 0.1; done
[ -s "$OUT/endpoints.json" ] || { echo "simulator did not start"; cat "$OUT/simulate.log"; exit 1; }

start=$(date +%s.%N)
"$HELMCAL" run "$OUT/soak.yaml" --config "$OUT/lab.yaml" --out "$OUT/run" --yes </dev/null >"$OUT/run.log" 2>&1 &
run_pid=$!
echo "t_s,rss_kb,fds" >"$OUT/samples.csv"
while kill -0 "$run_pid" 2>/dev/null; do
  rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$run_pid/status" 2>/dev/null || true)
  fds=$(ls "/proc/$run_pid/fd" 2>/dev/null | wc -l || true)
  [ -n "$rss" ] && echo "$(echo "$(date +%s.%N) - $start" | bc),$rss,$fds" >>"$OUT/samples.csv"
  sleep "$PERIOD"
done
status=0
wait "$run_pid" || status=$?
end=$(date +%s.%N)

python3 - "$OUT" "$status" "$(echo "$end - $start" | bc)" "$MAX_GROWTH_KB" <<'PY'
import csv, sys, re
out, status, wall, max_growth = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
rows = [(float(r["t_s"]), int(r["rss_kb"]), int(r["fds"])) for r in csv.DictReader(open(f"{out}/samples.csv")) if int(r["fds"]) > 0]  # 0: the process was exiting
lines = [l for l in open(f"{out}/run/measurements.csv") if l.strip() and not l.startswith("#")][1:] if status == 0 else []
# The campaign proper: after the first tenth (start-up, Earth field) and before the last
# twentieth (combine, calibrate and the report, whose working memory is freed at exit).
warm = rows[max(1, len(rows) // 10): len(rows) - max(1, len(rows) // 20)] or rows
rss_growth = warm[-1][1] - warm[0][1] if warm else 0
fds = [r[2] for r in warm]
print(f"exit {status}, wall {wall:.1f} s, {len(lines)} measurement rows, {len(rows)} samples")
print(f"RSS after warm-up: first {warm[0][1]} kB, last {warm[-1][1]} kB, max {max(r[1] for r in warm)} kB, growth {rss_growth} kB")
print(f"open fds after warm-up: min {min(fds)}, max {max(fds)}, first {fds[0]}, last {fds[-1]}")
print(f"whole run: RSS max {max(r[1] for r in rows)} kB, fds max {max(r[2] for r in rows)}")
ok = status == 0 and rss_growth <= max_growth and max(fds) <= fds[0]
print("soak:", "PASS" if ok else "FAIL")
sys.exit(0 if ok else 1)
PY
