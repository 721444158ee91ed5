#!/usr/bin/gawk -f
# Per-generation table of stats lines: for every column after the rank (the
# problem's terms, then fitness), the maximum and the average over the
# individuals of each generation.
#
#   gawk -f table.awk penalty.txt
#
# Input: a header "Penalty cycle group generation rank TERM... fitness" and
# lines "Penalty C G GEN RANK VALUE...".  Values that are not finite, and
# individuals that failed (fitness at or below -1e29), are left out of the
# averages and maxima and counted in the Failed column instead.
# Set -v tag=Stats to read Stats lines instead.

BEGIN {
	if (tag == "") tag = "Penalty"
	first = 6  # first value column
}

$1 != tag { next }

$2 == "cycle" {
	if (!ncols) {
		ncols = NF
		for (i = first; i <= NF; i++) name[i] = $i
	}
	next
}

{
	if (!ncols) {
		print "table.awk: " FILENAME ":" FNR ": stats line before the header" > "/dev/stderr"
		exit 1
	}
	if (NF != ncols) {
		printf "table.awk: %s:%d: %d fields, the header has %d\n", FILENAME, FNR, NF, ncols > "/dev/stderr"
		bad = 1
		next
	}
	gen = $4 + 0
	if (!(gen in seen)) { seen[gen] = 1; gens[++ngens] = gen }
	if (!usable()) { failed[gen]++; next }
	count[gen]++
	for (i = first; i <= NF; i++) {
		v = $i + 0
		sum[gen, i] += v
		if (count[gen] == 1 || v > max[gen, i]) max[gen, i] = v
	}
}

function usable(   i, v) {
	for (i = first; i <= NF; i++) {
		v = tolower($i)
		if (v ~ /nan|inf/) return 0
	}
	return ($NF + 0) > -1e29
}

END {
	if (!ncols) exit bad ? 1 : 0
	asort(gens)
	line = "Gen"
	for (i = first; i <= ncols; i++) line = line "\tMax." name[i] "\tAv." name[i]
	print line "\tCount\tFailed"
	for (k = 1; k <= ngens; k++) {
		g = gens[k]
		line = g
		for (i = first; i <= ncols; i++) {
			if (count[g]) line = line sprintf("\t%.6g\t%.6g", max[g, i], sum[g, i] / count[g])
			else line = line "\t-\t-"
		}
		print line "\t" (count[g] + 0) "\t" (failed[g] + 0)
	}
	exit bad ? 1 : 0
}
