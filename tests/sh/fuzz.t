#!/bin/sh
# The kept fuzz inputs (tests/fuzz/corpus/TARGET.tar.gz: what `make fuzz`
# found that adds coverage to the shipped files; tests/fuzz/regress: inputs
# that once crashed, hung or broke a round trip) and the shipped configs
# and characters replayed through the same entries as the fuzzer,
# built by g++ (tests/fuzz/replay).  Each target's inputs go through
# without an abort, in bounded time.
. tests/sh/tap.sh
R=tests/fuzz/replay
for t in config character records; do
	mkdir -p "$T/kept/$t"
	tar -xzf "tests/fuzz/corpus/$t.tar.gz" -C "$T/kept/$t" 2>"$T/err"
	st=$?
	check "$t: the kept inputs unpack$( [ -s "$T/err" ] && echo " ($(head -c 200 "$T/err"))")" test "$st" -eq 0
	case $t in config) seeds=share/configs ;; character) seeds=share/characters ;; records) seeds= ;; esac
	set --
	for f in "$T/kept/$t"/* tests/fuzz/regress/$t/* ${seeds:+$seeds/*}; do [ -f "$f" ] && set -- "$@" "$f"; done
	timeout 300 "$R" "$t" "$@" 2>"$T/err"
	st=$?
	check "$t: $# kept inputs and shipped files replay (status $st$( [ "$st" -eq 0 ] || echo ", at $(grep '^replay:' "$T/err" | tail -n 1)"))" \
		test "$st" -eq 0 -a "$#" -gt 10
	for f in tests/fuzz/regress/$t/*; do
		[ -f "$f" ] || continue
		timeout 60 "$R" "$t" "$f" 2>"$T/err"
		st=$?
		check "$t: ${f##*/} (status $st: $(grep -v '^replay:' "$T/err" | head -c 200))" test "$st" -eq 0
	done
done
# The replay refuses an unknown target.
fails_with 2 "usage: replay" "replay names its targets" "$R" nonsense
kb=$(cat tests/fuzz/corpus/* tests/fuzz/regress/*/* 2>/dev/null | wc -c | awk '{ print int($1 / 1024) }')
check "the kept inputs are small ($kb KB)" test "$kb" -le 400
done_testing
