#!/bin/sh
# Locks, signals and allocation: drivers started at once on one run, a
# batch killed and resumed at once, batches numbered at once, SIGTERM.
. tests/sh/tap.sh
C=$S/configs/quartic.cfg
export GP_DATA_ROOT="$T/root"

# stray DIR: the files a kill may leave and a resume must not keep.
stray() {
	find "$1" \( -name 'failed.*' -o -name '.new*' -o -name '.tmp.*' -o -name 'run-*.err' \
		-o \( -name tmp -path '*/raw/text/tmp' \) \) -print | sed "s|^$1/||" | tr '\n' ' '
}

# Three gp-evolve started at once on a run killed with -9 (its kernel lock
# gone with it, its pid-file lock of earlier versions naming a live,
# unrelated process: this shell): exactly one runs it, the other two are
# refused, and the run ends with the bytes of an uninterrupted one.
P="--population=100 --generations=6"
"$B/gp-evolve" -c "$C" -s 4 $P "$T/ref" 2>/dev/null
"$B/gp-evolve" -c "$C" -s 4 $P --until 2 "$T/stale" 2>/dev/null
# Resumed to stop at generation 4 at the latest, so that a kill the load
# delays still leaves a run to finish.
setsid "$B/gp-evolve" --until 4 "$T/stale" 2>/dev/null &
pid=$!
i=0
while [ ! -f "$T/stale/syntax/text/gen-003.sx" ] && [ "$i" -lt 400 ]; do sleep 0.01; i=$((i + 1)); done
kill -9 -- -"$pid" 2>/dev/null
wait "$pid" 2>/dev/null
mkdir -p "$T/stale/raw/text/lock" && echo $$ >"$T/stale/raw/text/lock/pid"
check "the killed run left a checkpoint to resume" test -s "$T/stale/syntax/text/population.sx" -a ! -e "$T/stale/syntax/text/gen-005.sx"
good=0 bad= contended=0
trial=1
while [ "$trial" -le 20 ]; do
	rm -rf "$T/trial" && cp -a "$T/stale" "$T/trial"
	"$B/gp-evolve" "$T/trial" 2>"$T/e1" & p1=$!
	"$B/gp-evolve" "$T/trial" 2>"$T/e2" & p2=$!
	"$B/gp-evolve" "$T/trial" 2>"$T/e3" & p3=$!
	wait "$p1"; s1=$?
	wait "$p2"; s2=$?
	wait "$p3"; s3=$?
	# A driver that the load kept from starting until the winner had
	# finished finds the run complete: it ran nothing, and says so.
	wins=0 refused=0 late=0
	for k in 1 2 3; do
		eval "st=\$s$k"
		if grep -q "is in use by" "$T/e$k"; then
			[ "$st" -eq 1 ] && refused=$((refused + 1))
		elif grep -q "is complete" "$T/e$k"; then
			[ "$st" -eq 0 ] && late=$((late + 1))
		elif [ "$st" -eq 0 ]; then
			wins=$((wins + 1))
		fi
	done
	same=yes
	for f in syntax/text/population.sx syntax/text/final.sx statistics/text/penalty.txt statistics/text/table.txt; do
		cmp -s "$T/ref/$f" "$T/trial/$f" || same=no
	done
	if [ "$wins" -eq 1 ] && [ $((refused + late)) -eq 2 ] && [ "$same" = yes ] && [ -z "$(stray "$T/trial")" ]; then
		good=$((good + 1))
		[ "$refused" -eq 2 ] && contended=$((contended + 1))
	else
		bad="$bad [trial $trial: statuses $s1 $s2 $s3, $refused refused, $late late, same bytes $same, stray $(stray "$T/trial")]"
	fi
	trial=$((trial + 1))
done
check "20 trials of three drivers on a killed run: one wins, two are refused, same bytes ($good of 20, $contended with both others refused rather than late)$bad" \
	test "$good" -eq 20 -a "$contended" -ge 10
check "the old lock directory is gone" test ! -e "$T/trial/raw/text/lock"

# A batch's process group killed with -9 at random moments (set-up
# included) and resumed at once: the bytes of an uninterrupted batch, and
# no file of the killed one left over.  The ten trials run two at a time
# (each on its own batch), beside the uninterrupted batch of the SIGTERM
# check below.
small="--population=40 --generations=4"
"$B/gp-batch" -c "$C" -n 2 -j 2 $small lab:dev:evolution:quartic.batch-100 2>/dev/null
rb=$GP_DATA_ROOT/lab/dev/evolution/quartic/batch-100
# The signal checks below stop physics runs, which last seconds (a short
# quartic run can end before the signal comes).
slow="-c $S/configs/biped-feet.cfg --population=10 --maxSteps=300 --generations=20"
"$B/gp-batch" $slow -n 2 -j 2 lab:dev:evolution:feet.batch-201 2>/dev/null &
ref201=$!
# kill_trial N: one trial; its verdict (empty when good) in $T/kill.N.
kill_trial() {
	kb=lab:dev:evolution:quartic.batch-1$(printf '%02d' "$1")
	kd=$GP_DATA_ROOT/lab/dev/evolution/quartic/batch-1$(printf '%02d' "$1")
	setsid "$B/gp-batch" -c "$C" -n 2 -j 2 $small "$kb" 2>/dev/null &
	pid=$!
	sleep "$(awk -v t="$1" 'BEGIN { srand(t); printf "%.3f", rand() * 0.4 }')"
	kill -9 -- -"$pid" 2>/dev/null
	wait "$pid" 2>/dev/null
	# Started again as it was started (killed before its set-up kept the
	# request, it is a new batch still).
	"$B/gp-batch" -c "$C" -n 2 -j 2 $small "$kb" 2>"$T/resume.$1.err"
	st=$?
	same=yes
	for k in 1 2; do
		for f in syntax/text/final.sx syntax/text/population.sx statistics/text/penalty.txt; do
			cmp -s "$rb/run-00$k/$f" "$kd/run-00$k/$f" || same=no
		done
	done
	left=$(stray "$kd")
	if [ "$st" -eq 0 ] && [ "$same" = yes ] && [ -z "$left" ]; then
		: >"$T/kill.$1"
	else
		echo " [trial $1: status $st ($(head -c 200 "$T/resume.$1.err")), same bytes $same, stray $left]" >"$T/kill.$1"
	fi
}
for lane in 1 2; do
	(trial=$lane; while [ "$trial" -le 10 ]; do kill_trial "$trial"; trial=$((trial + 2)); done) &
	eval "lane$lane=\$!"
