#!/bin/sh
# A run's best individual: best.sx kept by gp-evolve on a physics character,
# drawn by ghost-render by default; --generation N draws generation N's
# best as it was scored; a replay that differs from its record exits 1.
. tests/sh/tap.sh
G=$B/ghost-render
R=$T/root
export GP_DATA_ROOT="$R"
addr=job:seq:evolution:creature.batch-001:run-001
run=$R/job/seq/evolution/creature/batch-001/run-001
vis=$R/job/seq/visualisation/creature/batch-001/run-001/ghost/png
"$B/gp-evolve" -c creature -s 3 --population=8 --generations=3 --maxSteps=120 --elitism=1 "$addr" 2>/dev/null
check "a creature run keeps best.sx" test -s "$run/syntax/text/best.sx"
# best.sx is the first record of the generation it came from, and no
# later generation's best beats it when both are scored in that
# generation (a physics fitness weighs its penalties by phi).
bg=$(sed -n '1s/.*(gen \([0-9]*\)).*/\1/p' "$run/syntax/text/best.sx")
check "best.sx is the best of the generation it came from" sh -c "head -n 1 '$run/syntax/text/gen-$(printf %03d "${bg:-0}")'.sx | cmp -s - '$run/syntax/text/best.sx'"
fitness() { sed -n '1s/.*(fitness \([^)]*\)).*/\1/p' "$1"; }
beaten=
for k in $(seq $((${bg:-0} + 1)) 3); do
	"$B/gp-sim" -c "$run/raw/text/config.cfg" -g "$k" "$run/syntax/text/best.sx" >"$T/now.sx"
	awk -v a="$(fitness "$T/now.sx")" -v b="$(fitness "$run/syntax/text/gen-00$k.sx")" 'BEGIN { exit !(a + 0 >= b + 0) }' ||
		beaten="$beaten $k"
done
check "no later generation's best beats it scored in the same generation" test -z "$beaten"
best=$(sed -n '1s/^(ind (id \([^)]*\)).*/\1/p' "$run/syntax/text/best.sx")
"$G" --size 96x54 "$addr" 2>"$T/err"
check "ghost-render of a run draws best.sx's individual" test -f "$vis/$best.png"
check "and replays it as scored, in its own generation" test ! -s "$T/err"
g2=$(sed -n '1s/^(ind (id \([^)]*\)).*/\1/p' "$run/syntax/text/gen-002.sx")
"$G" --generation 2 --size 96x54 "$addr" 2>"$T/err2"
check "--generation 2 draws generation 2's best" test -f "$vis/$g2.png"
check "--generation 2 replays it with no warning" test ! -s "$T/err2"
"$G" -g 2 --size 96x54 -o "$T/g2.png" "$run" 2>"$T/err3"
check "-g 2 on a run draws generation 2's best too, with no warning" sh -c "test -f '$T/g2.png' && test ! -s '$T/err3' && cmp -s '$T/g2.png' '$vis/$g2.png'"
fails_with 1 "no syntax/text/gen-009.sx" "--generation of a generation not run is an error" "$G" --generation 9 -o "$T/x.png" "$run"
fails_with 2 "for a file of records give -g" "--generation needs a run" "$G" --generation 2 -o "$T/x.png" "$run/syntax/text/best.sx"
"$G" --size 120x90 --grid 2x2 "$addr" 2>"$T/err4"
check "--grid draws the generation best.sx came from" test -f "$vis/grid-gen-$(printf %03d "$bg").png"
check "--grid replays without a warning" test ! -s "$T/err4"
# What tells best.sx from the last generation's best in the checks above:
# this run's best ever is from before its last generation.
check "(the best ever is from generation $bg, before the last, 3)" test "${bg:-3}" -lt 3

# A record whose fitness does not replay: exit 1, unless --force.
cp "$run/syntax/text/best.sx" "$T/best.orig"
sed 's/(fitness [^)]*)/(fitness 99.5)/' "$T/best.orig" >"$run/syntax/text/best.sx"
fails_with 1 "replayed fitness .* differs from recorded fitness 99.5" "a replay mismatch exits 1" "$G" --size 64x36 -o "$T/m.png" "$run"
check "and writes no image" test ! -e "$T/m.png"
"$G" --force --size 64x36 -o "$T/m.png" "$run" 2>"$T/err5"
check "--force draws it with a warning" sh -c "test -f '$T/m.png' && grep -q 'warning: .*differs from recorded fitness 99.5' '$T/err5'"
cp "$T/best.orig" "$run/syntax/text/best.sx"

