#!/usr/bin/env bash
# Builds the libFuzzer targets in build-san (scripts/configure-sanitized.sh: clang, ASan + UBSan,
# the libraries instrumented for coverage; after scripts/sanitize.sh they are built already) and
# runs each for FUZZ_SECONDS (default 20). Any crash, leak or timeout input is copied into
# fuzz/regressions/<target>/ (replayed from then on by test_reliability) and the script exits 1.
# New coverage the run finds goes to build-san/corpus/<target>/, not into the tree.
#   FUZZ_SECONDS=60 scripts/fuzz.sh            all targets
#   FUZZ_SECONDS=60 scripts/fuzz.sh procedure  one target
set -euo pipefail
cd "$(dirname "$0")/.."
FUZZ_SECONDS="${FUZZ_SECONDS:-20}"
ALL_TARGETS=(bridge_line reference_line register_codec dataset_csv procedure lab_config hil_message)
[ $# -gt 0 ] && TARGETS=("$@") || TARGETS=("${ALL_TARGETS[@]}")

source scripts/configure-sanitized.sh
BUILD="$BUILD_SAN"
cmake --build "$BUILD" -j"$(nproc)" --target $(printf 'fuzz_%s ' "${TARGETS[@]}")

found=0
for t in "${TARGETS[@]}"; do
  work="$BUILD/corpus/$t"
  artifacts="$BUILD/artifacts/$t"
  mkdir -p "$work" "$artifacts" "fuzz/regressions/$t"
  rm -f "$artifacts"/*
  echo "== fuzz_$t for ${FUZZ_SECONDS}s"
  status=0
  # -max_len: the line assembler never hands over more than 4096 bytes; 8 KiB covers a few lines.
  # -timeout: any single input slower than 10 s is a hang.
  "$BUILD/fuzz/fuzz_$t" -max_total_time="$FUZZ_SECONDS" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" "$work" "fuzz/corpus/$t" "fuzz/regressions/$t" \
    >"$BUILD/fuzz-$t.log" 2>&1 || status=$?
  grep -E "^stat::number_of_executed_units|^stat::new_units_added" "$BUILD/fuzz-$t.log" | tr '\n' ' ' || true
  echo
  shopt -s nullglob
  crashes=("$artifacts"/crash-* "$artifacts"/leak-* "$artifacts"/timeout-* "$artifacts"/oom-* "$artifacts"/slow-unit-*)
  shopt -u nullglob
  if [ "$status" -ne 0 ] || [ "${#crashes[@]}" -gt 0 ]; then
    found=1
    echo "!! fuzz_$t found a problem (exit $status); log: $BUILD/fuzz-$t.log"
    grep -E "ERROR|runtime error|unexpected exception|fuzz target" "$BUILD/fuzz-$t.log" | head -5 || true
    for c in "${crashes[@]}"; do
      cp "$c" "fuzz/regressions/$t/"
      echo "   kept fuzz/regressions/$t/$(basename "$c")"
    done
  fi
done
exit "$found"
