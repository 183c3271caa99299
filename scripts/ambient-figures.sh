#!/usr/bin/env bash
# The figures of docs/ambient.md: the four-orientation campaign on the quiet simulated lab, and on
# the drifting one (config/simulated-drifting.yaml: 0.1 uT/min, a 0.45 uT step for 30 s of every
# 90 s) with `ambient: off` (recorded, not judged), with `ambient: watch` (the default there) and
# with `ambient: cancel`: each one's after std over its noise floor, its verdict, its constants
# against the quiet run's (scripts/compare-calibrations.py), what the monitor recorded (d over the
# campaign, the points the watch flagged), and the points cancel measured again.
#   scripts/ambient-figures.sh [OUT_DIR]        (HELMCAL=path/to/helmcal to choose the binary)
set -euo pipefail
cd "$(dirname "$0")/.."
helmcal=${HELMCAL:-build/src/app/helmcal}
out=${1:-$(mktemp -d /tmp/ambient-XXXXXX)}
mkdir -p "$out"

# four-orientation.yaml with an ambient: key and its own name.
procedure_with() {
  python3 - "$1" <<'PY'
import sys
text = open("procedures/four-orientation.yaml").read()
text = text.replace("steps:", "ambient: %s\nsteps:" % sys.argv[1], 1)
sys.stdout.write(text)
PY
}

run() {  # tag config procedure
  start=$(date +%s.%N)
  "$helmcal" run "$3" --config "$2" --yes --out "$out/run-$1" > "$out/$1.log" 2>&1 || true
  end=$(date +%s.%N)
  python3 - "$1" "$out/run-$1" "$(python3 -c "print($end - $start)")" <<'PY'
import json, sys
tag, run, wall = sys.argv[1], sys.argv[2], float(sys.argv[3])
c = json.load(open(run + "/calibration.json"))
after = c["metrics"]["after"]["std_ut"]
print(f"{tag:10s} after std {after:.4f} uT, noise floor {c['noise_floor_ut']:.4f} uT, "
      f"ratio {after / c['noise_floor_ut']:.3f}; verdict {'accepted' if c['accepted'] else 'REJECTED'}; "
      f"{wall:.0f} s wall")
for r in c["reasons"]:
    print("           reason:", r)
PY
}

procedure_with off > "$out/off.yaml"
procedure_with cancel > "$out/cancel.yaml"
run quiet config/simulated.yaml procedures/four-orientation.yaml
run off config/simulated-drifting.yaml "$out/off.yaml"
run watch config/simulated-drifting.yaml procedures/four-orientation.yaml
run cancel config/simulated-drifting.yaml "$out/cancel.yaml"

echo "drifting (ambient: off) against quiet:"
python3 scripts/compare-calibrations.py "$out/run-quiet/calibration.json" "$out/run-off/calibration.json" || true

echo "drifting (ambient: cancel) against quiet:"
python3 scripts/compare-calibrations.py "$out/run-quiet/calibration.json" "$out/run-cancel/calibration.json" || true
echo "points cancel measured again: $(grep -c 'measured again with the ambient change' "$out/run-cancel/campaign.log" || true)"

echo "what the monitor recorded (watch run):"
python3 - "$out/run-watch/measurements.csv" <<'PY'
import csv, math, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#"))]
seen, d, spread = set(), [], []
for r in rows:
    key = (r["orientation"], r["point"])
    if key in seen or not r["ambient_x_ut"]:
        continue
    seen.add(key)
    d.append(math.sqrt(sum(float(r["ambient_%s_ut" % a]) ** 2 for a in "xyz")))
    spread.append(float(r["ambient_spread_ut"]))
flagged = sum(1 for a, s in zip(d, spread) if a > 0.3 or s > 0.3)
print(f"{len(d)} points; |d| up to {max(d):.3f} uT, within a point up to {max(spread):.3f} uT; "
      f"{flagged} flagged at 0.3 uT ({sum(1 for a in d if a > 0.3)} by |d|, {sum(1 for s in spread if s > 0.3)} by "
      f"movement)")
PY
echo "folders in $out"
