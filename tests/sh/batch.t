#!/bin/sh
# Islands, crowding, batches in the data root, kill and resume, fan-out.
. tests/sh/tap.sh
C=$S/configs/quartic.cfg
export GP_DATA_ROOT="$T/root"

# Island groups: four groups, merged and dealt out every 3 generations.
isl="--population=80 --generations=7 --evolutionType=multiGroup --numGroups=4 --groupGenerations=3"
"$B/gp-evolve" -c "$C" -s 2 $isl "$T/islands" 2>/dev/null
check "an island run finishes" test -s "$T/islands/syntax/text/final.sx"
pen=$T/islands/statistics/text/penalty.txt
check "stats lines carry four groups" test "$(awk '$1 == "Penalty" && $2 != "cycle" { print $3 }' "$pen" | sort -u | wc -l)" -eq 4
check "each group has 20 members a generation" test "$(awk '$1 == "Penalty" && $2 != "cycle" && $4 == 5 && $3 == 2' "$pen" | wc -l)" -eq 20
check "cycles count groupGenerations: generations 1-3 cycle 1, 7 cycle 3" \
	test "$(awk '$1 == "Penalty" && $2 != "cycle" { print $4 ":" $2 }' "$pen" | sort -u | tr '\n' ' ')" = "1:1 2:1 3:1 4:2 5:2 6:2 7:3 "
check "ranks restart in every group" test "$(awk '$1 == "Penalty" && $2 != "cycle" && $4 == 1 && $5 == 1' "$pen" | wc -l)" -eq 4
"$B/gp-init" -c "$C" -s 2 $isl >"$T/g1.sx"
"$B/gp-sim" -c "$C" $isl "$T/g1.sx" >"$T/g1s.sx"
"$B/gp-select" -c "$C" -s 2 $isl -g 2 "$T/g1s.sx" >"$T/kept.sx"
grp() { sed 's/^(ind (id \([^)]*\)) (gen [0-9]*) (group \([0-9]*\)).*/\1 \2/' "$1" | sort -u; }
grp "$T/g1s.sx" >"$T/g1.groups"
grp "$T/kept.sx" | join - "$T/g1.groups" | awk '$2 != $3 { bad++ } END { exit bad > 0 || NR == 0 }'
check "between merges, parents stay in their group" test $? -eq 0
"$B/gp-select" -c "$C" -s 2 $isl -g 3 "$T/g1s.sx" >"$T/merged.sx"
best=$("$B/gp-select" -c "$C" $isl --best 4 "$T/g1s.sx" | sed 's/.*(id \([^)]*\)).*/\1/' | tr '\n' ' ')
groups=$(for id in $best; do grep -m1 "(id $id) " "$T/merged.sx" | sed 's/.*(group \([0-9]*\)).*/\1/'; done | sort -u | wc -l)
check "at a merge the best four are dealt to four groups" test "$groups" -eq 4

# Deterministic crowding for the first 4 generations.
crowd="--population=60 --generations=6 --crowding=1 --crowdGenerations=4"
"$B/gp-evolve" -c "$C" -s 3 $crowd "$T/crowd" 2>/dev/null
check "a crowding run finishes" test -s "$T/crowd/syntax/text/final.sx"
"$B/gp-init" -c "$C" -s 3 $crowd | "$B/gp-sim" -c "$C" >"$T/c1.sx"
"$B/gp-breed" -c "$C" -s 3 $crowd --crowd "$T/c1.sx" >"$T/c2.sx"
check "crowding children come in pairs of crossed parents" test "$(grep -c '(op crowd-' "$T/c2.sx")" -eq 60
"$B/gp-sim" -c "$C" "$T/c2.sx" >"$T/c2s.sx"
"$B/gp-select" -c "$C" -s 3 $crowd -g 2 --crowd "$T/c1.sx" "$T/c2s.sx" >"$T/c2w.sx"
check "crowding keeps the population size" test "$(wc -l <"$T/c2w.sx")" -eq 60
# Every survivor is at least as fit as the child whose place it takes.
paste -d ' ' "$T/c2s.sx" "$T/c2w.sx" | awk '{
	n = split($0, f, /\(fitness /); split(f[2], a, ")"); split(f[3], b, ")")
	if (b[1] + 0 < a[1] + 0) bad++ } END { exit bad > 0 }'
