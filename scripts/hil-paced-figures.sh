#!/usr/bin/env bash
# The paced-lab figures of docs/hil.md: `helmcal hil` on a lab whose links are paced (default the
# simulated Riden lab, config/simulated-riden.yaml: three RD6006 on their own RTU links and a
# relay board), and a client that sends SETS fields (default 40) at the budget `hil` prints (or at
# RATE_HZ), each a small step around a field whose currents keep their signs (no polarity relay
# moves), then leaves. Prints the budget and, from hil.json, the latency from a set received to the
# last write answered (p50, p99, max), to the reply, the settled first set, and the rate kept.
#   scripts/hil-paced-figures.sh [OUT_DIR]   (HELMCAL=path/to/helmcal, CONFIG=lab.yaml, SETS=N, RATE_HZ=R)
set -euo pipefail
cd "$(dirname "$0")/.."
helmcal=${HELMCAL:-build/src/app/helmcal}
config=${CONFIG:-config/simulated-riden.yaml}
sets=${SETS:-40}
out=${1:-$(mktemp -d /tmp/hil-paced-XXXXXX)}
mkdir -p "$out"

source scripts/hil-session.sh
hil_start "$out/hil.err" "$out/hil.out" --config "$config" --listen 127.0.0.1:0 --yes --out "$out/run" --clients 1
hil=$HIL_PID
trap 'kill $hil 2>/dev/null || true' EXIT
hil_wait_serving "$out/hil.err"
grep "update budget" "$out/hil.err"
budget=$(sed -n 's/.*update budget \([0-9.]*\) per s.*/\1/p' "$out/hil.err" | head -n 1)
rate=${RATE_HZ:-$budget}
read -r address token < <(hil_endpoint "$out/hil.err")

python3 - "$address" "$token" "$rate" "$sets" <<'PY'
import json, math, socket, sys, time
host, port = sys.argv[1].rsplit(":", 1)
rate_hz, sets = float(sys.argv[3]), int(sys.argv[4])
s = socket.create_connection((host, int(port)))
f = s.makefile("r")
def send(m):
    s.sendall((json.dumps(m) + "\n").encode())
def reply():
    while True:
        m = json.loads(f.readline())
        if m["type"] in ("applied", "error"):
            return m
send({"type": "hello", "token": sys.argv[2], "client": "paced", "rate_hz": rate_hz})
json.loads(f.readline())  # the hello's answer
# Around 30 uT on each axis against the simulated Earth field (20, 1.5, 43.5) uT: x and y need
# positive currents, z negative, each far from zero, so no relay moves; 0.3 uT steps.
# The first set ramps from zero and sets the relays, which takes its own time: the pace counts from
# its answer.
refused, start = 0, None
for k in range(sets):
    if start is not None:
        time.sleep(max(0.0, start + k / rate_hz - time.monotonic()))
    b = [30 + 0.3 * math.sin(0.5 * k), 30 + 0.3 * math.cos(0.5 * k), 30 - 0.3 * math.sin(0.5 * k)]
    send({"type": "set", "id": str(k), "t_s": k / rate_hz, "field_ut": b})
    if reply()["type"] != "applied":
        refused += 1
    if start is None:
        start = time.monotonic() - 1 / rate_hz
took_s = time.monotonic() - (start + 1 / rate_hz)
print("client: %d sets at %.2f per s asked, %d refused; after the first, %d sets in %.2f s: %.2f per s kept"
      % (sets, rate_hz, refused, sets - 1, took_s, (sets - 1) / took_s))
s.close()
PY
wait $hil
trap - EXIT
python3 - "$out/run/hil.json" <<'PY'
import json, sys
h = json.load(open(sys.argv[1]))
print("budget %.1f per s; rate kept %.2f per s; latency p50 %.1f ms, p99 %.1f ms, max %.1f ms (to the last write), "
      "p99 %.1f ms to the reply; %d settled set(s), at most %.0f ms" % (h["budget_hz"], h["rate_hz"], h["latency_p50_ms"],
      h["latency_p99_ms"], h["latency_max_ms"], h["reply_p99_ms"], h["settled_sets"], h["settled_max_ms"]))
PY
echo "run folder: $out/run"
