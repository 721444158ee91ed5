#!/bin/sh
# The physics characters through the tools: determinism under -j and split
# streams, every shipped character evolving, batches with islands and
# crowding, and the thesis's own config as a batch.
. tests/sh/tap.sh
C=$S/configs/creature.cfg
quick="--population=12 --generations=2 --maxSteps=80"

"$B/gp-init" -c "$C" -s 4 $quick >"$T/pop.sx"
"$B/gp-sim" -c "$C" $quick -j 1 "$T/pop.sx" >"$T/j1.sx"
"$B/gp-sim" -c "$C" $quick -j 2 "$T/pop.sx" >"$T/j2.sx"
check "creature: -j 1 and -j 2 give the same bytes" cmp -s "$T/j1.sx" "$T/j2.sx"
(cd "$T" && split -l 5 pop.sx piece.)
for p in "$T"/piece.*; do "$B/gp-sim" -c "$C" $quick -j 2 "$p"; done >"$T/split.sx"
check "creature: scoring pieces gives the pieces of scoring whole" cmp -s "$T/j1.sx" "$T/split.sx"
"$B/gp-sim" -c "$C" $quick -j 2 "$T/pop.sx" | cmp -s - "$T/j1.sx"
check "creature: scoring twice gives the same bytes" test $? -eq 0
check "creature: five terms, goal first" grep -q '(terms (distance [^)]*) (xmax [^)]*) (height [^)]*) (direction [^)]*) (early [^)]*))' "$T/j1.sx"
head -1 "$T/pop.sx" >"$T/one.sx"
"$B/gp-sim" -c "$C" $quick --trace "$T/trace.txt" "$T/one.sx" >/dev/null
check "--trace writes a header and one frame a step" sh -c "head -1 '$T/trace.txt' | grep -q '^(trace (id g1.i0)' && test \$(grep -c '^(frame' '$T/trace.txt') -ge 1"
"$B/gp-sim" -c "$C" $quick "$T/pop.sx" 2>/dev/null >"$T/stdout.sx"
check "gp-sim writes its records and nothing from ODE to stdout" \
	test "$(grep -c '^(ind .*(fitness ' "$T/stdout.sx")" -eq "$(wc -l <"$T/pop.sx")" -a "$(wc -l <"$T/stdout.sx")" -eq "$(wc -l <"$T/pop.sx")"

# Failures are read from the run itself: a creature whose torso rises over
# heightLimit fails (a failure score of -1 - 5 phi, far above -1e29), and
# table.txt counts it in Failed, out of the statistics.
"$B/gp-evolve" -c "$C" -s 2 $quick --heightLimit=0.8 "$T/fails" 2>/dev/null
tab=$T/fails/statistics/text/table.txt
awk '$1 == "Stats" && $2 != "cycle" && $7 == 1 { n[$4]++ } END { printf "%d %d\n", n[1], n[2] }' "$T/fails/statistics/text/penalty.txt" >"$T/stats-failed"
awk -F'\t' 'NR > 1 { printf "%s%d", (NR > 2 ? " " : ""), $NF } END { print "" }' "$tab" >"$T/table-failed"
check "some creatures fail (Stats lines say which)" sh -c "test \$(awk '{ print \$1 + \$2 }' '$T/stats-failed') -gt 0"
check "Failed counts a physics character's failures" cmp -s "$T/stats-failed" "$T/table-failed"
check "Count and Failed add up to the population" awk -F'\t' 'NR > 1 && $(NF - 1) + $NF != 12 { bad = 1 } END { exit bad }' "$tab"
check "scored creatures carry the steps simulated" grep -q '(steps [1-9][0-9]*)' "$T/fails/syntax/text/population.sx"
"$B/gp-evolve" -c "$C" -s 2 $quick --heightLimit=0 "$T/allfail" 2>/dev/null
check "when all fail, none is counted and the statistics are '-'" \
	awk -F'\t' 'NR == 2 { exit !($2 == "-" && $(NF - 1) == 0 && $NF == 12) }' "$T/allfail/statistics/text/table.txt"