check "the fitter of each match survives" test $? -eq 0
best_parent=$("$B/gp-select" -c "$C" --best 1 "$T/c1.sx" | sed 's/.*(fitness \([^)]*\)).*/\1/')
best_after=$("$B/gp-select" -c "$C" --best 1 "$T/c2w.sx" | sed 's/.*(fitness \([^)]*\)).*/\1/')
check "crowding never loses the best" awk -v a="$best_after" -v b="$best_parent" 'BEGIN { exit !(a + 0 >= b + 0) }'
check "survivors name the parent they were" test "$(grep -c '(op survivor) (parents g1\.' "$T/c2w.sx")" -gt 0
check "after crowdGenerations the usual operators return" grep -q '(op crossover)' "$T/crowd/syntax/text/population.sx"

# gp-evolve given a run address works in the data root.
"$B/gp-evolve" -c "$C" -s 1 --population=30 --generations=2 lab:solo:evolution:quartic.batch-001:run-001 2>/dev/null
check "gp-evolve takes a run address" test -s "$GP_DATA_ROOT/lab/solo/evolution/quartic/batch-001/run-001/syntax/text/final.sx"
fails_with 2 "level 5 (batch) has a bad character" "gp-evolve refuses a bad address level (a usage error)" "$B/gp-evolve" -c "$C" "lab:solo:evolution:quartic.ba!tch:run-001"
fails_with 2 "cannot leave the data root" "gp-evolve refuses an address that climbs out of the root" "$B/gp-evolve" -c "$C" "lab:..:evolution:quartic.batch-001:run-001"

# A batch in the data root.
addr=lab:dev:evolution:quartic
small="--population=50 --generations=5"
"$B/gp-batch" -c "$C" -n 3 -j 2 -d "a small batch" $small "$addr" 2>"$T/batch.err"
check "gp-batch finishes" test $? -eq 0
b1=$GP_DATA_ROOT/lab/dev/evolution/quartic/batch-001
for f in config/text/run.cfg config/text/character.sx config/text/quartic.dat config/text/description.txt \
	config/text/started.txt config/text/version.txt config/text/seeds.txt program/binary/gp-sim \
	program/binary/gp-evolve statistics/text/summary.txt; do
	check "the data run holds $f" test -s "$b1/data/$f"
done
check "the description is recorded" grep -qx "a small batch" "$b1/data/config/text/description.txt"
check "three distinct seeds" test "$(sort -u "$b1/data/config/text/seeds.txt" | wc -l)" -eq 3
for k in 1 2 3; do
	check "run-00$k has its final generation" test -s "$b1/run-00$k/syntax/text/final.sx"
	check "run-00$k recorded its seed" test "$(cat "$b1/run-00$k/raw/text/seed.txt")" = "$(sed -n "${k}p" "$b1/data/config/text/seeds.txt")"
done
check "the summary has one line per run with 5 of 5 generations" test "$(awk '$2 == 5 && $3 == 5' "$b1/data/statistics/text/summary.txt" | wc -l)" -eq 3
best1=$(sed -n 's/.*(fitness \([^)]*\)).*/\1/p' "$b1/run-001/syntax/text/final.sx" | head -1)
check "the summary's best is the run's best" awk -v s="$(awk '$1 == "run-001" { print $4 }' "$b1/data/statistics/text/summary.txt")" -v b="$best1" 'BEGIN { d = s - b; exit !(d < 1e-5 && d > -1e-5) }'
"$B/gp-batch" -c "$C" -n 2 $small "$addr" 2>/dev/null
check "a character address takes the next free batch" test -d "$GP_DATA_ROOT/lab/dev/evolution/quartic/batch-002/run-002"
"$B/gp-batch" -c "$C" -n 1 $small "$addr.+" 2>/dev/null
check "Character.+ takes the next free batch too" test -d "$GP_DATA_ROOT/lab/dev/evolution/quartic/batch-003/run-001"
fails_with 2 "not a batch address" "a path is not a batch address" "$B/gp-batch" -c "$C" -n 1 "$T/x"
fails_with 2 "level 2 (sequence)" "a bad level is named" "$B/gp-batch" -c "$C" -n 1 "lab:d!ev:evolution:quartic"
fails_with 2 'address "lab:d\\x1b\[2Jev:evolution:quartic": level 2 (sequence) has a bad character "\\x1b"' "a control character in an address is shown as \\xNN" \
	"$B/gp-batch" -c "$C" -n 1 "$(printf 'lab:d\033[2Jev:evolution:quartic')"
