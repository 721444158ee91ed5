#!/bin/sh
# Simulation benchmarks: prints "key value" lines (see bench/sim_bench.cc).
cd "$(dirname "$0")/.." || exit 1
[ -x bench/sim_bench ] || { echo "bench/sim.sh: bench/sim_bench is not built" >&2; exit 1; }
GP_SHARE=${GP_SHARE:-$PWD/share} exec bench/sim_bench "$@"
