#!/bin/sh
# gp-address against the shared table of addresses, and the confinement
# rule through every tool that writes the data root: a batch directory or a
# visualisation category that is a symbolic link to elsewhere is refused,
# naming the address and the link, and nothing is written there.
. tests/sh/tap.sh
R=$T/root O=$T/elsewhere
mkdir -p "$R" "$O"
R=$(cd "$R" && pwd -P) O=$(cd "$O" && pwd -P)
export GP_DATA_ROOT="$R"
C=$S/configs/quartic.cfg

# Every row of tests/fixtures/addresses.txt, through the tool.
tab=$(printf '\t')
rows=0 bad=
while IFS="$tab" read -r address want; do
	case $address in ''|'#'*) continue ;; esac
	rows=$((rows + 1))
	got=$("$B/gp-address" -- "$address" 2>"$T/err")
	st=$?
	case $want in
	error:*)
		msg=$(sed -n '1s/^gp-address: address "[^"]*": /error: /p' "$T/err")
		[ "$st" -eq 2 ] && [ "$msg" = "$want" ] || bad="$bad [$address: status $st, $msg]"
		;;
	*) [ "$st" -eq 0 ] && [ "$got" = "$R/$want" ] || bad="$bad [$address: status $st, $got]" ;;
	esac
done <tests/fixtures/addresses.txt
if [ "$rows" -gt 20 ] && [ -z "$bad" ]; then ok "gp-address answers all $rows rows of the shared table"; else not_ok "shared table:$bad"; fi

mkdir -p "$R/j/s/evolution/biped/batch-001"
check "-a gives the address of a directory" test "$("$B/gp-address" -a "$R/j/s/evolution/biped/batch-001")" = j:s:evolution:biped.batch-001
check "--visualisation makes a run's picture address" \
	test "$("$B/gp-address" --visualisation ghost:png j:s:evolution:biped.batch-001:run-002)" = j:s:visualisation:biped.batch-001:run-002:ghost:png
check "--generation reads digits only" test "$("$B/gp-address" --generation gen-012.sx)" = 12
fails_with 1 "not a generation file name" "--generation refuses another name" "$B/gp-address" --generation gen-notes.sx
check "--failed-fitness is the C++ constant" test "$("$B/gp-address" --failed-fitness)" = -1e+30
# --run: a driver's start in one call, for an address and for a path.
out=$("$B/gp-address" --run st:s:evolution:quartic.batch-001:run-001)
d=$R/st/s/evolution/quartic/batch-001/run-001
check "--run names the share directory as --share does" test "$(printf '%s\n' "$out" | sed -n 's/^share //p')" = "$("$B/gp-address" --share)"
check "--run resolves an address to its run directory" test "$(printf '%s\n' "$out" | sed -n 's/^run //p')" = "$d"
check "--run gives the whole layout under the run" \
	test "$(printf '%s\n' "$out" | sed '1,2d')" = "$("$B/gp-address" --layout "$d")"
check "--run makes the run's directories and its work directory" \
	test -d "$d/syntax/text" -a -d "$d/statistics/text" -a -d "$d/raw/text" -a -d "$d/raw/text/tmp"
check "--run takes a path too" test "$(cd "$R" && "$B/gp-address" --run ./p/run | sed -n 's/^run //p')" = "$R/p/run"
fails_with 2 "level 5 (batch) is missing" "--run refuses a malformed address as a usage error" \
	"$B/gp-address" --run lab:dev:evolution:quartic:batch-001:run-001
: >"$R/plain"
fails_with 1 "cannot create $R/plain/run" "--run says which run it cannot make" "$B/gp-address" --run "$R/plain/run"
ln -s "$R/j/s" "$R/j/t"
check "a link that stays inside the root is followed" test "$("$B/gp-address" j:t:evolution)" = "$R/j/s/evolution"

# A batch directory linked to elsewhere.
mkdir -p "$R/lab/dev/evolution/quartic" "$O/batch"
ln -s "$O/batch" "$R/lab/dev/evolution/quartic/batch-001"
link=$R/lab/dev/evolution/quartic/batch-001
fails_with 1 "address \"lab:dev:evolution:quartic.batch-001\": symbolic link $link leads outside the data root" \
	"gp-batch refuses a symlinked batch directory, naming the address and the link" \
	"$B/gp-batch" -c "$C" -n 1 --generations=1 --population=10 lab:dev:evolution:quartic.batch-001
fails_with 1 "symbolic link $link leads outside" "gp-evolve refuses a run address under it" \
	"$B/gp-evolve" -c "$C" --generations=1 --population=10 lab:dev:evolution:quartic.batch-001:run-001
fails_with 1 "symbolic link $link leads outside" "gp-evolve refuses a path through it too" \
	"$B/gp-evolve" -c "$C" --generations=1 --population=10 "$link/run-001"
check "nothing was written outside the root" test -z "$(ls -A "$O/batch")"

# A visualisation category linked to elsewhere.
"$B/gp-evolve" -c "$C" -s 3 --generations=2 --population=20 lab:dev:evolution:quartic.batch-002:run-001 2>/dev/null
check "a run to plot" test -s "$R/lab/dev/evolution/quartic/batch-002/run-001/statistics/text/table.txt"
mkdir -p "$O/vis"
ln -s "$O/vis" "$R/lab/dev/visualisation"
fails_with 1 "symbolic link $R/lab/dev/visualisation leads outside" "gp-plot refuses a symlinked visualisation category" \
	"$B/gp-plot" lab:dev:evolution:quartic.batch-002:run-001
fails_with 1 "address \"lab:dev:visualisation:quartic.batch-002:run-001:still:png\": symbolic link" \
	"ghost-render refuses an output address under it" \
	"$B/ghost-render" --trace tests/fixtures/render/slide.trace --size 32x24 -o lab:dev:visualisation:quartic.batch-002:run-001:still:png
check "nothing was drawn outside the root" test -z "$(ls -A "$O/vis")"
fails_with 2 "level 5 (batch) is missing" "a malformed address is a usage error in the drivers too" \
	"$B/gp-evolve" -c "$C" lab:dev:evolution:quartic:batch-001:run-001

done_testing
