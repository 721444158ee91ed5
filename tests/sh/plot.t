#!/bin/sh
# gp-plot: formats by extension, whole-number generation ticks, a batch's
# median and quartiles over its runs, per-run lines, any term.
. tests/sh/tap.sh
P=$B/gp-plot
R=$T/root
export GP_DATA_ROOT="$R"
b=$R/job/seq/evolution/creature/batch-001
for r in 1 2 3; do
	d=$b/run-00$r/statistics/text
	mkdir -p "$d"
	printf 'Gen\tMax.distance\tMin.distance\tMean.distance\tMedian.distance\tStd.distance\tMax.fitness\tMin.fitness\tMean.fitness\tMedian.fitness\tStd.fitness\tCount\tFailed\n' >"$d/table.txt"
	for g in 1 2 3 4 5; do
		printf '%d\t%d\t0\t%d\t%d\t1\t%d\t0\t%d\t%d\t1\t10\t0\n' "$g" $((g * r * 10)) "$g" "$g" $((g * g * r * 10)) "$g" "$g" >>"$d/table.txt"
	done
done

"$P" -o "$T/p.svg" job:seq:evolution:creature.batch-001
check "a .svg is a real SVG (XML)" sh -c "head -c 200 '$T/p.svg' | grep -q '<?xml' && grep -q '<svg' '$T/p.svg'"
"$P" -o "$T/p.pdf" job:seq:evolution:creature.batch-001
check "a .pdf is a PDF" sh -c "head -c 5 '$T/p.pdf' | grep -q '%PDF'"
"$P" -o "$T/p.png" job:seq:evolution:creature.batch-001
check "a .png is a PNG" sh -c "head -c 4 '$T/p.png' | od -c | grep -q 'P   N   G'"
fails_with 2 "must be .svg, .pdf or .png" "an unknown extension is bad usage" "$P" -o "$T/p.gif" job:seq:evolution:creature.batch-001
check "nothing is written for a refused extension" test ! -e "$T/p.gif"
check "generation ticks are whole numbers" sh -c "! grep -E -q '>[[:space:]]*[0-9]+\.5[[:space:]]*<' '$T/p.svg'"
check "a batch draws the median over its runs" grep -q 'batch-001 median of 3' "$T/p.svg"
check "and the quartiles' band" grep -q 'batch-001 quartiles' "$T/p.svg"
check "without --runs, no per-run lines" sh -c "! grep -q 'batch-001 runs' '$T/p.svg'"
"$P" --runs -t distance -s mean -o "$T/runs.svg" job:seq:evolution:creature.batch-001
check "--runs adds each run's line" grep -q 'batch-001 runs' "$T/runs.svg"
check "-s mean plots each run's mean" grep -q "median over runs of each run's mean" "$T/runs.svg"
fails_with 2 "-s takes max, min, mean or median" "an unknown statistic is bad usage" "$P" -s best -o "$T/x.svg" "$b"
"$P" -o "$T/run.svg" "$b/run-002"
check "a run draws its maximum and mean" sh -c "grep -q 'batch-001/run-002 max' '$T/run.svg' && grep -q 'batch-001/run-002 mean' '$T/run.svg'"

# The median and quartiles are those of the runs' values: Max.fitness at
# generation 5 is 250, 500 and 750: median 500, quartiles 375 and 625.
"$P" --table "$b" >"$T/band.txt"
check "--table gives the median and quartiles over the runs" grep -q '^batch-001	fitness	5	500	375	625	3$' "$T/band.txt"

# A real run: any term of its table.
"$B/gp-evolve" -c "$S/configs/quartic.cfg" -s 3 --population=30 --generations=3 "$T/real" 2>/dev/null
"$P" -t error -t hits -o "$T/real.svg" "$T/real"
check "any fitness term of a real run's table" sh -c "grep -q 'error: maximum' '$T/real.svg' && grep -q 'hits: maximum' '$T/real.svg'"
fails_with 1 "no term 'speed'" "an unknown term is named" "$P" -t speed -o "$T/s.svg" "$T/real"

done_testing
