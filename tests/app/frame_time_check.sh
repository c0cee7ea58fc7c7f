#!/usr/bin/env bash
# frame_time_check.sh MAGCONE LIMIT_MS [RUNS]: renders 120 frames at 1280x720 under Xvfb with
# 60 s of 100 Hz history in every plot (--advance 60, paused so the history stays full, and a
# 60 s plot window so every plot draws all of it), RUNS times (default 3), and prints the
# mean CPU time per frame of the app's thread (--stats) of each run, then their min and
# median. Fails unless the min is under LIMIT_MS: CPU time of the app's own thread does not
# count what else the machine runs, and interference only adds time, so the fastest run is
# the app's. LIMIT_MS "-" asserts nothing (the smoke run of scripts/test).
set -uo pipefail
magcone=$1 limit=$2 runs=${3:-3}
means=()
for ((i = 1; i <= runs; ++i)); do
  out=$(xvfb-run -a -s "-screen 0 1280x720x24" "$magcone" --headless --size 1280x720 --frames 120 \
        --advance 60 --paused --window 60 --stats 2>&1) || { echo "$out"; echo "FAIL: magcone exited non-zero"; exit 1; }
  echo "$out"
  mean=$(echo "$out" | sed -n 's/^frame time: mean \([0-9.]*\) ms, max .*/\1/p')
  [ -n "$mean" ] || { echo "FAIL: no 'frame time: mean X ms' line"; exit 1; }
  means+=("$mean")
done
printf '%s\n' "${means[@]}" | sort -g | awk -v l="$limit" -v n="$runs" '
  { v[NR] = $1 }
  END {
    med = (n % 2) ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2
    printf "frame time over %d runs: min %.3f ms, median %.3f ms (CPU time of the app thread per frame)\n", n, v[1], med
    if (l == "-") exit 0
    if (v[1] + 0 < l + 0) { printf "ok: min %.3f ms < %s ms\n", v[1], l; exit 0 }
    printf "FAIL: min %.3f ms >= %s ms\n", v[1], l; exit 1
  }'
