#!/bin/sh
# Prints one line: the seconds ghost-render's drawing takes for a ghost
# image of a 1000-step motion at 1280x720, on one core.
cd "$(dirname "$0")/.." || exit 1
[ -x bench/render_bench ] || make --no-print-directory -s bench/render_bench >&2 || exit 1
# llvmpipe would spread the rasterising over every core.
LP_NUM_THREADS=1 ./bench/render_bench
