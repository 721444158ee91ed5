#!/bin/sh
# Simulation benchmarks: prints "key value" lines (see bench/sim_bench.cc),
# then gp-sim -j 2 against -j 1 on one random biped-feet generation
# (bench/jobs.py).
cd "$(dirname "$0")/.." || exit 1
[ -x bench/sim_bench ] || { echo "bench/sim.sh: bench/sim_bench is not built" >&2; exit 1; }
GP_SHARE=${GP_SHARE:-$PWD/share} bench/sim_bench "$@" || exit 1
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
cfg=share/configs/biped-feet.cfg
bin/gp-init -c "$cfg" -s 1 --population=200 >"$tmp/pop.sx" || exit 1
# A speed-up is a ratio of wall times, which the load of a shared machine
# moves: -j 1 and -j 2 in turns, five times (bench/jobs.py).
python3 bench/jobs.py 5 bin/gp-sim -c "$cfg" "$tmp/pop.sx" || exit 1
