#!/usr/bin/env bash
# The figures of docs/hil.md, on the default simulated lab (Modbus TCP on loopback, started in the
# `helmcal hil` process):
#  - the B-dot example (examples/hil_bdot.py) at RATE_HZ (default 50) through the cage: its loop
#    rate and detumble, and from hil.json the latency from a set received to the supply's last
#    write done and its statuses read (p50, p99, max) and the tracking of the reference against the field asked;
#  - a client that sets a field and goes silent: from hil.json, how long after its last message the
#    coils were at zero (hil.client_timeout_ms included).
#   scripts/hil-figures.sh [OUT_DIR]        (HELMCAL=path/to/helmcal to choose the binary; CONFIG=lab.yaml)
set -euo pipefail
cd "$(dirname "$0")/.."
helmcal=${HELMCAL:-build/src/app/helmcal}
rate_hz=${RATE_HZ:-50}
out=${1:-$(mktemp -d /tmp/hil-figures-XXXXXX)}
mkdir -p "$out"
config_args=()
[ -n "${CONFIG:-}" ] && config_args=(--config "$CONFIG")

source scripts/hil-session.sh
hil_start "$out/hil.err" "$out/hil.out" "${config_args[@]}" --listen 127.0.0.1:0 --yes --out "$out/run" --clients 2
hil=$HIL_PID
trap 'kill $hil 2>/dev/null || true' EXIT
hil_wait_serving "$out/hil.err"
grep "update budget" "$out/hil.err"
read -r address token < <(hil_endpoint "$out/hil.err")

python3 examples/hil_bdot.py "$address" "$token" --rate-hz "$rate_hz" --duration-s 60 | tail -n 1
python3 - "$address" "$token" <<'PY'
import json, socket, sys, time
host, port = sys.argv[1].rsplit(":", 1)
s = socket.create_connection((host, int(port)))
s.sendall((json.dumps({"type": "hello", "token": sys.argv[2], "client": "silent"}) + "\n").encode())
s.sendall((json.dumps({"type": "set", "id": "1", "t_s": 0, "field_ut": [20, -10, 30]}) + "\n").encode())
time.sleep(3)  # silent: the server drops it after hil.client_timeout_ms
s.close()
PY
wait $hil
trap - EXIT
python3 - "$out/run/hil.json" <<'PY'
import json, sys
h = json.load(open(sys.argv[1]))
print("budget %.1f per s; latency p50 %.2f ms, p99 %.2f ms, max %.2f ms (to the last write; %.2f ms p99 to the reply); "
      "%d settled sets, at most %.2f ms; B-dot loop %.1f sets per s; tracking rms "
      "%s uT, |%.4f| uT over %d sets" % (h["budget_hz"], h["latency_p50_ms"], h["latency_p99_ms"], h["latency_max_ms"],
      h["reply_p99_ms"], h["settled_sets"], h["settled_max_ms"], h["rate_hz"], ", ".join("%.4f" % v for v in h["tracking_rms_ut"]), h["tracking_rms_norm_ut"], h["tracked"]))
for t in h["timeouts"]:
    print("client %d silent: coils at zero %.3f s after its last message (timeout %d ms)" % (t["client"], t["zero_after_s"], h["client_timeout_ms"]))
PY
# The tracking again over the reference samples that began at least one coil L/R (5 ms on the
# default simulated lab) after their set was written: a sample sooner than that was measured under
# the field before it, the coils still on their way.
python3 - "$out/run/hil.csv" <<'PY'
import csv, math, sys
squares = []
for r in csv.DictReader(open(sys.argv[1])):
    if r["result"] != "applied" or r["reference_t_s"] == "nan":
        continue
    if float(r["reference_t_s"]) - float(r["applied_t_s"]) < 0.005:
        continue
    squares.append(sum((float(r["reference_%s_ut" % a]) - float(r["field_%s_ut" % a])) ** 2 for a in "xyz"))
if squares:
    print("tracking over samples 5 ms or more after their set: |%.4f| uT rms over %d sets" % (math.sqrt(sum(squares) / len(squares)), len(squares)))
PY
echo "run folder: $out/run"
