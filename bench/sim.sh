#!/bin/sh
# Simulation benchmarks: prints "key value" lines (see bench/sim_bench.cc),
# then gp-sim -j 2 against -j 1 on one random biped-feet generation.
cd "$(dirname "$0")/.." || exit 1
[ -x bench/sim_bench ] || { echo "bench/sim.sh: bench/sim_bench is not built" >&2; exit 1; }
GP_SHARE=${GP_SHARE:-$PWD/share} bench/sim_bench "$@" || exit 1
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
cfg=share/configs/biped-feet.cfg
bin/gp-init -c "$cfg" -s 1 --population=200 >"$tmp/pop.sx" || exit 1
seconds() { # JOBS: wall time of scoring the generation
	a=$(date +%s.%N)
	bin/gp-sim -c "$cfg" -j "$1" "$tmp/pop.sx" >"$tmp/out.$1" || exit 1
	b=$(date +%s.%N)
	awk -v a="$a" -v b="$b" 'BEGIN { printf "%.3f", b - a }'
}
# A speed-up is a ratio of wall times, which the load of a shared machine
# moves: -j 1 and -j 2 in turns, three times, and the median of the three
# ratios, with the load average at the start to judge it by.
load=$(cut -d' ' -f1 /proc/loadavg 2>/dev/null)
rounds=
for k in 1 2 3; do
	t1=$(seconds 1) && t2=$(seconds 2) || exit 1
	cmp -s "$tmp/out.1" "$tmp/out.2" || { echo "sim.jobs2_speedup not made: -j 2 wrote other bytes than -j 1"; exit 1; }
	rounds="$rounds $t1 $t2"
done
echo "$rounds" | awk -v loadavg="${load:-?}" '{
	for (k = 0; k < 3; k++) { one[k] = $(2 * k + 1); two[k] = $(2 * k + 2); r[k] = one[k] / two[k] }
	for (i = 0; i < 3; i++) for (j = i + 1; j < 3; j++) if (r[j] < r[i]) { t = r[i]; r[i] = r[j]; r[j] = t }
	printf "sim.jobs1_seconds %s %s %s\nsim.jobs2_seconds %s %s %s\n", one[0], one[1], one[2], two[0], two[1], two[2]
	printf "sim.jobs2_speedup %.2f (median of 3 rounds, %.2f to %.2f, load average %s at the start; aim >= 1.9; same bytes: yes)\n", r[1], r[0], r[2], loadavg
}'
