#!/usr/bin/gawk -f
# One line per run of a batch from the runs' stats files:
#   run  done  total  best  best_gen  GOAL
# done is the generations done, best the highest fitness of any individual
# that did not fail and best_gen its generation, and GOAL (named after the
# problem's goal term, the first term: "error", "distance" ...) that
# individual's goal value, the goal's best whether lower or higher is better.
#
#   gawk -v total=100 -f summary.awk batch/run-*/statistics/text/penalty.txt
#
# The run's name is taken from the path (the directory above statistics/).
# Failures are read from the Stats lines beside the Penalty lines (their
# FAILED column); in files without them an individual whose fitness is at
# or below -1e29 (the regression failure score) or not a number has failed.

BEGIN {
	nfiles = ARGC - 1
	for (i = 1; i <= nfiles; i++) if (ARGV[i] == "-" || ARGV[i] ~ /^[A-Za-z_][A-Za-z0-9_]*=/) no_twice = 1
	if (nfiles > 0 && !no_twice) {
		for (i = 1; i <= nfiles; i++) ARGV[ARGC++] = ARGV[i]
		two_pass = 1
	}
}

# First pass: which individuals failed, by file.
two_pass && ARGIND <= nfiles {
	if ($1 == "Stats" && $2 != "cycle" && NF >= 8) {
		have_stats[ARGIND] = 1
		if ($7 + 0 == 1) failed_key[ARGIND, $3, $4, $5] = 1
	}
	next
}

BEGINFILE {
	run = FILENAME
	sub(/\/statistics\/text\/[^\/]*$/, "", run)
	sub(/.*\//, "", run)
	if (!(run in done)) runs[++nruns] = run
	done[run] = 0
	has_best[run] = 0
	file = two_pass ? ARGIND - nfiles : ARGIND
}

$1 == "Penalty" && $2 == "cycle" {
	if (goal == "" && NF >= 7) goal = $6
	next
}

$1 == "Penalty" {
	g = $4 + 0
	if (g > done[run]) done[run] = g
	f = $NF
	if (tolower(f) ~ /nan/) next
	if (file in have_stats) {
		if ((file, $3, $4, $5) in failed_key) next
	} else if (f + 0 <= -1e29) next
	if (!has_best[run] || f + 0 > best[run]) {
		best[run] = f + 0; best_gen[run] = g; has_best[run] = 1
		best_goal[run] = NF >= 7 ? $6 : "-"
	}
}

END {
	print "run\tdone\ttotal\tbest\tbest_gen\t" (goal == "" ? "goal" : goal)
	for (i = 1; i <= nruns; i++) {
		r = runs[i]
		printf "%s\t%d\t%s\t%s\t%s\t%s\n", r, done[r], (total == "" ? "-" : total),
			(has_best[r] ? sprintf("%.6g", best[r]) : "-"), (has_best[r] ? best_gen[r] : "-"),
			(has_best[r] ? sprintf("%.6g", best_goal[r]) : "-")
	}
}
