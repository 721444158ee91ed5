#!/bin/sh
# The measurement behind a config's elitism default (gp-config(5)): the same
# seeds run with each elitism setting, one line per run, then one summary
# line per setting.
#
#   sh bench/elitism.sh [-R] [-s "SEEDS"] [-e "ELITISMS"] [-P JOBS] OUTDIR CONFIG [--KEY=VALUE ...]
#
# -R reports on the runs there are and runs none (say, while another call
# is still running them).
#
# Per run: the CPU seconds of the whole run (user + system, so the machine's
# load does not enter), the fitness and generation of best.sx (the best ever
# seen), the best fitness of the last generation (final.sx; scored at the
# same phi in every run, so comparable across settings even for a fitness
# that phases its penalties in), the highest goal term (the first of the
# terms) of the records kept in the generation files that were simulated for
# all maxSteps, the most steps any kept record was simulated for (a test
# ends early on an exit or a failure), and whether the run solved: such a record's goal is at least
# SOLVE (environment; default 0.4, the creature's torso length), or, with
# SOLVE_STEPS=1, there is such a record at all.
# Runs are kept in OUTDIR/CONFIG-eE-sS, so a second call resumes nothing
# and reuses finished runs.
usage() {
	echo "usage: sh bench/elitism.sh [-R] [-s SEEDS] [-e ELITISMS] [-P JOBS] OUTDIR CONFIG [--KEY=VALUE ...]" >&2
	exit 2
}
seeds="1 2 3 4 5 6 7 8 9 10"
elitisms="0 1"
jobs=1
only_report=0
while getopts Rs:e:P: opt; do
	case $opt in
	R) only_report=1 ;;
	s) seeds=$OPTARG ;;
	e) elitisms=$OPTARG ;;
	P) jobs=$OPTARG ;;
	*) usage ;;
	esac
done
shift $((OPTIND - 1))
[ $# -ge 2 ] || usage
out=$1 cfg=$2
shift 2
top=$(cd "$(dirname "$0")/.." && pwd) || exit 1
mkdir -p "$out" || exit 1
name=$(basename "$cfg" .cfg)
maxsteps=$("$top/bin/gp-init" -c "$cfg" "$@" --print-config | awk '$1 == "maxSteps" { print $2 }')

run() { # ELITISM SEED [--KEY=VALUE ...]: the run, unless done already
	d=$out/$name-e$1-s$2 e=$1 s=$2
	shift 2
	[ -f "$d/cpu.txt" ] && return 0
	rm -rf "$d"
	/usr/bin/time -f '%U %S' -o "$d.time" \
		"$top/bin/gp-evolve" -c "$cfg" -s "$s" -j 1 --elitism="$e" "$@" "$d" 2>/dev/null || return 1
	awk '{ printf "%.2f\n", $1 + $2 }' "$d.time" >"$d/cpu.txt" && rm -f "$d.time"
}

report() { # ELITISM SEED
	d=$out/$name-e$1-s$2
	[ -f "$d/cpu.txt" ] || { printf '%s\telitism %s\tseed %s\tfailed\n' "$name" "$1" "$2"; return; }
	awk -v e="$1" -v s="$2" -v cfg="$name" -v cpu="$(cat "$d/cpu.txt")" \
	    -v maxsteps="$maxsteps" -v solve="${SOLVE:-0.4}" -v bysteps="${SOLVE_STEPS:-0}" '
		function field(f) { return match($0, "\\(" f " [^ )]*\\)") ? substr($0, RSTART + length(f) + 2, RLENGTH - length(f) - 3) : "" }
		FNR == 1 && FILENAME ~ /best\.sx$/ { bf = field("fitness"); bg = field("gen") }
		FNR == 1 && FILENAME ~ /final\.sx$/ { ff = field("fitness") }
		FILENAME ~ /gen-[0-9]*\.sx$/ && field("steps") + 0 > most { most = field("steps") + 0 }
		FILENAME ~ /gen-[0-9]*\.sx$/ && field("steps") + 0 >= maxsteps {
			# the goal is the first of the terms
			g = match($0, /\(terms \([^ ]* [^ )]*\)/) ? substr($0, RSTART, RLENGTH - 1) : ""
			sub(/.* /, "", g)
			if (!full || g + 0 > goal) goal = g + 0
			full = 1
			if (bysteps || g + 0 >= solve) solved = 1
		}
		END { printf "%s\telitism %s\tseed %s\tcpu %s s\tbest %s gen %s\tlast %s\tgoal %s\tsteps %d\t%s\n",
			cfg, e, s, cpu, bf, bg, ff, full ? goal : "-", most, solved ? "solved" : "-" }' \
		"$d/syntax/text/best.sx" "$d/syntax/text/final.sx" "$d"/syntax/text/gen-*.sx
}

# JOBS lanes, each running its share of the (elitism, seed) list in turn.
list=$(for e in $elitisms; do for s in $seeds; do echo "$e $s"; done; done)
lane=0
[ "$only_report" = 1 ] && lane=$jobs
while [ "$lane" -lt "$jobs" ]; do
	echo "$list" | awk -v j="$jobs" -v l="$lane" '(NR - 1) % j == l' | while read -r e s; do
		run "$e" "$s" "$@" || echo "elitism.sh: run e$e s$s failed" >&2
	done &
	lane=$((lane + 1))
done
wait
echo "$list" | while read -r e s; do report "$e" "$s"; done | tee "$out/$name.txt"
awk -F'\t' '$4 != "failed" {
	e = $2; n[e]++; split($4, c, " "); cpu[e] += c[2]; split($5, b, " "); best[e] += b[2]
	split($6, l, " "); last[e] += l[2]; split($7, q, " "); goal[e] += q[2]; split($8, st, " "); steps[e] += st[2]
	if ($9 == "solved") s[e]++
	v[e, n[e]] = l[2]
}
END {
	for (e in n) {
		# median of the best of the last generation
		m = n[e]; for (i = 1; i <= m; i++) w[i] = v[e, i]
		for (i = 2; i <= m; i++) for (k = i; k > 1 && w[k - 1] > w[k]; k--) { t = w[k]; w[k] = w[k - 1]; w[k - 1] = t }
		med = m % 2 ? w[(m + 1) / 2] : (w[m / 2] + w[m / 2 + 1]) / 2
		printf "%s:\tsolved %d of %d\tmean best %.4f\tmean last %.4f\tmedian last %.4f\tmean goal %.4f\tmean steps %.0f\tcpu %.0f s\n",
			e, s[e], n[e], best[e] / n[e], last[e] / n[e], med, goal[e] / n[e], steps[e] / n[e], cpu[e]
	}
}' "$out/$name.txt" | sort | tee "$out/$name-summary.txt"
