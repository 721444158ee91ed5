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
awk 'FNR == 1 { f = $0; sub(/.*\(fitness /, "", f); sub(/\).*/, "", f); if (!have || f + 0 > b) { b = f + 0; rec = $0; have = 1 } nextfile }
	END { print rec }' "$run"/syntax/text/gen-*.sx >"$T/fittest.sx"
check "best.sx is the fittest record of all generation files" cmp -s "$T/fittest.sx" "$run/syntax/text/best.sx"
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
bg=$(sed -n '1s/.*(gen \([0-9]*\)).*/\1/p' "$run/syntax/text/best.sx")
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

done_testing