# World settings ODE would abort on are refused when the config is read.
fails_with 1 "bad value '0' for stepSize" "gp-sim refuses stepSize 0 (ODE would abort)" "$B/gp-sim" -c "$C" --stepSize=0 "$T/one.sx"
fails_with 1 "bad value 'inf' for worldGravity" "gp-sim refuses an infinite gravity" "$B/gp-sim" -c "$C" --worldGravity=inf "$T/one.sx"
printf 'character creature\nstepSize -0.01\n' >"$T/neg.cfg"
fails_with 1 "$T/neg.cfg:2:1: bad value '-0.01' for stepSize" "and names the config line" "$B/gp-sim" -c "$T/neg.cfg" "$T/one.sx"

# A world that breaks down inside ODE (constraint force mixing of almost
# nothing) ends gp-sim with status 1 and a hint, not with ODE's abort.
"$B/gp-init" -c "$S/configs/biped-feet.cfg" -s 1 --population=30 >"$T/p30.sx"
fails_with 1 "broke down inside ODE; check the world settings" "an ODE internal error exits 1 with a hint" \
	"$B/gp-sim" -c "$S/configs/biped-feet.cfg" -j 2 --worldCFM=1e-20 "$T/p30.sx"

# Every shipped character evolves with its own config: final.sx holds
# finalGenerationOutput scored records (at most the population).
evolved=0
for cfg in "$S"/configs/*.cfg; do
	name=${cfg##*/}
	name=${name%.cfg}
	[ "$name" = quartic ] && continue
	"$B/gp-evolve" -c "$cfg" -s 1 -j 2 --population=10 --generations=2 --maxSteps=60 "$T/ev-$name" 2>"$T/ev-$name.err"
	want=$(awk '$1 == "finalGenerationOutput" { n = $2 } END { print n }' "$T/ev-$name/raw/text/config.cfg")
	[ "$want" -gt 10 ] 2>/dev/null && want=10
	check "$name evolves under gp-evolve with its own config" \
		test "$(grep -c '^(ind (id [^)]*) (gen [0-9]*) .*(fitness [^)]*) (terms ' "$T/ev-$name/syntax/text/final.sx")" -eq "${want:-0}"
	evolved=$((evolved + 1))
done
check "every shipped physics config was evolved ($evolved)" test "$evolved" -eq "$(ls "$S"/configs/*.cfg | grep -vc '/quartic.cfg$')" -a "$evolved" -ge 10

# Machines differ in the maths library variant glibc picks (FMA, AVX2, AVX
# or plain SSE2 builds of sin, cos, atan2 ...) and in the lanes the joint
# angles are read in (four with AVX, else two; gp::have_avx follows the
# mask): masking those CPU features stands in for another machine, and the
# scores must not change by a bit.
"$B/gp-init" -c "$S/configs/biped-feet.cfg" -s 3 --population=40 >"$T/cpu.sx"
"$B/gp-sim" -c "$S/configs/biped-feet.cfg" -j 2 --maxSteps=400 "$T/cpu.sx" >"$T/cpu-native.sx"
GLIBC_TUNABLES=glibc.cpu.hwcaps=-FMA,-FMA4,-AVX2,-AVX,-AVX512F \
	"$B/gp-sim" -c "$S/configs/biped-feet.cfg" -j 2 --maxSteps=400 "$T/cpu.sx" >"$T/cpu-plain.sx"
