#!/bin/sh
# make install: the installed tools find their data and each other from any
# directory, with no trace of the source tree.
. tests/sh/tap.sh
unset GP_SHARE
P=$T/prefix
make -s install PREFIX="$P" >"$T/install.out" 2>&1
check "make install PREFIX=... succeeds" test $? -eq 0
for t in gp-init gp-sim gp-select gp-breed gp-evolve gp-batch gp-blend ghost-render gp-plot gp-address pls pcp prm gp-tui gp-view; do
	check "$t is installed" test -x "$P/bin/$t"
done
for f in characters/biped-walk.sx configs/biped-walk.cfg blends/walker.sx blends/README awk/table.awk sh/gp-functions.sh view/view.js view/view.css; do
	check "share/gp/$f is installed" test -s "$P/share/gp/$f"
done
check "man pages in sections 1, 5 and 7" sh -c "test -s '$P/share/man/man1/gp-evolve.1' && test -s '$P/share/man/man5/gp-character.5' && test -s '$P/share/man/man7/gp-address.7'"

# From elsewhere, with the source tree out of reach of the tools' paths.
cd "$T" || exit 1
"$P/bin/gp-evolve" -c "$P/share/gp/configs/quartic.cfg" -s 1 --population=50 --generations=3 run 2>"$T/evolve.err"
check "the installed gp-evolve runs the quartic from another directory" test -s run/syntax/text/final.sx -a -s run/statistics/text/table.txt
check "and its config names its own copy of the installed character" sh -c \
	"grep -qx 'character character.sx' run/raw/text/config.cfg && cmp -s run/raw/text/character.sx '$P/share/gp/characters/quartic.sx'"
"$P/bin/gp-evolve" -c quartic -s 1 --population=30 --generations=2 byname 2>"$T/byname.err"
check "-c quartic finds the installed shipped config by name from another directory" test -s byname/syntax/text/best.sx
"$P/bin/gp-init" -c quartic.cfg --print-config >byname.cfg 2>&1
check "and so does -c quartic.cfg" grep -qx "population 500" byname.cfg
"$P/bin/ghost-render" -c "$P/share/gp/configs/biped-walk.cfg" --size 64x36 -o walker.png "$P/share/gp/blends/walker.sx" 2>"$T/render.err"
check "the installed ghost-render replays the installed walker without a warning" test -s walker.png -a ! -s "$T/render.err"
mkdir -p "$T/vroot"
GP_DATA_ROOT=$T/vroot "$P/bin/gp-view" --port 0 -q >"$T/view.out" 2>&1 &
vpid=$!
# It prints its URL once it listens: up to 30 s on a loaded machine.
url=
for _ in $(seq 60); do
	url=$(sed -n 's/^gp-view: serving .* at //p' "$T/view.out")
	[ -n "$url" ] && break
	sleep 0.5
done
check "the installed gp-view starts and prints its URL" test -n "$url"
check "and serves its page script and three.js" python3 -c "import sys, urllib.request as u
sys.exit(not (b'gp-data' in u.urlopen(sys.argv[1] + 'static/view.js').read() and b'REVISION' in u.urlopen(sys.argv[1] + 'three/three.min.js').read()))" "$url"
kill "$vpid" 2>/dev/null; wait "$vpid" 2>/dev/null
done_testing
