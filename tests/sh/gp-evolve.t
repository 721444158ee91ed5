#!/bin/sh
# gp-evolve and gp-batch: options as words, the generation files they own,
# the log line contract, and stopping only what they started.
. tests/sh/tap.sh
C=$S/configs/quartic.cfg
export GP_DATA_ROOT="$T/root"
small="--population=20 --generations=3"

"$B/gp-evolve" -c "$C" -s 2 $small --until=2 "$T/until" 2>/dev/null
check "--until=N is --until N" test -s "$T/until/syntax/text/gen-002.sx" -a ! -e "$T/until/syntax/text/gen-003.sx"
fails_with 2 "--until needs a generation number" "--until=x is refused" "$B/gp-evolve" -c "$C" --until=x "$T/x"

# An override with a space stays one word.
mkdir -p "$T/with space"
cp "$S/characters/quartic.sx" "$S/characters/quartic.dat" "$T/with space/"
"$B/gp-evolve" -c "$C" -s 2 $small "--character=$T/with space/quartic.sx" "$T/spaced" 2>"$T/spaced.err"
check "an override holding a space reaches gp-init whole" test -s "$T/spaced/syntax/text/final.sx"

# Files named gen-*.sx that are not generation files are not the run's to delete.
"$B/gp-evolve" -c "$C" -s 2 $small --until=1 "$T/notes" 2>/dev/null
echo keep >"$T/notes/syntax/text/gen-notes.sx"
echo keep >"$T/notes/syntax/text/gen-9x.sx"
"$B/gp-evolve" "$T/notes" 2>/dev/null
check "resuming keeps gen-notes.sx and gen-9x.sx" test -s "$T/notes/syntax/text/gen-notes.sx" -a -s "$T/notes/syntax/text/gen-9x.sx"
check "and finishes the run" test -s "$T/notes/syntax/text/final.sx"

# A run starts the tools of its generations and, besides them, only what
# the shell cannot do itself: one gp-address, flock, the gawk that copies
# the character, mkdir, mkfifo, mv and rm of its files.  A resume, however
# many generations the run has done, as few: no process a generation file.
# count_processes DIR COMMAND...: COMMAND run under strace, its processes
# counted by program, as "NAME COUNT," in the order of their names.
count_processes() {
	_d=$1
	shift
	mkdir "$_d"
	strace -f -ff -qq -e trace=execve -e status=successful -o "$_d/p" "$@" 2>/dev/null
	for f in "$_d"/p.*; do
		prog=$(sed -n 's/^execve("\([^"]*\)".*/\1/p' "$f" | tail -1)
		echo "${prog:-(subshell)}"
	done | sed 's,.*/,,' | sort | uniq -c | awk '{ printf "%s %s,", $2, $1 }'
}
if command -v strace >/dev/null 2>&1; then
	got=$(count_processes "$T/st" "$B/gp-evolve" -c "$C" -s 2 $small "$T/counted")
	check "a served run starts 15 processes: itself, its tools and 9 for its files ($got)" \
		test "$got" = "flock 1,gawk 1,gp-address 1,gp-breed 1,gp-evolve 1,gp-init 2,gp-select 1,gp-sim 1,mkdir 1,mkfifo 1,mv 3,rm 1,"
	"$B/gp-evolve" -c "$C" -s 2 --population=20 --generations=24 --until=20 "$T/twenty" 2>/dev/null
	got=$(count_processes "$T/st20" "$B/gp-evolve" "$T/twenty")
	check "resuming after 20 generations starts 10 processes, none a generation file ($got)" \
		test "$got" = "flock 1,gawk 1,gp-address 1,gp-breed 1,gp-evolve 1,gp-select 2,gp-sim 1,mkfifo 1,rm 1,"
	check "and finishes the run" test -s "$T/twenty/syntax/text/final.sx" -a -s "$T/twenty/syntax/text/gen-024.sx"
else
	ok "# SKIP strace not installed (Debian package strace): processes not counted"
	ok "# SKIP strace not installed (Debian package strace): processes not counted"
	ok "# SKIP strace not installed (Debian package strace): processes not counted"
fi

