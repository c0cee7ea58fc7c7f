#!/usr/bin/env bash
# The real magcone binary in headless mode under Xvfb (ctest runs one case per call):
#   headless_test.sh render MAGCONE PNGCHECK OUTDIR NAME [magcone args...]
#       renders 1280x720 frames, fails on a non-zero exit or a GL error on stderr, then
#       checks the PNG's pixels: every panel region holds many colours, and the colours of
#       the cone and the Earth field (in the scene, right of the legend) and of the plotted
#       truth and estimate are present.
#   headless_test.sh expect MAGCONE RC PATTERN [magcone args...]
#       expects exit code RC and PATTERN (grep -E) on stderr; with RC 4 it runs with no
#       DISPLAY (no GL context), otherwise under Xvfb.
set -uo pipefail
mode=$1; shift
xvfb=(xvfb-run -a -s "-screen 0 1280x720x24")

case "$mode" in
render)
  magcone=$1 pngcheck=$2 outdir=$3 name=$4; shift 4
  mkdir -p "$outdir"
  png="$outdir/$name.png"
  rm -f "$png"
  err=$(mktemp)
  "${xvfb[@]}" "$magcone" --headless --size 1280x720 --screenshot "$png" "$@" 2>"$err"
  rc=$?
  cat "$err" >&2
  if [ $rc -ne 0 ]; then echo "FAIL: magcone exited $rc" >&2; rm -f "$err"; exit 1; fi
  if grep -qi "GL error" "$err"; then echo "FAIL: GL errors reported" >&2; rm -f "$err"; exit 1; fi
  rm -f "$err"
  # Regions as fractions of 1280x720 (app_layout.cpp: controls 27 % wide; top row 56 %).
  exec "$pngcheck" "$png" --size 1280x720 \
    --region controls 0.00 0.00 0.26 0.94 40 \
    --region view3d   0.28 0.00 0.69 0.53 60 \
    --region side     0.71 0.00 1.00 0.53 30 \
    --region plots    0.28 0.56 1.00 0.94 60 \
    --region status   0.00 0.96 1.00 1.00 8 \
    --region scene    0.42 0.10 0.69 0.48 30 \
    --colour cone   80 200 230 scene 80 \
    --colour earth  220 90 230 scene 15 \
    --colour truth  90 200 90 plots 150 \
    --colour filter 70 150 255 plots 150
  ;;
expect)
  magcone=$1 want=$2 pattern=$3; shift 3
  err=$(mktemp)
  if [ "$want" = 4 ]; then
    env -u DISPLAY -u WAYLAND_DISPLAY "$magcone" "$@" 2>"$err"
  else
    "${xvfb[@]}" "$magcone" "$@" 2>"$err"
  fi
  rc=$?
  cat "$err" >&2
  ok=1
  [ $rc -eq "$want" ] || { echo "FAIL: exit code $rc, expected $want" >&2; ok=0; }
  grep -Eq -- "$pattern" "$err" || { echo "FAIL: stderr does not match '$pattern'" >&2; ok=0; }
  rm -f "$err"
  [ $ok = 1 ]
  ;;
*)
  echo "headless_test.sh: unknown mode '$mode'" >&2
  exit 2
  ;;
esac
