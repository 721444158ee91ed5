#!/bin/sh
# gp-evolve serving a run (one gp-breed, gp-sim and gp-select --serve for
# all its generations) keeps the same files, byte for byte, as starting the
# tools every generation (--per-generation): quartic, island groups,
# crowding, stopFitness, samples, a creature with elitism, a biped; a run
# in --until slices and resumed either way; a run killed mid-generation
# and resumed.  The serving tools read a stream of generations, refuse a
# bad record at its line in the whole stream and leave the checkpoint as
# it was.
. tests/sh/tap.sh
R=$T/root
export GP_DATA_ROOT="$R"
mkdir -p "$R"
# same A B: every file of run B is in run A with the same bytes, the log's
# timings aside, and A has no other.
same() {
	_a=$(cd "$1" && find . -type f | sort) _b=$(cd "$2" && find . -type f | sort)
	[ -n "$_a" ] && [ "$_a" = "$_b" ] || return 1
	for _f in $_a; do
		case $_f in
		./raw/text/log.txt)
			sed 's/ (scoring [^)]*)$//' "$1/$_f" >"$T/log.a" && sed 's/ (scoring [^)]*)$//' "$2/$_f" >"$T/log.b" &&
				cmp -s "$T/log.a" "$T/log.b" || return 1 ;;
		*) cmp -s "$1/$_f" "$2/$_f" || return 1 ;;
		esac
	done
}
# both NAME ARGS...: the run NAME served and NAME-each per generation.
both() {
	_name=$1
	shift
	"$B/gp-evolve" "$@" "$R/$_name" 2>"$T/$_name.err" &&
		"$B/gp-evolve" --per-generation "$@" "$R/$_name-each" 2>"$T/$_name-each.err"
}
q="-c quartic --population=120 --generations=6"
both quartic $q -s 3
check "quartic: served = per generation" same "$R/quartic" "$R/quartic-each"
check "quartic: the served run has every generation file and final.sx" \
	test -s "$R/quartic/syntax/text/gen-006.sx" -a -s "$R/quartic/syntax/text/final.sx"
both groups $q -s 4 --evolutionType=multiGroup --numGroups=3 --groupGenerations=2
check "island groups: served = per generation" same "$R/groups" "$R/groups-each"
both crowd $q -s 5 --crowding=1 --crowdGenerations=4
check "crowding: served = per generation" same "$R/crowd" "$R/crowd-each"
check "crowding: its generations were crowded" grep -q '(op survivor)\|(op crowd-' "$R/crowd/syntax/text/gen-003.sx"
both stop $q -s 3 --generations=30 --stopFitness=-2
check "stopFitness: served = per generation" same "$R/stop" "$R/stop-each"
check "stopFitness: the run stopped early" sh -c "grep -q '^stopped after generation' '$R/stop/raw/text/complete.txt' && test ! -f '$R/stop/syntax/text/gen-030.sx'"
head -n 5 "$R/quartic/syntax/text/final.sx" >"$T/samples.sx"
both samples $q -s 6 --samples "$T/samples.sx"
check "samples: served = per generation" same "$R/samples" "$R/samples-each"
both creature -c creature -s 2 --population=16 --generations=3 --maxSteps=100 --elitism=2
check "creature with elitism: served = per generation" same "$R/creature" "$R/creature-each"
both biped -c biped-feet -s 1 --population=10 --generations=2 --maxSteps=80 -j 2
check "biped, -j 2: served = per generation" same "$R/biped" "$R/biped-each"
# Scoring fanned out by GNU parallel takes the per-generation path: the
# same records and statistics as the served run.
if command -v parallel >/dev/null 2>&1; then
	"$B/gp-evolve" $q -s 3 --parallelJobs=2 "$R/fanned" 2>/dev/null
	check "parallelJobs (per generation, GNU parallel) = served" \
		sh -c "diff -r '$R/fanned/syntax' '$R/quartic/syntax' && diff -r '$R/fanned/statistics' '$R/quartic/statistics'"
else
	ok "# SKIP GNU parallel not installed"
fi
# Progress with -v: gp-sim's count of each generation through the filter,
# and a line a generation, served as per generation.
"$B/gp-evolve" -v $q -s 7 --generations=3 "$R/verbose" 2>"$T/verbose.err"
"$B/gp-evolve" --per-generation -v $q -s 7 --generations=3 "$R/verbose-each" 2>"$T/verbose-each.err"
check "-v served: a progress line a generation, as per generation" \
	sh -c "grep '^gp-evolve: generation [0-9]/3 best' '$T/verbose.err' | sed 's/, elapsed.*//' >'$T/v1' && grep '^gp-evolve: generation [0-9]/3 best' '$T/verbose-each.err' | sed 's/, elapsed.*//' >'$T/v2' && test \$(wc -l <'$T/v1') -eq 3 && cmp -s '$T/v1' '$T/v2'"
check "-v served: nothing but progress on stderr" sh -c "! grep -v '^gp-evolve: generation [0-9]/3' '$T/verbose.err'"
check "-v served: the log has a line a generation, for gp-batch, gp-tui and pls" \
	test "$(grep -c '^generation [0-9] of 3: best fitness' "$R/verbose/raw/text/log.txt")" -eq 3
# Slices: --until 2 served then resumed per generation, and the other way
# round, against the whole run.
"$B/gp-evolve" $q -s 3 --until 2 "$R/slice1" 2>/dev/null && "$B/gp-evolve" --per-generation --until 4 "$R/slice1" 2>/dev/null &&
	"$B/gp-evolve" "$R/slice1" 2>/dev/null
