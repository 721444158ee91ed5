#!/bin/sh
# The genetic tools on the quartic: streams, determinism, errors, gp-evolve.
. tests/sh/tap.sh
C=$S/configs/quartic.cfg
small="--population=60 --generations=4"

# Generation 1.
"$B/gp-init" -c "$C" -s 7 $small >"$T/p1.sx"
check "gp-init writes population records" test "$(wc -l <"$T/p1.sx")" -eq 60
check "every record is generation 1" test "$(grep -c '^(ind (id g1\.i[0-9]*) (gen 1) ' "$T/p1.sx")" -eq 60
check "ids are unique" test "$(grep -o '(id [^)]*)' "$T/p1.sx" | sort -u | wc -l)" -eq 60
"$B/gp-init" -c "$C" -s 7 $small >"$T/p1b.sx"
# Without -c the defaults are used, and said so on stderr; with -c, nothing.
"$B/gp-init" -s 7 --population=3 >"$T/nocfg.sx" 2>"$T/nocfg.err"
check "gp-init without -c says it uses the defaults" grep -q '^gp-init: no -c CFG: every key has its default value' "$T/nocfg.err"
check "gp-init without -c still writes the records" test "$(wc -l <"$T/nocfg.sx")" -eq 3
"$B/gp-init" -c "$C" -s 7 --population=3 >/dev/null 2>"$T/cfg.err"
check "gp-init with -c says nothing on stderr" test ! -s "$T/cfg.err"
check "same seed, same bytes" cmp -s "$T/p1.sx" "$T/p1b.sx"
"$B/gp-init" -c "$C" -s 8 $small >"$T/p1c.sx"
check "another seed, another population" sh -c "! cmp -s '$T/p1.sx' '$T/p1c.sx'"
check "half grown, half full" test "$(grep -c '(op init-full)' "$T/p1.sx")" -eq 30

# Scoring: -j and splits never change a byte.
"$B/gp-sim" -c "$C" -j 1 "$T/p1.sx" >"$T/s1.sx"
"$B/gp-sim" -c "$C" -j 2 <"$T/p1.sx" >"$T/s2.sx"
check "gp-sim -j 1 and -j 2 agree" cmp -s "$T/s1.sx" "$T/s2.sx"
(cd "$T" && split -l 17 p1.sx part.)
for f in "$T"/part.*; do "$B/gp-sim" -c "$C" "$f"; done >"$T/s3.sx"
check "scoring pieces gives the pieces of scoring whole" cmp -s "$T/s1.sx" "$T/s3.sx"
check "every record has fitness and terms" test "$(grep -c '(fitness [^)]*) (terms (error [^)]*) (hits [0-9]*))' "$T/s1.sx")" -eq 60
"$B/gp-sim" -c "$C" "$T/s1.sx" >"$T/s1b.sx"
check "rescoring a scored stream changes nothing" cmp -s "$T/s1.sx" "$T/s1b.sx"
echo '(ind (id a) (gen 1) (ctl (f (+ (* x (* x (* x x))) (+ (* x (* x x)) (+ (* x x) x))))))' |
	"$B/gp-sim" -c "$C" >"$T/exact.sx"
check "the exact quartic scores 20 hits" grep -q '(hits 20)' "$T/exact.sx"
check "the exact quartic's error is rounding only" awk '{ if (!match($0, /\(error [^)]*\)/)) exit 1; e = substr($0, RSTART + 7, RLENGTH - 8); exit !(e != "" && e + 0 < 1e-12) }' "$T/exact.sx"
echo '(ind (id a) (gen 1) (note "kept as is") (ctl (f x)) (later (1 2)))' | "$B/gp-sim" -c "$C" >"$T/pass.sx"
check "unknown fields pass through unchanged" grep -q '(note "kept as is") (later (1 2)) (ctl (f x))' "$T/pass.sx"
printf '(ind (id a)\n ; a comment\n (gen 1)\n (ctl (f\n  (+ x 1))))\n' | "$B/gp-sim" -c "$C" >"$T/multi.sx"
check "multi-line records with comments are read, one line written" test "$(wc -l <"$T/multi.sx")" -eq 1

"$B/gp-sim" -c "$C" "$T/p1.sx" >/dev/null 2>"$T/quiet.err"
check "no progress on stderr when it is not a terminal" test ! -s "$T/quiet.err"
"$B/gp-sim" -c "$C" -v "$T/p1.sx" >/dev/null 2>"$T/loud.err"
check "progress with -v" grep -q "60/60 scored" "$T/loud.err"

