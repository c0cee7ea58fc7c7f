#!/usr/bin/env bash
# frame_time_check.sh MAGCONE LIMIT_MS: renders 120 frames at 1280x720 under Xvfb with 60 s
# of 100 Hz history in every plot (--advance 60, paused so the history stays full, and a
# 60 s plot window so every plot draws all of it) and
# fails unless the mean CPU frame time that --stats prints is under LIMIT_MS.
set -uo pipefail
magcone=$1 limit=$2
out=$(xvfb-run -a -s "-screen 0 1280x720x24" "$magcone" --headless --size 1280x720 --frames 120 \
      --advance 60 --paused --window 60 --stats 2>&1) || { echo "$out"; echo "FAIL: magcone exited non-zero"; exit 1; }
echo "$out"
mean=$(echo "$out" | sed -n 's/^frame time: mean \([0-9.]*\) ms, max .*/\1/p')
[ -n "$mean" ] || { echo "FAIL: no 'frame time: mean X ms' line"; exit 1; }
awk -v m="$mean" -v l="$limit" 'BEGIN { if (m + 0 < l + 0) { print "ok: mean " m " ms < " l " ms"; exit 0 } print "FAIL: mean " m " ms >= " l " ms"; exit 1 }'