done
wait "$lane1" "$lane2"
good=0 bad=
trial=1
while [ "$trial" -le 10 ]; do
	if [ -f "$T/kill.$trial" ] && [ ! -s "$T/kill.$trial" ]; then
		good=$((good + 1))
	else
		bad="$bad$(cat "$T/kill.$trial" 2>/dev/null || echo " [trial $trial: no verdict]")"
	fi
	trial=$((trial + 1))
done
check "10 batches killed with -9 and resumed at once: same bytes, nothing stray ($good of 10)$bad" test "$good" -eq 10

# Two gp-batch asking for the next free batch at once take two numbers.
good=0 bad=
trial=1
while [ "$trial" -le 5 ]; do
	a=lab:race$trial:evolution:quartic
	"$B/gp-batch" -c "$C" -n 1 -s 100 -d first --population=20 --generations=1 "$a" 2>"$T/r1" & p1=$!
	"$B/gp-batch" -c "$C" -n 1 -s 200 -d second --population=20 --generations=1 "$a" 2>"$T/r2" & p2=$!
	wait "$p1"; s1=$?
	wait "$p2"; s2=$?
	d=$GP_DATA_ROOT/lab/race$trial/evolution/quartic
	pairs=$(for b in batch-001 batch-002; do
		echo "$(cat "$d/$b/data/config/text/description.txt" 2>/dev/null):$(cat "$d/$b/data/config/text/seeds.txt" 2>/dev/null)"
	done | sort | tr '\n' ' ')
	if [ "$s1" -eq 0 ] && [ "$s2" -eq 0 ] && [ "$pairs" = "first:100 second:200 " ] && [ ! -e "$d/batch-003" ]; then
		good=$((good + 1))
	else
		bad="$bad [trial $trial: statuses $s1 $s2, batches $pairs, $(cat "$T/r1" "$T/r2" | head -c 300)]"
	fi
	trial=$((trial + 1))
done
check "two next-free batches at once get batch-001 and batch-002, each its own ($good of 5)$bad" test "$good" -eq 5

# SIGTERM: gp-batch ends its runs (and only them: it shares this shell's
# process group), exits 130, and resumes to the uninterrupted bytes.
tb=lab:dev:evolution:feet.batch-200
td=$GP_DATA_ROOT/lab/dev/evolution/feet/batch-200
"$B/gp-batch" $slow -n 2 -j 2 "$tb" 2>/dev/null &
pid=$!
i=0
while [ ! -s "$td/run-001/syntax/text/population.sx" ] && [ "$i" -lt 400 ]; do sleep 0.05; i=$((i + 1)); done
kill -TERM "$pid"
wait "$pid"
st=$?
check "gp-batch killed with SIGTERM exits 130 (got $st), this shell lives on" test "$st" -eq 130
sleep 0.2
# What is left, if anything, named with its parent and state for the failure's message.
left=$(for p in $(pgrep -f "batch-200"); do ps -o pid=,ppid=,stat=,args= -p "$p"; done | tr -s ' \n' ' ')
check "and no process of that batch is left${left:+: $left}" test -z "$left"
wait "$ref201"
"$B/gp-batch" "$tb" 2>/dev/null
st=$?
same=yes
for k in 1 2; do
	cmp -s "$td/run-00$k/statistics/text/penalty.txt" \
		"$GP_DATA_ROOT/lab/dev/evolution/feet/batch-201/run-00$k/statistics/text/penalty.txt" || same=no
done
check "resumed after SIGTERM: status $st, same bytes $same, stray: $(stray "$td")" \
	test "$st" -eq 0 -a "$same" = yes -a -z "$(stray "$td")"

# A run in use is refused at once, naming the process that holds it.
"$B/gp-evolve" $slow -s 5 "$T/busy" 2>/dev/null &
pid=$!
i=0
while [ ! -s "$T/busy/raw/text/run.lock" ] && [ "$i" -lt 200 ]; do sleep 0.05; i=$((i + 1)); done
fails_with 1 "is in use by process $pid" "a second driver on a running run is refused" "$B/gp-evolve" "$T/busy"
kill -TERM "$pid"
wait "$pid"
check "gp-evolve killed with SIGTERM exits 130 and leaves no tmp" test $? -eq 130 -a ! -e "$T/busy/raw/text/tmp"

done_testing
