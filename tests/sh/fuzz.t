#!/bin/sh
# The kept fuzz inputs (tests/fuzz/corpus: what `make fuzz` found that
# adds coverage; tests/fuzz/regress: inputs that once crashed, hung or
# broke a round trip) replayed through the same entries as the fuzzer,
# built by g++ (tests/fuzz/replay).  Each target's inputs go through
# without an abort, in bounded time.
. tests/sh/tap.sh
R=tests/fuzz/replay
for t in config character records; do
	set --
	for f in tests/fuzz/corpus/$t/* tests/fuzz/regress/$t/*; do [ -f "$f" ] && set -- "$@" "$f"; done
	timeout 300 "$R" "$t" "$@" 2>"$T/err"
	st=$?
	check "$t: $# kept inputs replay (status $st$( [ "$st" -eq 0 ] || echo ", at $(grep '^replay:' "$T/err" | tail -n 1)"))" \
		test "$st" -eq 0 -a "$#" -gt 0
	for f in tests/fuzz/regress/$t/*; do
		[ -f "$f" ] || continue
		timeout 60 "$R" "$t" "$f" 2>"$T/err"
		st=$?
		check "$t: ${f##*/} (status $st: $(grep -v '^replay:' "$T/err" | head -c 200))" test "$st" -eq 0
	done
done
# The replay refuses an unknown target.
fails_with 2 "usage: replay" "replay names its targets" "$R" nonsense
kb=$(du -sk tests/fuzz/corpus tests/fuzz/regress | awk '{ s += $1 } END { print s }')
check "the kept inputs are small ($kb KB)" test "$kb" -le 400
done_testing
