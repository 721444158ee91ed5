#!/bin/sh
# The cost of a generation outside scoring: everything gp-evolve does in a
# generation besides gp-sim (selection, breeding, the stats and the
# checkpoint, the processes and the records they read and write), at three
# population sizes of the quartic (whose scoring is cheap, so the rest
# shows).  In CPU time, so the load of a shared machine does not count: a
# run of G generations less a run of F (the same first F generations),
# over G - F, is a bred generation; less the CPU time of scoring its last
# population again with gp-sim (less a gp-sim of one record: the process's
# start), the rest.  The shell's times gives the CPU
# time of every process a command started.
cd "$(dirname "$0")/.." || exit 1
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
cfg=share/configs/quartic.cfg
cpu() { awk 'NR == 2 { t = 0; for (i = 1; i <= 2; i++) { split($i, p, "m"); t += 60 * p[1] + p[2] } printf "%.3f", t }' "$1"; }
# Both ways gp-evolve runs: served (one gp-breed, gp-sim, gp-select for
# the run) and --per-generation (the tools started every generation).
# POPULATION GENERATIONS FIRST SCORINGS: the shell's times counts in
# hundredths of a second, so the small population runs more generations and
# its scoring is timed over several calls.
# Three rounds, served and per-generation in turns within each, and the
# median of the rounds: the load of a shared machine moves single rounds by
# more than the served cost itself.
rounds=3
for spec in "500 44 4 20" "5000 8 2 4" "50000 3 1 1"; do
	set -- $spec
	: >"$tmp/o-served"
	: >"$tmp/o-per-generation"
	r=0
	while [ "$r" -lt "$rounds" ]; do
		for way in served per-generation; do
			opt=
			[ "$way" = served ] || opt=--per-generation
			rm -rf "$tmp/f$1" "$tmp/p$1"
			times >"$tmp/t0"
			bin/gp-evolve $opt -c "$cfg" -s 1 --population="$1" --generations="$3" "$tmp/f$1" 2>/dev/null &&
				{ times >"$tmp/t1"; bin/gp-evolve $opt -c "$cfg" -s 1 --population="$1" --generations="$2" "$tmp/p$1" 2>/dev/null; } ||
				{ echo "generation	population $1, $way: gp-evolve failed"; continue; }
			times >"$tmp/t2"
			# Scoring: gp-sim on that population less gp-sim on its first
			# record (a process's start and its config and character loaded,
			# which a served generation does not pay).
			head -n 1 "$tmp/p$1/syntax/text/population.sx" >"$tmp/one.sx"
			k=0
			while [ "$k" -lt "$4" ]; do
				bin/gp-sim -c "$cfg" -s 1 -g "$2" --population="$1" "$tmp/p$1/syntax/text/population.sx" >/dev/null ||
					{ echo "generation	population $1: gp-sim failed"; break; }
				k=$((k + 1))
			done
			times >"$tmp/t3"
			k=0
			while [ "$k" -lt "$4" ]; do
				bin/gp-sim -c "$cfg" -s 1 -g "$2" --population="$1" "$tmp/one.sx" >/dev/null || break
				k=$((k + 1))
			done
			times >"$tmp/t4"
			# A round's rest and scoring, ms a generation.
			awk -v g="$2" -v f="$3" -v k="$4" -v t0="$(cpu "$tmp/t0")" -v t1="$(cpu "$tmp/t1")" -v t2="$(cpu "$tmp/t2")" \
				-v t3="$(cpu "$tmp/t3")" -v t4="$(cpu "$tmp/t4")" 'BEGIN {
				gen = ((t2 - t1) - (t1 - t0)) / (g - f)
				s = ((t3 - t2) - (t4 - t3)) / k
				printf "%.3f %.3f\n", 1000 * (gen - s), 1000 * s
			}' >>"$tmp/o-$way"
		done
		r=$((r + 1))
	done
	for way in served per-generation; do
		[ -s "$tmp/o-$way" ] || continue
		sort -n "$tmp/o-$way" | awk -v n="$1" -v bred="$(($2 - $3))" -v way="$way" '
			{ o[NR] = $1; s[NR] = $2 }
			END {
				m = int((NR + 1) / 2)
				# The scorings median too, on their own.
				for (i = 1; i <= NR; i++) t[i] = s[i]
				for (i = 1; i <= NR; i++) for (j = i + 1; j <= NR; j++) if (t[j] < t[i]) { x = t[i]; t[i] = t[j]; t[j] = x }
				range = sprintf("median of %d rounds, %.1f to %.1f", NR, o[1], o[NR])
				# Two differences of CPU times on a shared machine: where the
				# rest is smaller than their noise it can come out below 0.
				if (o[m] < 0)
					printf "generation\tpopulation %d, %s: below the noise of this measurement (%.1f ms a generation outside scoring; scoring %.1f ms; CPU time, %d bred generations, %s)\n",
						n, way, o[m], t[m], bred, range
				else
					printf "generation\tpopulation %d, %s: %.1f ms a generation outside scoring (%.2f us an individual; scoring %.1f ms; CPU time, %d bred generations, %s)\n",
						n, way, o[m], 1000 * o[m] / n, t[m], bred, range
			}'
	done