check "scores are byte-identical with the CPU's FMA and AVX maths variants masked" cmp -s "$T/cpu-native.sx" "$T/cpu-plain.sx"
# Controllers run as machine code (lib/gp/jit.cc) where they can; GP_JIT=0
# keeps them interpreted, which must give the very same scores.
GP_JIT=0 "$B/gp-sim" -c "$S/configs/biped-feet.cfg" -j 2 --maxSteps=400 "$T/cpu.sx" >"$T/cpu-interpreted.sx"
check "scores are byte-identical with the controllers interpreted (GP_JIT=0)" cmp -s "$T/cpu-native.sx" "$T/cpu-interpreted.sx"
# A symmetric character's paired trees run as two-lane code on both sides'
# inputs side by side (lib/gp/jit_lanes.cc); interpreted, each side's own
# inputs: the same scores, a plain set of trees and a blend of two.
"$B/gp-init" -c "$S/configs/biped-walk-staged.cfg" -s 5 --population=30 >"$T/pair.sx"
"$B/gp-sim" -c "$S/configs/biped-walk-staged.cfg" -j 2 --maxSteps=400 "$T/pair.sx" >"$T/pair-native.sx"
GP_JIT=0 "$B/gp-sim" -c "$S/configs/biped-walk-staged.cfg" -j 2 --maxSteps=400 "$T/pair.sx" >"$T/pair-interpreted.sx"
check "paired trees score byte-identically with the controllers interpreted (GP_JIT=0)" cmp -s "$T/pair-native.sx" "$T/pair-interpreted.sx"
"$B/gp-sim" -c "$S/configs/biped-stride-blend.cfg" "$S/blends/walk-balance-stride-blend.sx" >"$T/pair-blend-native.sx"
GP_JIT=0 "$B/gp-sim" -c "$S/configs/biped-stride-blend.cfg" "$S/blends/walk-balance-stride-blend.sx" >"$T/pair-blend-interpreted.sx"
check "and so does a blend of paired trees" cmp -s "$T/pair-blend-native.sx" "$T/pair-blend-interpreted.sx"
GLIBC_TUNABLES=glibc.cpu.hwcaps=-FMA,-FMA4,-AVX2,-AVX,-AVX512F \
	"$B/gp-sim" -c "$S/configs/biped-walk.cfg" -g 40 "$S/blends/walker.sx" | grep -o '(fitness [^)]*)' >"$T/walker-plain"
check "and the shipped walker scores as recorded" test "$(cat "$T/walker-plain")" = "$(grep -o '(fitness [^)]*)' "$S/blends/walker.sx")"

# The shipped walker steps: on biped-walk it replays its recorded fitness,
# lasts every step, ends upright with the pelvis well forward, and both feet
# have moved on (a fall forward would leave the pelvis low and a foot behind).
W=$S/blends/walker.sx
wcfg=$S/configs/biped-walk.cfg
"$B/ghost-render" -c "$wcfg" --size 64x36 -o "$T/walker.png" "$W" 2>"$T/walker.err"
check "the shipped walker replays its recorded fitness on biped-walk" test ! -s "$T/walker.err"
"$B/gp-sim" -c "$wcfg" -g 40 --trace "$T/walker.trace" "$W" >/dev/null
set -- $(awk '/^\(frame/ { n++; for (i = 1; i <= NF; i++) {
		if ($i == "(pelvis") { py = $(i + 2); pz = $(i + 3) }
		if ($i == "(foot.l") lz = $(i + 3)
		if ($i == "(foot.r") rz = $(i + 3) } }
	END { print n, py, pz, (lz < rz ? lz : rz) }' "$T/walker.trace")
check "the walker lasts all 1000 steps" test "$1" -eq 1000
check "and ends upright, 3.5 or more forward, its rear foot past 2 ($2 $3 $4)" \
	awk -v y="$2" -v z="$3" -v rear="$4" 'BEGIN { exit !(y > 6 && z > 3.5 && rear > 2) }'

# Batches of the creature with islands and with crowding, to the end.
export GP_DATA_ROOT="$T/root"
"$B/gp-batch" -c "$C" -n 2 -j 2 $quick --generations=4 --evolutionType=multiGroup --numGroups=3 --groupGenerations=2 \
	lab:islands:evolution:creature 2>/dev/null
b=$GP_DATA_ROOT/lab/islands/evolution/creature/batch-001
check "a creature batch with islands runs to the end" test "$(awk '$2 == 4' "$b/data/statistics/text/summary.txt" | wc -l)" -eq 2
check "its stats lines carry three groups" test "$(awk '$2 != "cycle" { print $3 }' "$b/run-001/statistics/text/penalty.txt" | sort -u | wc -l)" -eq 3
"$B/gp-batch" -c "$C" -n 2 -j 2 $quick --generations=4 --crowding=1 --crowdGenerations=3 lab:crowding:evolution:creature 2>/dev/null
b=$GP_DATA_ROOT/lab/crowding/evolution/creature/batch-001
check "a creature batch with crowding runs to the end" test "$(awk '$2 == 4' "$b/data/statistics/text/summary.txt" | wc -l)" -eq 2
check "its populations were made by crowding" grep -q '(op \(crowd-\|survivor\)' "$b/run-002/syntax/text/gen-003.sx"

