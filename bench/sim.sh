#!/bin/sh
# Simulation benchmarks: prints "key value" lines (see bench/sim_bench.cc),
# then gp-sim -j 2 against -j 1 on one random biped-feet generation
# (bench/jobs.py).  Arguments go to bench/sim_bench (the steps timed each
# way a round; 50000 when none is given).
cd "$(dirname "$0")/.." || exit 1
[ -x bench/sim_bench ] || { echo "bench/sim.sh: bench/sim_bench is not built" >&2; exit 1; }
[ $# -gt 0 ] || set -- 50000
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
# Scored over bare moves more from one process to the next (0.940 to
# 0.966 over six processes in a row here) than between the rounds of one
# process: three processes, and each ratio the median of their medians,
# all three shown.  The other lines are the first process's.
for i in 1 2 3; do
	GP_SHARE=${GP_SHARE:-$PWD/share} bench/sim_bench "$@" >"$tmp/sim.$i" || exit 1
done
gawk '
	function median3(a, b, c) { return a > b ? (b > c ? b : (a > c ? c : a)) : (a > c ? a : (b > c ? c : b)) }
	$1 ~ /scored_over_bare$/ { got[$1, ARGIND] = $2 }
	ARGIND == 1 { line[FNR] = $0; key[FNR] = $1; lines = FNR }
	END {
		for (i = 1; i <= lines; i++) {
			k = key[i]
			if (k !~ /scored_over_bare$/) { print line[i]; continue }
			# What the workload is: the first part of the description.
			what = line[i]; sub(/^[^(]*\(/, "", what); sub(/;.*/, "", what)
			printf "%s %s (%s; CPU time, individual by individual, each process the median of its 5 rounds; " \
			       "the median of 3 processes: %s %s %s; aim >= 0.95)\n", k,
			       median3(got[k, 1], got[k, 2], got[k, 3]), what, got[k, 1], got[k, 2], got[k, 3]
		}
	}' "$tmp/sim.1" "$tmp/sim.2" "$tmp/sim.3" || exit 1
cfg=share/configs/biped-feet.cfg
bin/gp-init -c "$cfg" -s 1 --population=200 >"$tmp/pop.sx" || exit 1
# A speed-up is a ratio of wall times, which the load of a shared machine
# moves: -j 1 and -j 2 in turns, five times (bench/jobs.py).
python3 bench/jobs.py 5 bin/gp-sim -c "$cfg" "$tmp/pop.sx" || exit 1
