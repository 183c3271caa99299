#!/usr/bin/env bash
# The ambient figures of docs/hil.md and docs/ambient.md: `helmcal hil` on the drifting simulated
# lab (config/simulated-drifting.yaml: 0.1 uT/min and a 0.45 uT step for 30 s of every 90 s from
# 60 s on), once with `--ambient off` and once with `--ambient cancel`, both at once, each with a
# client that sets a slowly turning field at RATE_HZ (default 10) for DURATION_S (default 160, so
# that the first step comes and goes). From hil.json the tracking of the reference against the
# field asked; from hil.csv the d the sets were decided with.
#   scripts/hil-ambient-figures.sh [OUT_DIR]        (HELMCAL=path/to/helmcal to choose the binary)
set -euo pipefail
cd "$(dirname "$0")/.."
helmcal=${HELMCAL:-build/src/app/helmcal}
rate_hz=${RATE_HZ:-10}
duration_s=${DURATION_S:-160}
out=${1:-$(mktemp -d /tmp/hil-ambient-XXXXXX)}
mkdir -p "$out"

source scripts/hil-session.sh
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done' EXIT
for mode in off cancel; do
  hil_start "$out/hil-$mode.err" "$out/hil-$mode.out" --config config/simulated-drifting.yaml --ambient "$mode" \
    --listen 127.0.0.1:0 --yes --out "$out/run-$mode" --clients 1
  pids+=("$HIL_PID")
done
for mode in off cancel; do hil_wait_serving "$out/hil-$mode.err"; done
client() {  # mode
  read -r address token < <(hil_endpoint "$out/hil-$1.err")
  python3 - "$address" "$token" "$rate_hz" "$duration_s" <<'PY'
import json, math, socket, sys, time
host, port = sys.argv[1].rsplit(":", 1)
rate_hz, duration_s = float(sys.argv[3]), float(sys.argv[4])
s = socket.create_connection((host, int(port)))
s.sendall((json.dumps({"type": "hello", "token": sys.argv[2], "client": "turning", "rate_hz": rate_hz}) + "\n").encode())
start = time.monotonic()
k = 0
while time.monotonic() - start < duration_s:
    a = 0.05 * k
    field = [15 + 2 * math.cos(a), -5 + 2 * math.sin(a), 25]
    s.sendall((json.dumps({"type": "set", "id": str(k), "t_s": k / rate_hz, "field_ut": field}) + "\n").encode())
    k += 1
    time.sleep(max(0.0, start + k / rate_hz - time.monotonic()))
s.close()
PY
}
client off &
client cancel &
wait %1 %2 2>/dev/null || wait
for p in "${pids[@]}"; do wait "$p"; done
pids=()
trap - EXIT
for mode in off cancel; do
  python3 - "$mode" "$out/run-$mode" <<'PY'
import csv, json, math, sys
mode, run = sys.argv[1], sys.argv[2]
h = json.load(open(run + "/hil.json"))
d = []
# The tracking (reference's last sample while held - field asked) of the sets taken while d was
# beyond 0.3 uT (inside the step, late on the ramp) and of the others.
squares = {True: [], False: []}
for r in csv.DictReader(open(run + "/hil.csv")):
    if r["result"] != "applied" or r["ambient_x_ut"] == "nan":
        continue
    d.append(math.sqrt(sum(float(r["ambient_%s_ut" % a]) ** 2 for a in "xyz")))
    if r["reference_t_s"] != "nan":
        squares[d[-1] > 0.3].append(sum((float(r["reference_%s_ut" % a]) - float(r["field_%s_ut" % a])) ** 2 for a in "xyz"))
rms = lambda v: math.sqrt(sum(v) / len(v)) if v else float("nan")
print(f"ambient {mode:6s} tracking rms |{h['tracking_rms_norm_ut']:.4f}| uT over {h['tracked']} sets "
      f"({h['updates']} applied at {h['rate_hz']:.1f} per s, {h['refused']} refused); d at the sets up to "
      f"{max(d):.3f} uT, beyond 0.3 uT at {sum(1 for v in d if v > 0.3)} of {len(d)}")
print(f"               tracking rms over the sets with |d| beyond 0.3 uT {rms(squares[True]):.4f} uT "
      f"({len(squares[True])} sets), the others {rms(squares[False]):.4f} uT ({len(squares[False])} sets)")
PY
done
echo "folders in $out"
