#!/usr/bin/env bash
# tools/paraview/open_run.py under pvpython, headless: a 2D column in a tank is opened with the tank hidden
# (1,250 column particles shown, not the 1,250 + tank) and a screenshot of the requested size is saved.
# Skipped (exit 77) when pvpython is not installed: apt-get install paraview python3-paraview xvfb.
set -euo pipefail
usph="$1"
src="$(cd "$(dirname "$0")/../.." && pwd)"
if ! command -v pvpython >/dev/null; then
  echo "SKIP: pvpython not found (Debian packages paraview python3-paraview, and xvfb for a headless X server)"
  exit 77
fi
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$usph" run "$src/tests/output/render_column_2d.yaml" --quiet --out "$tmp/run" >/dev/null
# Debian's ParaView renders through X: a virtual one (xvfb-run) when there is no display.
runner=()
if [ -z "${DISPLAY:-}" ]; then
  if ! command -v xvfb-run >/dev/null; then
    echo "SKIP: no DISPLAY and no xvfb-run (Debian package xvfb) for Debian's X-only ParaView"
    exit 77
  fi
  runner=(xvfb-run -a -s "-screen 0 1280x1024x24")
fi
# Under load Debian's ParaView sometimes finds no X server at the display xvfb-run gave it ("bad X server connection",
# then SIGABRT; 1 start in 3 with both cores busy): up to three tries, a pause between, each failure shown.
for try in 1 2 3; do
  if out="$("${runner[@]}" pvpython "$src/tools/paraview/open_run.py" "$tmp/run" --screenshot "$tmp/shot.png" --size 320x200 2>&1)"; then
    break
  fi
  echo "pvpython failed (try $try of 3): $(grep -o 'bad X server connection' <<<"$out" | head -1)"
  echo "$out" | tail -3
  [ "$try" = 3 ] && exit 1
  sleep 2
done
echo "$out"
grep -q "open_run.py: 1250 particles shown at t = 0.001 s (frame 1 of 2)" <<<"$out"
# PNG header: width and height are big-endian at bytes 16-23.
size="$(od -An -tu1 -j16 -N8 "$tmp/shot.png" | awk '{print $3*256+$4 "x" $7*256+$8}')"
echo "screenshot $size"
[ "$size" = "320x200" ]
