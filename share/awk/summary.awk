#!/usr/bin/gawk -f
# One line per run of a batch from the runs' stats files:
#   run  generations-done  generations-total  best-fitness  best-generation
#
#   gawk -v total=100 -f summary.awk batch/run-*/statistics/text/penalty.txt
#
# The run's name is taken from the path (the directory above statistics/).
# Failed individuals (fitness at or below -1e29) never count as the best.

BEGINFILE {
	run = FILENAME
	sub(/\/statistics\/text\/[^\/]*$/, "", run)
	sub(/.*\//, "", run)
	runs[++nruns] = run
	done[run] = 0
	has_best[run] = 0
}

$1 == "Penalty" && $2 != "cycle" {
	g = $4 + 0
	if (g > done[run]) done[run] = g
	f = $NF
	if (tolower(f) ~ /nan/ || f + 0 <= -1e29) next
	if (!has_best[run] || f + 0 > best[run]) { best[run] = f + 0; best_gen[run] = g; has_best[run] = 1 }
}

END {
	print "run\tdone\ttotal\tbest\tbest_gen"
	for (i = 1; i <= nruns; i++) {
		r = runs[i]
		printf "%s\t%d\t%s\t%s\t%s\n", r, done[r], (total == "" ? "-" : total),
			(has_best[r] ? sprintf("%.6g", best[r]) : "-"), (has_best[r] ? best_gen[r] : "-")
	}
}