# Selection and stats.
"$B/gp-select" -c "$C" --best 5 "$T/s1.sx" >"$T/best.sx"
check "--best 5 writes five" test "$(wc -l <"$T/best.sx")" -eq 5
sed 's/.*(fitness \([^)]*\)).*/\1/' "$T/best.sx" >"$T/fit"
check "--best is best first" sh -c "sort -g -r '$T/fit' | cmp -s - '$T/fit'"
best_all=$(sed 's/.*(fitness \([^)]*\)).*/\1/' "$T/s1.sx" | sort -g -r | head -1)
check "--best 1 is the fittest" test "$(head -1 "$T/fit")" = "$best_all"
sort -R "$T/s1.sx" >"$T/shuffled.sx"
"$B/gp-select" -c "$C" -s 3 "$T/s1.sx" >"$T/par1.sx"
"$B/gp-select" -c "$C" -s 3 "$T/shuffled.sx" >"$T/par2.sx"
check "tournament selection ignores input order" cmp -s "$T/par1.sx" "$T/par2.sx"
check "tournament selects population parents" test "$(wc -l <"$T/par1.sx")" -eq 60
rm -f "$T/stats.txt"
"$B/gp-select" -c "$C" --best 0 --stats "$T/stats.txt" "$T/s1.sx" >/dev/null
"$B/gp-select" -c "$C" --best 0 --stats "$T/stats.txt" "$T/s1.sx" >/dev/null
check "stats header written once" test "$(grep -c '^Penalty cycle group generation rank error hits fitness$' "$T/stats.txt")" -eq 1
check "one Penalty line per individual per call" test "$(grep -c '^Penalty 1 0 1 ' "$T/stats.txt")" -eq 120
check "ranks run 1..N" test "$(awk '$2 != "cycle" { print $5 }' "$T/stats.txt" | sort -n | uniq | wc -l)" -eq 60

# Breeding.
"$B/gp-breed" -c "$C" -s 3 $small --elitism=0 "$T/par1.sx" >"$T/p2.sx"
check "gp-breed writes population children" test "$(wc -l <"$T/p2.sx")" -eq 60
check "children are generation 2 with ids g2.iK" test "$(grep -c '^(ind (id g2\.i[0-9]*) (gen 2) ' "$T/p2.sx")" -eq 60
check "48 children of crossover (0.8), with two parents" test "$(grep -c '(op crossover) (parents g1\.i[0-9]* g1\.i[0-9]*)' "$T/p2.sx")" -eq 48
check "6 mutants (0.1), one parent each" test "$(grep -E -c '\(op (grow|shrink|switch|cycle)\) \(parents g1\.i[0-9]*\)' "$T/p2.sx")" -eq 6
check "the rest are copies" test "$(grep -c '(op copy)' "$T/p2.sx")" -eq 6
check "children carry no fitness" sh -c "! grep -q '(fitness' '$T/p2.sx'"
"$B/gp-breed" -c "$C" -s 3 $small --elitism=0 "$T/par1.sx" | cmp -s - "$T/p2.sx"
check "breeding is deterministic" test $? -eq 0

# Samples.
"$B/gp-init" -c "$C" -s 2 $small --samples "$T/best.sx" >"$T/fromsamples.sx"
check "--samples: initRecombinationFraction from crossover" test "$(grep -c '(op crossover)' "$T/fromsamples.sx")" -eq 36
check "--samples: initMutationFraction from mutation" test "$(grep -E -c '\(op (grow|shrink|switch|cycle|copy)\)' "$T/fromsamples.sx")" -eq 12
check "--samples: the rest random" test "$(grep -c '(op init-' "$T/fromsamples.sx")" -eq 12

"$B/gp-evolve" -c "$C" -s 2 $small --samples "$T/best.sx" "$T/fromsamples" 2>/dev/null
check "gp-evolve --samples starts from the samples" grep -q '(op crossover) (parents g1\.' "$T/fromsamples/syntax/text/gen-001.sx"
check "and keeps them with the run" cmp -s "$T/best.sx" "$T/fromsamples/raw/text/samples.sx"

# Thesis config (appendix B.2) is accepted as it is.
check "a thesis config file is accepted" "$B/gp-init" -c tests/fixtures/thesis.cfg --character=quartic --population=4