# The thesis's configuration (its appendix B.2) as typed, its BipedStats
# the biped with feet: population and steps cut down to keep the test short.
"$B/gp-batch" -c tests/fixtures/thesis.cfg -n 1 --population=16 --generations=2 --maxSteps=60 lab:thesis:evolution:biped-feet 2>"$T/thesis.err"
check "the thesis config runs as a batch" test $? -eq 0 -a -s "$GP_DATA_ROOT/lab/thesis/evolution/biped-feet/batch-001/run-001/syntax/text/final.sx"
check "with its tournament size and node limit" sh -c "grep -qx 'tournamentSize 12' '$GP_DATA_ROOT/lab/thesis/evolution/biped-feet/batch-001/data/config/text/run.cfg' && grep -qx 'nodeLimit 150' '$GP_DATA_ROOT/lab/thesis/evolution/biped-feet/batch-001/data/config/text/run.cfg'"

# replays FILE LINE NAME ARGS...: gp-sim ARGS (a --gait replay) into
# $T/FILE, whose line for the record must be LINE.
replays() {
	r_file=$1 r_line=$2 r_name=$3
	shift 3
	"$B/gp-sim" "$@" >"$T/$r_file"
	check "$r_name" grep -qx "$r_line" "$T/$r_file"
}

# The gait census: gp-sim --gait measures a replay, bench/census a batch.
"$B/gp-sim" -c "$wcfg" --gait "$W" >"$T/gait.txt"
check "gp-sim --gait: a header and one line for the walker, upright all 1000 steps" \
	awk 'NR == 1 && $1 == "id" && $12 == "walks" { h = 1 } NR == 2 && $3 == 1000 && $4 == "yes" { w = 1 } END { exit !(h && w && NR == 2) }' "$T/gait.txt"
fails_with 2 "gait-height goes with --gait" "gp-sim: --gait-height alone is a usage error" \
	"$B/gp-sim" -c "$wcfg" --gait-height 4 "$W"
fails_with 1 "needs (feet A B)" "gp-sim --gait: a character without feet is an error" \
	"$B/gp-sim" -c "$C" --gait "$T/one.sx"
sh bench/census -c "$S/configs/biped-walk.cfg" -n 2 -s 3 --population=8 --generations=1 --maxSteps=40 lab:census:evolution:biped-walk.batch-001 \
	>"$T/census.out" 2>"$T/census.err"
cen=$GP_DATA_ROOT/lab/census/evolution/biped-walk/batch-001/data/statistics/text/census.txt
check "bench/census: seeds 3 and 4 judged, the totals and the budget (wall and CPU seconds) in its table" \
	awk '$1 == "3" || $1 == "4" { n++ } /^# total: [0-9]+ of 2 walk/ { t = 1 } /population 8 x generations 1 x maxSteps 40 steps; wall [0-9]+ s, [0-9]+ CPU s,/ { b = 1 } END { exit !(n == 2 && t && b) }' "$cen"
check "and prints the same table" cmp -s "$cen" "$T/census.out"
check "and says that generation 1 was grown at random" grep -qx '# start: generation 1 grown at random' "$cen"
check "and how long each best stays up replayed to 3 x maxSteps: from its steps to 120, as long as its steps where it fell" \
	awk '/^# lasts: .*[(]120[)]$/ { l = 1 } $1 == "seed" { for (i = 1; i <= NF; i++) c[$i] = i; ok = c["lasts"] == NF - 1; next }
		/^#/ { next }
		{ n++; s = $c["steps"]; x = $c["lasts"]; if (x !~ /^[0-9]+$/ || x < s || x > 120 || (s < 40 && x != s)) bad++ }
		END { exit !(l && ok && n == 2 && !bad) }' "$cen"
# A seeded census says what it was seeded from.
sh bench/census -c "$S/configs/biped-stride-seeded.cfg" -n 1 --population=8 --generations=1 --maxSteps=40 \
	lab:census:evolution:biped-stride.batch-001 >"$T/census-seeded.out" 2>"$T/census-seeded.err"
check "bench/census of biped-stride-seeded.cfg names its seed on its start line" \
	grep -qE '^# start: 0[.]5 of generation 1 copies of hand[.]walker [(]the batch.s copy seed-[0-9a-f]{16}[.]sx of initSeed[)], 1 to 4 constants moved by 0[.]3; the rest grown at random$' "$T/census-seeded.out"