# What a killed generation left after the checkpoint goes on resume: its
# generation file, its stats lines (the last cut short) and its table row;
# names that are not generation files stay.
"$B/gp-evolve" -c "$C" -s 2 $small --until=2 "$T/left" 2>/dev/null
r=$T/left
cp "$r/statistics/text/penalty.txt" "$T/penalty.before"
cp "$r/statistics/text/table.txt" "$T/table.before"
cp "$r/syntax/text/gen-002.sx" "$r/syntax/text/gen-003.sx"
for k in 000 0000000003 3a; do echo keep >"$r/syntax/text/gen-$k.sx"; done
awk '($1 == "Penalty" || $1 == "Stats") && $2 != "cycle" && $4 == 2 { $4 = 3; print }' "$r/statistics/text/penalty.txt" >"$T/later"
cat "$T/later" >>"$r/statistics/text/penalty.txt"
printf 'Penalty 1 0 3 1 3.1' >>"$r/statistics/text/penalty.txt"
sed -n '$s/^2/3/p' "$r/statistics/text/table.txt" >>"$r/statistics/text/table.txt"
"$B/gp-evolve" --until=2 "$r" 2>/dev/null
check "resuming removes the killed generation's file" test ! -e "$r/syntax/text/gen-003.sx"
check "and keeps gen-000.sx, gen-0000000003.sx and gen-3a.sx" \
	test -s "$r/syntax/text/gen-000.sx" -a -s "$r/syntax/text/gen-0000000003.sx" -a -s "$r/syntax/text/gen-3a.sx"
check "its stats lines go" cmp -s "$T/penalty.before" "$r/statistics/text/penalty.txt"
check "and the table is the checkpoint's" cmp -s "$T/table.before" "$r/statistics/text/table.txt"

# The log line contract (gp-evolve(1)), which gp-batch and bench read.
log=$T/notes/raw/text/log.txt
check "one log line per generation in the documented form" \
	test "$(grep -c -E '^generation [0-9]+ of [0-9]+: best fitness [^ ]+ \(scoring [0-9]+\.[0-9]{3} s of [0-9]+\.[0-9]{3} s, [0-9]+ steps, [0-9]+ steps/s\)$' "$log")" -eq 3

# gp-batch stopped by SIGTERM ends its own processes, not its caller's
# process group: a sibling in the same group lives on.  A batch of physics
# runs (tens of seconds), so that it is still running when the signal
# comes however fast the machine: a quartic batch can end in under a second.
sh -c 'sleep 60 & echo $! >"$1/sibling"; exec "$2/gp-batch" -c "$3" -n 2 -j 2 -s 4 --population=30 --generations=50 k:k:evolution:feet 2>/dev/null' \
	sh "$T" "$B" "$S/configs/biped-feet.cfg" &
batch=$!
i=0
while [ ! -d "$T/root/k/k/evolution/feet/batch-001/run-001/syntax" ] && [ "$i" -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
sleep 0.5
kill -TERM "$batch"
wait "$batch"
status=$?
sibling=$(cat "$T/sibling")
check "gp-batch stopped by SIGTERM exits 130" test "$status" -eq 130
kill "$sibling" 2>/dev/null
sleep 0.5
check "no gp-evolve of the batch is left running" sh -c "! ps -eo args | grep -v grep | grep -q 'gp-evolve.*k/k/evolution/feet'"

# A seeded start (initSeed): the run keeps its own copy of the seed
# records and names it, so a resume needs no path outside the run, and it
# evolves the same bytes as a run never stopped.
cp "$S/blends/walker-hand.sx" "$T/hand.sx"
seeded="--population=6 --generations=2 --maxSteps=40 --initSeed=$T/hand.sx --initSeedFraction=0.5"
"$B/gp-evolve" -c "$S/configs/biped-stride.cfg" -s 3 $seeded "$T/seeded" 2>/dev/null
"$B/gp-evolve" -c "$S/configs/biped-stride.cfg" -s 3 $seeded --until=1 "$T/seeded2" 2>/dev/null
own=$(ls "$T/seeded2/raw/text/" | grep '^seed-.*\.sx$')
check "the run keeps a copy of the seed records" cmp -s "$T/hand.sx" "$T/seeded2/raw/text/$own"
check "and its config names the copy" grep -qx "initSeed $own" "$T/seeded2/raw/text/config.cfg"
check "generation 1 starts with the seed and moved copies of it" \
	test "$(grep -c -E '[(]op (seed|climb)[)] [(]parents hand.walker[)]' "$T/seeded2/syntax/text/gen-001.sx")" -eq 3
rm "$T/hand.sx"
"$B/gp-evolve" "$T/seeded2" 2>/dev/null
check "a resume without the original evolves the same bytes" cmp -s "$T/seeded/syntax/text/final.sx" "$T/seeded2/syntax/text/final.sx"

done_testing