# Bad input: clear errors, exit 1; bad usage: exit 2.
fails_with 1 "^gp-sim: <stdin>:1:25: unexpected ')'" "stray ')' is an error with line:col" sh -c "echo '(ind (id a) (ctl (f x))))' | '$B/gp-sim' -c '$C'"
printf '(ind (id a) (ctl (f (+ x 1' >"$T/trunc.sx"
fails_with 1 "trunc.sx:1:27: unexpected end of input: '(' opened at 1:21 is not closed" "truncated record" "$B/gp-sim" -c "$C" "$T/trunc.sx"
fails_with 1 "unknown node 'frob'" "unknown node" sh -c "echo '(ind (id a) (ctl (f (frob x))))' | '$B/gp-sim' -c '$C'"
printf '(ind (id a) (ctl (f (fr\033[2Job x))))\n' >"$T/escape.sx"
fails_with 1 "unknown node 'fr\\\\x1b\[2Job'" "a control character in a bad name is shown as \\xNN" "$B/gp-sim" -c "$C" "$T/escape.sx"
fails_with 1 "<stdin>:1:21: node '+' takes 2 inputs, got 3" "wrong arity" sh -c "echo '(ind (id a) (ctl (f (+ x 1 2))))' | '$B/gp-sim' -c '$C'"
fails_with 1 "over nodeLimit 3" "records too large for nodeLimit" sh -c "echo '(ind (id a) (ctl (f (+ x (* x x)))))' | '$B/gp-sim' -c '$C' --nodeLimit=3"
fails_with 1 "<stdin>: no records" "empty input" sh -c ": | '$B/gp-sim' -c '$C'"
fails_with 1 "has no (fitness" "gp-select wants scored records" "$B/gp-select" -c "$C" "$T/p1.sx"
printf 'population 10\npopulaton 20\n' >"$T/typo.cfg"
fails_with 1 "typo.cfg:2:1: unknown key 'populaton' (did you mean 'population'?)" "unknown config key names line and nearest key" "$B/gp-init" -c "$T/typo.cfg"
printf 'population ten\n' >"$T/bad.cfg"
fails_with 1 "bad.cfg:1:1: bad value 'ten' for population: expected an integer" "bad config value" "$B/gp-init" -c "$T/bad.cfg"
fails_with 1 "command line: bad value 'x' for tournamentSize" "bad --key=value" "$B/gp-init" -c "$C" --tournamentSize=x
fails_with 2 "unknown option '-q'" "unknown option is a usage error" "$B/gp-sim" -q
fails_with 2 "usage:" "missing option value is a usage error" "$B/gp-select" --best
fails_with 1 "no character 'nosuch'" "unknown character" "$B/gp-init" -c "$C" --character=nosuch
echo '(ind (id a) (gen 1) (ctl (f (/ 1 (- x x)))))' | "$B/gp-sim" -c "$C" >"$T/div.sx"
check "protected division: x/(x-x) scores, no crash" grep -q '(fitness' "$T/div.sx"
# Garbage never crashes a tool: cut records, random bytes, deep nesting.
crashed=0
i=0
while [ $i -lt 30 ]; do
	head -c $((i * 37 + 5)) "$T/s1.sx" >"$T/cut.sx"
	"$B/gp-select" -c "$C" --best 1 "$T/cut.sx" >/dev/null 2>&1
	[ $? -lt 128 ] || crashed=$((crashed + 1))
	head -c 300 /dev/urandom >"$T/noise.sx"
	"$B/gp-sim" -c "$C" "$T/noise.sx" >/dev/null 2>&1
	[ $? -lt 128 ] || crashed=$((crashed + 1))
	i=$((i + 1))
