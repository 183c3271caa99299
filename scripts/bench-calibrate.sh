#!/usr/bin/env bash
# Times the whole `helmcal calibrate` process on a 1e5-sample file (the goal: at most 0.1 s).
# Usage: scripts/bench-calibrate.sh [BUILD] [RUNS]   (default build-rel, 10 runs; configure it
# with -DCMAKE_BUILD_TYPE=Release). Prints each run's wall time and the median.
# The data: 25000 points on the sphere at 60 uT, 4 samples each, through a sensor with offsets,
# scale errors and noise (awk, seeded: the same file every time).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build-rel}"
RUNS="${2:-10}"
cmake --build "$BUILD" -j2 --target helmcal >/dev/null
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
awk 'BEGIN {
  srand(1);
  print "# 1e5 simulated samples, 60 uT, made by scripts/bench-calibrate.sh";
  print "point,x,y,z";
  pi = 3.141592653589793;
  for (p = 0; p < 25000; ++p) {
    u = 2 * rand() - 1; phi = 2 * pi * rand(); s = sqrt(1 - u * u);
    bx = 60 * s * cos(phi); by = 60 * s * sin(phi); bz = 60 * u;
    for (k = 0; k < 4; ++k) {
      n1 = 0.05 * (rand() + rand() + rand() - 1.5); n2 = 0.05 * (rand() + rand() + rand() - 1.5);
      n3 = 0.05 * (rand() + rand() + rand() - 1.5);
      printf "%d,%.6f,%.6f,%.6f\n", p, 1.04 * bx + 0.01 * by + 3.1 + n1, 0.97 * by - 2.2 + n2, 1.02 * bz + 0.02 * bx + 1.4 + n3;
    }
  }
}' >"$work/data.csv"
times=()
for ((i = 0; i < RUNS; ++i)); do
  start=$(date +%s%N)
  rc=0
  "$BUILD/src/app/helmcal" calibrate "$work/data.csv" --field-ut 60 --out "$work" >/dev/null || rc=$?
  end=$(date +%s%N)
  # 0 accepted, 1 rejected: both did the whole job; anything else is not a figure.
  if ((rc > 1)); then echo "helmcal calibrate failed (exit $rc)" >&2; exit 1; fi
  times+=("$(( (end - start) / 1000000 ))")
done
# CPU time of one more run: under a loaded machine the wall time is mostly waiting for a core.
/usr/bin/time -f "one more run: %e s wall, %U s user, %S s sys" \
  "$BUILD/src/app/helmcal" calibrate "$work/data.csv" --field-ut 60 --out "$work" >/dev/null || true
echo "helmcal calibrate, 1e5 samples, ${RUNS} runs, wall ms: ${times[*]}"
printf '%s\n' "${times[@]}" | sort -n | awk '{ t[NR] = $1 } END { printf "median %d ms\n", t[int((NR + 1) / 2)] }'