# The census's best with the means for walking replays as recorded.
replays servo-gait.txt 'g10.i14 0.4640098872360119 1000 yes 6.156 0.869 1.152 -0.589 0 1 0 no' "walker-servo.sx replays its census line on biped-walk-servo" \
	-c "$S/configs/biped-walk-servo.cfg" -s 4 --generations=10 --gait "$S/blends/walker-servo.sx"

# The staged fitness: the census's best replays its census line and its
# score; a biped that stands still earns nothing, where biped-walk-servo
# pays it 0.15.
replays staged-gait.txt 'g9.i47 0.5482451526447809 518 no 4.998 0.705 3.640 1.236 3 3 0 no' "walker-staged.sx replays its census line on biped-walk-staged" \
	-c "$S/configs/biped-walk-staged.cfg" -s 3 --generations=10 --gait "$S/blends/walker-staged.sx"
"$B/gp-sim" -c "$S/configs/biped-walk-staged.cfg" -s 3 -g 9 --generations=10 "$S/blends/walker-staged.sx" >"$T/staged.sx"
check "and scores as recorded" grep -q '(fitness 0.5482451526447809)' "$T/staged.sx"
printf '(ind (id g1.i0) (gen 1) (group 0) (ctl (hip.l.x 0) (hip.l.z 0) (knee.l 0) (ankle.l 0)))\n' >"$T/still.sx"
# (Held straight, this biped stands for 500 steps.)
"$B/gp-sim" -c "$S/configs/biped-walk-staged.cfg" -g 40 --maxSteps=500 "$T/still.sx" >"$T/still-staged.sx"
"$B/gp-sim" -c "$S/configs/biped-walk-servo.cfg" -g 40 --maxSteps=500 "$T/still.sx" >"$T/still-servo.sx"
check "standing still scores 0 on biped-walk-staged, about 0.15 on biped-walk-servo" \
	sh -c "grep -q '(fitness 0) .*(steps 500)' '$T/still-staged.sx' && grep -q '(fitness 0.149.*(steps 500)' '$T/still-servo.sx'"

# The census's best at the full budget (300 x 40 x 1000) replays its line.
replays full-gait.txt 'g40.i264 3.911837180082076 1000 yes 6.109 0.905 7.824 -0.291 1 0 0 no' "walker-full.sx replays its census line on biped-walk-staged" \
	-c "$S/configs/biped-walk-staged.cfg" -s 1 --gait "$S/blends/walker-full.sx"

# The hand-written walker (share/blends/README) needs the body sensors: it
# replays its census line on biped-walk-body, upright all 1000 steps with
# four and five alternating steps; without (sensors ... body) the
# character cannot read its trees.
replays hand-gait.txt 'hand.walker 0.6819673625616675 1000 yes 5.961 0.611 4.696 0.148 4 5 0 no' "walker-hand.sx replays its census line on biped-walk-body" \
	-c "$S/configs/biped-walk-body.cfg" --gait "$S/blends/walker-hand.sx"
sed 's/(sensors joint contact balance time body)/(sensors joint contact balance time)/' \
	"$S/characters/biped-walk-body.sx" >"$T/no-body.sx"
sed "s|^character .*|character $T/no-body.sx|" "$S/configs/biped-walk-body.cfg" >"$T/no-body.cfg"
fails_with 1 "unknown node 'body'" "and is refused where the body sensors are off" \
	"$B/gp-sim" -c "$T/no-body.cfg" --gait "$S/blends/walker-hand.sx"

# biped-stride, the census's biped (a human leg's ranges, the gait clock,
# a fitness of counted steps): its evolved best and its hand-tuned walker
# replay their census lines; the hand-tuned one walks by the census.
replays stride-gait.txt 'g10.i255 4.05422705369617 1000 yes 6.393 0.864 3.990 -0.296 3 3 0 no' "walker-stride-random.sx replays its census line on biped-stride" \
	-c "$S/configs/biped-stride.cfg" -s 1 --gait "$S/blends/walker-stride-random.sx"