done
check "cut records and random bytes: errors, never a crash ($crashed crashes)" test "$crashed" -eq 0
awk 'BEGIN { printf "(ind (id a) (deep "; for (i = 0; i < 100000; i++) printf "("; print "" }' >"$T/deep.sx"
fails_with 1 "not closed" "100000 unclosed lists: an error, not a stack overflow" "$B/gp-sim" -c "$C" "$T/deep.sx"
awk 'BEGIN { printf "(ind (id a) (ctl (f "; for (i = 0; i < 5000; i++) printf "(sin "; printf "x"; for (i = 0; i < 5000; i++) printf ")"; print ")))" }' >"$T/deeptree.sx"
fails_with 1 "over nodeLimit" "a 5000-deep tree is refused by nodeLimit, not a crash" "$B/gp-sim" -c "$C" --Sin=1 "$T/deeptree.sx"
echo '(ind (id a) (gen 1) (fitness nan) (terms (error nan) (hits 0)) (ctl (f x)))' >"$T/nan.sx"
"$B/gp-select" -c "$C" --best 1 "$T/nan.sx" "$T/s1.sx" >/dev/null 2>&1
fails_with 2 "one input at most" "two inputs are a usage error" "$B/gp-select" -c "$C" --best 1 "$T/nan.sx" "$T/s1.sx"
"$B/gp-select" -c "$C" --best 1 "$T/nan.sx" >"$T/nanbest.sx"
check "a NaN fitness is read and ranked, not a crash" grep -q '(fitness nan)' "$T/nanbest.sx"

for t in gp-init gp-sim gp-select gp-breed gp-blend ghost-render gp-evolve gp-batch gp-plot gp-address; do
	check "$t --help" sh -c "'$B/$t' --help | grep -q '^usage: $t'"
	check "$t -h" sh -c "'$B/$t' -h | grep -q '^usage: $t'"
	check "$t --version" sh -c "'$B/$t' --version | grep -q '^$t (gp toolkit) [0-9]'"
	fails_with 2 "^$t: unknown option" "$t: an unknown option is bad usage (status 2)" "$B/$t" --no-such-option
done

# gp-evolve: a run, and a killed run resumed to the same bytes.
"$B/gp-evolve" -c "$C" -s 5 --population=80 --generations=6 "$T/run" 2>"$T/evolve.err"
check "gp-evolve finishes" test $? -eq 0
for f in syntax/text/gen-001.sx syntax/text/gen-006.sx syntax/text/final.sx syntax/text/population.sx \
	statistics/text/penalty.txt statistics/text/table.txt raw/text/log.txt raw/text/config.cfg raw/text/seed.txt; do
	check "gp-evolve writes $f" test -s "$T/run/$f"
done
check "no temporary files left" sh -c "! find '$T/run' -name '*.tmp*' -o -name tmp | grep -q ."
check "perGenerationOutput records a generation" test "$(wc -l <"$T/run/syntax/text/gen-003.sx")" -eq 5
check "table has one row per generation" test "$(grep -c '^[0-9]' "$T/run/statistics/text/table.txt")" -eq 6
check "penalty.txt has 80 lines per generation" test "$(grep -c '^Penalty [0-9]' "$T/run/statistics/text/penalty.txt")" -eq 480
check "the checkpoint is the last generation" grep -q '^(ind (id g6\.' "$T/run/syntax/text/population.sx"
cp -R "$T/run" "$T/run.before"
"$B/gp-evolve" -c "$C" -s 5 --population=80 --generations=6 "$T/run" 2>/dev/null
check "running a finished run again changes nothing" diff -r "$T/run.before" "$T/run"

# Kill at several points, resume, compare every result file.
for cut in 2 4; do
	r=$T/cut$cut
	"$B/gp-evolve" -c "$C" -s 5 --population=80 --generations=6 --until $cut "$r" 2>/dev/null
	# Pretend generation cut+1 was killed half way: a stats line cut short.
	printf 'Penalty 1 0 %d 1 3.1' $((cut + 1)) >>"$r/statistics/text/penalty.txt"
	check "--until $cut stops after generation $cut" test ! -e "$r/syntax/text/gen-$(printf %03d $((cut + 1))).sx"
	"$B/gp-evolve" "$r" 2>/dev/null
	same=yes
	for f in syntax/text/final.sx syntax/text/best.sx syntax/text/population.sx syntax/text/gen-006.sx statistics/text/penalty.txt statistics/text/table.txt; do
		cmp -s "$T/run/$f" "$r/$f" || same="no ($f)"
	done
	check "resumed after generation $cut: same bytes as uninterrupted: $same" test "$same" = yes
done
# A real kill -9 at a random moment.
r=$T/killed
"$B/gp-evolve" -c "$C" -s 5 --population=80 --generations=6 "$r" 2>/dev/null &
pid=$!
sleep 0.$(awk 'BEGIN { srand(); printf "%d", 1 + rand() * 3 }')
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
# Resumed as it was started: killed before its config was kept, it starts
# over with that config.
"$B/gp-evolve" -c "$C" -s 5 --population=80 --generations=6 "$r" 2>/dev/null
same=yes
for f in syntax/text/final.sx syntax/text/best.sx syntax/text/population.sx statistics/text/penalty.txt statistics/text/table.txt; do
	cmp -s "$T/run/$f" "$r/$f" || same="no ($f)"
