#!/usr/bin/gawk -f
# Per-generation table of stats lines: for every column after the rank (the
# problem's terms, then fitness), the maximum, minimum, mean, median and
# standard deviation over the individuals of each generation that did not
# fail, then how many counted and how many failed.
#
#   gawk -f table.awk penalty.txt
#
# Input: a header "Penalty cycle group generation rank TERM... fitness" and
# lines "Penalty C G GEN RANK VALUE..."; beside them the Stats lines
# "Stats C G GEN RANK STEPS FAILED FITNESS" that gp-select writes, whose
# FAILED column (1 or 0) says which individuals failed when they were scored.
# A file with Stats lines is read twice (their failures first); without them
# (or on standard input) an individual fails when a value is not finite or
# its fitness is at or below -1e29, the regression failure score.  Either
# way individuals with values that are not finite are left out.
# Set -v tag=Stats for the table of the Stats lines themselves.
#
# Output: "Gen" then Max.T Min.T Mean.T Median.T Std.T for every column T,
# then Count and Failed; "-" where a generation has no individual counted.

BEGIN {
	if (tag == "") tag = "Penalty"
	first = 6  # first value column
	# Read every named file twice: the first pass gathers the failures.
	nfiles = ARGC - 1
	for (i = 1; i <= nfiles; i++) if (ARGV[i] == "-" || ARGV[i] ~ /^[A-Za-z_][A-Za-z0-9_]*=/) twice_ok = -1
	if (nfiles > 0 && twice_ok != -1) {
		for (i = 1; i <= nfiles; i++) ARGV[ARGC++] = ARGV[i]
		two_pass = 1
	}
}

two_pass && ARGIND <= nfiles {
	if ($1 == "Stats" && $2 != "cycle" && NF >= 8) {
		have_stats = 1
		if ($7 + 0 == 1) failed_key[$3, $4, $5] = 1
	}
	next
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
		fatal = 1
		exit 1
	}
	if (NF != ncols) {
		printf "table.awk: %s:%d: %d fields, the header has %d\n", FILENAME, FNR, NF, ncols > "/dev/stderr"
		bad = 1
		next
	}
	gen = $4 + 0
	if (ngens && gen != cur) {
		if (gen in seen) {
			printf "table.awk: %s:%d: generation %d again after generation %d\n", FILENAME, FNR, gen, cur > "/dev/stderr"
			fatal = 1
			exit 1
		}
		finish(cur)
	}
	if (!(gen in seen)) { seen[gen] = 1; gens[++ngens] = gen; cur = gen; n = 0; nfailed = 0 }
	if (!usable()) { nfailed++; next }
	n++
	for (i = first; i <= NF; i++) vals[i, n] = $i + 0
}

function usable(   i, v) {
	for (i = first; i <= NF; i++) {
		v = tolower($i)
		if (v ~ /nan|inf/) return 0
	}
	if (tag == "Stats") return $7 + 0 != 1
	if (have_stats) return !(($3, $4, $5) in failed_key)
	return ($NF + 0) > -1e29
}

# One row for generation g from vals[column, 1..n].
function finish(g,   line, i, k, sum, mean, var, lo, hi, m, sorted) {
	line = g
	for (i = first; i <= ncols; i++) {
		if (!n) { line = line "\t-\t-\t-\t-\t-"; continue }
		sum = 0
		delete sorted
		for (k = 1; k <= n; k++) { sum += vals[i, k]; sorted[k] = vals[i, k] }
		mean = sum / n
		var = 0
		for (k = 1; k <= n; k++) var += (vals[i, k] - mean) ^ 2
		asort(sorted)
		m = n % 2 ? sorted[(n + 1) / 2] : (sorted[n / 2] + sorted[n / 2 + 1]) / 2
		line = line sprintf("\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g", sorted[n], sorted[1], mean, m, sqrt(var / n))
	}
	rows[g] = line "\t" n "\t" nfailed
	for (i = first; i <= ncols; i++) for (k = 1; k <= n; k++) delete vals[i, k]
}

END {
	if (fatal) exit 1
	if (!ncols) exit bad ? 1 : 0
	if (ngens) finish(cur)
	line = "Gen"
	for (i = first; i <= ncols; i++)
		line = line "\tMax." name[i] "\tMin." name[i] "\tMean." name[i] "\tMedian." name[i] "\tStd." name[i]
	print line "\tCount\tFailed"
	asort(gens)
	for (k = 1; k <= ngens; k++) print rows[gens[k]]
	exit bad ? 1 : 0
}