fails_with 1 "has 3 runs, not 5" "resuming with another run count is refused" "$B/gp-batch" -n 5 "$addr.batch-001"

# Kill the whole batch with -9 at random moments, start it again, and get
# the same bytes as an uninterrupted batch.
ref=lab:dev:evolution:quartic.batch-010
"$B/gp-batch" -c "$C" -n 3 -j 2 $small "$ref" 2>/dev/null
rb=$GP_DATA_ROOT/lab/dev/evolution/quartic/batch-010
for attempt in 1 2 3; do
	kb=lab:dev:evolution:quartic.batch-02$attempt
	setsid "$B/gp-batch" -c "$C" -n 3 -j 2 $small "$kb" 2>/dev/null &
	pid=$!
	sleep "$(awk -v a="$attempt" 'BEGIN { srand(); printf "%.2f", 0.05 + a * 0.1 + rand() * 0.2 }')"
	kill -9 -- -"$pid" 2>/dev/null
	wait "$pid" 2>/dev/null
	"$B/gp-batch" "$kb" 2>/dev/null
	st=$?
	same=yes
	for k in 1 2 3; do
		for f in syntax/text/final.sx syntax/text/population.sx statistics/text/penalty.txt statistics/text/table.txt; do
			cmp -s "$rb/run-00$k/$f" "$GP_DATA_ROOT/lab/dev/evolution/quartic/batch-02$attempt/run-00$k/$f" || same="no (run-00$k/$f)"
		done
	done
	check "batch killed with -9 (attempt $attempt) and resumed: status $st, same bytes: $same" test "$same" = yes -a "$st" -eq 0
done

# Kill one run's gp-evolve: the batch names it; started again it completes.
kb=lab:dev:evolution:feet.batch-030
# A physics batch, which lasts seconds: a short quartic run can end before
# it is found.
"$B/gp-batch" -c "$S/configs/biped-feet.cfg" -n 2 -j 2 --population=10 --maxSteps=300 --generations=20 "$kb" 2>"$T/kill1.err" &
pid=$!
victim= i=0
# Poll for up to 10 s: a loaded machine may be slow to start the run.
while [ -z "$victim" ] && [ "$i" -lt 200 ]; do
	victim=$(pgrep -f "gp-evolve .*batch-030/run-002" | head -1)
	[ -n "$victim" ] || sleep 0.05
	i=$((i + 1))
done
check "the run to kill was found" test -n "$victim"
[ -n "$victim" ] && kill -9 "$victim"
wait "$pid"
st=$?
check "a batch with a killed run fails" test "$st" -ne 0
check "and names the run" grep -q "failed: run-002" "$T/kill1.err"
# The killed driver's tools hold the run's lock until they see it gone
# (gp-evolve(1)); a loaded machine may take more than the second a new
# driver gives them, so they are waited for here, as a user would.
i=0
while pgrep -f "batch-030/run-002" >/dev/null && [ "$i" -lt 600 ]; do sleep 0.05; i=$((i + 1)); done
"$B/gp-batch" "$kb" 2>"$T/kill2.err"
st=$?
check "started again, the batch completes (status $st$(tail -n 3 "$T/kill2.err" | tr '\n' ' ' | sed 's/^./: &/'))" \
	test "$st" -eq 0 -a -s "$GP_DATA_ROOT/lab/dev/evolution/feet/batch-030/run-002/syntax/text/final.sx"