done
check "killed with -9 and resumed: same bytes: $same" test "$same" = yes
# The best ever: best.sx is the fittest first record over the generation files.
check "gp-evolve keeps syntax/text/best.sx" test -s "$T/run/syntax/text/best.sx"
awk 'FNR == 1 { f = $0; sub(/.*\(fitness /, "", f); sub(/\).*/, "", f); if (!have || f + 0 > b) { b = f + 0; rec = $0; have = 1 } nextfile }
	END { print rec }' "$T"/run/syntax/text/gen-*.sx >"$T/fittest.sx"
check "best.sx is the fittest record of all generation files" cmp -s "$T/fittest.sx" "$T/run/syntax/text/best.sx"
check "best.sx holds one record with its generation" sh -c "test \$(wc -l <'$T/run/syntax/text/best.sx') -eq 1 && grep -q '(gen [0-9]*)' '$T/run/syntax/text/best.sx'"
check "scored records carry the steps simulated" grep -q '(steps 20)' "$T/run/syntax/text/best.sx"
check "the run log gives steps per second" grep -q '^generation 6 of 6: .* [0-9]* steps, [0-9]* steps/s)$' "$T/run/raw/text/log.txt"
fails_with 0 "is complete" "gp-evolve on a finished run says it is complete" "$B/gp-evolve" "$T/run"

# Stats lines beside the Penalty lines, in the shape the thesis's awk script reads.
pen=$T/run/statistics/text/penalty.txt
check "one Stats header" test "$(grep -c '^Stats cycle group generation rank steps failed fitness$' "$pen")" -eq 1
check "a Stats line per individual" test "$(grep -c '^Stats [0-9]' "$pen")" -eq 480
gawk '
	($1 == "Stats") && ($2 == "cycle") && (titles == 0) { titles = 1; for (f = 1; f <= NF; f++) name[f] = $f; nf = NF }
	($1 == "Stats") && ($2 !~ /cycle/) && ($0 !~ /nan/) {
		if (!($4 in count)) gens++
		count[$4]++
		for (f = 6; f <= NF; f++) { sum[f, $4] += $f; if (!($4 in seen) || $f > max[f, $4]) max[f, $4] = $f }
		seen[$4] = 1
	}
	END { for (g = 1; g <= gens; g++) printf "%d %s %d %.3f %.3f\n", g, name[6], count[g], max[6, g], sum[6, g] / count[g] }' "$pen" >"$T/thesis-stats"
check "Stats lines parse with the thesis-style awk script" sh -c "test \$(wc -l <'$T/thesis-stats') -eq 6 && awk '\$2 != \"steps\" || \$3 != 80 || \$4 != 20 { exit 1 }' '$T/thesis-stats'"
gawk -v tag=Stats -f "$S/awk/table.awk" "$pen" >"$T/stats-table"
check "table.awk reads Stats lines too" sh -c "head -1 '$T/stats-table' | grep -q 'Max.steps' && test \$(grep -c '^[0-9]' '$T/stats-table') -eq 6"

# table.txt after generation 1 of a run stopped there.
"$B/gp-evolve" -c "$C" -s 5 --population=80 --generations=6 --until 1 "$T/one" 2>/dev/null
tab=$T/one/statistics/text/table.txt
check "table.txt exists after generation 1" test -s "$tab"
check "table columns: Max Min Mean Median Std per term, Count, Failed" sh -c "head -1 '$tab' | grep -q '^Gen	Max.error	Min.error	Mean.error	Median.error	Std.error	.*	Max.fitness	Min.fitness	Mean.fitness	Median.fitness	Std.fitness	Count	Failed$'"
awk '$1 == "Penalty" && $2 != "cycle" { n++; f[n] = $NF; s += $NF } END {
	asort(f); m = n % 2 ? f[(n + 1) / 2] : (f[n / 2] + f[n / 2 + 1]) / 2
	printf "1\t%.6g\t%.6g\t%.6g\t%.6g\t%d\t0\n", f[n], f[1], s / n, m, n }' "$T/one/statistics/text/penalty.txt" >"$T/expect1"