check "served and per-generation slices (--until) = the whole run" same "$R/slice1" "$R/quartic"
"$B/gp-evolve" --per-generation $q -s 3 --until 3 "$R/slice2" 2>/dev/null && "$B/gp-evolve" "$R/slice2" 2>/dev/null
check "a per-generation start resumed served = the whole run" same "$R/slice2" "$R/quartic-each"
check "--until leaves no final.sx" sh -c "'$B/gp-evolve' $q -s 3 --until 2 '$R/slice3' && test ! -f '$R/slice3/syntax/text/final.sx' && test -s '$R/slice3/syntax/text/gen-002.sx' && test ! -f '$R/slice3/syntax/text/gen-003.sx'"

# A run killed mid-generation (the whole process group, as a crash would)
# resumes to the same bytes.
k="-c creature -s 4 --population=60 --generations=5 --maxSteps=1000"
"$B/gp-evolve" --per-generation $k "$R/whole" 2>/dev/null
setsid "$B/gp-evolve" $k "$R/killed" 2>/dev/null &
pid=$!
i=0
while [ ! -s "$R/killed/syntax/text/gen-002.sx" ] && [ "$i" -lt 600 ]; do sleep 0.1; i=$((i + 1)); done
kill -s KILL -- "-$pid" 2>/dev/null
wait "$pid" 2>/dev/null
gen=$(sed -n '1s/.*(gen \([0-9]*\)).*/\1/p' "$R/killed/syntax/text/population.sx" 2>/dev/null)
check "the kill came before the run's end" test "${gen:-0}" -ge 1 -a "${gen:-0}" -lt 5
"$B/gp-evolve" "$R/killed" 2>/dev/null
check "a served run killed mid-generation resumes to the same bytes" same "$R/killed" "$R/whole"

# The serving tools on a stream of generations.
cfg=$R/quartic/raw/text/config.cfg
pop=$R/quartic/syntax/text/gen-001.sx
{ "$B/gp-init" -c "$cfg"; echo '; end generation 1'; } >"$T/g1.sx"
"$B/gp-sim" -c "$cfg" --serve <"$T/g1.sx" >"$T/s1.sx"
"$B/gp-sim" -c "$cfg" -g 1 "$T/g1.sx" >"$T/s1-each.sx"
check "gp-sim --serve: a generation's records scored as gp-sim -g scores them" \
	sh -c "grep -v '^;' '$T/s1.sx' | cmp -s - '$T/s1-each.sx'"
check "gp-sim --serve: notice, records, end line" \
	sh -c "head -n 1 '$T/s1.sx' | grep -qx '; scoring generation 1' && tail -n 1 '$T/s1.sx' | grep -qx '; end generation 1'"
check "a stream of generations is a stream of records" sh -c "'$B/gp-select' -c '$cfg' --best 3 '$T/s1.sx' | wc -l | grep -qx 3"
# Generation 2 with a bad record on its third line: refused at its line
# in the whole stream, after generation 1 was answered.
n1=$(wc -l <"$T/g1.sx")
{ cat "$T/g1.sx"; head -n 2 "$pop" | sed 's/(gen 1)/(gen 2)/; s/g1\./g2./'; echo '(ind (id g2.bad) (gen 2) (ctl (f (+ x))))'; echo '; end generation 2'; } >"$T/bad.sx"
fails_with 1 "^gp-sim: <stdin>:$((n1 + 3)):" "gp-sim --serve: a bad record mid-stream is refused at its line in the stream" \
	sh -c "'$B/gp-sim' -c '$cfg' --serve <'$T/bad.sx' >'$T/bad-out.sx'"
check "and generation 1 was answered before it" sh -c "grep -c '^; end generation 1\$' '$T/bad-out.sx' | grep -qx 1 && ! grep -q 'generation 2' '$T/bad-out.sx'"
printf '(ind (id g1.i0) (gen 1) (ctl (f x)))\n' >"$T/cut.sx"
fails_with 1 "^gp-breed: <stdin>:2:1: the stream ends inside a generation" "input ending inside a generation is refused" \
	sh -c "'$B/gp-breed' -c '$cfg' --serve <'$T/cut.sx'"
# gp-select --serve keeping a run: a bad scored generation 2 leaves the
# checkpoint of generation 1 as it was.
mkdir -p "$R/book"
cp -R "$R/slice3/." "$R/book/"
rm -f "$R/book/raw/text/run.lock"
cp "$R/book/syntax/text/population.sx" "$T/checkpoint.sx"
"$B/gp-select" -c "$cfg" --serve "$R/book" </dev/null >"$T/parents.sx" 2>/dev/null
{ "$B/gp-breed" -c "$cfg" --serve <"$T/parents.sx" | "$B/gp-sim" -c "$cfg" --serve | sed '3s/(fitness [^)]*)/(fitness oops)/'; } >"$T/scored3.sx"
fails_with 1 "^gp-select: <stdin>:3:" "gp-select --serve: a bad scored record is refused at its line" \
	sh -c "'$B/gp-select' -c '$cfg' --serve '$R/book' <'$T/scored3.sx' >/dev/null"
check "and leaves the checkpoint intact" sh -c "cmp -s '$R/book/syntax/text/population.sx' '$T/checkpoint.sx' && test ! -f '$R/book/syntax/text/gen-003.sx'"
grep -v '^;' "$T/parents.sx" >"$T/parents-only.sx"
"$B/gp-select" -c "$cfg" -g 2 "$R/book/syntax/text/population.sx" >"$T/parents-each.sx"
check "gp-select --serve answers a checkpoint with the next generation's parents" cmp -s "$T/parents-only.sx" "$T/parents-each.sx"
fails_with 2 "does not go with --serve" "gp-sim --serve refuses --trace" "$B/gp-sim" -c "$cfg" --serve --trace "$T/t.txt"
done_testing
