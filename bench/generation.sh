#!/bin/sh
# The cost of a generation outside scoring: everything gp-evolve does in a
# generation besides gp-sim (selection, breeding, the stats and the
# checkpoint, the processes and the records they read and write), from the
# timings in the run's log, at three population sizes of the quartic (whose
# scoring is cheap, so the rest shows).  The median over the generations
# after the first (generation 1 is made by gp-init, not bred).
cd "$(dirname "$0")/.." || exit 1
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
for spec in "500 12" "5000 6" "50000 4"; do
	set -- $spec
	bin/gp-evolve -c share/configs/quartic.cfg -s 1 --population="$1" --generations="$2" "$tmp/p$1" 2>/dev/null ||
		{ echo "generation	population $1: gp-evolve failed"; continue; }
	gawk -v n="$1" '
		match($0, /^generation ([0-9]+) .*scoring ([0-9.]+) s of ([0-9.]+) s/, m) && m[1] > 1 {
			k++; out[k] = 1000 * (m[3] - m[2]); sc[k] = 1000 * m[2]
		}
		END {
			if (!k) { printf "generation\tpopulation %d: no bred generation in the log\n", n; exit }
			asort(out); asort(sc)
			o = out[int((k + 1) / 2)]; s = sc[int((k + 1) / 2)]
			printf "generation\tpopulation %d: %.1f ms a generation outside scoring (%.2f us an individual; scoring %.1f ms; median of %d)\n",
				n, o, 1000 * o / n, s, k
		}' "$tmp/p$1/raw/text/log.txt"
done
# The processes gp-evolve starts a generation: every process (fork) of a
# run of 5 generations less those of a run of 3, halved, by the program it
# ran (a fork that runs no program is a subshell of the driver).
if command -v strace >/dev/null 2>&1; then
	for g in 3 5; do
		mkdir -p "$tmp/st$g"
		strace -f -ff -qq -e trace=execve -e status=successful -o "$tmp/st$g/p" \
			bin/gp-evolve -c share/configs/quartic.cfg -s 1 --population=500 --generations="$g" "$tmp/f$g" 2>/dev/null
		for f in "$tmp/st$g"/p.*; do
			prog=$(sed -n 's/^execve("\([^"]*\)".*/\1/p' "$f" | tail -1)
			echo "${prog:-(subshell)}"
		done | sed 's,.*/,,' | sort | uniq -c >"$tmp/forks$g"
	done
	gawk 'FNR == 1 { k++ } { n[k, $2] += $1; names[$2] = 1 }
		END {
			for (p in names) {
				d = (n[2, p] - n[1, p]) / 2
				if (d <= 0) continue
				all += d
				if (p ~ /^gp-(init|select|breed|sim)$/) tools += d
				else other = other sprintf(" %s %g", p, d)
			}
			printf "forks\tquartic, population 500: %g processes a generation, %g of them the tools; the rest:%s\n", all, tools, other
		}' "$tmp/forks3" "$tmp/forks5"
else
	echo "forks	strace not installed: not counted"
fi