awk -F'\t' 'NR == 2 { printf "%s\t%s\t%s\t%s\t%s\t%s\t%s\n", $1, $(NF-6), $(NF-5), $(NF-4), $(NF-3), $(NF-1), $NF }' "$tab" >"$T/got1"
check "generation 1's row: max, min, mean, median of fitness, count, failed" cmp -s "$T/expect1" "$T/got1"
check "a run stopped with --until is not complete" sh -c "'$B/gp-evolve' -v --until 1 '$T/one' 2>&1 | grep -q 'resuming'"

# A config or override that differs from the run's own is refused, naming it.
fails_with 1 "population 90 (the run has 80)" "a differing override is refused with the difference named" "$B/gp-evolve" --population=90 "$T/one"
fails_with 1 "generations 50 (the run has 6)" "a differing config is refused with the difference named" "$B/gp-evolve" -c "$C" "$T/one"
"$B/gp-evolve" --until 2 --population=90 --force "$T/one" 2>/dev/null
check "--force adopts the given config" sh -c "grep -qx 'population 90' '$T/one/raw/text/config.cfg' && test \$(grep -c '(gen 2)' '$T/one/syntax/text/population.sx') -eq 90"

# Progress: generation, elapsed time and an ETA.
"$B/gp-evolve" -c "$C" -s 5 --population=40 --generations=3 -v "$T/verbose" 2>"$T/verbose.err"
check "gp-evolve -v shows the generation, elapsed time and an ETA" grep -q '^gp-evolve: generation 2/3 best .*, elapsed [0-9]*:[0-9][0-9], ETA [0-9]*:[0-9][0-9]$' "$T/verbose.err"

# Elitism: the best individuals are copied unchanged, so the best never gets worse.
"$B/gp-evolve" -c "$C" -s 9 --population=40 --generations=5 --elitism=2 "$T/elite" 2>/dev/null
check "elitism 2 copies two records per generation" test "$(grep -c '(op elite)' "$T/elite/syntax/text/population.sx")" -eq 2
awk 'FNR == 1 { f = $0; sub(/.*\(fitness /, "", f); sub(/\).*/, "", f); if (FILENAME != ARGV[1] && f + 0 < last) bad = 1; last = f + 0; nextfile } END { exit bad }' \
	"$T"/elite/syntax/text/gen-*.sx
check "with elitism each generation's best is no worse than the last" test $? -eq 0
"$B/gp-select" -c "$C" --elitism=2 -g 4 "$T/elite/syntax/text/population.sx" >"$T/elite-parents.sx"
"$B/gp-select" -c "$C" --best 2 "$T/elite/syntax/text/population.sx" >"$T/elite-best.sx"
check "gp-select with elitism puts the best first" sh -c "head -2 '$T/elite-parents.sx' | cmp -s - '$T/elite-best.sx'"

# stopFitness: the run ends when its best reaches it, and is complete.
"$B/gp-evolve" -c "$C" -s 5 --population=80 --generations=30 --stopFitness=-0.01 "$T/stop" 2>/dev/null
check "stopFitness ends the run early" test ! -e "$T/stop/syntax/text/gen-030.sx"
check "a stopped run has final.sx and is recorded complete" test -s "$T/stop/syntax/text/final.sx" -a -s "$T/stop/raw/text/complete.txt"
fails_with 0 "is complete: stopped after generation" "a run stopped at stopFitness resumes as complete" "$B/gp-evolve" "$T/stop"

# -c NAME finds a shipped config from any directory.
(cd "$T" && "$B/gp-init" -c quartic --print-config) >"$T/byname.cfg" 2>&1
check "-c quartic finds the shipped config by name" grep -qx 'population 500' "$T/byname.cfg"
(cd "$T" && "$B/gp-init" -c quartic.cfg --print-config) >"$T/byname2.cfg" 2>&1
check "-c quartic.cfg too" cmp -s "$T/byname.cfg" "$T/byname2.cfg"
fails_with 1 "started with seed 5, not 6" "resuming with another seed is refused" "$B/gp-evolve" -c "$C" -s 6 "$T/run"
fails_with 1 "typo.cfg:2:1: unknown key" "gp-evolve reports config errors" "$B/gp-evolve" -c "$T/typo.cfg" "$T/badrun"
check "a failed start leaves no config behind" test ! -e "$T/badrun/raw/text/config.cfg"
fails_with 2 "no run directory" "gp-evolve without a run is a usage error" "$B/gp-evolve" -c "$C"

done_testing