# Elitism on a physics character: the copy is scored again in its new
# generation (phi changes), so it carries its own fitness.
check "elite copies are in every later generation" test "$(grep -c '(op elite)' "$run/syntax/text/population.sx")" -eq 1

# Compared as each was scored, an earlier generation's best would have
# stayed: creature seed 6 (8 x 4, 120 steps) has generation 1's best
# fitter than generation 2's, yet generation 1's best scored in generation
# 2 is not.  A run stopped after generation 2 and resumed rebuilds the
# same best.sx.
"$B/gp-evolve" -c creature -s 6 --population=8 --generations=4 --maxSteps=120 "$T/s6" 2>/dev/null
f1=$(fitness "$T/s6/syntax/text/gen-001.sx") f2=$(fitness "$T/s6/syntax/text/gen-002.sx")
check "(seed 6: generation 1's best $f1 is fitter as scored than generation 2's $f2)" awk -v a="$f1" -v b="$f2" 'BEGIN { exit !(a + 0 > b + 0) }'
check "seed 6: best.sx is not generation 1's best" sh -c "! head -n 1 '$T/s6/syntax/text/gen-001.sx' | cmp -s - '$T/s6/syntax/text/best.sx'"
"$B/gp-evolve" -c creature -s 6 --population=8 --generations=4 --maxSteps=120 --until 2 "$T/s6r" 2>/dev/null
"$B/gp-evolve" "$T/s6r" 2>/dev/null
check "a run resumed after generation 2 ends with the same best.sx" cmp -s "$T/s6/syntax/text/best.sx" "$T/s6r/syntax/text/best.sx"
# A regression's fitness does not change with the generation: there best.sx
# is the fittest first record of all generation files.
"$B/gp-evolve" -c quartic -s 2 --generations=8 "$T/q" 2>/dev/null
awk 'FNR == 1 { f = $0; sub(/.*\(fitness /, "", f); sub(/\).*/, "", f); if (!have || f + 0 > b) { b = f + 0; rec = $0; have = 1 } nextfile }
	END { print rec }' "$T/q"/syntax/text/gen-*.sx >"$T/fittest.sx"
check "quartic: best.sx is the fittest record of all generation files" cmp -s "$T/fittest.sx" "$T/q/syntax/text/best.sx"
# A generation killed after it wrote best.sx but before its checkpoint left
# a best.sx the checkpoint does not know (here one claiming fitness 99): a
# resumed run takes it back from the generation files, served and per
# generation alike, and gp-select --recover alone does the same.
for how in served per-generation; do
	flag=
	[ "$how" = served ] || flag=--per-generation
	"$B/gp-evolve" -c quartic -s 2 --generations=8 --until 4 "$T/q-$how" 2>/dev/null
	sed 's/(fitness [^)]*)/(fitness 99)/' "$T/q-$how/syntax/text/best.sx" >"$T/fake.sx" &&
		cp "$T/fake.sx" "$T/q-$how/syntax/text/best.sx"
	"$B/gp-evolve" $flag "$T/q-$how" 2>/dev/null
	check "$how: a resumed run's best.sx is the whole run's, not a killed generation's" cmp -s "$T/q/syntax/text/best.sx" "$T/q-$how/syntax/text/best.sx"
done
cp "$T/fake.sx" "$T/q-served/syntax/text/best.sx"
"$B/gp-select" -c "$T/q-served/raw/text/config.cfg" --recover "$T/q-served" 2>"$T/recover.err"
check "gp-select --recover: best.sx from the generation files" cmp -s "$T/q/syntax/text/best.sx" "$T/q-served/syntax/text/best.sx"
"$B/gp-select" -c "$T/q-served/raw/text/config.cfg" -g 3 --keep "$T/q-served" "$T/q-served/syntax/text/population.sx" 2>"$T/keep.err"
fails_with 2 "^gp-select: --times needs RUN,FIRST,BEGAN,SCORING,SCORED: five numbers" "gp-select --times refuses what is not five numbers" \
	"$B/gp-select" -c "$T/q-served/raw/text/config.cfg" -g 9 --keep "$T/q-served" --times 1,2,3 "$T/q-served/syntax/text/population.sx"
check "gp-select --keep refuses a generation that does not follow the checkpoint" grep -q "^gp-select: generation 3 does not follow the checkpoint's, 8" "$T/keep.err"

done_testing
