#!/bin/sh
# bench/swim.sh: evolves the swimmer (share/configs/swimmer.cfg) for one seed and
# measures how far its best gets through the water in maxSteps steps, in
# body lengths, from the replay's trace; writes the run, the trace and a
# ghost image under DIR (default a fresh directory in /tmp) and prints
# "swim.KEY VALUE" lines.  Long: run it under nice -n 19.
usage() {
	cat <<USAGE
usage: bench/swim.sh [-s SEED] [-j J] [--KEY=VALUE ...] [DIR]
Evolves the swimmer with seed SEED (default 1), J threads (default 2), and
reports its best's travel: body lengths forward in maxSteps steps (aim >= 5),
with the run's wall and CPU seconds.
USAGE
}
here=$(cd "$(dirname "$0")/.." && pwd)
bin=$here/bin
seed=1 jobs=2 dir= overrides=
while [ $# -gt 0 ]; do
	case $1 in
	-h|--help) usage; exit 0 ;;
	-s) [ $# -ge 2 ] || { usage >&2; exit 2; }; seed=$2; shift ;;
	-j) [ $# -ge 2 ] || { usage >&2; exit 2; }; jobs=$2; shift ;;
	--*=*) overrides="$overrides $1" ;;
	-*) echo "swim: unknown option '$1'" >&2; usage >&2; exit 2 ;;
	*) [ -z "$dir" ] || { usage >&2; exit 2; }; dir=$1 ;;
	esac
	shift
done
[ -n "$dir" ] || dir=$(mktemp -d "${TMPDIR:-/tmp}/swim.XXXXXX") || exit 1
cfg=$here/share/configs/swimmer.cfg
start=$(date +%s)
cpu0=$(awk '{ print $14 + $15 + $16 + $17 }' /proc/$$/stat)
# shellcheck disable=SC2086
"$bin/gp-evolve" -c "$cfg" -s "$seed" -j "$jobs" $overrides "$dir/run" || exit 1
end=$(date +%s)
# shellcheck disable=SC2086
"$bin/gp-sim" -c "$cfg" -s "$seed" $overrides --trace "$dir/best.trace" "$dir/run/syntax/text/best.sx" >"$dir/best.sx" || exit 1
# shellcheck disable=SC2086
"$bin/ghost-render" -c "$cfg" -s "$seed" $overrides --size 960x540 -o "$dir/best.png" "$dir/run/syntax/text/best.sx" || exit 1
awk -v wall=$((end - start)) -v dir="$dir" '
	NR == 1 { for (i = 1; i <= NF; i++) if ($i == "(body" && $(i + 1) == "box") length_ = $(i + 4) + 0 }
	/^\(frame/ { n++; for (i = 1; i <= NF; i++) if ($i == "(body") { z = $(i + 3); if (n == 1) z0 = z } }
	END {
		printf "swim.steps %d\nswim.distance %.3f\nswim.body_lengths %.2f (aim >= 5)\n", n, z - z0, (z - z0) / length_
		printf "swim.wall_seconds %d\nswim.dir %s\n", wall, dir
	}' "$dir/best.trace"
awk '{ printf "swim.run_cpu_seconds %.1f\n", ($14 + $15 + $16 + $17 - c) / 100 }' c="$cpu0" /proc/$$/stat
