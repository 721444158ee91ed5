#!/bin/sh
# bench/ablate at a tiny budget: the table's shape, its bytes the same on a
# second table (all but the CPU seconds), a batch judged again, and the
# variant characters its edits make from biped-stride.
. tests/sh/tap.sh
export GP_DATA_ROOT="$T/root"
tiny="-n 1 -s 2 --population=8 --generations=2 --maxSteps=100"

sh bench/ablate $tiny baseline servo-off >"$T/one.txt" 2>"$T/one.err"
check "bench/ablate exits 0" test $? -eq 0
check "the table: a budget line, a legend, a header and one row a variant, in order" awk '
	NR == 1 && /^# ablate biped-stride: 1 seeds a variant from seed 2, each census -j 1, budget population 8 x generations 2 x maxSteps 100 steps$/ { a = 1 }
	NR == 2 && /^# walks, upright/ { l = 1 }
	NR == 3 && $1 == "variant" && $2 == "walks" && $3 == "upright" && $4 == "median_rear" && $5 == "best_rear" && $6 == "median_steps" && $7 == "cpu_s" { h = 1 }
	NR > 3 && NF == 7 && $2 ~ /^[01]\/1$/ && $3 ~ /^[01]\/1$/ && $4 ~ /^-?[0-9]+\.[0-9][0-9][0-9]$/ && $5 == $4 && $6 ~ /^[0-9]+$/ && $7 ~ /^[0-9]+$/ { r[++n] = $1 }
	END { exit !(a && l && h && n == 2 && r[1] == "baseline" && r[2] == "servo-off" && NR == 5) }' "$T/one.txt"
check "each variant is a census batch of its own" \
	test -s "$GP_DATA_ROOT/census/ablate/evolution/biped-stride-baseline/batch-001/data/statistics/text/census.txt" -a \
	-s "$GP_DATA_ROOT/census/ablate/evolution/biped-stride-servo-off/batch-001/data/statistics/text/census.txt"
v=$GP_DATA_ROOT/census/ablate/evolution/biped-stride-servo-off/batch-001/data/config/text
check "servo-off evolves on a character without servos, biped-stride's otherwise" sh -c "
	! grep -q '(servo ' '$v/character.sx' && grep -q '(servo ' '$S/characters/biped-stride.sx' &&
	sed 's/ (servo [0-9.]* [0-9.]*)//g' '$S/characters/biped-stride.sx' | cmp -s - '$v/character.sx'"

sh bench/ablate $tiny baseline servo-off >"$T/two.txt" 2>/dev/null
check "a second table (batch-002) is the same bytes but for the CPU seconds" sh -c "
	test -d '$GP_DATA_ROOT/census/ablate/evolution/biped-stride-baseline/batch-002' &&
	awk '{ \$7 = \"\" } 1' '$T/one.txt' >'$T/one.cut' && awk '{ \$7 = \"\" } 1' '$T/two.txt' >'$T/two.cut' &&
	cmp -s '$T/one.cut' '$T/two.cut'"
sh bench/ablate $tiny -b 1 baseline servo-off >"$T/again.txt" 2>/dev/null
check "-b 1 judges batch-001 again, without evolving: the same table" sh -c "
	cmp -s '$T/one.txt' '$T/again.txt' && ! test -d '$GP_DATA_ROOT/census/ablate/evolution/biped-stride-baseline/batch-003'"

# Every edit of bench/ablation changes biped-stride, and the result is a
# character gp-init takes.
for e in servo-off symmetry-off steps-off; do
	sed -f bench/ablation/$e.sed "$S/characters/biped-stride.sx" >"$T/$e.sx"
	sed "s|^character .*|character $T/$e.sx|" "$S/configs/biped-stride.cfg" >"$T/$e.cfg"
	check "$e: the edit changes biped-stride and gp-init takes the result" sh -c "
		! cmp -s '$S/characters/biped-stride.sx' '$T/$e.sx' && '$B/gp-init' -c '$T/$e.cfg' --population=2 >/dev/null"
done
check "symmetry-off has no (symmetry ...) and every joint angle a controller" sh -c "
	! grep -q '(symmetry' '$T/symmetry-off.sx' && '$B/gp-init' -c '$T/symmetry-off.cfg' --population=1 | grep -q '(hip.r.x '"
check "steps-off pays no step factor" sh -c "grep -q '(let stepping 1)' '$T/steps-off.sx' && ! grep -q '(let stepping (map' '$T/steps-off.sx'"

fails_with 2 "unknown variant 'nosuch'" "an unknown variant is a usage error" sh bench/ablate $tiny nosuch
check "--list names every variant, the baseline first" sh -c "
	sh bench/ablate --list | awk 'NR == 1 && \$1 == \"baseline\" { b = 1 } END { exit !(b && NR == 10) }'"
done_testing