done
# The processes gp-evolve starts a generation: every process (fork) of a
# run of 5 generations less those of a run of 3, halved, by the program it
# ran (a fork that runs no program is a subshell of the driver).
if command -v strace >/dev/null 2>&1; then
	for way in served per-generation; do
		opt=
		[ "$way" = served ] || opt=--per-generation
		for g in 3 5; do
			rm -rf "$tmp/st$g" "$tmp/f$g"
			mkdir -p "$tmp/st$g"
			strace -f -ff -qq -e trace=execve -e status=successful -o "$tmp/st$g/p" \
				bin/gp-evolve $opt -c share/configs/quartic.cfg -s 1 --population=500 --generations="$g" "$tmp/f$g" 2>/dev/null
			for f in "$tmp/st$g"/p.*; do
				prog=$(sed -n 's/^execve("\([^"]*\)".*/\1/p' "$f" | tail -1)
				echo "${prog:-(subshell)}"
			done | sed 's,.*/,,' | sort | uniq -c >"$tmp/forks$g"
		done
		# A run's own: those of the 3-generation run less 3 generations'.
		gawk -v way="$way" 'FNR == 1 { k++ } { n[k, $2] += $1; names[$2] = 1 }
			END {
				m = asorti(names, sorted)
				for (i = 1; i <= m; i++) {
					p = sorted[i]
					d = (n[2, p] - n[1, p]) / 2
					s = n[1, p] - 3 * (d > 0 ? d : 0)
					if (s > 0) {
						start += s
						if (p ~ /^gp-(init|select|breed|sim)$/) stools += s
						else sother = sother sprintf(" %s %g", p, s)
					}
					if (d <= 0) continue
					all += d
					if (p ~ /^gp-(init|select|breed|sim)$/) tools += d
					else other = other sprintf(" %s %g", p, d)
				}
				printf "forks\tquartic, population 500, %s: %g processes a generation, %g of them the tools; the rest:%s\n", way, all, tools, (other == "" ? " none" : other)
				printf "forks\tquartic, population 500, %s: %g processes a run besides its generations (gp-evolve itself among them), %g of them the tools; the rest:%s\n", way, start, stools, (sother == "" ? " none" : sother)
			}' "$tmp/forks3" "$tmp/forks5"
	done
	# A resume: a run stopped after 20 generations (--until) and resumed
	# for 2 more, every process of the resume (served, a generation starts
	# none, so all are the resume's own: none a generation file).
	rm -rf "$tmp/st20" "$tmp/r20"
	mkdir -p "$tmp/st20"
	bin/gp-evolve -c share/configs/quartic.cfg -s 1 --population=500 --generations=22 --until=20 "$tmp/r20" 2>/dev/null
	strace -f -ff -qq -e trace=execve -e status=successful -o "$tmp/st20/p" bin/gp-evolve "$tmp/r20" 2>/dev/null
	for f in "$tmp/st20"/p.*; do
		prog=$(sed -n 's/^execve("\([^"]*\)".*/\1/p' "$f" | tail -1)
		echo "${prog:-(subshell)}"
	done | sed 's,.*/,,' | sort | uniq -c | gawk '{ all += $1; if ($2 ~ /^gp-(init|select|breed|sim)$/) tools += $1; else other = other sprintf(" %s %g", $2, $1) }
		END { printf "forks\tquartic, population 500, served: %g processes to resume a run after 20 generations (gp-evolve itself among them), %g of them the tools; the rest:%s\n", all, tools, (other == "" ? " none" : other) }'
else
	echo "forks	strace not installed: not counted"
fi
