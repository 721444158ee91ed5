#!/bin/sh
# Simulation benchmarks: prints "key value" lines (see bench/sim_bench.cc),
# then gp-sim -j 2 against -j 1 on one random biped-feet generation.
cd "$(dirname "$0")/.." || exit 1
[ -x bench/sim_bench ] || { echo "bench/sim.sh: bench/sim_bench is not built" >&2; exit 1; }
GP_SHARE=${GP_SHARE:-$PWD/share} bench/sim_bench "$@" || exit 1
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
cfg=share/configs/biped-feet.cfg
bin/gp-init -c "$cfg" -s 1 --population=400 >"$tmp/pop.sx" || exit 1
seconds() { # JOBS: wall time of scoring the generation
	a=$(date +%s.%N)
	bin/gp-sim -c "$cfg" -j "$1" "$tmp/pop.sx" >"$tmp/out.$1" || exit 1
	b=$(date +%s.%N)
	awk -v a="$a" -v b="$b" 'BEGIN { printf "%.3f", b - a }'
}
t1=$(seconds 1)
t2=$(seconds 2)
cmp -s "$tmp/out.1" "$tmp/out.2" && same=yes || same=NO
awk -v t1="$t1" -v t2="$t2" -v same="$same" 'BEGIN {
	printf "sim.jobs1_seconds %s\nsim.jobs2_seconds %s\nsim.jobs2_speedup %.2f (aim >= 1.9; same bytes: %s)\n", t1, t2, t1 / t2, same }'