# The seeded census's best (biped-stride-seeded.cfg, seed 5): a walker
# past 20; and seed 4's of the census at population 300.
replays stride-seeded.txt 'g31.i60 20.145160370760323 1000 yes 5.891 0.706 20.124 0.266 6 5 0 yes' "walker-stride.sx replays its census line on biped-stride-seeded: a walker, 20.12 forward" \
	-c "$S/configs/biped-stride-seeded.cfg" -s 5 --gait "$S/blends/walker-stride.sx"
replays stride-seeded-300.txt 'g24.i121 18.442310929952303 1000 yes 6.302 0.959 18.351 0.059 5 6 0 yes' "walker-stride-300.sx replays its census line on biped-stride-seeded: a walker" \
	-c "$S/configs/biped-stride-seeded.cfg" -s 4 --population=300 --gait "$S/blends/walker-stride-300.sx"
replays stride-hand.txt 'hand.stride 2.4581626682217426 1000 yes 6.084 0.663 12.166 3.318 6 6 0 yes' "walker-stride-hand.sx replays its census line on biped-stride: a walker" \
	-c "$S/configs/biped-stride.cfg" --gait "$S/blends/walker-stride-hand.sx"
# walker-hand-single.sx, walker-hand.sx's four trees as one tree of set
# nodes, moves biped-stride-single as walker-hand.sx moves biped-stride:
# the same census line (it falls at step 280).
"$B/gp-sim" -c "$S/configs/biped-stride.cfg" --gait "$S/blends/walker-hand.sx" >"$T/hand-stride.txt"
replays hand-single.txt "$(sed -n 2p "$T/hand-stride.txt")" "walker-hand-single.sx on biped-stride-single replays walker-hand.sx's census line on biped-stride" \
	-c "$S/configs/biped-stride-single.cfg" --gait "$S/blends/walker-hand-single.sx"
check "and that line is the seed's fall at step 280" grep -qx 'hand.walker 0.0029379110244655564 280 no 5.737 0.637 -0.915 3.286 1 0 0 no' "$T/hand-single.txt"
# The census's best of biped-stride-single (one tree for every joint)
# from a random start replays its census line: upright, 3.95 forward, two
# steps a foot.
replays stride-single.txt 'g11.i25 2.9173751209206267 1000 yes 6.422 0.825 3.954 0.229 2 2 0 no' "walker-stride-single-random.sx replays its census line on biped-stride-single" \
	-c "$S/configs/biped-stride-single.cfg" -s 1 --generations=20 --gait "$S/blends/walker-stride-single-random.sx"
# The seeded census's best of biped-stride-single (seed 8): a walker.
replays stride-single-seeded.txt 'g40.i1 21.986809183414707 1000 yes 6.203 0.675 22.100 -0.311 5 6 0 yes' "walker-stride-single.sx replays its census line on biped-stride-single-seeded: a walker" \
	-c "$S/configs/biped-stride-single-seeded.cfg" -s 8 --gait "$S/blends/walker-stride-single.sx"
# biped-stride-drift's drift term (cost only past 2 to the side) ranks the
# hand-tuned walker, drifting 3.3, above the evolved stepper (4.05).
replays stride-drift.txt 'hand.stride 8.438353355762228 1000 yes 6.084 0.663 12.166 3.318 6 6 0 yes' "walker-stride-hand.sx on biped-stride-drift scores above walker-stride-random.sx" \
	-c "$S/configs/biped-stride-drift.cfg" --gait "$S/blends/walker-stride-hand.sx"
replays stride-drift-stepper.txt 'g10.i255 4.05422705369617 1000 yes 6.393 0.864 3.990 -0.296 3 3 0 no' "and walker-stride-random.sx scores as on biped-stride (it drifts 0.3)" \
	-c "$S/configs/biped-stride-drift.cfg" -s 1 --gait "$S/blends/walker-stride-random.sx"
# biped-stride-staged pays survival first: standing for the whole test
# is 1, the walkers score 1 and more.
replays stride-staged.txt 'hand.stride 9.438353355762228 1000 yes 6.084 0.663 12.166 3.318 6 6 0 yes' "biped-stride-staged: the hand-tuned walker scores 1 + its paid distance" \
	-c "$S/configs/biped-stride-staged.cfg" --gait "$S/blends/walker-stride-hand.sx"
