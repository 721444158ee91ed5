#!/bin/sh
# Self-contained runs and the thesis side of the drivers: a run keeps its
# character and samples, so a data root moved elsewhere (its character
# file edited meanwhile) resumes and replays identically; the thesis's
# B.2 file as typed; gp-batch --samples; options a driver must refuse.
. tests/sh/tap.sh
A=$T/first-root
M=$T/moved-root
cp "$S/characters/biped.sx" "$T/walker.sx"
P="--character=$T/walker.sx --population=16 --generations=3 --maxSteps=60"

# Uninterrupted, for reference.
"$B/gp-evolve" -c "$S/configs/biped.cfg" -s 7 $P "$T/ref" 2>/dev/null
check "the reference run finishes" test -s "$T/ref/syntax/text/final.sx"
# One generation in the first root; then the character file is edited and
# the root moved; the run is resumed and replayed from the new place.
run=lab:move:evolution:walker.batch-001:run-001
GP_DATA_ROOT=$A "$B/gp-evolve" -c "$S/configs/biped.cfg" -s 7 $P --until 1 "$run" 2>/dev/null
r=$M/lab/move/evolution/walker/batch-001/run-001
check "the run holds its character" cmp -s "$T/walker.sx" "$A/lab/move/evolution/walker/batch-001/run-001/raw/text/character.sx"
check "and names it relatively" grep -qx "character character.sx" "$A/lab/move/evolution/walker/batch-001/run-001/raw/text/config.cfg"
sed 's/(density 1)/(density 3)/' "$T/walker.sx" >"$T/walker.new" && mv "$T/walker.new" "$T/walker.sx"
mv "$A" "$M"
GP_DATA_ROOT=$M "$B/gp-evolve" "$run" 2>"$T/resume.err"
check "the moved root resumes (status $?)" test -s "$r/syntax/text/final.sx"
same=yes
for f in syntax/text/population.sx syntax/text/final.sx syntax/text/gen-003.sx statistics/text/penalty.txt statistics/text/table.txt; do
	cmp -s "$T/ref/$f" "$r/$f" || same="no ($f)"
done
check "to the bytes of the uninterrupted run: $same" test "$same" = yes
check "nothing in the run names the old root" test -z "$(grep -rl "$A" "$M" 2>/dev/null)"
GP_DATA_ROOT=$M "$B/ghost-render" --size 64x48 --ghosts 2 -o "$T/replay.png" "$run" 2>"$T/replay.err"
check "the moved run replays (status $?)" test -s "$T/replay.png"
check "with the recorded fitness" test -z "$(grep differs "$T/replay.err")"

# A whole batch moved: its runs and tools go with it.
b=lab:move:evolution:quartic
GP_DATA_ROOT=$A "$B/gp-batch" -c "$S/configs/quartic.cfg" -n 1 --population=30 --generations=2 "$b" 2>/dev/null
mv "$A" "$T/third-root"
mb=$T/third-root/lab/move/evolution/quartic/batch-001
mv "$mb/run-001" "$T/run-before"
GP_DATA_ROOT=$T/third-root "$B/gp-batch" "$b.batch-001" 2>"$T/b.err"
check "a moved batch resumes, its run made again from the batch alone (status $?: $(head -c 200 "$T/b.err"))" \
	cmp -s "$T/run-before/syntax/text/final.sx" "$mb/run-001/syntax/text/final.sx"

# The thesis's appendix B.2 file as typed: character BipedStats is the
# biped with feet (population and steps cut down on the command line).
"$B/gp-evolve" -c tests/fixtures/thesis.cfg --population=16 --generations=2 --maxSteps=60 "$T/thesis" 2>"$T/thesis.err"
check "the B.2 file verbatim runs through gp-evolve (status $?: $(head -c 200 "$T/thesis.err"))" test -s "$T/thesis/syntax/text/final.sx"
check "as the biped with feet" cmp -s "$S/characters/biped-feet.sx" "$T/thesis/raw/text/character.sx"
check "with the file's tournament size" grep -qx "tournamentSize 12" "$T/thesis/raw/text/config.cfg"
check "and its stats lines" grep -q "^Penalty " "$T/thesis/statistics/text/penalty.txt"

# gp-batch --samples: every run starts from the samples, kept in the run.
export GP_DATA_ROOT="$T/root"
"$B/gp-init" -c "$S/configs/quartic.cfg" -s 3 --population=5 >"$T/samples.sx"
"$B/gp-batch" -c "$S/configs/quartic.cfg" -n 2 --population=20 --generations=1 --initMutationFraction=0 \
	--initRecombinationFraction=0 --samples "$T/samples.sx" lab:samples:evolution:quartic 2>"$T/s.err"
sb=$GP_DATA_ROOT/lab/samples/evolution/quartic/batch-001
check "gp-batch --samples runs (status $?: $(head -c 200 "$T/s.err"))" test -s "$sb/run-002/syntax/text/final.sx"
check "the batch keeps the samples" cmp -s "$T/samples.sx" "$sb/data/config/text/samples.sx"
check "and so does each run" sh -c "cmp -s '$T/samples.sx' '$sb/run-001/raw/text/samples.sx' && cmp -s '$T/samples.sx' '$sb/run-002/raw/text/samples.sx'"
first=$(sed -n '1s/.*(ctl \(.*\))$/\1/p' "$T/samples.sx" | head -c 60)
check "generation 1 holds the samples' programs" grep -qF "$first" "$sb/run-001/syntax/text/gen-001.sx"

# Counts and names gp-batch must refuse or skip.
fails_with 2 "needs a positive count" "gp-batch -n 00 is refused" "$B/gp-batch" -c "$S/configs/quartic.cfg" -n 00 lab:dev:evolution:quartic
fails_with 2 "needs a positive count" "gp-batch -j 00 is refused" "$B/gp-batch" -c "$S/configs/quartic.cfg" -n 1 -j 00 lab:dev:evolution:quartic
check "and made no batch" test ! -e "$GP_DATA_ROOT/lab/dev"
fails_with 2 "unknown option '--sample'" "a misspelt option is refused" "$B/gp-batch" -c "$S/configs/quartic.cfg" -n 1 --sample "$T/samples.sx" lab:dev:evolution:quartic
fails_with 2 "unknown option '-g'" "gp-init refuses -g, which it does not use" "$B/gp-init" -c "$S/configs/quartic.cfg" -g 3
fails_with 2 "unknown option '-j'" "gp-select refuses -j" "$B/gp-select" -c "$S/configs/quartic.cfg" -j 2 "$T/samples.sx"
mkdir -p "$GP_DATA_ROOT/lab/samples/evolution/quartic/batch-001abc" "$GP_DATA_ROOT/lab/samples/evolution/quartic/batch-7x"
"$B/gp-batch" -c "$S/configs/quartic.cfg" -n 1 --population=20 --generations=1 lab:samples:evolution:quartic 2>/dev/null
check "a directory batch-001abc does not break next-free numbering" \
	test -s "$GP_DATA_ROOT/lab/samples/evolution/quartic/batch-002/run-001/syntax/text/final.sx" -a \
	! -e "$GP_DATA_ROOT/lab/samples/evolution/quartic/batch-"

done_testing
