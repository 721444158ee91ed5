#!/bin/sh
# The evolution driver's own cost, and batch throughput.
#   driver share: everything gp-evolve does besides scoring (gp-sim), as a
#   share of each generation's time, from the timings in its log.
cd "$(dirname "$0")/.." || exit 1
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
share() {
	# "generation G of N: best fitness F (scoring S s of T s, K steps, R steps/s)"
	awk -v what="$1" '/^generation .*\(scoring / { for (i = 1; i < NF; i++) if ($i == "(scoring") { s += $(i + 1); t += $(i + 4) } } END {
		if (t <= 0) { printf "driver\t%s: no timed generation in the log\n", what; exit }
		printf "driver\t%s: %.1f %% of a generation outside gp-sim (%.3f s scoring of %.3f s)\n", what, 100 * (t - s) / t, s, t }' "$2"
}
bin/gp-evolve -c share/configs/quartic.cfg -s 1 -j 2 "$tmp/q" 2>/dev/null
share "quartic, population 500, 50 generations" "$tmp/q/raw/text/log.txt"
if [ -f share/configs/biped-feet.cfg ]; then
	bin/gp-evolve -c share/configs/biped-feet.cfg -s 1 -j 2 --population=2000 --generations=3 "$tmp/b" 2>/dev/null &&
		share "biped-feet, population 2000, 3 generations, -j 2 (aim <= 5 %)" "$tmp/b/raw/text/log.txt"
fi
if [ -f share/configs/creature.cfg ]; then
	export GP_DATA_ROOT="$tmp/root"
	small="--population=60 --generations=5"
	for j in 1 2; do
		t0=$(date +%s.%N)
		bin/gp-batch -c share/configs/creature.cfg -n 4 -j "$j" $small bench:b:evolution:creature 2>/dev/null
		t1=$(date +%s.%N)
		awk -v j="$j" -v a="$t0" -v b="$t1" 'BEGIN {
			printf "batch\tcreature, 4 runs of population 60 x 5 generations, -j %d: %.0f runs per hour\n", j, 4 * 3600 / (b - a) }'
	done
fi
