#!/bin/sh
# Memory: the largest resident set of gp-sim, gp-select and gp-breed on one
# generation of 100 000 quartic individuals, beside the size of the stream.
cd "$(dirname "$0")/.." || exit 1
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
cfg=share/configs/quartic.cfg
n=100000
bin/gp-init -c "$cfg" -s 1 --population=$n >"$tmp/pop.sx" || exit 1
mb=$(awk -v b="$(wc -c <"$tmp/pop.sx")" 'BEGIN { printf "%.1f", b / 1048576 }')
sim=$(python3 bench/maxrss.py "$tmp/scored.sx" bin/gp-sim -c "$cfg" -g 1 "$tmp/pop.sx") || exit 1
sel=$(python3 bench/maxrss.py "$tmp/parents.sx" bin/gp-select -c "$cfg" -g 1 "$tmp/scored.sx") || exit 1
# gp-breed makes as many children as it has parents (the population the
# config names would be 500): each parent held once, children written as made.
breed=$(python3 bench/maxrss.py "$tmp/children.sx" bin/gp-breed -c "$cfg" -g 1 --population=$n "$tmp/parents.sx") || exit 1
printf 'memory\tpopulation %d (%s MB of records): max RSS gp-sim %s MB, gp-select %s MB, gp-breed %s MB (%d children)\n' \
	"$n" "$mb" "$sim" "$sel" "$breed" "$(grep -c '^(ind ' "$tmp/children.sx")"
