# Sourced by the hil figure scripts (hil-figures.sh, hil-paced-figures.sh, hil-ambient-figures.sh):
# `helmcal hil` in the background and the endpoint it prints. Needs $helmcal.
#   hil_start ERR OUT ARG...   starts `$helmcal hil ARG...` (stdout to OUT, stderr to ERR); its pid
#                              is $HIL_PID
#   hil_wait_serving ERR       waits up to 120 s for "serving on" in ERR; 1 if it never came
#   hil_endpoint ERR           prints "ADDRESS TOKEN" from ERR

hil_start() {
  local err=$1 out=$2
  shift 2
  "$helmcal" hil "$@" > "$out" 2> "$err" &
  HIL_PID=$!
}

hil_wait_serving() {
  for _ in $(seq 1 1200); do
    grep -q "helmcal hil: serving on" "$1" && return 0
    sleep 0.1
  done
  echo "helmcal hil did not start serving within 120 s: see $1" >&2
  return 1
}

hil_endpoint() {
  sed -n 's/.*listening on \([^ ]*\) (token \([0-9a-f]*\)).*/\1 \2/p' "$1"
}
