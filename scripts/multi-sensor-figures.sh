#!/usr/bin/env bash
# The figures of docs/multi-sensor.md, on the simulated lab with two sensors:
#  - the three-orientation dry run (procedures/two-sensors.yaml) with both sensors, then with each
#    alone on the same lab: the wall time of each, and each sensor's constants against its
#    campaign alone, difference over the combined sigma (scripts/compare-calibrations.py);
#  - the relative rotation recovered against the simulator's mountings.
#   scripts/multi-sensor-figures.sh [OUT_DIR]        (HELMCAL=path/to/helmcal to choose the binary)
set -euo pipefail
cd "$(dirname "$0")/.."
helmcal=${HELMCAL:-build/src/app/helmcal}
config=config/simulated-two-sensors.yaml
out=${1:-$(mktemp -d /tmp/multi-sensor-XXXXXX)}
mkdir -p "$out"

# The procedure with its sensors: block replaced by the given names.
procedure_for() {
  python3 - "$@" <<'PY'
import re, sys
text = open("procedures/two-sensors.yaml").read()
names = sys.argv[1:]
block = "sensors:\n" + "".join("  %s: {}\n" % n for n in names)
text = re.sub(r"sensors:\n(  .*\n)+", block, text, count=1)
text = text.replace("name: two-sensors", "name: two-sensors-" + "-".join(names))
sys.stdout.write(text)
PY
}

for variant in "adcs boom" "adcs" "boom"; do
  tag=${variant// /-}
  procedure_for $variant > "$out/$tag.yaml"
  start=$(date +%s.%N)
  "$helmcal" run "$out/$tag.yaml" --config "$config" --yes --out "$out/run-$tag" > "$out/$tag.log" 2>&1
  end=$(date +%s.%N)
  printf '%-10s %6.1f s wall (%s)\n' "$tag" "$(python3 -c "print($end - $start)")" \
    "$(grep -o 'sweeps .*points in [0-9.]* s' "$out/$tag.log")"
done

echo "adcs in the two-sensor campaign against adcs alone:"
python3 scripts/compare-calibrations.py "$out/run-adcs/calibration.json" "$out/run-adcs-boom/sensors/adcs/calibration.json" || true
echo "boom in the two-sensor campaign against boom alone:"
python3 scripts/compare-calibrations.py "$out/run-boom/calibration.json" "$out/run-adcs-boom/sensors/boom/calibration.json" || true

echo "relative rotation against the simulator's mountings:"
python3 - "$config" "$out/run-adcs-boom/alignment.json" <<'PY'
import json, math, re, sys
# The simulator's mountings in the sensors' order (sensor -> fixture = Rz Ry Rx, degrees).
angles = [[float(v) for v in m.split(",")] for m in
          re.findall(r"mounting_rotation_deg: \[([^\]]*)\]", open(sys.argv[1]).read())]
def mm(a, b): return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
def t(a): return [[a[j][i] for j in range(3)] for i in range(3)]
def rot(rx, ry, rz):
    cx, sx, cy, sy, cz, sz = (f(math.radians(v)) for v in (rx, ry, rz) for f in (math.cos, math.sin))
    x = [[1, 0, 0], [0, cx, -sx], [0, sx, cx]]
    y = [[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]]
    z = [[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]]
    return mm(z, mm(y, x))
pair = json.load(open(sys.argv[2]))["pairs"][0]
truth = mm(t(rot(*angles[0])), rot(*angles[1]))
e = mm(t(truth), pair["rotation"])
w = [math.degrees(v) for v in ((e[2][1] - e[1][2]) / 2, (e[0][2] - e[2][0]) / 2, (e[1][0] - e[0][1]) / 2)]
print("  R_%s_%s angle %.4f deg (truth %.4f deg); error about a's x, y, z %s deg, |error| %.4f deg; 1-sigma %s deg"
      % (pair["sensor_a"], pair["sensor_b"], pair["angle_deg"],
         math.degrees(math.acos(max(-1.0, min(1.0, (truth[0][0] + truth[1][1] + truth[2][2] - 1) / 2)))),
         " ".join("%+.4f" % v for v in w), math.sqrt(sum(v * v for v in w)),
         " ".join("%.4f" % s for s in pair["sigma_deg"])))
print("  corrected fields differ by %.3f uT rms, %.3f uT at most, over %d points"
      % (pair["residual_rms_ut"], pair["residual_max_ut"], len(pair["residual_ut"])))
PY
echo "runs in $out"
