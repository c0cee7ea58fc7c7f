#!/usr/bin/env bash
# Wasm against native run time of magcone-cli on the same scenario (the tumble preset for
# DURATION simulated seconds at 100 Hz), best of three wall times each, node's start-up
# included. Prints both and the ratio; fails when the ratio exceeds MAX_RATIO.
# usage: cli_speed_ratio.sh NATIVE_CLI WASM_CLI_JS MAX_RATIO [DURATION_S]
set -euo pipefail
native=$1 wasm=$2 max=$3 duration=${4:-12000}
args=(run --preset tumble --set "duration_s=$duration" --quiet)
best() {
  local b="" t0 t1 dt i
  for i in 1 2 3; do
    t0=$(date +%s.%N)
    "$@" "${args[@]}" >/dev/null
    t1=$(date +%s.%N)
    dt=$(python3 -c "print($t1 - $t0)")
    if [ -z "$b" ] || python3 -c "import sys; sys.exit(0 if $dt < $b else 1)"; then b=$dt; fi
  done
  echo "$b"
}
tn=$(best "$native")
tw=$(best node --no-experimental-fetch "$wasm")
python3 - "$tn" "$tw" "$max" "$duration" <<'PY'
import sys
tn, tw, mx, d = map(float, sys.argv[1:])
steps = int(d * 100)
print(f"magcone-cli run, tumble, {steps} steps: native {tn:.2f} s ({steps / tn / 1e6:.2f} M steps/s), "
      f"Wasm under node {tw:.2f} s ({steps / tw / 1e6:.2f} M steps/s); ratio {tw / tn:.2f} (target <= {mx:g})")
sys.exit(0 if tw / tn <= mx else 1)
PY
