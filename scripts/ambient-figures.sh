#!/usr/bin/env bash
# The figures of docs/ambient.md: the four-orientation campaign on the quiet simulated lab, and on
# the drifting one (config/simulated-drifting.yaml: 0.1 uT/min, a 0.45 uT step for 30 s of every
# 90 s) with `ambient: off` (recorded, not judged), with `ambient: watch` (the default there) and
# with `ambient: cancel`: each one's after std over its noise floor, its verdict, its constants
# against the quiet run's (scripts/compare-calibrations.py), what the monitor recorded (d over the
# campaign, the points the watch flagged), and the points cancel measured again.
# `reference`: the quiet run, then the drifting lab with the reference as its monitor
# (config/simulated-drifting-reference-monitor.yaml) under `ambient: watch` and `ambient: cancel`.
# `playback`: a 10-minute orbit (ISS, 1 Hz, LVLH) played on the drifting lab with `ambient: off`
# and with `ambient: cancel`, both at once, and the tracking rms of each (playback.json).
#   scripts/ambient-figures.sh [OUT_DIR] [campaigns|reference|playback|all]   (default campaigns;
#                                             HELMCAL=path/to/helmcal to choose the binary)
set -euo pipefail
cd "$(dirname "$0")/.."
helmcal=${HELMCAL:-build/src/app/helmcal}
out=${1:-$(mktemp -d /tmp/ambient-XXXXXX)}
what=${2:-campaigns}
case "$what" in campaigns|reference|playback|all) ;; *)
  echo "ambient-figures.sh: the second argument is campaigns, reference, playback or all (got $what)" >&2; exit 2 ;;
esac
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

campaigns() {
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
}

reference() {
procedure_with cancel > "$out/cancel.yaml"
run quiet config/simulated.yaml procedures/four-orientation.yaml
run refwatch config/simulated-drifting-reference-monitor.yaml procedures/four-orientation.yaml
run refcancel config/simulated-drifting-reference-monitor.yaml "$out/cancel.yaml"
echo "drifting, the reference as the monitor (ambient: cancel) against quiet:"
python3 scripts/compare-calibrations.py "$out/run-quiet/calibration.json" "$out/run-refcancel/calibration.json" || true
echo "points cancel measured again: $(grep -c 'measured again with the ambient change' "$out/run-refcancel/campaign.log" || true)"
}

playback() {
# The playback: a 10-minute orbit (ISS, 1 Hz, LVLH) on the drifting lab, with `ambient: off` and
# with `ambient: cancel`; the tracking rms (reference at the centre less the target) of each.
playback_with() {  # mode
  cat <<YAML
metadata: {name: orbit-ambient-$1}
ambient: $1
steps:
  - check
  - earth_field
  - playback: {profile: "$out/orbit10.csv"}
YAML
}
printf '%s\n%s\n' "1 25544U 98067A   18304.35926896  .00001207  00000-0  25703-4 0  9995" \
  "2 25544  51.6420  60.1332 0004268 356.0118  61.1534 15.53880871139693" > "$out/iss.tle"
"$helmcal" orbit --tle "$out/iss.tle" --start 2018-10-31T09:00:00Z --duration-s 600 --step-s 1 --attitude lvlh \
  --out "$out/orbit10.csv" > /dev/null
for mode in off cancel; do
  playback_with $mode > "$out/playback-$mode.yaml"
  "$helmcal" run "$out/playback-$mode.yaml" --config config/simulated-drifting.yaml --yes --out "$out/run-playback-$mode" \
    > "$out/playback-$mode.log" 2>&1 &
done
wait
for mode in off cancel; do
  python3 - "$mode" "$out/run-playback-$mode" <<'PY'
import json, sys
mode, run = sys.argv[1], sys.argv[2]
p = json.load(open(run + "/playback.json"))
print(f"playback, ambient: {mode:6s} tracking rms {p['tracking_rms_ut']:.4f} uT; "
      f"ambient drift over it {p['ambient_drift_norm_ut']:.3f} uT")
PY
  echo "  updates set again: $(grep -c 'set again with the ambient change' "$out/run-playback-$mode/campaign.log" || true)"
done
}

case "$what" in
  campaigns) campaigns ;;
  reference) reference ;;
  playback) playback ;;
  all) campaigns; reference; playback ;;
esac
echo "folders in $out"
