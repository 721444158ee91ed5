#!/bin/sh
# The source tree keeps its own rules: each unit test file is named after
# the library source it tests, gp-toolkit(7)'s map names every source, and
# the build keeps the objects it links.
. tests/sh/tap.sh

# tests/unit/test_DIR_FILE.cc tests lib/DIR/FILE.cc (or a header-only
# lib/DIR/FILE.hpp).
misnamed=$(for f in tests/unit/test_*.cc; do
	n=${f#tests/unit/test_} n=${n%.cc} d=${n%%_*} b=${n#*_}
	[ -f "lib/$d/$b.cc" ] || [ -f "lib/$d/$b.hpp" ] || echo "$f"
done)
check "every unit test file is named after its library source${misnamed:+ (not: $misnamed)}" test -z "$misnamed"

# Objects of the tools, tests and benchmarks outlive their linking (make
# deletes intermediate files otherwise), so a library change only relinks.
make -pq build 2>/dev/null | sed -n 's/^\.SECONDARY://p' | tr ' ' '\n' >"$T/secondary"
check "the tools', tests' and benchmarks' objects are kept after linking" sh -c \
	"grep -qx bin/gp-sim.o '$T/secondary' && grep -qx tests/unit/test_gp_rng.o '$T/secondary' && grep -qx bench/gp_bench.o '$T/secondary'"

# gp-toolkit(7)'s map names every library source in its room.
missing=$(for f in lib/*/*.cc; do
	d=${f#lib/} d=${d%%/*} b=${f##*/} b=${b%.cc}
	awk -v d="$d" -v b="$b" '/^\.It Pa lib\// { room = $3 } room == "lib/" d "/" && /^\.Pq Pa / {
		for (i = 3; i <= NF; i++) { w = $i; sub(/[,.;]$/, "", w); if (w == b) found = 1 } } END { exit !found }' \
		share/man/man7/gp-toolkit.7 || echo "$f"
done)
check "gp-toolkit(7) names every library source in its directory${missing:+ (missing: $missing)}" test -z "$missing"

done_testing