# Scoring fanned out with GNU parallel: local slots, and "remote" hosts
# through a stand-in ssh; both give the bytes of scoring locally.
fan="--population=120 --generations=3"
"$B/gp-evolve" -c "$C" -s 9 $fan "$T/local" 2>/dev/null
"$B/gp-evolve" -c "$C" -s 9 $fan --parallelJobs=3 "$T/slots" 2>/dev/null
check "parallel job slots: same population" cmp -s "$T/local/syntax/text/population.sx" "$T/slots/syntax/text/population.sx"
check "parallel job slots: same stats" cmp -s "$T/local/statistics/text/penalty.txt" "$T/slots/statistics/text/penalty.txt"
printf '1/nodeA\n1/nodeB\n' >"$T/logins"
# Without SHELL and HOME here, as under a bare CI runner: a real ssh
# session supplies both on the far side, and so does the stand-in.
env -u SHELL -u HOME FAKE_SSH_LOG="$T/ssh.log" PARALLEL_SSH="$(pwd)/tests/fixtures/fake-ssh" \
	"$B/gp-evolve" -c "$C" -s 9 $fan --sshloginfile="$T/logins" "$T/remote" 2>"$T/remote.err"
check "remote hosts: the run succeeds" test $? -eq 0
[ -s "$T/remote.err" ] && sed 's/^/# /' "$T/remote.err" "$T/remote/raw/text/log.txt"
check "remote hosts: same population" cmp -s "$T/local/syntax/text/population.sx" "$T/remote/syntax/text/population.sx"
check "remote hosts: same stats" cmp -s "$T/local/statistics/text/penalty.txt" "$T/remote/statistics/text/penalty.txt"
check "both remote hosts were used" test "$(sort -u "$T/ssh.log" | wc -l)" -eq 2
# Without GNU parallel, or with a login file that is not there, a fanned-out
# run stops before its first generation and says why.
mkdir "$T/nopar"
for f in /usr/bin/* /bin/*; do
	case ${f##*/} in parallel) continue ;; esac
	[ -e "$T/nopar/${f##*/}" ] || ln -s "$f" "$T/nopar/${f##*/}"
done
fails_with 1 "need GNU parallel" "parallelJobs without GNU parallel is refused" \
	env PATH="$T/nopar" "$B/gp-evolve" -c "$C" -s 9 $fan --parallelJobs=2 "$T/nopar-run"
fails_with 1 "sshloginfile $T/no-such-file: cannot read it" "a missing sshloginfile is named" \
	"$B/gp-evolve" -c "$C" -s 9 $fan --sshloginfile="$T/no-such-file" "$T/nologin-run"
# A host that runs nothing and still exits 0 must not shrink the population.
PARALLEL_SSH=true "$B/gp-evolve" -c "$C" -s 9 $fan --sshloginfile="$T/logins" "$T/lost" 2>"$T/lost.err"
check "records lost on the way back: the run fails" test $? -ne 0
check "and the log says how many came back" grep -q "0 of 120 records came back" "$T/lost/raw/text/log.txt"

GP_DATA_ROOT="$T/with space" "$B/gp-batch" -c "$C" -n 2 -j 2 --population=30 --generations=2 lab:dev:evolution:quartic 2>/dev/null
check "a data root whose path has a space" test "$(awk '$2 == 2' "$T/with space/lab/dev/evolution/quartic/batch-001/data/statistics/text/summary.txt" | wc -l)" -eq 2
check "gp-batch --help" sh -c "'$B/gp-batch' --help | grep -q '^usage: gp-batch'"
check "gp-batch --version" sh -c "'$B/gp-batch' --version | grep -q '^gp-batch (gp toolkit) [0-9]'"
fails_with 2 "no batch address" "gp-batch without an address is a usage error" "$B/gp-batch" -c "$C" -n 1
fails_with 2 "needs a positive count" "gp-batch -n 0 is a usage error" "$B/gp-batch" -c "$C" -n 0 lab:dev:evolution:quartic

done_testing
