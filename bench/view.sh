#!/bin/sh
# gp-view in headless chromium: time to the first frame of a 1000-step
# motion in the viewer (re-simulation by gp-sim included, nothing cached),
# and frames per second of the 3x3 review grid playing.
cd "$(dirname "$0")/.." || exit 1
command -v chromium >/dev/null 2>&1 || { echo "gp-view\tchromium not installed: no browser benchmark"; exit 0; }
exec python3 bench/view_bench.py