replays stride-staged-stepper.txt 'g10.i255 5.05422705369617 1000 yes 6.393 0.864 3.990 -0.296 3 3 0 no' "and walker-stride-random.sx 1 more than on biped-stride" \
	-c "$S/configs/biped-stride-staged.cfg" -s 1 --gait "$S/blends/walker-stride-random.sx"
# (gait-steps foot.l foot.r) as the whole goal scores the steps the census
# counts for the same replay.
sed 's/(goal distance .*/(goal distance (gait-steps foot.l foot.r))/' "$S/characters/biped-stride.sx" >"$T/steps.sx"
sed "s|^character .*|character $T/steps.sx|" "$S/configs/biped-stride.cfg" >"$T/steps.cfg"
"$B/gp-sim" -c "$T/steps.cfg" "$S/blends/walker-stride-hand.sx" >"$T/steps-scored.sx"
check "(gait-steps foot.l foot.r) scores the steps gp-sim --gait counts" \
	awk -v f="$(grep -o '(fitness [^)]*)' "$T/steps-scored.sx")" 'NR == 2 { n = $9 + $10; exit !(f == "(fitness " n ")" && n >= 6) }' "$T/stride-hand.txt"

# The balance study (share/blends/README): the hand-written and the evolved
# balancer stand through all four pushes of biped-balance-push, as their
# test lines say; the blend replays its own.
BP=$S/configs/biped-balance-push.cfg
"$B/gp-sim" -c "$BP" -s 1 --generations=15 --gait --tests "$S/blends/balancer-push.sx" >"$T/bal-push.txt"
check "balancer-push.sx replays its four test lines, upright in each" sh -c "
	grep -qx 'id test fitness steps upright min_height min_up rear drift steps_1 steps_2 lcp walks' '$T/bal-push.txt' &&
	grep -qx 'g15.i91 front 3.9047952911939086 1000 yes 6.143 0.982 0.034 -0.002 0 0 0 no' '$T/bal-push.txt' &&
	grep -qx 'g15.i91 back 3.9047952911939086 1000 yes 6.143 0.978 0.034 -0.002 0 0 0 no' '$T/bal-push.txt' &&
	grep -qx 'g15.i91 left 3.9047952911939086 1000 yes 6.142 0.982 0.040 0.007 0 0 0 no' '$T/bal-push.txt' &&
	grep -qx 'g15.i91 right 3.9047952911939086 1000 yes 6.143 0.982 0.035 -0.002 0 0 0 no' '$T/bal-push.txt' &&
	test \$(wc -l <'$T/bal-push.txt') -eq 5"
"$B/gp-sim" -c "$BP" -s 1 -g 15 --generations=15 "$S/blends/balancer-push.sx" >"$T/bal-push.sx"
check "and scores as recorded" grep -q '(fitness 3.9047952911939086)' "$T/bal-push.sx"
"$B/gp-sim" -c "$BP" -s 1 --generations=15 --gait --tests "$S/blends/balancer-hand.sx" >"$T/bal-hand.txt"
check "balancer-hand.sx stands through all four pushes" \
	test "$(grep -c '^hand [a-z]* 3.9796493191858913 1000 yes ' "$T/bal-hand.txt")" -eq 4
"$B/gp-sim" -c "$S/configs/biped-walk-balance.cfg" -s 1 -g 1 --gait --tests "$S/blends/walk-balance-push.sx" >"$T/wb.txt"
check "walk-balance-push.sx replays its test lines" sh -c "
	grep -qx 'g0.i0 front 0.17292687502866252 485 no 4.848 0.635 2.037 -6.639 1 1 0 no' '$T/wb.txt' &&
	grep -qx 'g0.i0 right 0.17292687502866252 492 no 4.874 0.581 3.641 1.269 2 3 0 no' '$T/wb.txt'"
"$B/gp-blend" -c "$S/configs/biped-walk-balance.cfg" "$S/blends/walker-staged.sx" "$S/blends/balancer-push.sx" >"$T/wb.sx"
check "and is gp-blend's blend of walker-staged.sx and balancer-push.sx" cmp -s "$T/wb.sx" "$S/blends/walk-balance-push.sx"
"$B/gp-sim" -c "$BP" --tests "$S/blends/balancer-hand.sx" >/dev/null 2>&1
check "gp-sim --tests without --gait is a usage error" test $? -eq 2

done_testing
